// Convex polygons in a plane (the floor's xy-plane in metres, or the image in pixels).
// Fixed capacity, no heap: these run inside the sampler loop.
#pragma once

#include <array>
#include <stdexcept>

#include "geometry/types.h"

namespace holistic {

// A convex polygon with vertices in counter-clockwise order (in a y-up frame; in the
// image's y-down frame the same routines work, the order is then clockwise on screen).
// The capacity is fixed: the polygons here are box footprints and rectangles (4
// vertices), projected box hulls (at most 20) and their intersections (at most the sum
// of the inputs' counts), all within 32. A vertex past the capacity is a programming
// error, reported by std::length_error rather than dropped (which would silently change
// an area).
struct ConvexPolygon {
  static constexpr int kMaxVertices = 32;
  std::array<Vec2, kMaxVertices> v;
  int n = 0;

  void clear() { n = 0; }
  void push(const Vec2& p) {
    if (n >= kMaxVertices) [[unlikely]]
      overflow();
    v[n++] = p;
  }
  bool empty() const { return n < 3; }

 private:
  [[noreturn]] static void overflow();
};

// Area of a simple polygon (absolute value; 0 for fewer than three vertices).
double polygon_area(const ConvexPolygon& poly);

// Intersection of two convex counter-clockwise polygons (Sutherland-Hodgman), written
// to *out, counter-clockwise. Empty when they do not overlap.
void clip_convex(const ConvexPolygon& subject, const ConvexPolygon& clip, ConvexPolygon* out);

// Area of the intersection of two convex counter-clockwise polygons.
double convex_intersection_area(const ConvexPolygon& a, const ConvexPolygon& b);

// Convex hull (Andrew's monotone chain) of n points, counter-clockwise, collinear
// points dropped. More than ConvexPolygon::kMaxVertices points: std::length_error.
void convex_hull(const Vec2* points, int n, ConvexPolygon* out);

// Axis-aligned bounding rectangle of the polygon (an invalid Rect2 when empty).
Rect2 bounding_rect(const ConvexPolygon& poly);

// The rectangle as a counter-clockwise polygon (in a y-up frame).
ConvexPolygon rect_polygon(const Rect2& r);

// IoU in [0, 1] between a convex polygon and an axis-aligned rectangle; 0 when either
// is empty.
double iou_polygon_rect(const ConvexPolygon& poly, const Rect2& rect);

}  // namespace holistic
