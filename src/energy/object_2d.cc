#include "energy/object_2d.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {

namespace {

// Two doubles, one per corner: GCC/Clang vector extensions, whose + - * / and compares
// are the scalar IEEE operations lane by lane (SSE2 on x86-64).
typedef double Pair __attribute__((vector_size(16)));
typedef long long PairMask __attribute__((vector_size(16)));

inline Pair splat(double x) { return Pair{x, x}; }
// std::min(a, b) and std::max(a, b) lane by lane: b when b < a (b > a), else a. A NaN in
// b is never taken, as in the scalar loop.
inline Pair pair_min(Pair a, Pair b) { return (b < a) ? b : a; }
inline Pair pair_max(Pair a, Pair b) { return (b > a) ? b : a; }

// projected_rect_corners, inlined into projected_rect (a call passes the four vectors
// through memory).
[[gnu::always_inline]] inline bool corners_paired(const Vec3& centre, const Vec3& ax, const Vec3& ay,
                                                  const Vec3& az, const Mat3& K, Rect2* rect) {
  // The corners centre (+-) ax (+-) ay (+-) az, summed in that order; corner k takes +ax
  // when bit 0 of k is set, +ay for bit 1, +az for bit 2. Lane l of pair m is corner
  // l + 2m: the x-sign is the lane, so each level of the sum is shared by the corners
  // below it (42 additions instead of 72).
  const Pair sx = {-1.0, 1.0};
  Pair level1[3], level2[2][3], x[4][3];
  // (Unrolled by hand-placed pragmas: at -O2 the compiler keeps these loops and the
  // arrays they fill in memory.)
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) level1[i] = splat(centre[i]) + sx * splat(ax[i]);
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
    level2[0][i] = level1[i] + splat(-ay[i]);
    level2[1][i] = level1[i] + splat(ay[i]);
  }
#pragma GCC unroll 4
  for (int m = 0; m < 4; ++m)
#pragma GCC unroll 3
    for (int i = 0; i < 3; ++i) x[m][i] = level2[m & 1][i] + splat((m & 2) ? az[i] : -az[i]);
  const Pair k00 = splat(K(0, 0)), k01 = splat(K(0, 1)), k02 = splat(K(0, 2));
  const Pair k11 = splat(K(1, 1)), k12 = splat(K(1, 2)), one = splat(1.0), near = splat(Camera::kNearM);
  Pair x1 = splat(INFINITY), y1 = splat(INFINITY), x2 = splat(-INFINITY), y2 = splat(-INFINITY);
  PairMask in_front = {-1, -1};
#pragma GCC unroll 4
  for (int m = 0; m < 4; ++m) {
    in_front &= (x[m][2] >= near);
    const Pair inv_z = one / x[m][2];
    const Pair u = (k00 * x[m][0] + k01 * x[m][1]) * inv_z + k02;
    const Pair v = k11 * x[m][1] * inv_z + k12;
    x1 = pair_min(x1, u);
    y1 = pair_min(y1, v);
    x2 = pair_max(x2, u);
    y2 = pair_max(y2, v);
  }
  if (!(in_front[0] && in_front[1])) return false;
  // The two lanes' extremes: the same as the extremes over all eight in corner order
  // (NaNs were never taken; a -0 against a +0 could tell the orders apart, which the
  // caller rules out).
  *rect = Rect2{std::min(x1[0], x1[1]), std::min(y1[0], y1[1]), std::max(x2[0], x2[1]),
                std::max(y2[0], y2[1])};
  return true;
}

}  // namespace

bool projected_rect_corners(const Vec3& centre, const Vec3& ax, const Vec3& ay, const Vec3& az,
                            const Mat3& K, Rect2* rect) {
  return corners_paired(centre, ax, ay, az, K, rect);
}

bool projected_rect_corners_loop(const Vec3& centre, const Vec3& ax, const Vec3& ay, const Vec3& az,
                                 const Mat3& K, Rect2* rect) {
  Rect2 r{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (int k = 0; k < 8; ++k) {
    const Vec3 x = centre + ((k & 1) ? ax : -ax) + ((k & 2) ? ay : -ay) + ((k & 4) ? az : -az);
    if (!(x.z() >= Camera::kNearM)) return false;
    const double inv_z = 1.0 / x.z();
    const double u = (K(0, 0) * x.x() + K(0, 1) * x.y()) * inv_z + K(0, 2);
    const double v = K(1, 1) * x.y() * inv_z + K(1, 2);
    r.x1 = std::min(r.x1, u);
    r.y1 = std::min(r.y1, v);
    r.x2 = std::max(r.x2, u);
    r.y2 = std::max(r.y2, v);
  }
  *rect = r;
  return true;
}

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
    // Pixels of -0 (only a principal point of -0 gives them) take the loop, whose order
    // of min and max decides between -0 and +0.
    const bool paired = !std::signbit(K(0, 2)) && !std::signbit(K(1, 2));
    if (paired ? corners_paired(centre, ax, ay, az, K, rect)
               : projected_rect_corners_loop(centre, ax, ay, az, K, rect))
      return true;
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
