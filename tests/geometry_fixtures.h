// Shared helpers of the geometry tests (geometry_test.cc, geometry_camera_test.cc):
// polygon checks independent of the library's own, seeded random shapes, a test camera.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/box.h"
#include "geometry/camera.h"
#include "geometry/polygon.h"
#include "geometry/types.h"

namespace holistic {
namespace testing {

constexpr double kPi = 3.14159265358979323846;
const double kOctagon = 2.0 * (std::sqrt(2.0) - 1.0);

inline ConvexPolygon square(double cx, double cy, double side, double angle) {
  return YawBox{Vec3(cx, cy, 0), Vec3(side, side, 1), angle}.footprint();
}

inline ConvexPolygon reversed(const ConvexPolygon& p) {
  ConvexPolygon r;
  for (int i = p.n - 1; i >= 0; --i) r.push(p.v[i]);
  return r;
}

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

inline double signed_area(const ConvexPolygon& p) {
  double s = 0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++) s += cross2(p.v[j], p.v[i]);
  return 0.5 * s;
}

// True when q is inside or on the polygon, whatever its winding.
inline bool inside(const ConvexPolygon& p, const Vec2& q, double tol) {
  const double sgn = signed_area(p) >= 0 ? 1.0 : -1.0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++) {
    const Vec2 e = p.v[i] - p.v[j];
    if (sgn * cross2(e, q - p.v[j]) < -tol * e.norm()) return false;
  }
  return true;
}

inline bool all_finite(const ConvexPolygon& p) {
  return std::all_of(p.v.begin(), p.v.begin() + p.n, [](const Vec2& q) { return q.allFinite(); });
}

inline ConvexPolygon random_convex(std::mt19937& rng) {
  std::uniform_real_distribution<double> c(-2, 2), r(0.1, 2);
  const Vec2 o(c(rng), c(rng));
  const double rad = r(rng);
  std::uniform_real_distribution<double> u(-rad, rad);
  Vec2 pts[12];
  for (auto& p : pts) p = o + Vec2(u(rng), u(rng));
  ConvexPolygon h;
  convex_hull(pts, 12, &h);
  return h;
}

inline YawBox random_box(std::mt19937& rng) {
  std::uniform_real_distribution<double> c(-1.5, 1.5), s(0.2, 2.0), y(-kPi, kPi);
  return YawBox{Vec3(c(rng), c(rng), c(rng)), Vec3(s(rng), s(rng), s(rng)), y(rng)};
}

// The point of `box` at local coordinates `f` times its size, f in [-0.5, 0.5]^3.
inline Vec3 box_point(const YawBox& box, const Vec3& f) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Vec3 l = f.cwiseProduct(box.size);
  return box.center + Vec3(c * l.x() - s * l.y(), s * l.x() + c * l.y(), l.z());
}

inline Camera test_camera(double pitch = 0, double roll = 0) {
  Camera cam;
  cam.K << 500, 0, 320, 0, 520, 240, 0, 0, 1;
  cam.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
  return cam;
}

}  // namespace testing
}  // namespace holistic
