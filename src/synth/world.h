// The shifted world's own tables (SynthWorld::kShifted, generator.h): object sizes, seat
// heights, cameras, statures and postures that do not come from the model's tables
// (data/categories.json, energy/prior.h, init/pose_library.h), so that the benchmark in
// this mode measures the model on scenes its priors did not make. Internals of the
// generator, not a public header. Units: metres and radians; person frame as in
// scene/skeleton.h (+x forward, +y left, +z up, pelvis at the origin).
#pragma once

#include <cmath>
#include <span>
#include <string>

#include "inference/rng.h"
#include "scene/actions.h"
#include "scene/skeleton.h"

namespace holistic::synth_detail {

// A person's body activity (people.cc draws it with the hand action).
enum class Body { kSitAt, kSit, kStand, kWalk, kBend };

// One category of the generator's size table. Axes as the generator places the
// category: x, y, z full extents (for chairs and stools x runs front to back, as they
// face their local +x; for everything else x is the width, y the depth). Each extent is
// mean + std * N(0, 1) clipped at 2 std and at 40 % of the mean (as in the default
// mode), then to the physical limits: the footprint's sides at least min_xy_m (a desk
// a laptop fits on), the height within [min_z_m, max_z_m] (a seat one can sit on, a
// shelf under the ceiling).
struct ShiftedSize {
  const char* label;
  double mean_m[3];
  double std_m[3];
  double min_xy_m;
  double min_z_m, max_z_m;
  const char* source;  // where the shift comes from
};

// The whole table, and one row (nullptr when the table lacks the label).
std::span<const ShiftedSize> shifted_sizes();
const ShiftedSize* shifted_size(const std::string& label);
Vec3 draw_shifted_size(const ShiftedSize& row, Rng& rng);

// Height of the seat surface above the seat's bottom for a person sitting on `label`
// with a box `box_height_m` tall: chairs and sofas at an absolute seat height drawn
// here (the box holds the backrest, so the model's fixed fraction of the box is off by
// its back's height), stools and benches at their top.
double draw_shifted_seat_height(const std::string& label, double box_height_m, Rng& rng);

// Where people sit, against the model's interaction priors (data/hoi_priors.json): the
// pelvis behind the seat's front (the side faced), from perched forward to leaning back,
// 0.22 +- 0.10 m (the model's prior: 0.278 +- 0.094 m, measured on i3DB; its four seat
// visits span 0.19-0.34 m); behind a
// table top's near edge, a chair pushed back from a desk or drawn up to it, 0.38 +- 0.10
// m (the model's: 0.30 +- 0.10 m, hand-set). Clipped at 2 std.
double draw_shifted_seat_depth_m(Rng& rng);
double draw_shifted_table_gap_m(Rng& rng);

struct CameraDraw {
  double height_m, pitch_rad, roll_rad;
};
// Three kinds of recordings: low (0.8-1.1 m, a tripod or a camera held at the chest, as
// in i3DB's ~1.0 m), eye level (1.1-1.7 m) and raised (1.7-2.3 m, looking down).
CameraDraw draw_shifted_camera(Rng& rng);

// An adult's stature: women N(1.63, 0.07) m and men N(1.77, 0.075) m, one or the other
// with equal odds, clipped to [1.50, 1.95] m.
double draw_stature_m(Rng& rng);
// The pose library's reference stature; a person's scale is stature / this.
constexpr double kReferenceStatureM = 1.75;

// What a posture must fit: for a sitter, the pelvis height above the floor (world
// metres) and the table top above the pelvis (sit_at; NaN otherwise). NaN when standing.
struct PostureContext {
  double pelvis_above_floor_m = NAN;
  double table_above_pelvis_m = NAN;
  double scale = 1.0;  // stature / kReferenceStatureM; the joints are scaled by it
};

// A posture built from joint angles and hand targets (posture.cc), not from the pose
// library: the person's own segment lengths (a 1.75 m adult's, each varied by 4 %), a
// torso lean, twist and side bend, legs by hip and knee angles (a sitter's feet on the
// floor where the seat lets them reach, dangling from a high stool), arms by two-bone
// inverse kinematics to a hand target drawn per action (an ear for a call, the table
// for a laptop, the lap at rest) with a random elbow swivel. Local joints of a 1.75 m
// reference (the world joints are pelvis + scale * Rz(yaw) * local), pelvis at 0.
Joints3 shifted_posture(Body body, Action hands, const PostureContext& context, Rng& rng);

}  // namespace holistic::synth_detail
