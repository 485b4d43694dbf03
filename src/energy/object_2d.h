// 2D likelihood of objects (paper eq. 6, first sum), per detected object, comparing the
// detection with the projection of the 3D box as
//   kRect (default): 1 - GIoU(detection, bounding rectangle of the projected hull cut by
//         the image border), in [0, 2]; 2 when the box is wholly behind the camera.
//         A detector's box bounds the object's image, so at the true 3D box the IoU is 1.
//         The border cut matters for objects the frame cuts: their detection stops at the
//         border, and comparing it with the uncut projection pulls them into the frame.
//         The generalised IoU equals the IoU when one rectangle holds the other and keeps
//         a slope when they are disjoint, where the IoU is flat and an object that has
//         lost its detection would drift freely along its ray;
//   kHull (the paper's wording): 1 - IoU(detection, the convex hull itself), in [0, 1].
//         A hull never fills a rectangle, so its IoU peaks for boxes nearer or larger than
//         the truth: on the office test scene it pulls every object about 0.2 m toward
//         the camera.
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
  std::vector<Rect2> detection_;  // per factor, cut by the image like the projection
  Object2dShape shape_;
  bool has_image_ = false;
  Rect2 image_;
};

// The bounding rectangle (pixels) of the projection of the part of `box` in front of the
// camera; false when none is.
bool projected_rect(const YawBox& box, const Camera& camera, Rect2* rect);

// The bounding rectangle (pixels, intrinsics K upper triangular) of the eight corners
// centre (+-) ax (+-) ay (+-) az, given in the camera frame; false (rect untouched) when a
// corner is nearer than Camera::kNearM. projected_rect's kernel, two corners per
// operation; projected_rect_corners_loop is the plain loop it must match bit for bit.
bool projected_rect_corners(const Vec3& centre, const Vec3& ax, const Vec3& ay, const Vec3& az,
                            const Mat3& K, Rect2* rect);
bool projected_rect_corners_loop(const Vec3& centre, const Vec3& ax, const Vec3& ay, const Vec3& az,
                                 const Mat3& K, Rect2* rect);

// The kRect energy of one detection: 1 - GIoU of the detection with the projected
// rectangle, cut by `image` (pixels) when given.
double object_2d_energy(const YawBox& box, const Camera& camera, const Rect2& detection,
                        const Rect2* image);

// IoU of a detection with the projection of a box (0 when behind the camera).
double projected_iou(const YawBox& box, const Camera& camera, const Rect2& detection,
                     Object2dShape shape = Object2dShape::kRect);

}  // namespace holistic
