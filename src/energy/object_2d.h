// 2D likelihood of objects (paper eq. 6, first sum): per detected object
//   1 - IoU(detected box, projection of the 3D box), in [0, 1]; 1 when the box is wholly
// behind the camera. The projection is compared as
//   kRect (default): the bounding rectangle of the projected convex hull. A detector's box
//         bounds the object's image, so at the true 3D box this IoU is 1;
//   kHull (the paper's wording): the convex hull itself. A hull never fills a rectangle,
//         so its IoU peaks for boxes nearer or larger than the truth: on the office test
//         scene it pulls every object about 0.2 m toward the camera.
#pragma once

#include "energy/term.h"

namespace holistic {

enum class Object2dShape { kRect, kHull };
class Object2dTerm final : public FactorTerm {
 public:
  explicit Object2dTerm(Object2dShape shape = Object2dShape::kRect) : shape_(shape) {}
  std::string_view name() const override { return "objects_2d"; }
  void bind(const Problem& problem, const SceneState& state) override;

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  const Problem* problem_ = nullptr;
  std::vector<int> object_of_factor_;
  Object2dShape shape_;
};

// IoU of a detection with the projection of a box (0 when behind the camera).
double projected_iou(const YawBox& box, const Camera& camera, const Rect2& detection,
                     Object2dShape shape = Object2dShape::kRect);

}  // namespace holistic
