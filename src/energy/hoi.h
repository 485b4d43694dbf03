// Interaction energy (paper eq. 4): for each HOI edge (person, action, object),
// K = -log N3(offset; mu_a, Sigma_a) of the offset from the action's key joint to the
// object's centre in the person's frame (hoi_prior.h).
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
