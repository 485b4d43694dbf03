// Pinhole camera at the world origin (the scene format's frames): world is z up, y forward;
// camera is OpenCV (x right, y down, z forward). x_cam = cam_from_world * x_world.
#pragma once

#include "geometry/box.h"
#include "geometry/polygon.h"
#include "geometry/types.h"

namespace holistic {

// The level camera's rotation: camera x = world x, camera y = -world z, camera z = world y.
Mat3 level_cam_from_world();

// cam_from_world for a camera pitched by `pitch_rad` about world x (positive looks up)
// and rolled by `roll_rad` about its forward axis:
//   world_from_cam = Rx(pitch) * Ry(roll) * level_cam_from_world()^T.
// Positive roll lowers the camera's right side (the image turns counter-clockwise).
Mat3 cam_from_world_from_pitch_roll(double pitch_rad, double roll_rad);

// Inverse of the above for any rotation whose yaw is zero; yaw, if present, is ignored.
void pitch_roll_from_cam_from_world(const Mat3& cam_from_world, double* pitch_rad,
                                    double* roll_rad);

// True when R is orthonormal with determinant +1 within `tol` (max abs entry error).
bool is_rotation(const Mat3& R, double tol = 1e-4);

// m * v written out: Eigen's fixed-size product is an out-of-line call at -O2, and the
// 2D terms project every joint of every proposal. The sums are in the order Eigen 3.4's
// SSE2 product uses (rows 0 and 1 as one packet, row 2 from its second term), so the
// pixels are bit for bit those of `m * v`.
inline Vec3 mul3(const Mat3& m, const Vec3& v) {
  return Vec3(m(0, 0) * v.x() + m(0, 1) * v.y() + m(0, 2) * v.z(),
              m(1, 0) * v.x() + m(1, 1) * v.y() + m(1, 2) * v.z(),
              m(2, 1) * v.y() + m(2, 2) * v.z() + m(2, 0) * v.x());
}

struct Camera {
  Mat3 K = Mat3::Identity();                 // intrinsics, pixels
  Mat3 cam_from_world = level_cam_from_world();

  // Points closer than this in front of the camera (camera z, metres) count as behind.
  static constexpr double kNearM = 0.05;

  Vec3 to_cam(const Vec3& point_in_world) const { return mul3(cam_from_world, point_in_world); }
  // Pixel of a world point; false (pixel untouched) when camera z <= kNearM.
  bool project(const Vec3& point_in_world, Vec2* pixel) const {
    const Vec3 pc = to_cam(point_in_world);
    if (!(pc.z() > kNearM)) return false;
    *pixel = project_cam(pc);
    return true;
  }
  // Pixel of a point already in the camera frame (no near test).
  Vec2 project_cam(const Vec3& point_in_cam) const {
    const Vec3 q = mul3(K, point_in_cam);
    return Vec2(q.x() / q.z(), q.y() / q.z());
  }
  // Unit direction in the world frame of the ray through a pixel.
  Vec3 ray_in_world(const Vec2& pixel) const;
};

// The point where the ray origin + t*dir (t > 0) meets the plane z = z_plane; false when
// the ray is parallel to it or points away.
bool intersect_ray_plane_z(const Vec3& origin, const Vec3& dir, double z_plane, Vec3* hit);

// Convex hull, in pixels, of the projection of the part of `box` in front of the camera's
// near plane (the box is clipped against z_cam = near_m, corners behind are not projected).
// Empty when the whole box is behind the near plane.
void projected_hull(const YawBox& box, const Camera& camera, ConvexPolygon* hull,
                    double near_m = Camera::kNearM);

}  // namespace holistic
