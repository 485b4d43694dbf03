// The 17-joint skeleton (Human3.6M order, the scene format's `joints3d`) and its
// parametrisation in the paper: scale, pelvis centre, yaw and local joint offsets.
#pragma once

#include <array>
#include <string_view>

#include "geometry/types.h"

namespace holistic {

constexpr int kNumJoints = 17;
enum Joint : int {
  kPelvis = 0, kRightHip, kRightKnee, kRightAnkle, kLeftHip, kLeftKnee, kLeftAnkle,
  kSpine, kThorax, kNeck, kHeadTop, kLeftShoulder, kLeftElbow, kLeftWrist,
  kRightShoulder, kRightElbow, kRightWrist
};
std::string_view joint_name(int joint);

// Parent of each joint in the kinematic tree (-1 for the pelvis).
extern const std::array<int, kNumJoints> kJointParent;

using Joints3 = std::array<Vec3, kNumJoints>;
// All joints at the origin. (Eigen vectors are not zeroed by `{}`: use this instead.)
inline Joints3 zero_joints() {
  Joints3 j;
  j.fill(Vec3::Zero());
  return j;
}

// A person's pose. The person's own frame has +x forward (the way the chest faces),
// +y to the person's left, +z up, origin at the pelvis. World joints are
//   joint_in_world[j] = pelvis_in_world + scale * Rz(yaw) * joint_local[j].
// Length (m) of the legs and trunk: both hips, thighs and shins from the pelvis, and the
// spine to the thorax (the neck and head are left out: datasets define them differently).
// A person's size, whatever the pose.
double leg_and_trunk_length_m(const Joints3& joints);
// That length for the standing template of an adult of 1.75 m (init/pose_library.h; a
// test holds them equal): the reference of a person's scale.
constexpr double kReferenceLegAndTrunkM = 2.441838;

struct HumanPose {
  double scale = 1.0;
  Vec3 pelvis_in_world = Vec3::Zero();  // metres
  double yaw = 0.0;                     // rad, about world +z; 0 faces world +x
  Joints3 joint_local = zero_joints();  // metres, person frame, joint_local[kPelvis] = 0

  Joints3 joints_in_world() const;
  void joints_in_world(Joints3* out) const;  // the same, written into *out
  Vec3 joint_in_world(int j) const;
  // The person's forward direction in the world (unit, horizontal).
  Vec3 forward() const;

  // Parametrises world joints: pelvis from joint 0, yaw from the hips and shoulders,
  // scale 1, local offsets the rest.
  static HumanPose from_joints(const Joints3& joints_in_world);
};

}  // namespace holistic
