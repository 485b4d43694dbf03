#include "energy/object_2d.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {

double projected_iou(const YawBox& box, const Camera& camera, const Rect2& detection,
                     Object2dShape shape) {
  const Mat3& K = camera.K;
  const bool upper_triangular = K(1, 0) == 0 && K(2, 0) == 0 && K(2, 1) == 0 && K(2, 2) == 1;
  if (shape == Object2dShape::kRect && upper_triangular) {
    // The hull's bounding rectangle is the corners' bounding rectangle when all corners
    // are in front of the near plane (the usual case): no clipping, no hull.
    // Corners in the camera frame as centre +- three half-axes: three rotations, not eight.
    double s, c;
    cached_sincos(box.yaw, &s, &c);
    const Mat3& R = camera.cam_from_world;
    const Vec3 centre = R * box.center;
    const Vec3 ax = R * Vec3(0.5 * box.size.x() * c, 0.5 * box.size.x() * s, 0.0);
    const Vec3 ay = R * Vec3(-0.5 * box.size.y() * s, 0.5 * box.size.y() * c, 0.0);
    const Vec3 az = R.col(2) * (0.5 * box.size.z());
    Rect2 r{INFINITY, INFINITY, -INFINITY, -INFINITY};
    bool in_front = true;
    for (int k = 0; k < 8 && in_front; ++k) {
      const Vec3 x = centre + ((k & 1) ? ax : -ax) + ((k & 2) ? ay : -ay) + ((k & 4) ? az : -az);
      if (!(x.z() >= Camera::kNearM)) {
        in_front = false;
        break;
      }
      const double inv_z = 1.0 / x.z();
      const double u = (K(0, 0) * x.x() + K(0, 1) * x.y()) * inv_z + K(0, 2);
      const double v = K(1, 1) * x.y() * inv_z + K(1, 2);
      r.x1 = std::min(r.x1, u);
      r.y1 = std::min(r.y1, v);
      r.x2 = std::max(r.x2, u);
      r.y2 = std::max(r.y2, v);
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
