// 2D likelihood of objects (paper eq. 6, first sum): per detected object
//   1 - IoU(detected box, convex hull of the projected 3D box),
// in [0, 1]; 1 when the box is wholly behind the camera.
#pragma once

#include "energy/term.h"

namespace holistic {

class Object2dTerm final : public FactorTerm {
 public:
  std::string_view name() const override { return "objects_2d"; }
  void bind(const Problem& problem, const SceneState& state) override;

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  const Problem* problem_ = nullptr;
  std::vector<int> object_of_factor_;
};

// IoU of a detection with the projected hull of a box (0 when behind the camera).
double projected_iou(const YawBox& box, const Camera& camera, const Rect2& detection);

}  // namespace holistic
