// sin and cos of an angle through a small per-thread memo. The sampler asks for the same
// few yaws over and over (the moved box, its neighbours, the room), and libm's sincos
// was a fifth of a proposal's time. Values are exactly std::sin and std::cos.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace holistic {

// 1024 slots (24 KB): a room of a hundred boxes asks for about two hundred angles (each
// yaw and four times it, for the yaw prior), which 256 slots kept thrashing.
constexpr int kSincosSlotBits = 10;

// The memo slot of an angle: a multiplicative (Fibonacci) hash of all its bits, taken
// from the top of the product, so the exponent counts too. A hash of mantissa bits alone
// sent yaw and 4 yaw, which the prior asks for right after the yaw, to one slot.
inline unsigned sincos_slot(double angle) {
  std::uint64_t bits;
  std::memcpy(&bits, &angle, sizeof bits);
  return static_cast<unsigned>((bits * 0x9E3779B97F4A7C15ull) >> (64 - kSincosSlotBits));
}

inline void cached_sincos(double angle, double* s, double* c) {
  struct Entry {
    double angle, s, c;
  };
  constexpr int kSlots = 1 << kSincosSlotBits;
  static thread_local Entry cache[kSlots] = {};
  static thread_local bool ready = false;
  if (!ready) {
    for (Entry& e : cache) e.angle = NAN;  // NaN never equals a query
    ready = true;
  }
  Entry& e = cache[sincos_slot(angle)];
  if (e.angle != angle) {
    e.angle = angle;
    e.s = std::sin(angle);
    e.c = std::cos(angle);
  }
  *s = e.s;
  *c = e.c;
}

}  // namespace holistic
