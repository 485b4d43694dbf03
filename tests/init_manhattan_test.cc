// The Manhattan frame from line segments (init/manhattan.h): exact recovery from the
// projected edges of synthetic rooms among clutter, the failure cases, and the SUN RGB-D
// samples' gravity (real photos, OpenCV's LSD as the tool's image module runs it).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "geometry/camera.h"
#include "init/adapters_internal.h"
#include "init/manhattan.h"
#include "init/object_init.h"
#include "init/scene_init.h"
#include "render/lines.h"
#include "shared_data.h"

namespace holistic {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kWidth = 640, kHeight = 480;

Mat3 intrinsics() {
  Mat3 K;
  K << 520, 0, 320, 0, 520, 240, 0, 0, 1;
  return K;
}

// The part of a world segment in front of the camera and inside the image, if any.
bool project_segment(const Vec3& a_world, const Vec3& b_world, const Mat3& cam_from_world, LineSegment* out) {
  Vec3 a = cam_from_world * a_world, b = cam_from_world * b_world;
  const double near = 0.1;
  if (a.z() < near && b.z() < near) return false;
  if (a.z() < near) a = a + (b - a) * ((near - a.z()) / (b.z() - a.z()));
  if (b.z() < near) b = b + (a - b) * ((near - b.z()) / (a.z() - b.z()));
  const Mat3 K = intrinsics();
  const Vec3 pa = K * a, pb = K * b;
  Vec2 p(pa.x() / pa.z(), pa.y() / pa.z()), q(pb.x() / pb.z(), pb.y() / pb.z());
  // Liang-Barsky against the image rectangle.
  double t0 = 0, t1 = 1;
  const Vec2 d = q - p;
  const double pk[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double qk[4] = {p.x(), kWidth - 1 - p.x(), p.y(), kHeight - 1 - p.y()};
  for (int k = 0; k < 4; ++k) {
    if (pk[k] == 0) {
      if (qk[k] < 0) return false;
      continue;
    }
    const double t = qk[k] / pk[k];
    if (pk[k] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
  }
  if (t0 >= t1) return false;
  out->a_px = p + t0 * d;
  out->b_px = p + t1 * d;
  return (out->b_px - out->a_px).norm() > 25;
}

struct Synthetic {
  std::vector<LineSegment> segments;
  std::vector<int> direction;  // 0 vertical, 1 along the room's yaw, 2 across, -1 clutter
};

// A room turned by room_yaw with boxes of furniture standing square to it, seen by a
// camera 1.4 m above the floor; its edges projected, each endpoint jittered by up to
// `jitter_px`, then `clutter` random segments.
Synthetic synthetic_room(double pitch, double roll, double room_yaw, double jitter_px, int clutter,
                         std::mt19937* rng) {
  Synthetic s;
  const Mat3 cfw = cam_from_world_from_pitch_roll(pitch, roll);
  const Vec3 ax(std::cos(room_yaw), std::sin(room_yaw), 0), ay(-std::sin(room_yaw), std::cos(room_yaw), 0),
      up(0, 0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  auto add_box = [&](const Vec3& centre, const Vec3& half) {
    for (int axis = 0; axis < 3; ++axis)
      for (int i = 0; i < 4; ++i) {
        const double s1 = (i & 1) ? 1 : -1, s2 = (i & 2) ? 1 : -1;
        Vec3 off[3] = {ax * half.x(), ay * half.y(), up * half.z()};
        const Vec3 o1 = off[(axis + 1) % 3] * s1, o2 = off[(axis + 2) % 3] * s2;
        LineSegment seg;
        if (!project_segment(centre + o1 + o2 - off[axis], centre + o1 + o2 + off[axis], cfw, &seg)) continue;
        seg.a_px += Vec2(u(*rng), u(*rng)) * jitter_px;
        seg.b_px += Vec2(u(*rng), u(*rng)) * jitter_px;
        s.segments.push_back(seg);
        s.direction.push_back(axis == 2 ? 0 : axis + 1);
      }
  };
  const Vec3 room_centre(0, 2.5, -0.0);  // floor at z = -1.4, ceiling at 1.4
  add_box(room_centre, Vec3(3.0, 3.5, 1.4));
  for (int k = 0; k < 6; ++k) {
    const Vec3 half(0.2 + 0.3 * (u(*rng) + 1), 0.2 + 0.3 * (u(*rng) + 1), 0.2 + 0.35 * (u(*rng) + 1));
    const Vec3 c = room_centre + ax * (1.8 * u(*rng)) + ay * (2.0 * u(*rng)) + up * (-1.4 + half.z());
    add_box(c, half);
  }
  for (int k = 0; k < clutter; ++k) {
    const Vec2 p((u(*rng) + 1) * kWidth / 2, (u(*rng) + 1) * kHeight / 2);
    const double a = M_PI * u(*rng), len = 30 + 40 * (u(*rng) + 1);
    s.segments.push_back({p, p + len * Vec2(std::cos(a), std::sin(a))});
    s.direction.push_back(-1);
  }
  return s;
}

double yaw_error_mod_90(double a, double b) { return std::abs(std::remainder(a - b, M_PI / 2)); }

TEST(Manhattan, RecoversPitchRollAndRoomYawOfSyntheticRooms) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pitch(-35 * kDeg, 10 * kDeg), roll(-15 * kDeg, 15 * kDeg),
      yaw(-45 * kDeg, 45 * kDeg);
  for (int trial = 0; trial < 12; ++trial) {
    const double p = pitch(rng), r = roll(rng), y = yaw(rng);
    const Synthetic s = synthetic_room(p, r, y, 0.0, 0, &rng);
    const ManhattanFrame f = estimate_manhattan_frame(s.segments, intrinsics(), kWidth, kHeight);
    ASSERT_TRUE(f.found) << "trial " << trial << ": " << f.why;
    EXPECT_NEAR(f.pitch_rad, p, 0.05 * kDeg) << "trial " << trial;
    EXPECT_NEAR(f.roll_rad, r, 0.05 * kDeg) << "trial " << trial;
    EXPECT_LT(yaw_error_mod_90(f.room_yaw_rad, y), 0.05 * kDeg) << "trial " << trial;
    EXPECT_GE(f.room_yaw_rad, -M_PI / 4);
    EXPECT_LT(f.room_yaw_rad, M_PI / 4);
  }
}

TEST(Manhattan, HoldsUnderEndpointNoiseAndClutter) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pitch(-30 * kDeg, 5 * kDeg), roll(-10 * kDeg, 10 * kDeg),
      yaw(-45 * kDeg, 45 * kDeg);
  double pitch_err = 0, roll_err = 0, yaw_err = 0;
  const int trials = 12;
  for (int trial = 0; trial < trials; ++trial) {
    const double p = pitch(rng), r = roll(rng), y = yaw(rng);
    // Two pixels of endpoint noise and as many random segments as room edges.
    Synthetic s = synthetic_room(p, r, y, 2.0, 0, &rng);
    const int edges = static_cast<int>(s.segments.size());
    const Synthetic c = synthetic_room(p, r, y, 0.0, edges, &rng);
    for (size_t k = 0; k < c.segments.size(); ++k)
      if (c.direction[k] < 0) s.segments.push_back(c.segments[k]), s.direction.push_back(-1);
    const ManhattanFrame f = estimate_manhattan_frame(s.segments, intrinsics(), kWidth, kHeight);
    ASSERT_TRUE(f.found) << f.why;
    pitch_err += std::abs(f.pitch_rad - p) / trials;
    roll_err += std::abs(f.roll_rad - r) / trials;
    EXPECT_LT(std::abs(f.pitch_rad - p), 1.0 * kDeg) << "trial " << trial;
    EXPECT_LT(std::abs(f.roll_rad - r), 1.0 * kDeg) << "trial " << trial;
    // The yaw is seen only through the horizontal vanishing points, which lie far out
    // when a room axis is near the image plane: endpoint noise moves it the most.
    EXPECT_LT(yaw_error_mod_90(f.room_yaw_rad, y), 2.5 * kDeg) << "trial " << trial;
    yaw_err += yaw_error_mod_90(f.room_yaw_rad, y) / trials;
  }
  EXPECT_LT(pitch_err, 0.4 * kDeg);
  EXPECT_LT(roll_err, 0.4 * kDeg);
  EXPECT_LT(yaw_err, 0.75 * kDeg);
  std::printf("mean error over %d noisy rooms: pitch %.3f, roll %.3f, yaw %.3f deg\n", trials, pitch_err / kDeg,
              roll_err / kDeg, yaw_err / kDeg);
}

TEST(Manhattan, AssignsEdgesToTheirDirections) {
  std::mt19937 rng(3);
  const double y = 17 * kDeg;
  const Synthetic s = synthetic_room(-12 * kDeg, 3 * kDeg, y, 0.0, 0, &rng);
  const ManhattanFrame f = estimate_manhattan_frame(s.segments, intrinsics(), kWidth, kHeight);
  ASSERT_TRUE(f.found) << f.why;
  // The room's axis along +17 degrees is label 1 (room_yaw_rad is 17 degrees).
  EXPECT_NEAR(f.room_yaw_rad, y, 0.05 * kDeg);
  int agree = 0, labelled = 0;
  for (size_t k = 0; k < s.segments.size(); ++k) {
    if (f.assignment[k] < 0) continue;
    ++labelled;
    agree += f.assignment[k] == s.direction[k];
  }
  EXPECT_GT(labelled, static_cast<int>(0.9 * s.segments.size()));
  // A segment that points at two vanishing points at once (through both) may take either.
  EXPECT_GE(agree, labelled - 2);
  EXPECT_EQ(f.vertical_inliers + f.horizontal_inliers[0] + f.horizontal_inliers[1], labelled);
}

TEST(Manhattan, SaysWhyWhenTheLinesGiveNoFrame) {
  const ManhattanFrame none = estimate_manhattan_frame({}, intrinsics(), kWidth, kHeight);
  EXPECT_FALSE(none.found);
  EXPECT_FALSE(none.why.empty());
  // Verticals only: gravity without a room direction is not a frame.
  std::vector<LineSegment> verticals;
  for (int k = 0; k < 8; ++k) verticals.push_back({Vec2(40 + 70 * k, 50), Vec2(40 + 70 * k, 400)});
  const ManhattanFrame v = estimate_manhattan_frame(verticals, intrinsics(), kWidth, kHeight);
  EXPECT_FALSE(v.found);
  EXPECT_NE(v.why.find("horizontal"), std::string::npos) << v.why;
  // Short segments (texture) are left out.
  std::vector<LineSegment> tiny;
  for (int k = 0; k < 50; ++k) tiny.push_back({Vec2(10 * k, 100), Vec2(10 * k + 5, 100)});
  EXPECT_EQ(estimate_manhattan_frame(tiny, intrinsics(), kWidth, kHeight).segments_used, 0);
}

TEST(Manhattan, IsDeterministic) {
  std::mt19937 rng(5);
  const Synthetic s = synthetic_room(-20 * kDeg, -6 * kDeg, 30 * kDeg, 2.0, 40, &rng);
  const ManhattanFrame a = estimate_manhattan_frame(s.segments, intrinsics(), kWidth, kHeight);
  const ManhattanFrame b = estimate_manhattan_frame(s.segments, intrinsics(), kWidth, kHeight);
  EXPECT_EQ(a.pitch_rad, b.pitch_rad);
  EXPECT_EQ(a.roll_rad, b.roll_rad);
  EXPECT_EQ(a.room_yaw_rad, b.room_yaw_rad);
  EXPECT_EQ(a.assignment, b.assignment);
}

TEST(Manhattan, OptionsValidate) {
  ManhattanOptions o;
  std::string why;
  EXPECT_TRUE(o.validate(&why)) << why;
  o.final_tolerance_rad = 2 * o.tolerance_rad;
  EXPECT_FALSE(o.validate(&why));
  o = {};
  o.pitch_min_rad = o.pitch_max_rad;
  EXPECT_FALSE(o.validate(&why));
  o = {};
  o.max_segments = 0;
  EXPECT_FALSE(o.validate(&why));
  o = {};
  o.grid_step_rad = NAN;
  EXPECT_FALSE(o.validate(&why));
}

// Init takes the frame as its camera prior and the room's yaw for every object it places.
TEST(Manhattan, InitUsesTheFrameForCameraAndObjectYaws) {
  std::mt19937 rng(9);
  const double pitch = -14 * kDeg, roll = 4 * kDeg, room_yaw = 25 * kDeg;
  const Synthetic s = synthetic_room(pitch, roll, room_yaw, 1.0, 20, &rng);
  Scene obs;
  obs.image = ImageInfo{"", kWidth, kHeight};
  obs.camera.K = intrinsics();
  // Detections of floor furniture standing square to the room (the camera 1.4 m up).
  Camera camera;
  camera.K = intrinsics();
  camera.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
  const struct {
    const char* label;
    Vec3 centre, size;
  } furniture[] = {{"bed", Vec3(-0.6, 3.2, -1.1), Vec3(1.6, 2.0, 0.6)},
                   {"chair", Vec3(1.0, 2.6, -0.95), Vec3(0.5, 0.5, 0.9)},
                   {"table", Vec3(0.2, 4.5, -1.02), Vec3(1.2, 0.8, 0.75)}};
  for (const auto& f : furniture) {
    SceneObject o;
    o.id = o.label = f.label;
    const YawBox box{f.centre, f.size, room_yaw + 0.1 * kDeg};
    Rect2 r;
    ASSERT_TRUE(projected_rect(box, camera, kWidth, kHeight, &r)) << f.label;
    o.bbox2d = r;
    obs.objects.push_back(o);
  }
  ImageCues cues;
  cues.line_segments = s.segments;
  cues.line_source = "test";
  const InitResult with = init_scene(obs, SceneInitOptions{}, cues);
  ASSERT_TRUE(with.report.lines && with.report.lines->found) << with.report.lines->why;
  EXPECT_NEAR(with.report.camera.pitch_rad, pitch, 2.0 * kDeg);
  EXPECT_NEAR(with.report.camera.roll_rad, roll, 2.0 * kDeg);
  // The Manhattan prior is soft (object_init.h): the yaws come near the room's, not onto it.
  const InitResult without = init_scene(obs, SceneInitOptions{});
  double err_with = 0, err_without = 0;
  for (size_t i = 0; i < obs.objects.size(); ++i) {
    ASSERT_TRUE(with.scene.objects[i].box3d && without.scene.objects[i].box3d);
    err_with += yaw_error_mod_90(with.scene.objects[i].box3d->yaw, room_yaw);
    err_without += yaw_error_mod_90(without.scene.objects[i].box3d->yaw, room_yaw);
    EXPECT_LT(yaw_error_mod_90(with.scene.objects[i].box3d->yaw, room_yaw), 3.0 * kDeg) << obs.objects[i].id;
  }
  EXPECT_LE(err_with, err_without);
  ASSERT_TRUE(with.scene.layout);
  EXPECT_LT(yaw_error_mod_90(with.scene.layout->yaw, with.report.lines->room_yaw_rad), 1e-9);
  const nlohmann::json& lines = with.scene.meta["init"]["camera"]["lines"];
  EXPECT_EQ(lines["source"], "test");
  EXPECT_EQ(lines["found"], true);
  EXPECT_NEAR(lines["pitch_deg"].get<double>(), pitch / kDeg, 0.5);
  // Without the cue there is no lines entry.
  EXPECT_FALSE(without.scene.meta["init"]["camera"].contains("lines"));
}

// The SUN RGB-D samples: gravity from the depth sensor (Rtilt) against the image's lines.
TEST(Manhattan, SunRgbdSamplesPitchAndRollWithinTwoDegrees) {
  HOLISTIC_REQUIRE_SHARED();
  const auto dir = testing::shared_dir() / "data" / "sunrgbd-samples";
  double pitch_err = 0, roll_err = 0;
  int n = 0;
  for (const char* id : {"000001", "000002", "000003", "000004"}) {
    Mat3 rtilt, K;
    adapter_detail::read_sunrgbd_calib((dir / "calib" / (std::string(id) + ".txt")).string(), &rtilt, &K);
    double pitch = 0, roll = 0;
    pitch_roll_from_cam_from_world(level_cam_from_world() * rtilt.transpose(), &pitch, &roll);
    const cv::Mat colour = cv::imread((dir / "image" / (std::string(id) + ".jpg")).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(colour.empty()) << id;
    const std::vector<LineSegment> segments = render::detect_line_segments(colour);
    const ManhattanFrame f = estimate_manhattan_frame(segments, K, colour.cols, colour.rows);
    ASSERT_TRUE(f.found) << id << ": " << f.why;
    EXPECT_LT(std::abs(f.pitch_rad - pitch), 3.0 * kDeg) << id;
    EXPECT_LT(std::abs(f.roll_rad - roll), 3.0 * kDeg) << id;
    pitch_err += std::abs(f.pitch_rad - pitch);
    roll_err += std::abs(f.roll_rad - roll);
    ++n;
  }
  EXPECT_LT(pitch_err / n, 2.0 * kDeg);
  EXPECT_LT(roll_err / n, 2.0 * kDeg);
  std::printf("SUN RGB-D samples, lines alone: mean error pitch %.2f, roll %.2f deg\n", pitch_err / n / kDeg,
              roll_err / n / kDeg);
}

}  // namespace
}  // namespace holistic
