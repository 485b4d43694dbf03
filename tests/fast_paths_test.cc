// The sampler's hand-written fast paths against their straightforward versions: memoised
// sines, cached local energies and the written-out kernels must give the very bits the
// plain code gives (results are byte-identical for the same input and seed).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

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

}  // namespace
}  // namespace holistic
