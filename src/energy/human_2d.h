// 2D likelihood of humans (paper eq. 6, second sum): per person with keypoints, the
// confidence-weighted mean pixel distance between projected 3D joints and the observed
// keypoints. A joint behind the camera counts as one image diagonal away.
#pragma once

#include "energy/term.h"

namespace holistic {

class Human2dTerm final : public FactorTerm {
 public:
  std::string_view name() const override { return "humans_2d"; }
  void bind(const Problem& problem, const SceneState& state) override;

  // The mean pixel error of world joints against keypoints (0 when none is visible).
  static double pixel_error(const Joints3& joints_in_world, const Camera& camera,
                            const Keypoints2& keypoints, double behind_penalty_px);
  // The same, one joint at a time through Camera::project (the reference the paired
  // kernel above is tested against, bit for bit).
  static double pixel_error_plain(const Joints3& joints_in_world, const Camera& camera,
                                  const Keypoints2& keypoints, double behind_penalty_px);

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  const Problem* problem_ = nullptr;
  std::vector<int> human_of_factor_;
  double behind_penalty_px_ = 1000.0;
};

}  // namespace holistic
