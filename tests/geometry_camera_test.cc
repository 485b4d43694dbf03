// Geometry layer, the camera and projections: hand-computed values, seeded property
// tests, and real SUN RGB-D boxes projected onto their 2D boxes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "geometry/box.h"
#include "geometry/camera.h"
#include "geometry/polygon.h"
#include "geometry/types.h"
#include "geometry_fixtures.h"
#include "shared_data.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace holistic {
namespace {

using namespace testing;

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
