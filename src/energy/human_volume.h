// The space a person occupies, for collision and support: five gravity-aligned boxes in
// the person's heading (torso with head, two thighs, two shins), each the bounding box,
// in the person's own frame, of its bone's joints grown by a body radius. Arms are left
// out on purpose: hands reach onto tables and into laps in every interaction.
#pragma once

#include <array>
#include <limits>

#include "geometry/box.h"
#include "scene/skeleton.h"

namespace holistic {

constexpr int kNumBodyParts = 5;
constexpr double kTorsoRadiusM = 0.13;   // half the chest depth, grown around spine joints
constexpr double kLimbRadiusM = 0.07;    // thigh and shin half-thickness
constexpr double kAnkleHeightM = 0.08;   // ankle joint above the sole
// Pelvis joint above the seat surface when sitting: the sit prior's height (the i3DB
// sitters pooled with the hand-set prior, data/hoi_priors.json); a test holds the two equal.
constexpr double kSeatDropM = 0.12;

// A person's geometry relative to the pelvis, in world axes: what the yaw, the scale and
// the joints' local positions make of it, wherever the pelvis is. A move that only
// translates a person places the shape it kept instead of rebuilding it
// (HumanGeometry::place); the result is bit for bit what update() makes.
struct HumanShape {
  double yaw = std::numeric_limits<double>::quiet_NaN();    // of the pose it was made from
  double scale = std::numeric_limits<double>::quiet_NaN();  // (NaN: made from none)
  Joints3 joint_offset = zero_joints();                      // joint minus pelvis, metres
  std::array<Vec3, kNumBodyParts> part_offset{};             // part centre minus pelvis
  std::array<Vec3, kNumBodyParts> part_size{};               // metres, person frame
  std::array<double, kNumBodyParts> part_radius{};           // YawBox::footprint_radius

  static HumanShape of(const HumanPose& pose);
  // True when made from a pose of this yaw and scale (bit for bit). The local joints are
  // not compared: who keeps a shape keeps it for one person whose joints do not change.
  bool fits(const HumanPose& pose) const { return yaw == pose.yaw && scale == pose.scale; }
};

struct HumanGeometry {
  HumanPose pose;
  Joints3 joints = zero_joints();              // world frame
  std::array<YawBox, kNumBodyParts> parts{};   // world frame
  Vec3 bound_center = Vec3::Zero();            // centre of the xy bounding circle
  double bound_radius = 0.0;                   // of all parts, metres
  double bottom_z = 0.0, top_z = 0.0;          // z extent of all parts

  // Recomputes joints, parts and bounds from `pose`.
  void update();
  // Joints, parts and bounds of `shape` placed at pose.pelvis_in_world; the same as
  // update() when shape.fits(pose) and the shape was made from this person's joints.
  void place(const HumanShape& shape);
  static HumanGeometry from_pose(const HumanPose& pose);
  // Lowest sole height: min ankle z minus the ankle height (scaled).
  double sole_z() const;
  // Height of the surface a sitting person rests on (pelvis minus the seat drop).
  double seat_z() const;
};

}  // namespace holistic
