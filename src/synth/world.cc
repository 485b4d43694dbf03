// The shifted world's tables (world.h). The model's own figures, for comparison, are the
// category table's (data/categories.json): each row below says how it departs from them
// and why. "SUN RGB-D mean" is the per-class mean box of SUN RGB-D's training set as
// VoteNet ships it (type_mean_size in votenet's sunrgbd/sunrgbd_utils.py; footprint
// sides quoted long side first, then the height); "the shared samples" are the four
// bedroom frames in ../shared/data/sunrgbd-samples/label. The other figures are typical
// catalogue and standards dimensions of real furniture. Spreads are 1.4-1.8 times the
// category table's (1.5 the median), except where a row says why not (a lamp's, a
// dining table's standard height).
#include "synth/world.h"

#include <algorithm>
#include <cstring>

#include "synth/room.h"

namespace holistic::synth_detail {
namespace {

// clang-format off
constexpr ShiftedSize kSizes[] = {
  // Seats. Chairs: x front to back (they face +x), y across.
  {"chair", {0.74, 0.66, 1.00}, {0.18, 0.18, 0.20}, 0.40, 0.75, 1.30,
   "office armchairs, 0.60-0.70 wide, 0.70-0.85 deep, 1.00-1.10 high (issue 10's i3DB chairs: 0.56 x 0.84 x "
   "1.05 m); the table's 0.55 x 0.57 x 0.85 is SUN RGB-D's mean (0.59 x 0.55 x 0.83), dining chairs included"},
  {"sofa", {2.15, 0.95, 0.80}, {0.68, 0.30, 0.20}, 0.70, 0.60, 1.10,
   "three-seat sofas 2.0-2.4 m long with lower backs (0.75-0.85 m); SUN RGB-D mean 1.87 x 0.92 x 0.85"},
  {"stool", {0.40, 0.40, 0.64}, {0.18, 0.18, 0.25}, 0.28, 0.42, 0.95,
   "bar and counter stools 0.65-0.80 m high beside low 0.45 m stools; the table has 0.55 m"},
  {"bench", {1.40, 0.40, 0.46}, {0.60, 0.18, 0.15}, 0.30, 0.38, 0.65,
   "seat height 0.43-0.48 m by seating standards, lengths from 0.9 m entry benches to 2 m"},
  {"bed", {1.75, 2.15, 1.25}, {0.55, 0.30, 0.35}, 0.90, 0.45, 1.80,
   "beds boxed to the top of their headboards, 1.0-1.4 m (SUN RGB-D's mean 2.11 x 1.62 x 0.93, the model's "
   "table since 2026-12-18, counts the beds without; the shared samples' boxes are 1.4-2.0 m high)"},
  // Tables: x the long side.
  {"table", {1.40, 0.85, 0.72}, {0.60, 0.38, 0.14}, 0.50, 0.45, 1.05,
   "SUN RGB-D mean 1.28 x 0.79 x 0.72, longer; side and bar-height tables widen the height"},
  {"desk", {1.50, 0.72, 0.74}, {0.50, 0.25, 0.09}, 0.50, 0.62, 0.90,
   "office desks 1.4-1.8 m wide (SUN RGB-D mean 1.35 x 0.70 x 0.74); sit-stand desks widen the height"},
  {"coffee_table", {1.10, 0.62, 0.40}, {0.45, 0.30, 0.13}, 0.40, 0.25, 0.60,
   "low coffee tables, 0.35-0.45 m high, the table's 0.45 m at the top of that range"},
  {"dining_table", {1.80, 0.95, 0.76}, {0.60, 0.30, 0.06}, 0.70, 0.66, 0.86,
   "six-seat tables 1.6-2.0 m; the height 0.72-0.78 m is standard, so its spread is 1.2x, not 1.5x"},
  // Storage.
  {"night_stand", {0.76, 0.48, 0.74}, {0.20, 0.16, 0.20}, 0.30, 0.40, 1.00,
   "the shared samples' night stands, 0.62-0.92 wide and 0.68-0.97 high (SUN RGB-D mean 0.63 x 0.50 x 0.68)"},
  {"dresser", {1.25, 0.55, 1.20}, {0.55, 0.16, 0.40}, 0.35, 0.70, 2.10,
   "SUN RGB-D mean 1.00 x 0.53 x 1.17; the shared samples 1.2-1.6 wide, 0.9-2.1 high (with mirrors)"},
  {"cabinet", {0.95, 0.52, 1.25}, {0.65, 0.22, 0.70}, 0.30, 0.40, 2.30,
   "0.9 m base cabinets beside 1.8-2.2 m tall storage cabinets and wardrobes"},
  {"bookshelf", {0.85, 0.32, 2.00}, {0.52, 0.15, 0.60}, 0.22, 1.20, 2.40,
   "tall bookcases 1.8-2.1 m (SUN RGB-D mean 1.07 x 0.40 x 1.69, the table's 1.7 m)"},
  {"shelf", {1.00, 0.38, 1.45}, {0.65, 0.18, 0.85}, 0.22, 0.40, 2.40,
   "open shelving from 0.4 m low units to 2.1 m racks"},
  {"counter", {2.20, 0.62, 0.91}, {1.20, 0.18, 0.09}, 0.45, 0.85, 1.10,
   "kitchen counters 0.86-0.91 m high and 0.60-0.65 m deep by standard, bar counters 1.05 m"},
  // On walls.
  {"picture", {0.70, 0.04, 0.60}, {0.50, 0.045, 0.40}, 0, 0.15, 1.40,
   "frames from 0.2 m prints to 1.2 m canvases"},
  {"window", {1.30, 0.15, 1.40}, {0.75, 0.12, 0.60}, 0, 0.40, 2.00,
   "casements 0.6 m to picture windows 2.4 m"},
  // Small objects, on tops or in the hands.
  {"laptop", {0.37, 0.26, 0.23}, {0.08, 0.06, 0.12}, 0, 0.02, 0.35,
   "15-inch laptops 0.36 x 0.25 m, the open lid 0.22-0.25 m high, closed ones 0.02 m"},
  {"monitor", {0.62, 0.22, 0.48}, {0.20, 0.12, 0.16}, 0, 0.25, 0.75,
   "24-27 inch monitors on stands: 0.54-0.61 wide, 0.45-0.55 high"},
  {"keyboard", {0.44, 0.14, 0.035}, {0.09, 0.05, 0.015}, 0, 0.015, 0.07,
   "full-size and compact keyboards"},
  {"book", {0.16, 0.23, 0.03}, {0.08, 0.08, 0.05}, 0, 0.005, 0.10,
   "paperbacks 0.11 x 0.18 to A4 hardcovers"},
  {"paper", {0.216, 0.279, 0.004}, {0.09, 0.12, 0.015}, 0, 0.001, 0.03,
   "letter sheets and stacks (A4: 0.21 x 0.297)"},
  {"notebook", {0.15, 0.21, 0.012}, {0.07, 0.09, 0.015}, 0, 0.003, 0.04,
   "A5 notebooks, A6 to A4"},
  {"tablet", {0.20, 0.27, 0.008}, {0.07, 0.07, 0.005}, 0, 0.005, 0.02,
   "8 to 13 inch tablets"},
  {"phone", {0.072, 0.150, 0.009}, {0.015, 0.03, 0.0075}, 0, 0.006, 0.02,
   "phones 0.065-0.078 wide, 0.14-0.165 long"},
  {"cup", {0.09, 0.09, 0.11}, {0.035, 0.035, 0.05}, 0, 0.05, 0.20,
   "mugs 0.08-0.09 across, 0.09-0.12 high; tumblers"},
  {"bottle", {0.07, 0.07, 0.22}, {0.04, 0.04, 0.12}, 0, 0.10, 0.40,
   "0.5 l bottles 0.065 x 0.20, wine bottles 0.30"},
  {"lamp", {0.28, 0.28, 0.52}, {0.20, 0.20, 0.55}, 0, 0.20, 1.00,
   "table lamps 0.4-0.6 m (lamps go on tops here); the table's 0.6 m mixes in floor lamps; spread 1.3-1.4x"},
  {"tv", {1.10, 0.10, 0.65}, {0.50, 0.12, 0.30}, 0, 0.30, 1.10,
   "43-55 inch televisions: 0.97-1.23 wide"},
  {"box", {0.45, 0.35, 0.32}, {0.30, 0.22, 0.22}, 0, 0.08, 0.80,
   "shoe boxes to moving boxes"},
  {"pillow", {0.55, 0.40, 0.18}, {0.22, 0.18, 0.18}, 0, 0.08, 0.50,
   "bed pillows 0.5 x 0.7 lying flat (0.12-0.18 high) and sofa cushions"},
  {"bag", {0.35, 0.18, 0.42}, {0.22, 0.15, 0.22}, 0, 0.15, 0.80,
   "handbags to backpacks"},
};
// clang-format on

}  // namespace

std::span<const ShiftedSize> shifted_sizes() { return kSizes; }

const ShiftedSize* shifted_size(const std::string& label) {
  for (const ShiftedSize& row : kSizes)
    if (label == row.label) return &row;
  return nullptr;
}

Vec3 draw_shifted_size(const ShiftedSize& row, Rng& rng) {
  Vec3 s;
  for (int k = 0; k < 3; ++k)
    s[k] = std::max(0.4 * row.mean_m[k], row.mean_m[k] + row.std_m[k] * clipped_normal(rng));
  s.x() = std::max(s.x(), row.min_xy_m);
  s.y() = std::max(s.y(), row.min_xy_m);
  s.z() = std::clamp(s.z(), row.min_z_m, row.max_z_m);
  return s;
}

double draw_shifted_seat_height(const std::string& label, double box_height_m, Rng& rng) {
  // Seat surfaces 0.40-0.54 m on chairs (office chairs adjust over about that range) and
  // 0.38-0.50 m on sofas, whose cushions sit lower; never above most of the box, whose
  // top is the backrest. The category table's model puts both at 0.53 of the box.
  if (label == "chair") return std::min(0.75 * box_height_m, 0.47 + 0.035 * clipped_normal(rng));
  if (label == "sofa") return std::min(0.70 * box_height_m, 0.43 + 0.03 * clipped_normal(rng));
  return box_height_m;
}

double draw_shifted_seat_depth_m(Rng& rng) { return 0.22 + 0.10 * clipped_normal(rng); }
double draw_shifted_table_gap_m(Rng& rng) { return 0.38 + 0.10 * clipped_normal(rng); }

CameraDraw draw_shifted_camera(Rng& rng) {
  // Heights against the model's prior N(1.3, 0.4) m and the default mode's U(1.0, 1.8):
  // 40 % low recordings (i3DB's cameras stand about 1.0 m high; issue 10's frame: 0.97 m,
  // pitch -4.7 degrees) that look level or up, 35 % at eye level, 25 % raised (on a
  // shelf or held up) that look down. Pitch and roll ranges are wider than the default's
  // -30..+5 and +-5 degrees.
  constexpr double kDeg = M_PI / 180.0;
  CameraDraw c;
  const double u = rng.uniform();
  if (u < 0.40) {
    c.height_m = rng.uniform(0.8, 1.1);
    c.pitch_rad = rng.uniform(-20.0, 12.0) * kDeg;
  } else if (u < 0.75) {
    c.height_m = rng.uniform(1.1, 1.7);
    c.pitch_rad = rng.uniform(-35.0, 5.0) * kDeg;
  } else {
    c.height_m = rng.uniform(1.7, 2.3);
    c.pitch_rad = rng.uniform(-45.0, -8.0) * kDeg;
  }
  c.roll_rad = rng.uniform(-8.0, 8.0) * kDeg;
  return c;
}

double draw_stature_m(Rng& rng) {
  // Adult statures as European and North American surveys give them (NCD-RisC 2016:
  // national means of about 1.62-1.70 m for women and 1.75-1.83 m for men, standard
  // deviations near 0.07 m): the mixture spans 1.45-2.00 m, against the default mode's
  // 1.75 m +- 5 %.
  const bool woman = rng.uniform() < 0.5;
  const double h = woman ? 1.63 + 0.07 * rng.normal() : 1.77 + 0.075 * rng.normal();
  return std::clamp(h, 1.45, 2.00);
}

}  // namespace holistic::synth_detail
