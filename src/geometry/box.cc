#include "geometry/box.h"

#include "geometry/trig.h"

#include <algorithm>
#include <cmath>

namespace holistic {
namespace {

// Below this |sin| or |cos| of the relative yaw the two footprints are treated as aligned
// rectangles, whose overlap is a product of interval overlaps (exact and much cheaper).
constexpr double kAlignedEps = 1e-12;

inline double interval_overlap(double c1, double h1, double c2, double h2) {
  return std::max(0.0, std::min(c1 + h1, c2 + h2) - std::max(c1 - h1, c2 - h2));
}

inline double z_overlap(const YawBox& a, const YawBox& b) {
  return std::max(0.0, std::min(a.top_z(), b.top_z()) - std::max(a.bottom_z(), b.bottom_z()));
}

}  // namespace

// sqrt, not hypot: sizes are far from overflow and hypot is several times slower.
double YawBox::footprint_radius() const {
  return 0.5 * std::sqrt(size.x() * size.x() + size.y() * size.y());
}

std::array<Vec3, 8> YawBox::corners() const {
  double c, s;
  cached_sincos(yaw, &s, &c);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  const double lx[4] = {-hx, hx, hx, -hx};
  const double ly[4] = {-hy, -hy, hy, hy};
  std::array<Vec3, 8> out;
  for (int i = 0; i < 4; ++i) {
    const double x = center.x() + c * lx[i] - s * ly[i];
    const double y = center.y() + s * lx[i] + c * ly[i];
    out[i] = Vec3(x, y, bottom_z());
    out[i + 4] = Vec3(x, y, top_z());
  }
  return out;
}

ConvexPolygon YawBox::footprint() const {
  double c, s;
  cached_sincos(yaw, &s, &c);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  const double lx[4] = {-hx, hx, hx, -hx};
  const double ly[4] = {-hy, -hy, hy, hy};
  ConvexPolygon p;
  for (int i = 0; i < 4; ++i) {
    p.push(Vec2(center.x() + c * lx[i] - s * ly[i], center.y() + s * lx[i] + c * ly[i]));
  }
  return p;
}

bool YawBox::contains(const Vec3& point_in_world) const {
  // Absorbs rounding so that the box's own corners count as inside.
  constexpr double kTol = 1e-9;
  const Vec3 d = point_in_world - center;
  double c, s;
  cached_sincos(yaw, &s, &c);
  const double lx = c * d.x() + s * d.y();
  const double ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= 0.5 * size.x() + kTol && std::abs(ly) <= 0.5 * size.y() + kTol &&
         std::abs(d.z()) <= 0.5 * size.z() + kTol;
}

double footprint_intersection_area(const YawBox& a, const YawBox& b) {
  const double dx = b.center.x() - a.center.x();
  const double dy = b.center.y() - a.center.y();
  const double r = a.footprint_radius() + b.footprint_radius();
  if (dx * dx + dy * dy >= r * r) return 0.0;

  const double rel = b.yaw - a.yaw;
  double sr, cr;
  cached_sincos(rel, &sr, &cr);
  const bool parallel = std::abs(sr) <= kAlignedEps;
  if (parallel || std::abs(cr) <= kAlignedEps) {
    double sa, ca;
    cached_sincos(a.yaw, &sa, &ca);
    const double lx = ca * dx + sa * dy;  // b's centre in a's frame
    const double ly = -sa * dx + ca * dy;
    const double bx = 0.5 * (parallel ? b.size.x() : b.size.y());
    const double by = 0.5 * (parallel ? b.size.y() : b.size.x());
    return interval_overlap(0.0, 0.5 * a.size.x(), lx, bx) *
           interval_overlap(0.0, 0.5 * a.size.y(), ly, by);
  }
  return convex_intersection_area(a.footprint(), b.footprint());
}

double intersection_volume(const YawBox& a, const YawBox& b) {
  // The z test is the cheapest rejection; the circle test is inside the footprint routine.
  const double dz = z_overlap(a, b);
  if (dz <= 0.0) return 0.0;
  return dz * footprint_intersection_area(a, b);
}

namespace {

// Whether the footprint of `inner` lies within that of `outer` (corners tested in the
// outer box's frame): the common case of a box in a room or a laptop on a desk, decided
// without clipping.
bool footprint_within(const YawBox& inner, const YawBox& outer) {
  double c, s;
  cached_sincos(outer.yaw, &s, &c);
  const double hx = 0.5 * outer.size.x(), hy = 0.5 * outer.size.y();
  const ConvexPolygon fp = inner.footprint();
  for (int k = 0; k < fp.n; ++k) {
    const double dx = fp.v[k].x() - outer.center.x(), dy = fp.v[k].y() - outer.center.y();
    if (std::abs(c * dx + s * dy) > hx || std::abs(-s * dx + c * dy) > hy) return false;
  }
  return true;
}

}  // namespace

double volume_outside(const YawBox& box, const YawBox& container) {
  if (box.bottom_z() >= container.bottom_z() && box.top_z() <= container.top_z() &&
      footprint_within(box, container))
    return 0.0;
  return std::max(0.0, box.volume() - intersection_volume(box, container));
}

double xy_overlap_ratio(const YawBox& child, const YawBox& parent) {
  const double child_area = child.size.x() * child.size.y();
  if (!(child_area > 0.0)) return 0.0;
  if (footprint_within(child, parent)) return 1.0;
  return std::clamp(footprint_intersection_area(child, parent) / child_area, 0.0, 1.0);
}

double iou3d(const YawBox& a, const YawBox& b) {
  const double inter = intersection_volume(a, b);
  const double uni = a.volume() + b.volume() - inter;
  return uni > 0.0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

}  // namespace holistic
