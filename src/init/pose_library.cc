#include "init/pose_library.h"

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

}  // namespace holistic
