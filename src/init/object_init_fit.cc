#include "init/object_init.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "energy/object_2d.h"
#include "energy/prior.h"

// The per-hypothesis box fit of step 2 (object_init.h): Levenberg-Marquardt on the
// rectangle of the projected box against the detection, with the size prior.
namespace holistic {

namespace {

constexpr int kMaxParams = 7;  // x, y, log sx, log sy, log sz, [z], [yaw]
constexpr int kResiduals = 7;  // 4 rectangle sides, 3 sizes
using ParamVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
using ResVec = Eigen::Matrix<double, kResiduals, 1>;
using Jacobian = Eigen::Matrix<double, kResiduals, Eigen::Dynamic, 0, kResiduals, kMaxParams>;
using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxParams, kMaxParams>;

// The fit of one box under one hypothesis, as a least-squares problem.
class Fitter {
 public:
  Fitter(const FitRequest& q, const ObjectInitOptions& o)
      : q_(q), o_(o), free_z_(!q.support_z), free_yaw_(q.free_yaw) {
    const Rect2& d = q.detection;
    sigma_px_ = o.pixel_sigma_px + o.pixel_sigma_rel * std::hypot(d.width(), d.height());
    n_ = 5 + (free_z_ ? 1 : 0) + (free_yaw_ ? 1 : 0);
  }
  int num_params() const { return n_; }

  YawBox box(const ParamVec& t) const {
    YawBox b;
    for (int k = 0; k < 3; ++k) b.size[k] = std::exp(std::clamp(t[2 + k], -4.0, 2.5));
    int next = 5;
    const double z = free_z_ ? t[next++] : *q_.support_z + 0.5 * b.size.z();
    b.center = Vec3(t[0], t[1], z);
    b.yaw = free_yaw_ ? t[next] : q_.yaw;
    return b;
  }

  // Residuals (pixels over sigma, sizes over the prior spread); false when behind.
  void residuals(const ParamVec& t, ResVec* r) const {
    const YawBox b = box(t);
    Rect2 p;
    if (projected_rect(b, *q_.camera, q_.image_width, q_.image_height, &p)) {
      const Rect2& d = q_.detection;
      (*r)[0] = (p.x1 - d.x1) / sigma_px_;
      (*r)[1] = (p.y1 - d.y1) / sigma_px_;
      (*r)[2] = (p.x2 - d.x2) / sigma_px_;
      (*r)[3] = (q_.bottom_hidden ? std::min(p.y2 - d.y2, 0.0) : p.y2 - d.y2) / sigma_px_;
    } else {
      r->head<4>().setConstant(1e3);
    }
    for (int k = 0; k < 3; ++k) (*r)[4 + k] = (b.size[k] - q_.size_mean_m[k]) / q_.size_std_m[k];
  }

  double half_squared(const ParamVec& t) const {
    ResVec r;
    residuals(t, &r);
    return 0.5 * r.squaredNorm();
  }

  ParamVec start(const YawBox& b) const {
    ParamVec t(n_);
    t[0] = b.center.x();
    t[1] = b.center.y();
    for (int k = 0; k < 3; ++k) t[2 + k] = std::log(b.size[k]);
    int next = 5;
    if (free_z_) t[next++] = b.center.z();
    if (free_yaw_) t[next] = b.yaw;
    return t;
  }

  // Levenberg-Marquardt with forward-difference Jacobians (the rectangle is piecewise
  // smooth in the parameters: which corner is extreme changes, the values do not jump).
  ParamVec solve(ParamVec t) const {
    ResVec r, rt;
    residuals(t, &r);
    double cost = r.squaredNorm();
    double lambda = 1e-3;
    Jacobian J(kResiduals, n_);
    for (int it = 0; it < o_.max_iterations; ++it) {
      for (int k = 0; k < n_; ++k) {
        ParamVec tk = t;
        const double h = 1e-5 * std::max(1.0, std::abs(t[k]));
        tk[k] += h;
        residuals(tk, &rt);
        J.col(k) = (rt - r) / h;
      }
      const Normal A = J.transpose() * J;
      const ParamVec g = J.transpose() * r;
      bool accepted = false;
      double new_cost = cost;
      for (int tries = 0; tries < 16 && !accepted; ++tries) {
        Normal M = A;
        for (int k = 0; k < n_; ++k) M(k, k) += lambda * A(k, k) + 1e-9;
        const ParamVec step = M.ldlt().solve(-g);
        ParamVec tn = t + step;
        residuals(tn, &rt);
        new_cost = rt.squaredNorm();
        if (std::isfinite(new_cost) && new_cost < cost) {
          accepted = true;
          t = tn;
          r = rt;
          lambda = std::max(lambda / 3.0, 1e-7);
        } else {
          lambda *= 4.0;
        }
      }
      if (!accepted) break;
      const double gain = cost - new_cost;
      cost = new_cost;
      if (gain < 1e-9 * (1.0 + cost)) break;
    }
    return t;
  }

 private:
  const FitRequest& q_;
  const ObjectInitOptions& o_;
  bool free_z_, free_yaw_;
  int n_ = 5;
  double sigma_px_ = 1.0;
};

// Half the footprint's extent along the horizontal unit direction u.
double half_extent_along(const Vec3& size, double yaw, const Vec2& u) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return 0.5 * (std::abs(size.x() * (c * u.x() + s * u.y())) + std::abs(size.y() * (-s * u.x() + c * u.y())));
}

// Starting boxes: resting where the bottom edge's ray meets the support plane, and at
// the distance the size prior implies along the detection centre's ray.
std::vector<YawBox> starts(const FitRequest& q) {
  std::vector<YawBox> out;
  if (q.start) {
    out.push_back(*q.start);
    return out;
  }
  const Rect2& d = q.detection;
  const Camera& cam = *q.camera;
  const double fx = cam.K(0, 0), fy = cam.K(1, 1);
  YawBox b;
  b.size = q.size_mean_m;
  b.yaw = q.yaw;
  const bool cut_bottom = (q.image_height > 0 && d.y2 >= q.image_height - 2.0) || q.bottom_hidden;
  const bool cut_top = d.y1 <= 2.0;
  if (q.support_z && !cut_bottom) {
    Vec3 hit;
    const Vec3 ray = cam.ray_in_world(Vec2(0.5 * (d.x1 + d.x2), d.y2));
    if (intersect_ray_plane_z(Vec3::Zero(), ray, *q.support_z, &hit) && hit.head<2>().norm() < 60.0) {
      const Vec2 u = Vec2(ray.x(), ray.y()).normalized();
      const Vec2 c = hit.head<2>() + u * half_extent_along(b.size, b.yaw, u);
      b.center = Vec3(c.x(), c.y(), *q.support_z + 0.5 * b.size.z());
      out.push_back(b);
    }
  }
  // Distance from the box's height in pixels when both ends are seen, else its width.
  const double typical_width = (2.0 / M_PI) * (b.size.x() + b.size.y());
  double dist = (!cut_top && !cut_bottom) ? fy * b.size.z() / d.height() : fx * typical_width / d.width();
  dist = std::clamp(dist, 0.3, 60.0);
  const Vec3 c = cam.ray_in_world(Vec2(0.5 * (d.x1 + d.x2), 0.5 * (d.y1 + d.y2))) * dist;
  b.center = Vec3(c.x(), c.y(), q.support_z ? *q.support_z + 0.5 * b.size.z() : c.z());
  out.push_back(b);
  return out;
}

double fit_cost(const BoxFit& f, const ObjectInitOptions& o) {
  return o.weights.objects_2d * (1.0 - f.iou) + o.weights.prior * f.size_energy;
}

}  // namespace

bool ObjectInitOptions::validate(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "object init: " + m;
    return false;
  };
  if (yaw_hypotheses < 1 || yaw_hypotheses > 360) return fail("yaw_hypotheses must be in [1, 360]");
  if (!(pixel_sigma_px > 0 && pixel_sigma_rel >= 0)) return fail("pixel sigmas must be positive");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(support_lambda >= 0)) return fail("support_lambda must be non-negative");
  std::string why;
  if (!weights.validate(&why)) return fail(why);
  if (!(min_parent_probability >= 0 && min_parent_probability <= 1))
    return fail("min_parent_probability must be in [0, 1]");
  if (!(wall_min_probability >= 0 && wall_min_probability <= 1))
    return fail("wall_min_probability must be in [0, 1]");
  if (support_passes < 0) return fail("support_passes must be non-negative");
  if (!(manhattan_weight >= 0)) return fail("manhattan_weight must be non-negative");
  if (!(yaw_vote_temperature > 0)) return fail("yaw_vote_temperature must be positive");
  if (!(parent_reach_m >= 0)) return fail("parent_reach_m must be non-negative");
  if (!(min_fit_iou >= 0 && min_fit_iou < 1)) return fail("min_fit_iou must be in [0, 1)");
  if (!(occlusion_penalty >= 0 && hidden_bottom_penalty >= 0)) return fail("penalties must be non-negative");

  if (!(min_alignment >= 0 && min_alignment <= 1)) return fail("min_alignment must be in [0, 1]");
  if (std::isinf(room_yaw_rad)) return fail("room_yaw_rad must be finite (or NaN: none)");
  return true;
}


bool projected_rect(const YawBox& box, const Camera& camera, int w, int h, Rect2* rect) {
  Rect2 r;
  if (!holistic::projected_rect(box, camera, &r)) return false;  // the energy's, uncut
  // A detector reports the visible part of an object cut by the image border.
  if (w > 0 && h > 0) {
    r = {std::clamp(r.x1, 0.0, double(w)), std::clamp(r.y1, 0.0, double(h)),
         std::clamp(r.x2, 0.0, double(w)), std::clamp(r.y2, 0.0, double(h))};
  }
  *rect = r;
  return true;
}

BoxFit fit_box(const FitRequest& q, const ObjectInitOptions& o) {
  BoxFit best;
  const Fitter fitter(q, o);
  for (const YawBox& s : starts(q)) {
    const auto t = fitter.solve(fitter.start(s));
    const YawBox b = fitter.box(t);
    BoxFit f;
    f.ls_cost = fitter.half_squared(t);
    Rect2 r;
    f.box = b;
    f.iou = 0.0;
    if (projected_rect(b, *q.camera, q.image_width, q.image_height, &r)) {
      if (q.bottom_hidden) r.y2 = std::min(r.y2, q.detection.y2);  // the visible part
      f.iou = rect_iou(r, q.detection);
    }
    f.size_energy = PriorTerm::size_energy(b.size, q.size_mean_m, q.size_std_m);
    f.fit_cost = fit_cost(f, o);
    f.ok = true;
    if (f.fit_cost < best.fit_cost) best = f;
    // The contact start is the informed one; the distance start is for when it fails.
    if (best.iou > 0.7) break;
  }
  return best;
}

}  // namespace holistic
