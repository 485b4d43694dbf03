#include "energy/object_2d.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {

bool projected_rect(const YawBox& box, const Camera& camera, Rect2* rect) {
  const Mat3& K = camera.K;
  const bool upper_triangular = K(1, 0) == 0 && K(2, 0) == 0 && K(2, 1) == 0 && K(2, 2) == 1;
  if (upper_triangular) {
    // The hull's bounding rectangle is the corners' bounding rectangle when all corners
    // are in front of the near plane (the usual case): no clipping, no hull.
    // Corners in the camera frame as centre +- three half-axes: three rotations, not eight.
    double s, c;
    cached_sincos(box.yaw, &s, &c);
    const Mat3& R = camera.cam_from_world;
    const Vec3 centre = mul3(R, box.center);
    const Vec3 ax = mul3(R, Vec3(0.5 * box.size.x() * c, 0.5 * box.size.x() * s, 0.0));
    const Vec3 ay = mul3(R, Vec3(-0.5 * box.size.y() * s, 0.5 * box.size.y() * c, 0.0));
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
    if (in_front) {
      *rect = r;
      return true;
    }
  }
  ConvexPolygon hull;
  projected_hull(box, camera, &hull);
  if (hull.empty()) return false;
  *rect = bounding_rect(hull);
  return true;
}

double projected_iou(const YawBox& box, const Camera& camera, const Rect2& detection,
                     Object2dShape shape) {
  if (shape == Object2dShape::kHull) {
    ConvexPolygon hull;
    projected_hull(box, camera, &hull);
    return hull.empty() ? 0.0 : iou_polygon_rect(hull, detection);
  }
  Rect2 r;
  return projected_rect(box, camera, &r) ? rect_iou(r, detection) : 0.0;
}

double object_2d_energy(const YawBox& box, const Camera& camera, const Rect2& detection,
                        const Rect2* image) {
  Rect2 r;
  if (!projected_rect(box, camera, &r)) return 2.0;
  if (image) {
    // A detector's box stops at the image border; so does the part of the object it saw.
    const Rect2 cut{std::max(r.x1, image->x1), std::max(r.y1, image->y1), std::min(r.x2, image->x2),
                    std::min(r.y2, image->y2)};
    // Wholly outside the frame: the uncut rectangle still says which way is back.
    if (cut.valid()) r = cut;
  }
  return 1.0 - rect_giou(r, detection);
}

void Object2dTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  has_image_ = problem.image_width > 0 && problem.image_height > 0;
  image_ = Rect2{0.0, 0.0, static_cast<double>(problem.image_width), static_cast<double>(problem.image_height)};
  clear_factors(problem.num_nodes());
  object_of_factor_.clear();
  detection_.clear();
  for (int i = 0; i < problem.num_objects(); ++i) {
    if (!problem.objects[i].bbox2d) continue;
    add_factor(problem.object_node(i), kCameraNode);
    object_of_factor_.push_back(i);
    // A box drawn past the border (by hand, or by a detector that does not clip) is
    // compared with the projection as the image shows it, so both are cut alike.
    Rect2 d = *problem.objects[i].bbox2d;
    if (has_image_) {
      const Rect2 cut{std::max(d.x1, image_.x1), std::max(d.y1, image_.y1), std::min(d.x2, image_.x2),
                      std::min(d.y2, image_.y2)};
      if (cut.valid()) d = cut;
    }
    detection_.push_back(d);
  }
  finish_factors();
}

double Object2dTerm::factor_value(int f, const StateView& view) const {
  const int i = object_of_factor_[f];
  if (shape_ == Object2dShape::kHull)
    return 1.0 - projected_iou(view.object(i), view.camera().camera, *problem_->objects[i].bbox2d, shape_);
  return object_2d_energy(view.object(i), view.camera().camera, detection_[f], has_image_ ? &image_ : nullptr);
}

}  // namespace holistic
