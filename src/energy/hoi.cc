#include "energy/hoi.h"

#include <algorithm>
#include <cmath>

namespace holistic {

namespace {

// -log(exp(-m) + exp(-c)), without overflow for large m or c.
double soft_min(double m, double c) { return std::min(m, c) - std::log1p(std::exp(-std::abs(m - c))); }

}  // namespace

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
  const HoiPrior& prior = (*priors_)[e.action];
  const double k = prior.energy(h.joints, h.pose.yaw,
                                prior.anchor_for(view.object(e.object), problem_->objects[e.object].seat_height_fraction,
                                                 h.joints, h.pose.yaw));
  const double c = problem_->hoi_outlier_nats;
  if (!(c > 0)) return k;
  return prior.log_normalizer + soft_min(k - prior.log_normalizer, c);
}

}  // namespace holistic
