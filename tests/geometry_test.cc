// Geometry layer, rectangles, polygons and boxes: hand-computed values and seeded
// property tests (the camera and projections: geometry_camera_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <stdexcept>
#include <vector>

#include "alloc_counter.h"
#include "geometry/box.h"
#include "geometry/camera.h"
#include "geometry/polygon.h"
#include "geometry/types.h"
#include "geometry_fixtures.h"

namespace holistic {
namespace {

using namespace testing;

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

// By hand: a 2 x 1 m footprint turned 90 degrees at (1, 1) spans x 0.5..1.5, y 0..2.
// Any height counts; inside it the distance is 0, and every point of the footprint
// polygon's own boundary is at 0 too.
TEST(Box, FootprintDistance) {
  const YawBox b{Vec3(1, 1, 1), Vec3(2, 1, 1), kPi / 2};
  EXPECT_NEAR(b.footprint_distance(Vec3(1.2, 1.5, 9)), 0.0, 1e-12);
  EXPECT_NEAR(b.footprint_distance(Vec3(2.5, 1.0, 0)), 1.0, 1e-12);    // beyond x = 1.5
  EXPECT_NEAR(b.footprint_distance(Vec3(1.0, -0.3, 0)), 0.3, 1e-12);   // below y = 0
  EXPECT_NEAR(b.footprint_distance(Vec3(1.8, 2.4, 0)), 0.5, 1e-12);    // off the corner (1.5, 2): 0.3, 0.4
  for (const Vec3& c : b.corners()) EXPECT_NEAR(b.footprint_distance(c), 0.0, 1e-12);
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

// A room 4 x 6 m turned by 30 degrees; a 1 x 0.2 m box square to it, 0.3 m in from its
// +y wall: that wall, 0.3 m away; turned by 90 degrees, its far side reaches 0.4 m
// farther.
TEST(Box, NearestWallHandValues) {
  const double yaw = M_PI / 6;
  const Vec2 x(std::cos(yaw), std::sin(yaw)), y(-std::sin(yaw), std::cos(yaw));
  const YawBox room{Vec3(1, 2, 0), Vec3(4, 6, 3), yaw};
  const Vec2 at = Vec2(1, 2) + y * (3.0 - 0.3 - 0.1) + x * 0.5;
  YawBox box{Vec3(at.x(), at.y(), 0.5), Vec3(1, 0.2, 0.5), yaw};
  NearestWall w = nearest_wall(box, room);
  EXPECT_EQ(w.axis, 1);
  EXPECT_NEAR((w.normal - y).norm(), 0, 1e-12);
  EXPECT_NEAR(w.offset_m, y.dot(Vec2(1, 2)) + 3.0, 1e-12);
  EXPECT_NEAR(w.gap_m(), 0.3, 1e-12);
  box.yaw += M_PI / 2;  // now 1 m along the wall's normal: reaches 0.4 m nearer the wall
  w = nearest_wall(box, room);
  EXPECT_EQ(w.axis, 1);  // the +x wall is 2 - 0.5 - 0.1 = 1.4 m away
  EXPECT_NEAR(w.gap_m(), 0.1, 1e-12);
  EXPECT_NEAR(w.reach_m - w.offset_m, 0.1, 1e-12);  // through the wall by 0.1 m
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
// Past its capacity a polygon refuses a vertex loudly instead of dropping it (which
// would silently shrink an area); the hull refuses more points than a polygon holds.
TEST(Polygon, CapacityIsAnErrorNotASilentDrop) {
  ConvexPolygon p;
  for (int i = 0; i < ConvexPolygon::kMaxVertices; ++i) p.push(Vec2(std::cos(i * 0.19), std::sin(i * 0.19)));
  EXPECT_EQ(p.n, ConvexPolygon::kMaxVertices);
  EXPECT_THROW(p.push(Vec2(0, 0)), std::length_error);
  EXPECT_EQ(p.n, ConvexPolygon::kMaxVertices);
  std::vector<Vec2> circle;
  for (int i = 0; i < 33; ++i) circle.push_back(Vec2(std::cos(i * 0.19), std::sin(i * 0.19)));
  ConvexPolygon hull;
  EXPECT_NO_THROW(convex_hull(circle.data(), 32, &hull));
  EXPECT_EQ(hull.n, 32);
  EXPECT_THROW(convex_hull(circle.data(), 33, &hull), std::length_error);
  // Two 20-gons (about the most a projected box makes) intersect within the capacity.
  ConvexPolygon a, b;
  for (int i = 0; i < 20; ++i) {
    const double t = 2 * M_PI * i / 20;
    a.push(Vec2(std::cos(t), std::sin(t)));
    b.push(Vec2(0.3 + std::cos(t + 0.1), std::sin(t + 0.1)));
  }
  ConvexPolygon out;
  EXPECT_NO_THROW(clip_convex(a, b, &out));
  EXPECT_GT(polygon_area(out), 0.0);
}

}  // namespace holistic
