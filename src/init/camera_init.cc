#include "init/camera_init.h"
#include "init/camera_init_internal.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "geometry/camera.h"
#include "init/pose_library.h"
#include "scene/categories.h"

namespace holistic {
namespace {

constexpr double kMinJointConfidence = 0.2;
// A human's legs are "long" in the image (standing) when the pelvis-to-ankle drop is at
// least this many torso lengths; a standing template has 1.74, a sitting one about 0.9.
constexpr double kStandingLegToTorso = 1.3;

enum class Posture { kStanding, kSitting, kNone };

double action_p(const SceneHuman& h, const char* name) {
  auto it = h.actions.find(name);
  return it == h.actions.end() ? 0.0 : it->second;
}

bool seen(const Keypoints2& k, int j) { return k.confidence[j] >= kMinJointConfidence; }

Posture posture_of(const SceneHuman& h) {
  if (!h.actions.empty()) {
    if (std::max(action_p(h, "sit"), action_p(h, "sit_at")) >= 0.5) return Posture::kSitting;
    if (std::max(action_p(h, "lie"), action_p(h, "bend")) >= 0.5) return Posture::kNone;
    if (std::max(action_p(h, "stand"), action_p(h, "walk")) >= 0.5) return Posture::kStanding;
  }
  const Keypoints2& k = h.keypoints;
  if (!seen(k, kPelvis) || !seen(k, kThorax)) return Posture::kNone;
  const double torso = (k.uv[kThorax] - k.uv[kPelvis]).norm();
  double drop = 0;
  int n = 0;
  for (int a : {kLeftAnkle, kRightAnkle})
    if (seen(k, a)) {
      drop += k.uv[a].y() - k.uv[kPelvis].y();
      ++n;
    }
  if (n == 0 || torso < 1.0) return Posture::kNone;
  // A short drop may be sitting, kneeling or foreshortening; only the clear case counts.
  return drop / n >= kStandingLegToTorso * torso ? Posture::kStanding : Posture::kNone;
}

bool human_evidence(const SceneHuman& h, int index, const CameraInitOptions& o, HeightEvidence* e) {
  if (!h.keypoint_layout) return false;
  const Posture posture = posture_of(h);
  if (posture == Posture::kNone) return false;
  const Keypoints2& k = h.keypoints;
  Vec2 foot = Vec2::Zero();
  double conf = 0;
  int n = 0;
  for (int a : {kLeftAnkle, kRightAnkle})
    if (seen(k, a)) {
      foot += k.uv[a];
      conf += k.confidence[a];
      ++n;
    }
  if (n == 0) return false;
  foot /= n;
  int top = -1;
  for (int j : {kHeadTop, kNeck, kThorax})
    if (top < 0 && seen(k, j)) top = j;
  if (top < 0 || k.uv[top].y() >= foot.y() - o.min_box_height_px) return false;
  const bool sitting = posture == Posture::kSitting;
  // The standing template, pelvis at its standing height, puts the ankles at their
  // height above the floor; the posture's template, ankles there, puts the rest.
  auto ankle_z = [](const Joints3& j) { return 0.5 * (j[kLeftAnkle].z() + j[kRightAnkle].z()); };
  const double ankle_h = kStandingPelvisHeightM + ankle_z(pose_template(false, kStand));
  const Joints3 t = pose_template(sitting, kStand);
  const double pelvis_h = ankle_h - ankle_z(t);
  e->human = true;
  e->index = index;
  e->foot_px = foot;
  e->top_px = k.uv[top];
  // The templates are an adult of 1.75 m; people are o.stature_ratio of it. A sitter's
  // pelvis is held by the seat, which does not scale with the person.
  const double r = o.stature_ratio;
  e->contact_height_m = r * ankle_h;
  e->top_height_m = (sitting ? pelvis_h : r * pelvis_h) + r * t[top].z();
  // Seats vary in height more than people do in stature.
  e->rel_std = sitting ? 1.5 * o.human_height_rel_std : o.human_height_rel_std;
  e->depth_ratio = 0.0;
  e->top_cut = false;
  e->weight = std::clamp(0.5 * (conf / n + k.confidence[top]), 0.1, 1.0);
  return true;
}

int category_of(const SceneObject& obj) {
  return obj.category >= 0 ? obj.category : CategoryTable::builtin().find(obj.label);
}

bool object_evidence(const SceneObject& obj, int index, int image_w, int image_h,
                     const CameraInitOptions& o, HeightEvidence* e) {
  if (!obj.bbox2d) return false;
  const CategoryTable& table = CategoryTable::builtin();
  const int cat = category_of(obj);
  if (cat == table.unknown_index()) return false;  // a generic prior says nothing
  const Category& c = table[cat];
  const double p_floor = table.support_probability(cat, "floor");
  if (c.small || p_floor < o.min_floor_probability) return false;
  const Rect2& b = *obj.bbox2d;
  if (b.height() < o.min_box_height_px) return false;
  // Cut at the bottom, the contact is unseen; cut at the top, the height is a bound.
  if (image_h > 0 && b.y2 >= image_h - o.border_px) return false;
  const double xc = 0.5 * (b.x1 + b.x2);
  e->human = false;
  e->index = index;
  e->foot_px = Vec2(xc, b.y2);
  e->top_px = Vec2(xc, b.y1);
  e->contact_height_m = 0.0;
  e->top_height_m = c.size_mean_m.z();
  e->rel_std = std::max(c.size_std_m.z() / c.size_mean_m.z(), o.min_object_height_rel_std);
  // Mean extent of the footprint along a viewing direction, over uniform yaw.
  e->depth_ratio = (2.0 / M_PI) * (c.size_mean_m.x() + c.size_mean_m.y()) / c.size_mean_m.z();
  e->top_cut = b.y1 <= o.border_px;
  e->weight = obj.score * p_floor;
  return true;
}

// The bottom of detection i lies inside another detection that reaches lower in the
// image, which may stand in front and hide the real bottom: no floor contact to trust.
bool bottom_maybe_hidden(const Scene& s, size_t i) {
  const Rect2& d = *s.objects[i].bbox2d;
  const double x = 0.5 * (d.x1 + d.x2);
  for (size_t j = 0; j < s.objects.size(); ++j) {
    if (j == i || !s.objects[j].bbox2d) continue;
    const Rect2& e = *s.objects[j].bbox2d;
    if (x > e.x1 && x < e.x2 && d.y2 > e.y1 && e.y2 > d.y2 + 2.0) return true;
  }
  return false;
}

// Height (m) along the line P + t*a at which it passes closest to the ray s*b, for
// a.z() = 1; NaN when the closest point is behind the camera or below P.
double closest_height(const Vec3& p, const Vec3& a, const Vec3& b) {
  const double A = a.dot(a), B = a.dot(b), C = b.dot(b), D = a.dot(p), E = b.dot(p);
  const double den = A * C - B * B;
  if (!(den > 1e-12 * A * C)) return NAN;
  const double t = (B * E - C * D) / den;
  const double s = (A * E - B * D) / den;
  if (!(t > 0.0) || !(s > 0.0)) return NAN;
  return t;
}

}  // namespace

namespace camera_detail {
// The implied height of the top above the contact plane for a camera 1 m above it.
double unit_height(const HeightEvidence& e, const Mat3& K, const Mat3& R) {
  const auto Kt = K.triangularView<Eigen::Upper>();
  const Vec3 df = R.transpose() * Kt.solve(Vec3(e.foot_px.x(), e.foot_px.y(), 1.0));
  const Vec3 dt = R.transpose() * Kt.solve(Vec3(e.top_px.x(), e.top_px.y(), 1.0));
  if (!(df.z() < -1e-6 * df.norm())) return NAN;  // at or above the horizon
  const Vec3 p = df / -df.z();
  double z = closest_height(p, Vec3::UnitZ(), dt);
  if (e.depth_ratio > 0.0) {
    const Vec2 u = Vec2(df.x(), df.y()).normalized();
    const double far = closest_height(p, Vec3(e.depth_ratio * u.x(), e.depth_ratio * u.y(), 1.0), dt);
    if (std::isfinite(far) && !(far >= z)) z = far;
  }
  return z;
}

double cauchy(double e, double c) { return 0.5 * c * c * std::log1p((e * e) / (c * c)); }

void share_category_weights(const std::vector<int>& category, double rho, std::vector<double*>* weights) {
  if (rho == 0.0) return;
  for (size_t i = 0; i < category.size(); ++i) {
    if (category[i] < 0) continue;
    const auto n = std::count(category.begin(), category.end(), category[i]);
    *(*weights)[i] /= 1.0 + static_cast<double>(n - 1) * rho;
  }
}

double height_residual(const HeightEvidence& e, double z, double h) {
  if (!std::isfinite(z)) return NAN;
  const double q = std::max(h - e.contact_height_m, 1e-3);
  const double r = (std::log(q * z) - std::log(e.top_height_m - e.contact_height_m)) / e.rel_std;
  return e.top_cut ? std::max(r, 0.0) : r;
}
}  // namespace camera_detail

namespace {
using camera_detail::cauchy;
using camera_detail::unit_height;

// The objective at fixed angles, minimised over log height unless the height is fixed.
class Objective {
 public:
  Objective(const std::vector<HeightEvidence>& ev, const Mat3& K, const CameraInitOptions& o)
      : ev_(ev), K_(K), o_(o), z_(ev.size()) {}

  // Returns the energy; *height is the height used (in: start or fixed value).
  double evaluate(double pitch, double roll, double* height, bool fixed_height) {
    const Mat3 R = cam_from_world_from_pitch_roll(pitch, roll);
    for (size_t i = 0; i < ev_.size(); ++i) z_[i] = unit_height(ev_[i], K_, R);
    double l = std::log(std::clamp(*height, o_.min_height_m, o_.max_height_m));
    if (!fixed_height) {
      const double lo = std::log(o_.min_height_m), hi = std::log(o_.max_height_m);
      for (int it = 0; it < 12; ++it) {
        double grad = 0, hess = 0;
        accumulate(l, &grad, &hess);
        if (!(hess > 0)) break;
        const double step = std::clamp(-grad / hess, -0.5, 0.5);
        l = std::clamp(l + step, lo, hi);
        if (std::abs(step) < 1e-7) break;
      }
    }
    *height = std::exp(l);
    const double dp = (pitch - o_.pitch_prior_mean_rad) / o_.pitch_prior_std_rad;
    const double dr = (roll - o_.roll_prior_mean_rad) / o_.roll_prior_std_rad;
    return data_energy(*height) + 0.5 * (dp * dp + dr * dr);
  }

  // Residual of item i at height h, in spreads; NaN when the camera cannot see it.
  double residual(size_t i, double h) const { return camera_detail::height_residual(ev_[i], z_[i], h); }
  double unit(size_t i) const { return z_[i]; }

 private:
  double data_energy(double h) const {
    const double c = o_.robust_scale;
    double sum = 0;
    for (size_t i = 0; i < ev_.size(); ++i) {
      const double r = residual(i, h);
      // A floor object the camera would see above the horizon is as unlikely as one
      // three robust scales off.
      sum += ev_[i].weight * cauchy(std::isfinite(r) ? r : 3.0 * c, c);
    }
    const double dh = (h - o_.height_prior_mean_m) / o_.height_prior_std_m;
    return sum + 0.5 * dh * dh;
  }

  // Gauss-Newton on the IRLS-weighted residuals and the height prior, in log height.
  void accumulate(double l, double* grad, double* hess) const {
    const double h = std::exp(l), c = o_.robust_scale;
    for (size_t i = 0; i < ev_.size(); ++i) {
      const double r = residual(i, h);
      if (!std::isfinite(r) || (ev_[i].top_cut && r <= 0.0)) continue;
      const double q = std::max(h - ev_[i].contact_height_m, 1e-3);
      const double g = (h / q) / ev_[i].rel_std;
      const double w = ev_[i].weight / (1.0 + (r * r) / (c * c));
      *grad += w * r * g;
      *hess += w * g * g;
    }
    const double rp = (h - o_.height_prior_mean_m) / o_.height_prior_std_m;
    const double jp = h / o_.height_prior_std_m;
    *grad += rp * jp;
    *hess += jp * jp;
  }

  const std::vector<HeightEvidence>& ev_;
  const Mat3& K_;
  const CameraInitOptions& o_;
  std::vector<double> z_;
};

}  // namespace

bool CameraInitOptions::validate(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = std::string("camera init: ") + m;
    return false;
  };
  if (!(pitch_prior_std_rad > 0 && roll_prior_std_rad > 0 && height_prior_std_m > 0))
    return fail("prior spreads must be positive");
  if (!(height_prior_mean_m > 0)) return fail("height_prior_mean_m must be positive");
  if (!(std::abs(pitch_prior_mean_rad) < M_PI / 2 && std::abs(roll_prior_mean_rad) < M_PI / 2))
    return fail("prior means must lie within (-90, 90) degrees");
  if (!(pitch_min_rad < pitch_max_rad)) return fail("need pitch_min_rad < pitch_max_rad");
  if (!(pitch_min_rad > -M_PI / 2 && pitch_max_rad < M_PI / 2))
    return fail("the pitch range must lie within (-90, 90) degrees");
  if (!(roll_max_rad >= 0 && roll_max_rad < M_PI / 2)) return fail("roll_max_rad must be in [0, pi/2)");
  if (!(coarse_step_rad > 0 && fine_step_rad > 0 && fine_step_rad <= coarse_step_rad))
    return fail("need 0 < fine_step_rad <= coarse_step_rad");
  if (!(min_height_m > 0.1 && max_height_m > min_height_m))
    return fail("need 0.1 < min_height_m < max_height_m");
  if (!(min_floor_probability >= 0 && min_floor_probability <= 1))
    return fail("min_floor_probability must be in [0, 1]");
  if (!(robust_scale > 0)) return fail("robust_scale must be positive");
  if (!(same_category_correlation >= 0 && same_category_correlation <= 1))
    return fail("same_category_correlation must lie in [0, 1]");
  if (!(stature_ratio >= 0.5 && stature_ratio <= 1.5)) return fail("stature_ratio must lie in [0.5, 1.5]");
  if (!(min_object_height_rel_std > 0 && human_height_rel_std > 0))
    return fail("height spreads must be positive");
  if (!(min_box_height_px >= 0 && border_px >= 0)) return fail("pixel thresholds must be non-negative");
  if (!(refine_robust_scale > 0)) return fail("refine_robust_scale must be positive");
  if (!(known_height_m >= 0)) return fail("known_height_m must be non-negative (0: unknown)");
  if (refine_max_evaluations < 0) return fail("refine_max_evaluations must be non-negative");
  return true;
}

std::vector<HeightEvidence> collect_height_evidence(const Scene& scene, const CameraInitOptions& o) {
  std::vector<HeightEvidence> out;
  const int w = scene.image ? scene.image->width : 0, h = scene.image ? scene.image->height : 0;
  HeightEvidence e;
  if (o.use_objects)
    for (size_t i = 0; i < scene.objects.size(); ++i)
      if (object_evidence(scene.objects[i], static_cast<int>(i), w, h, o, &e) &&
          !(o.skip_hidden_bottoms && bottom_maybe_hidden(scene, i)))
        out.push_back(e);
  if (o.use_humans)
    for (size_t j = 0; j < scene.humans.size(); ++j)
      if (human_evidence(scene.humans[j], static_cast<int>(j), o, &e)) out.push_back(e);
  std::vector<int> category;
  std::vector<double*> weights;
  for (HeightEvidence& x : out) {
    category.push_back(x.human ? -1 : category_of(scene.objects[x.index]));
    weights.push_back(&x.weight);
  }
  camera_detail::share_category_weights(category, o.same_category_correlation, &weights);
  return out;
}

double implied_height(const HeightEvidence& item, const Mat3& K, const Mat3& cam_from_world,
                      double camera_height_m) {
  const double z = unit_height(item, K, cam_from_world);
  if (!std::isfinite(z)) return NAN;
  return item.contact_height_m + (camera_height_m - item.contact_height_m) * z;
}

CameraEstimate estimate_camera(const Scene& scene, const CameraInitOptions& o) {
  CameraEstimate est;
  est.evidence = collect_height_evidence(scene, o);
  for (const HeightEvidence& e : est.evidence) (e.human ? est.evidence_humans : est.evidence_objects)++;
  const bool fixed_rotation = scene.has_rotation;
  const bool fixed_height = scene.layout.has_value() || o.known_height_m > 0;
  double pitch = o.pitch_prior_mean_rad, roll = o.roll_prior_mean_rad, height = o.height_prior_mean_m;
  if (fixed_rotation) pitch_roll_from_cam_from_world(scene.camera.cam_from_world, &pitch, &roll);
  if (fixed_height) height = scene.layout ? -scene.layout->bottom_z() : o.known_height_m;
  Objective f(est.evidence, scene.camera.K, o);

  if (fixed_rotation && fixed_height) {
    est.source = "given";
  } else if (est.evidence.empty()) {
    est.source = fixed_rotation ? "given_rotation" : "prior";
  } else if (fixed_rotation) {
    est.source = "given_rotation";
  } else {
    est.source = "estimated";
    // Coarse grid over pitch and roll, then a pattern search down to the fine step.
    double best = INFINITY, best_h = height;
    for (double p = o.pitch_min_rad; p <= o.pitch_max_rad + 1e-12; p += o.coarse_step_rad)
      for (double r = -o.roll_max_rad; r <= o.roll_max_rad + 1e-12; r += o.coarse_step_rad) {
        double h = fixed_height ? height : o.height_prior_mean_m;
        const double v = f.evaluate(p, r, &h, fixed_height);
        if (v < best) {
          best = v;
          pitch = p;
          roll = r;
          best_h = h;
        }
      }
    for (double step = 0.5 * o.coarse_step_rad; step >= o.fine_step_rad;) {
      bool moved = false;
      const double cand[4][2] = {{step, 0}, {-step, 0}, {0, step}, {0, -step}};
      for (const auto& d : cand) {
        const double p = std::clamp(pitch + d[0], o.pitch_min_rad, o.pitch_max_rad);
        const double r = std::clamp(roll + d[1], -o.roll_max_rad, o.roll_max_rad);
        double h = best_h;
        const double v = f.evaluate(p, r, &h, fixed_height);
        if (v < best - 1e-12) {
          best = v;
          pitch = p;
          roll = r;
          best_h = h;
          moved = true;
        }
      }
      if (!moved) step *= 0.5;
    }
    height = best_h;
  }
  // The height at the chosen angles (also fills the per-item implied heights).
  est.energy = f.evaluate(pitch, roll, &height, fixed_height || est.source == "prior");
  est.pitch_rad = pitch;
  est.roll_rad = roll;
  est.height_m = height;
  const Mat3 R = cam_from_world_from_pitch_roll(pitch, roll);
  const Mat3 Ruse = fixed_rotation ? scene.camera.cam_from_world : R;
  for (const HeightEvidence& e : est.evidence)
    est.implied_height_m.push_back(implied_height(e, scene.camera.K, Ruse, height));
  return est;
}

}  // namespace holistic
