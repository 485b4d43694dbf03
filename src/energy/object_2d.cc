#include "energy/object_2d.h"

#include <algorithm>
#include <cmath>

namespace holistic {

double projected_iou(const YawBox& box, const Camera& camera, const Rect2& detection,
                     Object2dShape shape) {
  if (shape == Object2dShape::kRect) {
    // The hull's bounding rectangle is the corners' bounding rectangle when all corners
    // are in front of the near plane (the usual case): no clipping, no hull.
    const std::array<Vec3, 8> corners = box.corners();
    Rect2 r{INFINITY, INFINITY, -INFINITY, -INFINITY};
    bool in_front = true;
    for (const Vec3& c : corners) {
      const Vec3 x = camera.cam_from_world * c;
      if (!(x.z() >= Camera::kNearM)) {
        in_front = false;
        break;
      }
      const Vec2 uv = camera.project_cam(x);
      r.x1 = std::min(r.x1, uv.x());
      r.y1 = std::min(r.y1, uv.y());
      r.x2 = std::max(r.x2, uv.x());
      r.y2 = std::max(r.y2, uv.y());
    }
    if (in_front) return rect_iou(r, detection);
  }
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
