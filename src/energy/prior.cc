#include "energy/prior.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {

double PriorTerm::size_energy(const Vec3& size, const Vec3& mean, const Vec3& std) {
  auto sq = [](double x) { return x * x; };
  const double z = sq((size.z() - mean.z()) / std.z());
  const double straight = sq((size.x() - mean.x()) / std.x()) + sq((size.y() - mean.y()) / std.y());
  const double turned = sq((size.y() - mean.x()) / std.x()) + sq((size.x() - mean.y()) / std.y());
  return 0.5 * (z + std::min(straight, turned));
}

double PriorTerm::size_energy(const Vec3& size, const Vec3& mean, const Vec3& std, double nu) {
  if (!(nu > 0)) return size_energy(size, mean, std);
  // sum_k log(1 + z_k^2 / nu) is the log of a product, so one log per box; and as log is
  // increasing, the better width/depth assignment is the smaller product.
  const double inv = 1.0 / nu;
  auto f = [inv](double s, double m, double sd) {
    const double z = (s - m) / sd;
    return 1.0 + z * z * inv;
  };
  const double z = f(size.z(), mean.z(), std.z());
  const double straight = f(size.x(), mean.x(), std.x()) * f(size.y(), mean.y(), std.y());
  const double turned = f(size.y(), mean.x(), std.x()) * f(size.x(), mean.y(), std.y());
  return 0.5 * nu * std::log(z * std::min(straight, turned));
}

double PriorTerm::wall_energy(const YawBox& layout, const YawBox& observed, double std_m) {
  double c, s;
  cached_sincos(observed.yaw, &s, &c);
  double e = 0;
  for (int axis = 0; axis < 2; ++axis) {
    const Vec2 dir = axis == 0 ? Vec2(c, s) : Vec2(-s, c);
    const double at = dir.dot(layout.center.head<2>()), at_obs = dir.dot(observed.center.head<2>());
    const double half = 0.5 * layout.size[axis], half_obs = 0.5 * observed.size[axis];
    for (double sign : {1.0, -1.0}) {
      const double z = ((at + sign * half) - (at_obs + sign * half_obs)) / std_m;
      e += 0.5 * z * z;
    }
  }
  return e;
}

void PriorTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  clear_factors(problem.num_nodes());
  add_factor(kLayoutNode);  // factor 0: camera height
  // sin and cos of 4 yaw0 once (a hundred fixed angles would crowd the sincos memo).
  yaw_init_sincos_.resize(problem.num_objects());
  for (int i = 0; i < problem.num_objects(); ++i) {
    const double a = 4.0 * problem.objects[i].yaw_init_rad;
    yaw_init_sincos_[i] = {std::sin(a), std::cos(a)};
  }
  for (int i = 0; i < problem.num_objects(); ++i) add_factor(problem.object_node(i));
  for (int j = 0; j < problem.num_humans(); ++j) add_factor(problem.human_node(j));
  finish_factors();
}

double PriorTerm::factor_value(int f, const StateView& view) const {
  auto sq = [](double x) { return x * x; };
  if (f == 0) {
    const double camera = 0.5 * sq((-view.floor_z() - kCameraHeightMeanM) / kCameraHeightStdM);
    if (!problem_->has_layout_observation || !(problem_->layout_wall_std_m > 0)) return camera;
    return camera + wall_energy(view.layout(), problem_->layout_observed, problem_->layout_wall_std_m);
  }
  const int i = f - 1;
  if (i < problem_->num_objects()) {
    const ObjectObservation& o = problem_->objects[i];
    const YawBox& b = view.object(i);
    double e = size_energy(b.size, o.size_mean_m, o.size_std_m, problem_->size_prior_nu);
    const double s = problem_->yaw_init_std_rad;
    if (s > 0 && std::isfinite(o.yaw_init_rad)) {
      // cos 4(a - b) from memoised sines and cosines: a std::cos here was 4 % of a proposal.
      double sa, ca;
      cached_sincos(4.0 * b.yaw, &sa, &ca);
      const double sb = yaw_init_sincos_[i].s, cb = yaw_init_sincos_[i].c;
      e += (1.0 - (ca * cb + sa * sb)) / (16.0 * s * s);
    }
    return e;
  }
  const int j = i - problem_->num_objects();
  return 0.5 * sq((view.human(j).pose.scale / problem_->humans[j].reference_scale - 1.0) / kHumanScaleStd);
}

}  // namespace holistic
