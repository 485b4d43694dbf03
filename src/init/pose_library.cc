#include "init/pose_library.h"

#include "geometry/rotation.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace holistic {

Joints3 pose_template(bool sitting, Action hands) {
  Joints3 j = zero_joints();
  // Legs.
  for (int side = 0; side < 2; ++side) {
    const double y = side == 0 ? -0.10 : 0.10;  // right, left
    const int hip = side == 0 ? kRightHip : kLeftHip;
    const int knee = side == 0 ? kRightKnee : kLeftKnee;
    const int ankle = side == 0 ? kRightAnkle : kLeftAnkle;
    j[hip] = Vec3(0, y, 0);
    if (sitting) {
      j[knee] = Vec3(0.43, y, -0.02);
      j[ankle] = Vec3(0.47, y, -0.45);
    } else {
      j[knee] = Vec3(0.02, y, -0.43);
      j[ankle] = Vec3(0.0, y, -0.87);
    }
  }
  const double lean = sitting ? -0.03 : 0.0;
  j[kSpine] = Vec3(lean * 0.5, 0, 0.24);
  j[kThorax] = Vec3(lean, 0, 0.50);
  j[kNeck] = Vec3(lean, 0, 0.60);
  j[kHeadTop] = Vec3(lean + 0.03, 0, 0.80);
  j[kLeftShoulder] = Vec3(lean, 0.18, 0.49);
  j[kRightShoulder] = Vec3(lean, -0.18, 0.49);
  // Arms hang by default.
  j[kLeftElbow] = Vec3(lean, 0.21, 0.17);
  j[kRightElbow] = Vec3(lean, -0.21, 0.17);
  j[kLeftWrist] = Vec3(lean + 0.04, 0.22, -0.08);
  j[kRightWrist] = Vec3(lean + 0.04, -0.22, -0.08);
  switch (hands) {
    case kUseLaptop:  // forearms forward onto a keyboard at table height
      j[kLeftElbow] = Vec3(0.10, 0.22, 0.24);
      j[kRightElbow] = Vec3(0.10, -0.22, 0.24);
      j[kLeftWrist] = Vec3(0.35, 0.13, 0.24);
      j[kRightWrist] = Vec3(0.35, -0.13, 0.24);
      break;
    case kRead:  // both hands hold a book in front of the chest
      j[kLeftElbow] = Vec3(0.08, 0.20, 0.22);
      j[kRightElbow] = Vec3(0.08, -0.20, 0.22);
      j[kLeftWrist] = Vec3(0.30, 0.08, 0.30);
      j[kRightWrist] = Vec3(0.30, -0.08, 0.30);
      break;
    case kCall:  // right hand at the right ear
      j[kRightElbow] = Vec3(0.12, -0.25, 0.40);
      j[kRightWrist] = Vec3(0.04, -0.12, 0.66);
      break;
    case kHold:  // right forearm forward
      j[kRightElbow] = Vec3(0.02, -0.22, 0.20);
      j[kRightWrist] = Vec3(0.28, -0.20, 0.20);
      break;
    default:
      break;
  }
  return j;
}

Joints3 pose_variation(bool sitting, Action hands, double sigma_m, Rng& rng) {
  Joints3 j = pose_template(sitting, hands);
  for (int k = 1; k < kNumJoints; ++k)
    j[k] += normal_vector<Vec3>(rng) * sigma_m;
  return j;
}

// ---- Postures -------------------------------------------------------------------------


bool in_subtree(int joint, int root) {
  for (int j = joint; j >= 0; j = kJointParent[j])
    if (j == root) return true;
  return false;
}

void rotate_subtree(Joints3* joints, int root, const Mat3& rotation) {
  const int parent = kJointParent[root];
  const Vec3 pivot = parent >= 0 ? (*joints)[parent] : Vec3::Zero();
  for (int j = 0; j < kNumJoints; ++j)
    if (in_subtree(j, root)) (*joints)[j] = pivot + rotation * ((*joints)[j] - pivot);
}

std::string_view posture_name(Posture posture) {
  static constexpr std::array<std::string_view, kNumPostures> kNames = {"stand", "walk", "sit",
                                                                       "bend", "lie"};
  return kNames[static_cast<int>(posture)];
}

Action posture_action(Posture posture) {
  static constexpr std::array<Action, kNumPostures> kActions = {kStand, kWalk, kSit, kBend, kLie};
  return kActions[static_cast<int>(posture)];
}

double posture_pelvis_height(Posture posture) {
  switch (posture) {
    case Posture::kSit:
      return kTypicalSeatHeightM + kSittingPelvisAboveSeatM;
    case Posture::kLie:
      return kLyingPelvisHeightM;
    default:
      return kStandingPelvisHeightM;
  }
}

namespace {

bool swings_arms(Action hands) { return hands != kRead && hands != kUseLaptop; }

// Walking at phase s in [-1, 1]: s > 0 has the right leg forward and the left arm
// forward (arms swing against the legs); |s| is the stride. Rotations about +y with a
// negative angle move a downward limb forward (+x).
Joints3 walk_pose(Action hands, double s) {
  Joints3 j = pose_template(false, hands);
  const double a = std::abs(s);
  const bool right_front = s >= 0;
  const int front_knee = right_front ? kRightKnee : kLeftKnee;
  const int back_knee = right_front ? kLeftKnee : kRightKnee;
  rotate_subtree(&j, front_knee, rot_y(-0.40 * a));
  rotate_subtree(&j, back_knee, rot_y(0.35 * a));
  // The trailing leg pushes off with a bent knee, the leading one is nearly straight.
  rotate_subtree(&j, right_front ? kLeftAnkle : kRightAnkle, rot_y(0.55 * a));
  rotate_subtree(&j, right_front ? kRightAnkle : kLeftAnkle, rot_y(0.08 * a));
  const bool call_or_hold = hands == kCall || hands == kHold;  // the right arm is busy
  if (swings_arms(hands)) {
    const int front_elbow = right_front ? kLeftElbow : kRightElbow;
    const int back_elbow = right_front ? kRightElbow : kLeftElbow;
    if (!(call_or_hold && front_elbow == kRightElbow)) {
      rotate_subtree(&j, front_elbow, rot_y(-0.35 * a));
      rotate_subtree(&j, right_front ? kLeftWrist : kRightWrist, rot_y(-0.30 * a));
    }
    if (!(call_or_hold && back_elbow == kRightElbow)) rotate_subtree(&j, back_elbow, rot_y(0.30 * a));
  }
  return j;
}

// Bending forward by `angle` (rad from upright) at the hips; resting arms hang straight
// down from the shoulders again, legs lean back a little to keep the balance.
Joints3 bend_pose(Action hands, double angle) {
  Joints3 j = pose_template(false, hands);
  rotate_subtree(&j, kSpine, rot_y(angle));
  if (hands != kCall) {
    const double rehang = hands == kRead || hands == kUseLaptop ? -0.5 * angle : -angle - 0.15;
    rotate_subtree(&j, kLeftElbow, rot_y(rehang));
    if (hands != kHold) rotate_subtree(&j, kRightElbow, rot_y(rehang));
  }
  rotate_subtree(&j, kRightKnee, rot_y(-0.12));
  rotate_subtree(&j, kLeftKnee, rot_y(-0.12));
  return j;
}

// Lying on the back: the standing pose, knees a little bent, turned about +y by -90
// degrees so that the head points to -x and the chest up (+z). `roll` turns the body
// about its own long axis (onto its side).
Joints3 lie_pose(Action hands, double roll, double knee) {
  Joints3 j = pose_template(false, hands);
  rotate_subtree(&j, kRightKnee, rot_y(-knee));
  rotate_subtree(&j, kLeftKnee, rot_y(-knee));
  rotate_subtree(&j, kRightAnkle, rot_y(2 * knee));
  rotate_subtree(&j, kLeftAnkle, rot_y(2 * knee));
  const Mat3 r = rot_x(roll) * rot_y(-0.5 * std::numbers::pi);
  for (Vec3& p : j) p = r * p;
  return j;
}

// Per-joint sigma (rad) of the random rotation of the joint's subtree about its parent.
constexpr std::array<double, kNumJoints> kJointSigma = {
    0.0,                 // pelvis
    0.04, 0.15, 0.15,    // right hip, knee (thigh), ankle (shin)
    0.04, 0.15, 0.15,    // left
    0.08, 0.08, 0.12, 0.20,  // spine, thorax, neck, head
    0.06, 0.30, 0.35,    // left shoulder, elbow (upper arm), wrist (forearm)
    0.06, 0.30, 0.35,    // right
};

Mat3 rotation_from_vector(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

Joints3 posture_template(Posture posture, Action hands) {
  switch (posture) {
    case Posture::kStand:
      return pose_template(false, hands);
    case Posture::kSit:
      return pose_template(true, hands);
    case Posture::kWalk:
      return walk_pose(hands, 1.0);
    case Posture::kBend:
      return bend_pose(hands, 1.0);
    case Posture::kLie:
      return lie_pose(hands, 0.0, 0.15);
  }
  return pose_template(false, hands);
}

Joints3 random_pose(Posture posture, Action hands, double amount, Rng& rng) {
  Joints3 j;
  switch (posture) {
    case Posture::kStand:
      j = pose_template(false, hands);
      break;
    case Posture::kWalk: {
      // Down to slow, short steps (i3DB's walkers open their thighs by 8 degrees in the
      // median frame), which look much like standing.
      const double stride = amount > 0 ? rng.uniform(0.2, 1.0) : 1.0;
      const bool right_front = amount > 0 ? rng.uniform() < 0.5 : true;
      j = walk_pose(hands, right_front ? stride : -stride);
      break;
    }
    case Posture::kSit: {
      j = pose_template(true, hands);
      if (amount > 0) {
        const double lean = rng.uniform(-0.25, 0.35);
        const double thigh_r = rng.uniform(-0.2, 0.2), thigh_l = rng.uniform(-0.2, 0.2);
        const double shin_r = rng.uniform(-0.5, 0.4), shin_l = rng.uniform(-0.5, 0.4);
        rotate_subtree(&j, kSpine, rot_y(lean));
        rotate_subtree(&j, kRightKnee, rot_y(thigh_r));
        rotate_subtree(&j, kLeftKnee, rot_y(thigh_l));
        rotate_subtree(&j, kRightAnkle, rot_y(shin_r));
        rotate_subtree(&j, kLeftAnkle, rot_y(shin_l));
      }
      break;
    }
    case Posture::kBend:
      j = bend_pose(hands, amount > 0 ? rng.uniform(0.5, 1.5) : 1.0);
      break;
    case Posture::kLie: {
      const double roll = amount > 0 ? rng.uniform(-0.6, 0.6) : 0.0;
      const double knee = amount > 0 ? rng.uniform(0.0, 0.5) : 0.15;
      j = lie_pose(hands, roll, knee);
      break;
    }
  }
  if (amount <= 0) return j;
  for (int k = 1; k < kNumJoints; ++k) {  // parents come first in the H36M order
    const Vec3 w = normal_vector<Vec3>(rng) * (amount * kJointSigma[k]);
    rotate_subtree(&j, k, rotation_from_vector(w));
  }
  return j;
}

}  // namespace holistic
