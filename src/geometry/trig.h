// sin and cos of an angle through a small per-thread memo. The sampler asks for the same
// few yaws over and over (the moved box, its neighbours, the room), and libm's sincos
// was a fifth of a proposal's time. Values are exactly std::sin and std::cos.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace holistic {

inline void cached_sincos(double angle, double* s, double* c) {
  struct Entry {
    double angle, s, c;
  };
  // 256 slots (6 KB): a room of a hundred boxes keeps every yaw of a neighbourhood.
  constexpr int kSlots = 256;
  static thread_local Entry cache[kSlots] = {};
  static thread_local bool ready = false;
  if (!ready) {
    for (Entry& e : cache) e.angle = NAN;  // NaN never equals a query
    ready = true;
  }
  std::uint64_t bits;
  std::memcpy(&bits, &angle, sizeof bits);
  Entry& e = cache[(bits ^ (bits >> 23) ^ (bits >> 41)) & (kSlots - 1)];
  if (e.angle != angle) {
    e.angle = angle;
    e.s = std::sin(angle);
    e.c = std::cos(angle);
  }
  *s = e.s;
  *c = e.c;
}

}  // namespace holistic
