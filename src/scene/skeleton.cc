#include "scene/skeleton.h"

#include "geometry/trig.h"

#include <cmath>
#include <numbers>

namespace holistic {

namespace {

constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "pelvis",     "right_hip",  "right_knee",     "right_ankle", "left_hip",   "left_knee",
    "left_ankle", "spine",      "thorax",         "neck",        "head_top",   "left_shoulder",
    "left_elbow", "left_wrist", "right_shoulder", "right_elbow", "right_wrist"};

// Rotation about world +z applied to a vector; the skeleton only ever turns about z.
Vec3 rotate_z(double angle, const Vec3& v) {
  const double c = std::cos(angle), s = std::sin(angle);
  return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

// Into (-pi, pi] so that equal headings get equal yaws (a round trip through
// from_joints compares yaws directly).
double wrap_yaw(double a) {
  constexpr double kPi = std::numbers::pi;
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace

std::string_view joint_name(int joint) {
  if (joint < 0 || joint >= kNumJoints) return "invalid";
  return kJointNames[joint];
}

const std::array<int, kNumJoints> kJointParent = {
    -1,              // pelvis
    kPelvis,         // right_hip
    kRightHip,       // right_knee
    kRightKnee,      // right_ankle
    kPelvis,         // left_hip
    kLeftHip,        // left_knee
    kLeftKnee,       // left_ankle
    kPelvis,         // spine
    kSpine,          // thorax
    kThorax,         // neck
    kNeck,           // head_top
    kThorax,         // left_shoulder
    kLeftShoulder,   // left_elbow
    kLeftElbow,      // left_wrist
    kThorax,         // right_shoulder
    kRightShoulder,  // right_elbow
    kRightElbow,     // right_wrist
};

Vec3 HumanPose::joint_in_world(int j) const {
  return pelvis_in_world + scale * rotate_z(yaw, joint_local[j]);
}

Joints3 HumanPose::joints_in_world() const {
  Joints3 out;
  joints_in_world(&out);
  return out;
}

void HumanPose::joints_in_world(Joints3* out_joints) const {
  // One memoised sincos for all joints: this runs on every proposal that moves a person,
  // and most of those moves keep the yaw.
  double c, s;
  cached_sincos(yaw, &s, &c);
  c *= scale;
  s *= scale;
  // Component by component: `pelvis + Vec3(...)` built the offset in memory with two
  // 8-byte stores and read it back as one 16-byte load, which cannot be forwarded from
  // them (a stall per joint: 6 % of a proposal's time).
  const double px = pelvis_in_world.x(), py = pelvis_in_world.y(), pz = pelvis_in_world.z();
  Joints3& out = *out_joints;
  for (int j = 0; j < kNumJoints; ++j) {
    const Vec3& l = joint_local[j];
    out[j] = Vec3(px + (c * l.x() - s * l.y()), py + (s * l.x() + c * l.y()), pz + scale * l.z());
  }
}

Vec3 HumanPose::forward() const { return Vec3(std::cos(yaw), std::sin(yaw), 0.0); }

double leg_and_trunk_length_m(const Joints3& j) {
  constexpr int kBones[][2] = {{kPelvis, kRightHip}, {kRightHip, kRightKnee}, {kRightKnee, kRightAnkle},
                               {kPelvis, kLeftHip},  {kLeftHip, kLeftKnee},   {kLeftKnee, kLeftAnkle},
                               {kPelvis, kSpine},    {kSpine, kThorax}};
  double sum = 0;
  for (const auto& b : kBones) sum += (j[b[0]] - j[b[1]]).norm();
  return sum;
}

HumanPose HumanPose::from_joints(const Joints3& joints_in_world) {
  HumanPose pose;
  pose.scale = 1.0;
  pose.pelvis_in_world = joints_in_world[kPelvis];
  // Hips and shoulders together: either pair alone is noisy (twisted torso, crossed
  // legs), their sum points to the person's left more reliably.
  const Vec3 left = (joints_in_world[kLeftHip] - joints_in_world[kRightHip]) +
                    (joints_in_world[kLeftShoulder] - joints_in_world[kRightShoulder]);
  // A degenerate skeleton (all joints on a vertical line) has no heading; keep yaw 0
  // rather than returning the arbitrary angle atan2(0, 0) would give.
  if (std::hypot(left.x(), left.y()) > 1e-12) {
    pose.yaw = wrap_yaw(std::atan2(left.y(), left.x()) - 0.5 * std::numbers::pi);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    pose.joint_local[j] = rotate_z(-pose.yaw, joints_in_world[j] - pose.pelvis_in_world);
  }
  pose.joint_local[kPelvis] = Vec3::Zero();
  return pose;
}

}  // namespace holistic
