// Geometry layer: hand-computed values and seeded property tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include "geometry/box.h"
#include "geometry/camera.h"
#include "geometry/polygon.h"
#include "geometry/types.h"
#include "alloc_counter.h"
#include "shared_data.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace holistic {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kOctagon = 2.0 * (std::sqrt(2.0) - 1.0);

ConvexPolygon square(double cx, double cy, double side, double angle) {
  return YawBox{Vec3(cx, cy, 0), Vec3(side, side, 1), angle}.footprint();
}

ConvexPolygon reversed(const ConvexPolygon& p) {
  ConvexPolygon r;
  for (int i = p.n - 1; i >= 0; --i) r.push(p.v[i]);
  return r;
}

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const ConvexPolygon& p) {
  double s = 0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++) s += cross2(p.v[j], p.v[i]);
  return 0.5 * s;
}

// True when q is inside or on the polygon, whatever its winding.
bool inside(const ConvexPolygon& p, const Vec2& q, double tol) {
  const double sgn = signed_area(p) >= 0 ? 1.0 : -1.0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++) {
    const Vec2 e = p.v[i] - p.v[j];
    if (sgn * cross2(e, q - p.v[j]) < -tol * e.norm()) return false;
  }
  return true;
}

bool all_finite(const ConvexPolygon& p) {
  return std::all_of(p.v.begin(), p.v.begin() + p.n, [](const Vec2& q) { return q.allFinite(); });
}

ConvexPolygon random_convex(std::mt19937& rng) {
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

YawBox random_box(std::mt19937& rng) {
  std::uniform_real_distribution<double> c(-1.5, 1.5), s(0.2, 2.0), y(-kPi, kPi);
  return YawBox{Vec3(c(rng), c(rng), c(rng)), Vec3(s(rng), s(rng), s(rng)), y(rng)};
}

// The point of `box` at local coordinates `f` times its size, f in [-0.5, 0.5]^3.
Vec3 box_point(const YawBox& box, const Vec3& f) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Vec3 l = f.cwiseProduct(box.size);
  return box.center + Vec3(c * l.x() - s * l.y(), s * l.x() + c * l.y(), l.z());
}

Camera test_camera(double pitch = 0, double roll = 0) {
  Camera cam;
  cam.K << 500, 0, 320, 0, 520, 240, 0, 0, 1;
  cam.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
  return cam;
}

// ---------------------------------------------------------------- rectangles, polygons

TEST(RectIou, HandValues) {
  EXPECT_DOUBLE_EQ(rect_iou({0, 0, 2, 2}, {1, 1, 3, 3}), 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(rect_iou({0, 0, 2, 2}, {0, 0, 2, 2}), 1.0);
  EXPECT_DOUBLE_EQ(rect_iou({0, 0, 4, 4}, {1, 1, 2, 2}), 1.0 / 16.0);
  EXPECT_DOUBLE_EQ(rect_iou({0, 0, 2, 1}, {1, 0, 3, 1}), 1.0 / 3.0);
  EXPECT_EQ(rect_iou({0, 0, 1, 1}, {1, 0, 2, 1}), 0.0);  // touching
  EXPECT_EQ(rect_iou({0, 0, 1, 1}, {5, 5, 6, 6}), 0.0);
  EXPECT_EQ(rect_iou({0, 0, 0, 1}, {0, 0, 1, 1}), 0.0);  // empty
  EXPECT_EQ(rect_iou({2, 2, 1, 1}, {0, 0, 3, 3}), 0.0);  // invalid
}

TEST(Polygon, AreaIsAbsoluteAndBoundingRect) {
  const ConvexPolygon r = rect_polygon({1, 2, 4, 6});
  EXPECT_DOUBLE_EQ(polygon_area(r), 12.0);
  EXPECT_GT(signed_area(r), 0.0);
  EXPECT_DOUBLE_EQ(polygon_area(reversed(r)), 12.0);
  const Rect2 b = bounding_rect(square(0, 0, 1, kPi / 4));
  EXPECT_NEAR(b.x1, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(b.y2, std::sqrt(0.5), 1e-12);
  EXPECT_FALSE(bounding_rect(ConvexPolygon{}).valid());
  ConvexPolygon two;
  two.push(Vec2(0, 0));
  two.push(Vec2(1, 1));
  EXPECT_EQ(polygon_area(two), 0.0);
}

TEST(Polygon, RotatedSquareOctagon) {
  const ConvexPolygon a = square(0, 0, 1, 0), b = square(0, 0, 1, kPi / 4);
  ConvexPolygon out;
  clip_convex(a, b, &out);
  EXPECT_EQ(out.n, 8);
  EXPECT_GT(signed_area(out), 0.0);
  EXPECT_NEAR(polygon_area(out), kOctagon, 1e-12);
  EXPECT_NEAR(convex_intersection_area(b, a), kOctagon, 1e-12);
  const double iou = kOctagon / (2.0 - kOctagon);
  const YawBox unit{Vec3::Zero(), Vec3::Ones(), 0}, turned{Vec3::Zero(), Vec3::Ones(), kPi / 4};
  EXPECT_NEAR(iou3d(unit, turned), iou, 1e-12);
  // Either winding of either input gives the same counter-clockwise result.
  clip_convex(reversed(a), reversed(b), &out);
  EXPECT_NEAR(polygon_area(out), kOctagon, 1e-12);
  EXPECT_GT(signed_area(out), 0.0);
}

TEST(Polygon, DegenerateAndTouchingClips) {
  const ConvexPolygon a = square(0, 0, 1, 0);
  ConvexPolygon out;
  for (const Vec2& c : {Vec2(1, 0), Vec2(1, 1), Vec2(0, -1)}) {  // shared edge or corner
    clip_convex(a, square(c.x(), c.y(), 1, 0), &out);
    EXPECT_TRUE(all_finite(out));
    EXPECT_NEAR(polygon_area(out), 0.0, 1e-15);
  }
  clip_convex(a, square(5, 0, 1, 0), &out);  // disjoint
  EXPECT_TRUE(out.empty());
  clip_convex(a, a, &out);  // identical
  EXPECT_NEAR(polygon_area(out), 1.0, 1e-15);
  clip_convex(a, square(0, 0, 0, 0), &out);  // a flat clip polygon keeps nothing
  EXPECT_TRUE(out.empty());
  clip_convex(square(0.2, 0.1, 0.3, 0.4), a, &out);  // contained
  EXPECT_NEAR(polygon_area(out), 0.09, 1e-15);
  ConvexPolygon dup = a;  // repeated vertices in the clip polygon
  dup.push(a.v[3]);
  clip_convex(square(0.5, 0.5, 1, 0), dup, &out);
  EXPECT_NEAR(polygon_area(out), 0.25, 1e-15);
  clip_convex(a, square(0.5, 0.5, 1, 0), &out);
  clip_convex(out, out, &out);  // aliasing
  EXPECT_NEAR(polygon_area(out), 0.25, 1e-15);
}

TEST(Polygon, ConvexHullSmallCases) {
  ConvexPolygon h;
  convex_hull(nullptr, 0, &h);
  EXPECT_EQ(h.n, 0);
  const Vec2 same[4] = {{1, 1}, {1, 1}, {1, 1}, {1, 1}};
  convex_hull(same, 4, &h);
  EXPECT_EQ(h.n, 1);
  EXPECT_TRUE(h.empty());
  const Vec2 line[5] = {{0, 0}, {2, 2}, {1, 1}, {3, 3}, {1, 1}};
  convex_hull(line, 5, &h);
  ASSERT_EQ(h.n, 2);
  EXPECT_TRUE(h.v[0] == Vec2(0, 0) && h.v[1] == Vec2(3, 3));
  // Square with duplicates, an interior point and edge midpoints (collinear, dropped).
  const Vec2 pts[10] = {{1, 1}, {0, 0}, {1, 0}, {0.5, 0}, {0, 1}, {0.5, 0.5},
                        {0, 0}, {1, 0.5}, {1, 1}, {0, 0.5}};
  convex_hull(pts, 10, &h);
  ASSERT_EQ(h.n, 4);  // counter-clockwise from the lowest of the leftmost points
  const Vec2 want[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h.v[i], want[i]) << i;
}

TEST(Polygon, HullProperties) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % ConvexPolygon::kMaxVertices;
    Vec2 pts[ConvexPolygon::kMaxVertices];
    for (int i = 0; i < n; ++i) pts[i] = Vec2(std::round(u(rng)), u(rng));  // ties in x
    ConvexPolygon h;
    convex_hull(pts, n, &h);
    if (n >= 3) {
      ASSERT_GE(h.n, 3);
      for (int i = 0; i < h.n; ++i) {  // strictly convex, counter-clockwise
        const Vec2 a = h.v[i], b = h.v[(i + 1) % h.n], c = h.v[(i + 2) % h.n];
        ASSERT_GT(cross2(b - a, c - b), 0.0);
      }
      for (int i = 0; i < n; ++i) ASSERT_TRUE(inside(h, pts[i], 1e-9)) << trial;
    }
  }
}

TEST(Polygon, IntersectionProperties) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 3000; ++trial) {
    const ConvexPolygon a = random_convex(rng), b = random_convex(rng);
    ConvexPolygon ab, ba;
    clip_convex(a, b, &ab);
    clip_convex(b, a, &ba);
    ASSERT_TRUE(all_finite(ab));
    const double area = polygon_area(ab);
    EXPECT_NEAR(area, polygon_area(ba), 1e-9);
    EXPECT_LE(area, std::min(polygon_area(a), polygon_area(b)) + 1e-9);
    EXPECT_NEAR(area, convex_intersection_area(reversed(a), b), 1e-9);
    EXPECT_GE(signed_area(ab), -1e-12);
    for (int i = 0; i < ab.n; ++i) {
      ASSERT_TRUE(inside(a, ab.v[i], 1e-9));
      ASSERT_TRUE(inside(b, ab.v[i], 1e-9));
    }
    const Rect2 r = bounding_rect(b);
    const double iou = iou_polygon_rect(a, r);
    ASSERT_TRUE(iou >= 0.0 && iou <= 1.0);
    const double inter = convex_intersection_area(a, rect_polygon(r));
    EXPECT_NEAR(iou, inter / (polygon_area(a) + r.area() - inter), 1e-9);
    EXPECT_NEAR(iou, iou_polygon_rect(reversed(a), r), 1e-12);
  }
  // Monte Carlo check of the area itself.
  for (int trial = 0; trial < 10; ++trial) {
    const ConvexPolygon a = random_convex(rng), b = random_convex(rng);
    const Rect2 r = bounding_rect(a);
    int hits = 0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
      const Vec2 q(r.x1 + u01(rng) * r.width(), r.y1 + u01(rng) * r.height());
      hits += inside(a, q, 0) && inside(b, q, 0);
    }
    EXPECT_NEAR(convex_intersection_area(a, b), r.area() * hits / n, 0.015 * r.area());
  }
}

TEST(Polygon, IouPolygonRect) {
  const Rect2 r{0, 0, 2, 2};
  EXPECT_NEAR(iou_polygon_rect(rect_polygon(r), r), 1.0, 1e-15);
  EXPECT_NEAR(iou_polygon_rect(rect_polygon({1, 1, 3, 3}), r), 1.0 / 7.0, 1e-15);
  EXPECT_NEAR(iou_polygon_rect(reversed(rect_polygon({1, 1, 3, 3})), r), 1.0 / 7.0, 1e-15);
  EXPECT_NEAR(iou_polygon_rect(square(0, 0, 1, kPi / 4), {-0.5, -0.5, 0.5, 0.5}),
              kOctagon / (2.0 - kOctagon), 1e-12);
  EXPECT_EQ(iou_polygon_rect(ConvexPolygon{}, r), 0.0);
  EXPECT_EQ(iou_polygon_rect(rect_polygon(r), Rect2{}), 0.0);
  EXPECT_EQ(iou_polygon_rect(rect_polygon({5, 5, 6, 6}), r), 0.0);
}

// ---------------------------------------------------------------- boxes

TEST(Box, CornerOrderYaw0) {
  const YawBox b{Vec3(1, 2, 3), Vec3(2, 4, 6), 0};
  const auto c = b.corners();
  EXPECT_TRUE(c[0].isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(c[1].isApprox(Vec3(2, 0, 0)));
  EXPECT_TRUE(c[2].isApprox(Vec3(2, 4, 0)));
  EXPECT_TRUE(c[3].isApprox(Vec3(0, 4, 0)));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(c[i + 4].isApprox(c[i] + Vec3(0, 0, 6)));
  const ConvexPolygon f = b.footprint();
  ASSERT_EQ(f.n, 4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(f.v[i].isApprox(c[i].head<2>()));
  EXPECT_DOUBLE_EQ(polygon_area(f), 8.0);
  EXPECT_GT(signed_area(f), 0.0);
  EXPECT_TRUE(b.volume() == 48.0 && b.bottom_z() == 0.0 && b.top_z() == 6.0);
  EXPECT_DOUBLE_EQ(b.footprint_radius(), 0.5 * std::sqrt(20.0));
}

TEST(Box, CornerOrderYaw90) {
  const YawBox b{Vec3(0, 0, 0), Vec3(2, 1, 1), kPi / 2};
  const auto c = b.corners();
  const Vec3 want[4] = {{0.5, -1, -0.5}, {0.5, 1, -0.5}, {-0.5, 1, -0.5}, {-0.5, -1, -0.5}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR((c[i] - want[i]).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR((c[i + 4] - want[i] - Vec3(0, 0, 1)).norm(), 0.0, 1e-12) << i;
  }
  EXPECT_NEAR(polygon_area(b.footprint()), 2.0, 1e-12);
  EXPECT_GT(signed_area(b.footprint()), 0.0);
}

TEST(Box, Contains) {
  const YawBox b{Vec3(1, 1, 1), Vec3(2, 1, 1), kPi / 2};
  for (const Vec3& c : b.corners()) EXPECT_TRUE(b.contains(c));
  EXPECT_TRUE(b.contains(Vec3(1.4, 1.9, 0.6)));   // long axis along world y
  EXPECT_FALSE(b.contains(Vec3(1.9, 1.4, 1.0)));  // would be inside at yaw 0
  EXPECT_FALSE(b.contains(Vec3(1, 1, 1.6)));
  std::mt19937 rng(3);
  for (int t = 0; t < 500; ++t) {
    const YawBox r = random_box(rng);
    std::uniform_real_distribution<double> w(0, 1);
    const auto c = r.corners();
    double k[8], total = 0;
    for (double& x : k) total += (x = w(rng));
    Vec3 p = Vec3::Zero();  // a convex combination of the corners
    for (int i = 0; i < 8; ++i) p += (k[i] / total) * c[i];
    EXPECT_TRUE(r.contains(p));
    EXPECT_FALSE(r.contains(r.center + 1.01 * (c[6] - r.center)));
  }
}

TEST(Box, IntersectionVolumeHandValues) {
  const YawBox a{Vec3(0, 0, 0), Vec3(2, 2, 2), 0};
  const YawBox b{Vec3(1, 0.5, 0.5), Vec3(2, 2, 2), 0};
  EXPECT_DOUBLE_EQ(intersection_volume(a, b), 1.0 * 1.5 * 1.5);
  EXPECT_DOUBLE_EQ(intersection_volume(a, a), 8.0);
  EXPECT_DOUBLE_EQ(iou3d(a, b), 2.25 / (16.0 - 2.25));
  EXPECT_EQ(intersection_volume(a, YawBox{Vec3(0, 0, 2.5), Vec3(2, 2, 2), 0}), 0.0);
  EXPECT_EQ(intersection_volume(a, YawBox{Vec3(3, 0, 0), Vec3(2, 2, 2), 0.3}), 0.0);
  // Same box described with yaw 90 and swapped sizes.
  const YawBox b90{Vec3(1, 0.5, 0.5), Vec3(2, 2, 2), kPi / 2};
  EXPECT_NEAR(intersection_volume(a, b90), 2.25, 1e-12);
  const YawBox c{Vec3(0.5, 0, 0), Vec3(1, 3, 1), 0}, c90{Vec3(0.5, 0, 0), Vec3(3, 1, 1), kPi / 2};
  EXPECT_NEAR(intersection_volume(a, c), intersection_volume(a, c90), 1e-12);
  EXPECT_NEAR(intersection_volume(a, c), 1.0 * 2.0 * 1.0, 1e-12);
  // 45 degrees: the octagon times the z overlap.
  const YawBox u{Vec3::Zero(), Vec3::Ones(), 0}, r45{Vec3(0, 0, 0.5), Vec3::Ones(), kPi / 4};
  EXPECT_NEAR(intersection_volume(u, r45), 0.5 * kOctagon, 1e-12);
  // The aligned fast path and the general clip agree near the switch-over.
  const YawBox tiny{Vec3(1, 0.5, 0.5), Vec3(2, 2, 2), 1e-9};
  EXPECT_NEAR(intersection_volume(a, tiny), 2.25, 1e-6);
}

TEST(Box, VolumeOutsideAndOverlapRatio) {
  const YawBox room{Vec3(0, 0, 1.5), Vec3(4, 5, 3), 0.4};
  const YawBox inside_box{Vec3(0, 0, 0.5), Vec3(1, 1, 1), 0.4};
  EXPECT_NEAR(volume_outside(inside_box, room), 0.0, 1e-12);
  // Half below the floor.
  EXPECT_NEAR(volume_outside(YawBox{Vec3(0, 0, 0), Vec3(1, 1, 1), 1.0}, room), 0.5, 1e-12);
  // Half through a wall: the box's centre sits on the room's +x face.
  const Vec3 on_wall = Vec3(2 * std::cos(0.4), 2 * std::sin(0.4), 1.0);
  const YawBox half{on_wall, Vec3(1, 2, 1), 0.4};
  EXPECT_NEAR(volume_outside(half, room), 1.0, 1e-12);
  EXPECT_NEAR(xy_overlap_ratio(half, room), 0.5, 1e-12);
  EXPECT_NEAR(xy_overlap_ratio(inside_box, room), 1.0, 1e-12);
  EXPECT_EQ(xy_overlap_ratio(YawBox{Vec3::Zero(), Vec3(0, 1, 1), 0}, room), 0.0);
  EXPECT_EQ(xy_overlap_ratio(YawBox{Vec3(10, 0, 0), Vec3(1, 1, 1), 0}, room), 0.0);
  EXPECT_NEAR(volume_outside(room, room), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(volume_outside(YawBox{Vec3(10, 0, 0), Vec3(1, 2, 3), 0}, room), 6.0);
}

TEST(Box, RandomPairProperties) {
  std::mt19937 rng(2024);
  for (int t = 0; t < 5000; ++t) {
    const YawBox a = random_box(rng), b = random_box(rng);
    const double v = intersection_volume(a, b);
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_NEAR(v, intersection_volume(b, a), 1e-9);
    EXPECT_TRUE(v >= 0.0 && v <= std::min(a.volume(), b.volume()) + 1e-9);
    EXPECT_NEAR(intersection_volume(a, a), a.volume(), 1e-9);
    const double iou = iou3d(a, b), ratio = xy_overlap_ratio(a, b);
    EXPECT_TRUE(iou >= 0.0 && iou <= 1.0 && ratio >= 0.0 && ratio <= 1.0);
    EXPECT_NEAR(iou, iou3d(b, a), 1e-9);
    EXPECT_NEAR(volume_outside(a, b), a.volume() - v, 1e-9);
    // Turning a box by 180 degrees describes the same box.
    const YawBox a2{a.center, a.size, a.yaw + kPi};
    EXPECT_NEAR(intersection_volume(a2, b), v, 1e-9);
  }
}

TEST(Box, IntersectionVolumeMonteCarlo) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int t = 0; t < 20; ++t) {
    const YawBox a = random_box(rng);
    YawBox b = random_box(rng);
    b.center = a.center + 0.5 * (b.center - a.center);  // make overlaps likely
    int hits = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) hits += b.contains(box_point(a, Vec3(u(rng), u(rng), u(rng))));
    EXPECT_NEAR(intersection_volume(a, b), a.volume() * hits / n, 0.02 * a.volume()) << t;
  }
}

// The box overlap routines take shortcuts (rectangle-in-frame clipping, separating
// axes, containment without clipping); the general polygon clip of the two footprints is
// the reference they must match.
double reference_footprint_area(const YawBox& a, const YawBox& b) {
  return convex_intersection_area(a.footprint(), b.footprint());
}

double reference_z_overlap(const YawBox& a, const YawBox& b) {
  return std::max(0.0, std::min(a.top_z(), b.top_z()) - std::max(a.bottom_z(), b.bottom_z()));
}

// A box near the walls, the floor or the ceiling of `room` (the sampler's slow case: boxes
// flush against a wall or the floor, moved a little across it), mostly turned by a
// multiple of 90 degrees from the room plus a little.
YawBox box_near_room_faces(const YawBox& room, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), s(0.05, 1.5), face(0, 4);
  std::uniform_int_distribution<int> quarter(0, 3);
  YawBox b;
  b.size = Vec3(s(rng), s(rng), s(rng));
  b.yaw = room.yaw + kPi / 2 * quarter(rng) + (u(rng) < 0 ? 0.0 : 0.2 * u(rng));
  const double hx = 0.5 * room.size.x(), hy = 0.5 * room.size.y();
  double lx = hx * u(rng), ly = hy * u(rng);
  const int f = static_cast<int>(face(rng));
  if (f == 0) lx = (u(rng) < 0 ? -1 : 1) * (hx + 0.4 * u(rng));
  if (f == 1) ly = (u(rng) < 0 ? -1 : 1) * (hy + 0.4 * u(rng));
  const double c = std::cos(room.yaw), sn = std::sin(room.yaw);
  b.center = room.center + Vec3(c * lx - sn * ly, sn * lx + c * ly, 0.5 * room.size.z() * u(rng));
  if (f == 2) b.center.z() = room.bottom_z() + 0.5 * b.size.z() + 0.1 * u(rng);
  return b;
}

TEST(Box, FastOverlapsMatchTheGeneralClip) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1, 1);
  int partly_outside = 0, straddling_pairs = 0;
  for (int t = 0; t < 20000; ++t) {
    const YawBox room{Vec3(u(rng), 3 + u(rng), 0.5 * u(rng)), Vec3(4 + u(rng), 5 + u(rng), 2.8),
                      t % 3 == 0 ? 0.0 : 0.5 * u(rng)};
    YawBox a = t % 2 ? random_box(rng) : box_near_room_faces(room, rng);
    YawBox b = random_box(rng);
    if (t % 4 == 0) b = box_near_room_faces(room, rng);
    if (t % 5 == 0) b.yaw = a.yaw + kPi / 2 * (t % 3);  // aligned or turned by 90 degrees
    if (t % 7 == 0) b.center = a.center + 0.3 * (b.center - a.center);  // nested or deep
    const double area = reference_footprint_area(a, b);
    const double tol = 1e-9 * std::max(1.0, a.volume() + b.volume());
    ASSERT_NEAR(footprint_intersection_area(a, b), area, tol) << t;
    ASSERT_NEAR(footprint_intersection_area(b, a), area, tol) << t;
    ASSERT_NEAR(intersection_volume(a, b), reference_z_overlap(a, b) * area, tol) << t;
    straddling_pairs += area > 0 && area < std::min(a.size.x() * a.size.y(), b.size.x() * b.size.y()) - 1e-6;

    const double room_area = reference_footprint_area(a, room);
    const double outside = std::max(0.0, a.volume() - reference_z_overlap(a, room) * room_area);
    ASSERT_NEAR(volume_outside(a, room), outside, 1e-9 * std::max(1.0, a.volume())) << t;
    partly_outside += outside > 1e-6 && outside < a.volume() - 1e-6;
    const double child_area = a.size.x() * a.size.y();
    ASSERT_NEAR(xy_overlap_ratio(a, b), std::clamp(area / child_area, 0.0, 1.0), 1e-9) << t;
    ASSERT_NEAR(xy_overlap_ratio(a, room), std::clamp(room_area / child_area, 0.0, 1.0), 1e-9) << t;
  }
  EXPECT_GT(partly_outside, 2000);   // the clipping path, not only the shortcuts
  EXPECT_GT(straddling_pairs, 2000);
}

TEST(Box, FastOverlapsOnDegenerateBoxes) {
  const YawBox room{Vec3(0, 0, 1.5), Vec3(4, 5, 3), 0.3};
  const YawBox flat{Vec3(1.9, 0, 1), Vec3(0, 1, 1), 0.7};
  EXPECT_EQ(footprint_intersection_area(flat, room), 0.0);
  EXPECT_EQ(xy_overlap_ratio(flat, room), 0.0);
  EXPECT_EQ(volume_outside(flat, room), 0.0);
  // A negative size describes the same rectangle (the footprint turns clockwise).
  const YawBox a{Vec3(1.8, 0.2, 1), Vec3(1, 1.2, 1), 0.5};
  YawBox neg = a;
  neg.size.x() = -1;
  EXPECT_NEAR(footprint_intersection_area(neg, room), footprint_intersection_area(a, room), 1e-12);
  EXPECT_NEAR(footprint_intersection_area(neg, room), reference_footprint_area(a, room), 1e-12);
  // Exactly touching: zero overlap, nothing outside.
  const YawBox left{Vec3(-1, 0, 0), Vec3(2, 2, 2), 0}, right{Vec3(1, 0, 0), Vec3(2, 2, 2), 0.0};
  EXPECT_EQ(intersection_volume(left, right), 0.0);
  const YawBox flush{Vec3(1.5, 0, 0.5), Vec3(1, 1, 1), 0}, box_room{Vec3(0, 0, 1.5), Vec3(4, 5, 3), 0};
  EXPECT_EQ(volume_outside(flush, box_room), 0.0);
}

// ---------------------------------------------------------------- camera

TEST(Camera, LevelCameraAndPitch) {
  const Camera level = test_camera();
  EXPECT_TRUE(level.cam_from_world.isApprox(level_cam_from_world()));
  Vec2 px;
  ASSERT_TRUE(level.project(Vec3(0, 3, 0), &px));
  EXPECT_NEAR((px - Vec2(320, 240)).norm(), 0.0, 1e-12);
  ASSERT_TRUE(level.project(Vec3(1, 2, 0.5), &px));  // up and right of centre
  EXPECT_NEAR((px - Vec2(320 + 500 * 0.5, 240 - 520 * 0.25)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(level.project(Vec3(0, -1, 0), &px));
  EXPECT_FALSE(level.project(Vec3(0, 0.5 * Camera::kNearM, 0), &px));
  EXPECT_TRUE(level.ray_in_world(Vec2(320, 240)).isApprox(Vec3(0, 1, 0)));

  // Looking up moves a point ahead at eye height down in the image.
  ASSERT_TRUE(test_camera(0.2, 0).project(Vec3(0, 3, 0), &px));
  EXPECT_NEAR((px - Vec2(320, 240 + 520 * std::tan(0.2))).norm(), 0.0, 1e-9);
  // Positive roll lowers the camera's right side, so a point ahead-right rises.
  ASSERT_TRUE(test_camera(0, 0.1).project(Vec3(1, 3, 0), &px));
  EXPECT_LT(px.y(), 240);
  // Camera forward in the world is (0, cos p, sin p).
  const Mat3 r = cam_from_world_from_pitch_roll(0.3, 0.1);
  EXPECT_TRUE((r.transpose() * Vec3(0, 0, 1)).isApprox(Vec3(0, std::cos(0.3), std::sin(0.3))));
}

TEST(Camera, PitchRollRoundTripAndIsRotation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pitch(-0.6, 0.3), roll(-0.2, 0.2);
  for (int t = 0; t < 2000; ++t) {
    const double p = pitch(rng), r = roll(rng);
    const Mat3 m = cam_from_world_from_pitch_roll(p, r);
    ASSERT_TRUE(is_rotation(m));
    double p2 = 0, r2 = 0;
    pitch_roll_from_cam_from_world(m, &p2, &r2);
    EXPECT_NEAR(p2, p, 1e-12);
    EXPECT_NEAR(r2, r, 1e-12);
    EXPECT_FALSE(is_rotation(1.01 * m));
    EXPECT_FALSE(is_rotation(-m));  // determinant -1
  }
  EXPECT_TRUE(is_rotation(Mat3::Identity()));
  EXPECT_FALSE(is_rotation(Mat3::Zero()));
  EXPECT_FALSE(is_rotation(Mat3::Constant(std::nan(""))));
}

// The written-out product the projections use, against Eigen's (bit for bit on x86-64
// with Eigen 3.4; anywhere, within rounding).
TEST(Camera, WrittenOutProductMatchesEigen) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-10, 10);
  int same_bits = 0;
  for (int t = 0; t < 10000; ++t) {
    Mat3 m;
    for (int i = 0; i < 9; ++i) m(i) = u(rng);
    const Vec3 v(u(rng), u(rng), u(rng));
    const Vec3 e = m * v, w = mul3(m, v);
    ASSERT_LE((e - w).norm(), 1e-12 * (m.norm() * v.norm())) << t;
    same_bits += e == w;
  }
  std::cout << "mul3 equals Eigen's product bit for bit in " << same_bits << " of 10000\n";
}

TEST(Camera, ProjectUnprojectRoundTrip) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> pitch(-0.6, 0.3), roll(-0.2, 0.2), u(0, 640), v(0, 480),
      depth(0.5, 20);
  for (int t = 0; t < 5000; ++t) {
    Camera cam = test_camera(pitch(rng), roll(rng));
    if (t % 2) cam.K(0, 1) = 3.0;  // skew exercises the full back substitution
    const Vec2 px(u(rng), v(rng));
    const Vec3 ray = cam.ray_in_world(px);
    EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
    Vec2 back;
    ASSERT_TRUE(cam.project(depth(rng) * ray, &back));
    EXPECT_NEAR((back - px).norm(), 0.0, 1e-8);
  }
}

TEST(Camera, IntersectRayPlaneZ) {
  Vec3 hit;
  ASSERT_TRUE(intersect_ray_plane_z(Vec3::Zero(), Vec3(0, 1, -1), -1.5, &hit));
  EXPECT_TRUE(hit.isApprox(Vec3(0, 1.5, -1.5)));
  EXPECT_FALSE(intersect_ray_plane_z(Vec3::Zero(), Vec3(0, 1, 1), -1.5, &hit));  // away
  EXPECT_FALSE(intersect_ray_plane_z(Vec3::Zero(), Vec3(0, 1, 0), -1.5, &hit));  // parallel
  ASSERT_TRUE(intersect_ray_plane_z(Vec3(1, 0, 2), Vec3(0, 0, 1), 3, &hit));
  EXPECT_TRUE(hit.isApprox(Vec3(1, 0, 3)));
  // The floor pixel of a camera pitched down, back to its floor point.
  const Camera cam = test_camera(-0.3, 0.05);
  const Vec3 floor_pt(0.7, 4.0, -1.4);
  Vec2 px;
  ASSERT_TRUE(cam.project(floor_pt, &px));
  ASSERT_TRUE(intersect_ray_plane_z(Vec3::Zero(), cam.ray_in_world(px), -1.4, &hit));
  EXPECT_NEAR((hit - floor_pt).norm(), 0.0, 1e-9);
}

TEST(ProjectedHull, FullyInFrontAndBehind) {
  const Camera cam = test_camera(-0.1, 0.05);
  const YawBox box{Vec3(0.5, 4, -0.5), Vec3(1, 0.8, 1.2), 0.7};
  ConvexPolygon hull, want;
  projected_hull(box, cam, &hull);
  Vec2 pts[8];
  int i = 0;
  for (const Vec3& c : box.corners()) ASSERT_TRUE(cam.project(c, &pts[i++]));
  convex_hull(pts, 8, &want);
  ASSERT_EQ(hull.n, want.n);
  for (int k = 0; k < hull.n; ++k) EXPECT_NEAR((hull.v[k] - want.v[k]).norm(), 0.0, 1e-9);

  projected_hull(YawBox{Vec3(0, -5, 0), Vec3(1, 1, 1), 0.3}, cam, &hull);
  EXPECT_EQ(hull.n, 0);
}

TEST(ProjectedHull, StraddlingEqualsFrontPart) {
  // For a level camera z_cam = world y, so cutting at the near plane is cutting the box
  // at y = near: the hull must be that of the front part, a smaller box.
  const Camera cam = test_camera();
  const double near = Camera::kNearM;
  const YawBox box{Vec3(0.2, 0.5, -0.3), Vec3(1, 2, 1), 0};
  const YawBox front{Vec3(0.2, 0.5 * (near + 1.5), -0.3), Vec3(1, 1.5 - near, 1), 0};
  ConvexPolygon hull, want;
  projected_hull(box, cam, &hull);
  projected_hull(front, cam, &want);
  ASSERT_FALSE(hull.empty());
  EXPECT_TRUE(all_finite(hull));
  EXPECT_NEAR(polygon_area(hull), polygon_area(want), 1e-9 * polygon_area(want));
  EXPECT_NEAR(convex_intersection_area(hull, want), polygon_area(want), 1e-9 * polygon_area(want));
  // Near face: x in [-0.3, 0.7], z in [-0.8, 0.2] at depth `near`.
  const Rect2 r = bounding_rect(hull);
  EXPECT_NEAR(r.x1, 320 - 500 * 0.3 / near, 1e-6);
  EXPECT_NEAR(r.x2, 320 + 500 * 0.7 / near, 1e-6);
  EXPECT_NEAR(r.y1, 240 - 520 * 0.2 / near, 1e-6);
  EXPECT_NEAR(r.y2, 240 + 520 * 0.8 / near, 1e-6);
}

TEST(ProjectedHull, RandomStraddlingProperties) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> pitch(-0.6, 0.3), roll(-0.2, 0.2), w(-0.5, 0.5);
  int straddling = 0;
  for (int t = 0; t < 2000; ++t) {
    const Camera cam = test_camera(pitch(rng), roll(rng));
    const YawBox box = random_box(rng);  // centres within 1.5 m: many straddle the camera
    ConvexPolygon hull, wide;
    projected_hull(box, cam, &hull);
    projected_hull(box, cam, &wide, 0.5 * Camera::kNearM);
    ASSERT_TRUE(all_finite(hull));
    int front = 0;
    for (const Vec3& c : box.corners()) front += cam.to_cam(c).z() >= Camera::kNearM;
    if (front == 0) {
      EXPECT_TRUE(hull.empty());
      continue;
    }
    straddling += front < 8;
    if (hull.empty()) continue;  // a sliver whose projection is flat
    // A nearer plane keeps more of the box, so its hull contains this one.
    const double area = polygon_area(hull);
    EXPECT_NEAR(convex_intersection_area(hull, wide), area, 1e-6 * area);
    // Points of the box in front of the near plane project inside the hull.
    for (int i = 0; i < 50; ++i) {
      Vec2 px;
      if (cam.project(box_point(box, Vec3(w(rng), w(rng), w(rng))), &px)) {
        ASSERT_TRUE(inside(hull, px, 1e-6 * std::sqrt(area)));
      }
    }
  }
  EXPECT_GT(straddling, 100);
}

TEST(ProjectedHull, HeadOnIouWithRect) {
  // Level camera, box 3..5 m ahead: the hull is the front face, a square of side
  // 2 * 500 * 0.5 / 3 centred on the principal point (fx = 500, fy = 520 here).
  Camera cam = test_camera();
  cam.K(1, 1) = 500;
  ConvexPolygon hull;
  projected_hull(YawBox{Vec3(0, 4, 0), Vec3(1, 2, 1), 0}, cam, &hull);
  ASSERT_EQ(hull.n, 4);
  const double h = 500 * 0.5 / 3;  // half side, 83.33 px
  EXPECT_NEAR(polygon_area(hull), 4 * h * h, 1e-6);
  const Rect2 rect{320, 240, 500, 400};  // overlaps one quadrant of the square
  EXPECT_NEAR(iou_polygon_rect(hull, rect), h * h / (4 * h * h + 180.0 * 160.0 - h * h), 1e-12);
  EXPECT_NEAR(iou_polygon_rect(hull, bounding_rect(hull)), 1.0, 1e-12);
}

TEST(Performance, NoHeapAllocationInHotRoutines) {
  std::mt19937 rng(1);
  const YawBox a = random_box(rng), b = random_box(rng);
  const Camera cam = test_camera(-0.2, 0.1);
  volatile double sink = 0;
  const long before = g_allocs.load();
  for (int i = 0; i < 100; ++i) {
    ConvexPolygon hull;
    projected_hull(b, cam, &hull);
    sink = sink + intersection_volume(a, b) + iou3d(a, b) + volume_outside(a, b) +
           xy_overlap_ratio(a, b) + iou_polygon_rect(hull, {0, 0, 640, 480}) +
           convex_intersection_area(a.footprint(), b.footprint());
    Vec2 px;
    cam.project(a.center, &px);
    sink = sink + cam.ray_in_world(px).x();
  }
  EXPECT_EQ(g_allocs.load(), before);
  // The counter itself works (a global sink keeps the allocation from being elided).
  static void* volatile escaped = nullptr;
  escaped = new int(1);
  EXPECT_GT(g_allocs.load(), before);
  delete static_cast<int*>(escaped);
}

}  // namespace
}  // namespace holistic

// Real data: SUN RGB-D frames (mmdetection3d's samples). Each label's 3D box, projected
// with the frame's Rtilt and K through our camera model, must land roughly on its 2D box.
namespace holistic {
namespace {

std::vector<double> read_numbers(const std::filesystem::path& p, int line_index) {
  std::ifstream in(p);
  std::string line;
  for (int k = 0; k <= line_index; ++k) std::getline(in, line);
  std::istringstream ss(line);
  std::vector<double> v;
  double x;
  while (ss >> x) v.push_back(x);
  return v;
}

TEST(RealData, SunRgbdBoxesProjectOntoTheir2dBoxes) {
  HOLISTIC_REQUIRE_SHARED();
  const auto dir = testing::shared_dir() / "data" / "sunrgbd-samples";
  Mat3 A;
  A << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  double iou_sum = 0;
  int boxes = 0;
  for (const char* frame : {"000001", "000002", "000003", "000004"}) {
    const auto calib = dir / "calib" / (std::string(frame) + ".txt");
    const std::vector<double> rt = read_numbers(calib, 0), k = read_numbers(calib, 1);
    ASSERT_EQ(rt.size(), 9u);
    ASSERT_EQ(k.size(), 9u);
    Mat3 Rtilt, K;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) {  // column-major in the file
        Rtilt(r, c) = rt[3 * c + r];
        K(r, c) = k[3 * c + r];
      }
    Camera cam;
    cam.K = K;
    cam.cam_from_world = A * Rtilt.transpose();
    ASSERT_TRUE(is_rotation(cam.cam_from_world, 1e-3));
    std::ifstream labels(dir / "label" / (std::string(frame) + ".txt"));
    std::string line;
    while (std::getline(labels, line)) {
      std::istringstream ss(line);
      std::string name;
      double x, y, w, h, cx, cy, cz, hw, hl, hh, o0, o1;
      ss >> name >> x >> y >> w >> h >> cx >> cy >> cz >> hw >> hl >> hh >> o0 >> o1;
      // votenet: half sizes (w across, l along the heading), heading from (o0, o1).
      const YawBox box{Vec3(cx, cy, cz), Vec3(2 * hl, 2 * hw, 2 * hh), std::atan2(o1, o0)};
      ConvexPolygon hull;
      projected_hull(box, cam, &hull);
      ASSERT_FALSE(hull.empty()) << frame << " " << name;
      Rect2 r = bounding_rect(hull);
      r = {std::max(r.x1, 0.0), std::max(r.y1, 0.0), std::min(r.x2, 730.0), std::min(r.y2, 530.0)};
      iou_sum += rect_iou(r, Rect2{x, y, x + w, y + h});
      ++boxes;
    }
  }
  ASSERT_GT(boxes, 10);
  // Annotators drew the 2D and 3D boxes separately, so they agree only roughly; a wrong
  // frame convention (transposed Rtilt, swapped axes) gives well under 0.3.
  EXPECT_GT(iou_sum / boxes, 0.6) << boxes << " boxes";
  std::cout << "mean IoU of projected SUN RGB-D boxes with their 2D boxes: " << iou_sum / boxes
            << " over " << boxes << " boxes\n";
}

}  // namespace
}  // namespace holistic
