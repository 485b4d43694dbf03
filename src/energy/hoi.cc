#include "energy/hoi.h"

namespace holistic {

void HoiTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  clear_factors(problem.num_nodes());
  for (const HoiEdge& e : problem.hoi) add_factor(problem.human_node(e.human), problem.object_node(e.object));
  finish_factors();
}

double HoiTerm::factor_value(int f, const StateView& view) const {
  const HoiEdge& e = problem_->hoi[f];
  if (!priors_->has(e.action)) return 0.0;
  const HumanGeometry& h = view.human(e.human);
  return (*priors_)[e.action].energy(h.joints, h.pose.yaw, view.object(e.object).center);
}

}  // namespace holistic
