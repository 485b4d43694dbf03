// Interaction energy (paper eq. 4): for each HOI edge (person, action, object),
// K = -log N3(offset; mu_a, Sigma_a) of the offset from the action's key joint to the
// object's anchor in the person's frame (hoi_prior.h: the centre, or for sit the seat's
// place the person sits on).
//
// With problem.hoi_outlier_nats = C > 0 the factor is robust: with m = K - K_min (half
// the squared Mahalanobis distance), it is K_min - log(exp(-m) + exp(-C)), the Gaussian
// near the mean and flat (K_min + C) far from it. An edge is a hypothesis (a detected
// action, matched to the nearest object of a fitting category), and a wrong one, with a
// hand-held prior of a few centimetres, would otherwise cost hundreds of nats and drag
// an object across the room, away from its detection, into a hand.
#pragma once

#include "energy/hoi_prior.h"
#include "energy/term.h"

namespace holistic {

class HoiTerm final : public FactorTerm {
 public:
  explicit HoiTerm(const HoiPriors& priors = HoiPriors::builtin()) : priors_(&priors) {}
  std::string_view name() const override { return "hoi"; }
  void bind(const Problem& problem, const SceneState& state) override;

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  const HoiPriors* priors_;
  const Problem* problem_ = nullptr;
};

}  // namespace holistic
