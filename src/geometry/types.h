// Basic value types shared by every layer. Units: metres and radians in 3D, pixels in 2D.
#pragma once

#include <Eigen/Core>

namespace holistic {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// An axis-aligned image rectangle in pixels: [x1, y1, x2, y2], x1 < x2, y1 < y2 when valid.
struct Rect2 {
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;
  double width() const { return x2 - x1; }
  double height() const { return y2 - y1; }
  double area() const { return (x2 > x1 && y2 > y1) ? (x2 - x1) * (y2 - y1) : 0.0; }
  bool valid() const { return x2 > x1 && y2 > y1; }
};

// IoU of two rectangles, in [0, 1]; 0 when either is empty.
double rect_iou(const Rect2& a, const Rect2& b);
// Generalised IoU (Rezatofighi et al. 2019): IoU - area(C minus the union) / area(C), C
// the smallest rectangle enclosing both; in [-1, 1], equal to the IoU when one holds the
// other, and still falling as disjoint rectangles move apart (where the IoU is flat 0).
double rect_giou(const Rect2& a, const Rect2& b);

}  // namespace holistic
