// The sampler's hand-written fast paths against their straightforward versions: memoised
// sines, cached local energies and the written-out kernels must give the very bits the
// plain code gives (results are byte-identical for the same input and seed).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "energy/object_2d.h"
#include "geometry/trig.h"

namespace holistic {
namespace {

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(CachedSincos, EqualsLibmBitForBitThroughHitsAndEvictions) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> yaw(-7.0, 7.0);
  std::vector<double> angles;
  for (int i = 0; i < 3000; ++i) {
    const double a = yaw(rng);
    angles.push_back(a);
    angles.push_back(4.0 * a);  // the prior asks for 4 yaw right after yaw
    angles.push_back(-a);
  }
  for (double a : {0.0, -0.0, 1e-300, -1e-300, 1e6, -1e6, 3.141592653589793})
    angles.push_back(a);
  // Three passes: the first fills the memo, the later ones mix hits and evictions.
  for (int pass = 0; pass < 3; ++pass) {
    for (size_t i = 0; i < angles.size(); ++i) {
      const double a = angles[(i * 7919 + pass * 104729) % angles.size()];
      double s, c;
      cached_sincos(a, &s, &c);
      ASSERT_EQ(bits(s), bits(std::sin(a))) << a;
      ASSERT_EQ(bits(c), bits(std::cos(a))) << a;
    }
  }
  double s, c;
  cached_sincos(NAN, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  cached_sincos(INFINITY, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(CachedSincos, YawAndFourYawTakeDifferentSlots) {
  // The prior asks for 4 yaw right after the yaw: sharing a slot, each evicted the other
  // on every proposal. Over random yaws the two should collide about as often as any
  // two angles do (1 in 1024), not always.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> yaw(-3.2, 3.2);
  int same = 0, neighbours = 0;
  for (int i = 0; i < 2000; ++i) {
    const double a = yaw(rng);
    same += sincos_slot(a) == sincos_slot(4.0 * a);
    neighbours += sincos_slot(a) == sincos_slot(std::nextafter(a, 10.0));
  }
  EXPECT_LT(same, 12);
  EXPECT_LT(neighbours, 12);
}

void expect_same_rect(const Rect2& a, const Rect2& b) {
  EXPECT_EQ(bits(a.x1), bits(b.x1));
  EXPECT_EQ(bits(a.y1), bits(b.y1));
  EXPECT_EQ(bits(a.x2), bits(b.x2));
  EXPECT_EQ(bits(a.y2), bits(b.y2));
}

TEST(ProjectedRectCorners, PairedKernelEqualsTheLoopBitForBit) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> pos(-4.0, 4.0), depth(-0.5, 8.0), half(0.0, 1.5);
  int in_front = 0, behind = 0;
  for (int i = 0; i < 20000; ++i) {
    Mat3 K;
    K << 500 + 100 * half(rng), (i % 3 == 0) ? 0.0 : pos(rng), 320 + pos(rng), 0, 480 + 100 * half(rng),
        240 + pos(rng), 0, 0, 1;
    const Vec3 centre(pos(rng), pos(rng), depth(rng));
    const Vec3 ax(half(rng), pos(rng) * 0.1, half(rng) * 0.3), ay(pos(rng) * 0.2, half(rng), half(rng) * 0.1),
        az(0.0, half(rng), (i % 5 == 0) ? 0.0 : half(rng) * 0.2);
    Rect2 a{1, 2, 3, 4}, b{1, 2, 3, 4};
    const bool pa = projected_rect_corners(centre, ax, ay, az, K, &a);
    const bool pb = projected_rect_corners_loop(centre, ax, ay, az, K, &b);
    ASSERT_EQ(pa, pb) << i;
    expect_same_rect(a, b);  // untouched alike when behind
    (pa ? in_front : behind) += 1;
  }
  EXPECT_GT(in_front, 5000);  // both branches are exercised
  EXPECT_GT(behind, 2000);
}

TEST(ProjectedRectCorners, NonFiniteInputsAgreeWithTheLoop) {
  Mat3 K;
  K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  const Vec3 centre(0.1, -0.2, 3.0), ay(0, 0.3, 0), az(0, 0, 0.2);
  for (const double bad : {double(NAN), double(INFINITY), -double(INFINITY)}) {
    for (int component = 0; component < 3; ++component) {
      Vec3 ax(0.4, 0.0, 0.1);
      ax[component] = bad;
      Rect2 a{1, 2, 3, 4}, b{1, 2, 3, 4};
      const bool pa = projected_rect_corners(centre, ax, ay, az, K, &a);
      const bool pb = projected_rect_corners_loop(centre, ax, ay, az, K, &b);
      ASSERT_EQ(pa, pb) << bad << " in " << component;
      expect_same_rect(a, b);
    }
  }
}

TEST(ProjectedRect, MatchesTheCornersOfTheBox) {
  // The whole function on boxes, against corners() projected one by one.
  Camera cam;
  cam.K << 520, 0, 310, 0, 515, 250, 0, 0, 1;
  cam.cam_from_world = cam_from_world_from_pitch_roll(-0.2, 0.05);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    YawBox box;
    box.center = Vec3(2 * u(rng), 5 + 1.5 * u(rng), u(rng));
    box.size = Vec3(0.3 + 0.5 * (u(rng) + 1), 0.3 + 0.5 * (u(rng) + 1), 0.2 + 0.5 * (u(rng) + 1));
    box.yaw = 3 * u(rng);
    Rect2 r;
    ASSERT_TRUE(projected_rect(box, cam, &r));
    Rect2 ref{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (const Vec3& c : box.corners()) {
      Vec2 px;
      ASSERT_TRUE(cam.project(c, &px));
      ref = Rect2{std::min(ref.x1, px.x()), std::min(ref.y1, px.y()), std::max(ref.x2, px.x()),
                  std::max(ref.y2, px.y())};
    }
    EXPECT_NEAR(r.x1, ref.x1, 1e-9);
    EXPECT_NEAR(r.y1, ref.y1, 1e-9);
    EXPECT_NEAR(r.x2, ref.x2, 1e-9);
    EXPECT_NEAR(r.y2, ref.y2, 1e-9);
  }
}

}  // namespace
}  // namespace holistic
