// The space a person occupies, for collision and support: five gravity-aligned boxes in
// the person's heading (torso with head, two thighs, two shins), each the bounding box,
// in the person's own frame, of its bone's joints grown by a body radius. Arms are left
// out on purpose: hands reach onto tables and into laps in every interaction.
#pragma once

#include <array>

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

struct HumanGeometry {
  HumanPose pose;
  Joints3 joints = zero_joints();              // world frame
  std::array<YawBox, kNumBodyParts> parts{};   // world frame
  Vec3 bound_center = Vec3::Zero();            // centre of the xy bounding circle
  double bound_radius = 0.0;                   // of all parts, metres
  double bottom_z = 0.0, top_z = 0.0;          // z extent of all parts

  // Recomputes joints, parts and bounds from `pose`.
  void update();
  static HumanGeometry from_pose(const HumanPose& pose);
  // Lowest sole height: min ankle z minus the ankle height (scaled).
  double sole_z() const;
  // Height of the surface a sitting person rests on (pelvis minus the seat drop).
  double seat_z() const;
};

}  // namespace holistic
