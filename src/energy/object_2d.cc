#include "energy/object_2d.h"

namespace holistic {

double projected_iou(const YawBox& box, const Camera& camera, const Rect2& detection,
                     Object2dShape shape) {
  ConvexPolygon hull;
  projected_hull(box, camera, &hull);
  if (hull.empty()) return 0.0;
  return shape == Object2dShape::kHull ? iou_polygon_rect(hull, detection)
                                       : rect_iou(bounding_rect(hull), detection);
}

void Object2dTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  clear_factors(problem.num_nodes());
  object_of_factor_.clear();
  for (int i = 0; i < problem.num_objects(); ++i) {
    if (!problem.objects[i].bbox2d) continue;
    add_factor(problem.object_node(i), kCameraNode);
    object_of_factor_.push_back(i);
  }
  finish_factors();
}

double Object2dTerm::factor_value(int f, const StateView& view) const {
  const int i = object_of_factor_[f];
  return 1.0 - projected_iou(view.object(i), view.camera().camera, *problem_->objects[i].bbox2d, shape_);
}

}  // namespace holistic
