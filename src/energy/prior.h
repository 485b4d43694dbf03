// Size and height priors, the terms that hold depth where the 2D likelihood cannot
// (scaling a box and moving it along its viewing ray leave its projection unchanged):
//   objects: 0.5 * sum_k ((size_k - mean_k) / std_k)^2 from the category table, taking
//            the better of the two width/depth assignments (a box turned 90 degrees);
//   humans:  0.5 * ((scale - 1) / kHumanScaleStd)^2;
//   camera:  0.5 * ((height - kCameraHeightMeanM) / kCameraHeightStdM)^2 on the layout
//            node, height = -floor z.
#pragma once

#include "energy/term.h"

namespace holistic {

constexpr double kHumanScaleStd = 0.07;
constexpr double kCameraHeightMeanM = 1.3;
constexpr double kCameraHeightStdM = 0.4;

class PriorTerm final : public FactorTerm {
 public:
  std::string_view name() const override { return "prior"; }
  void bind(const Problem& problem, const SceneState& state) override;

  static double size_energy(const Vec3& size, const Vec3& mean, const Vec3& std);

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  const Problem* problem_ = nullptr;
};

}  // namespace holistic
