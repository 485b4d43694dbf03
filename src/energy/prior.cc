#include "energy/prior.h"

#include <algorithm>

namespace holistic {

double PriorTerm::size_energy(const Vec3& size, const Vec3& mean, const Vec3& std) {
  auto sq = [](double x) { return x * x; };
  const double z = sq((size.z() - mean.z()) / std.z());
  const double straight = sq((size.x() - mean.x()) / std.x()) + sq((size.y() - mean.y()) / std.y());
  const double turned = sq((size.y() - mean.x()) / std.x()) + sq((size.x() - mean.y()) / std.y());
  return 0.5 * (z + std::min(straight, turned));
}

void PriorTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  clear_factors(problem.num_nodes());
  add_factor(kLayoutNode);  // factor 0: camera height
  for (int i = 0; i < problem.num_objects(); ++i) add_factor(problem.object_node(i));
  for (int j = 0; j < problem.num_humans(); ++j) add_factor(problem.human_node(j));
  finish_factors();
}

double PriorTerm::factor_value(int f, const StateView& view) const {
  auto sq = [](double x) { return x * x; };
  if (f == 0) return 0.5 * sq((-view.floor_z() - kCameraHeightMeanM) / kCameraHeightStdM);
  const int i = f - 1;
  if (i < problem_->num_objects()) {
    const ObjectObservation& o = problem_->objects[i];
    return size_energy(view.object(i).size, o.size_mean_m, o.size_std_m);
  }
  const int j = i - problem_->num_objects();
  return 0.5 * sq((view.human(j).pose.scale - 1.0) / kHumanScaleStd);
}

}  // namespace holistic
