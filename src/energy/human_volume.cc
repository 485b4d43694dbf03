#include "energy/human_volume.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {
namespace {

// Bounding box, in the person's frame scaled to metres, of the listed joints (`scaled`:
// scale * joint_local) grown by (rx, ry) sideways and by (down, up) vertically; then
// placed in the world, written into *box in place (a YawBox returned by value was stored
// with scalar moves and read back as packets, a forwarding stall per part).
template <size_t N>
void part_box(const HumanPose& pose, const Vec3* scaled, double cy, double sy, const int (&joints)[N],
              double rx, double ry, double down, double up, YawBox* box) {
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (int j : joints) {
    lo = lo.cwiseMin(scaled[j]);
    hi = hi.cwiseMax(scaled[j]);
  }
  // Component by component (a Vec3 of scalars added as a packet is stored and reloaded
  // through memory, a forwarding stall).
  lo = Vec3(lo.x() - rx, lo.y() - ry, lo.z() - down);
  hi = Vec3(hi.x() + rx, hi.y() + ry, hi.z() + up);
  const Vec3 c = 0.5 * (lo + hi);
  const Vec3& pelvis = pose.pelvis_in_world;
  box->center = Vec3(pelvis.x() + (cy * c.x() - sy * c.y()), pelvis.y() + (sy * c.x() + cy * c.y()),
                     pelvis.z() + c.z());
  box->size = hi - lo;
  box->yaw = pose.yaw;
}

constexpr int kTorsoJoints[] = {kPelvis, kRightHip, kLeftHip, kSpine, kThorax, kNeck, kHeadTop,
                                kLeftShoulder, kRightShoulder};
constexpr int kRightThigh[] = {kRightHip, kRightKnee}, kLeftThigh[] = {kLeftHip, kLeftKnee};
constexpr int kRightShin[] = {kRightKnee, kRightAnkle}, kLeftShin[] = {kLeftKnee, kLeftAnkle};

}  // namespace

void HumanGeometry::update() {
  pose.joints_in_world(&joints);
  const double s = pose.scale;
  const double rt = kTorsoRadiusM * s, rl = kLimbRadiusM * s;
  // Memoised: most moves of a person (translations, scaling) keep the yaw.
  double cy, sy;
  cached_sincos(pose.yaw, &sy, &cy);
  // The joints the boxes take, scaled once (each box took its own before).
  Vec3 scaled[kNumJoints];
  for (int j = 0; j <= kRightShoulder; ++j) scaled[j] = s * pose.joint_local[j];
  part_box(pose, scaled, cy, sy, kTorsoJoints, rt, 0.05 * s, kSeatDropM * s, 0.0, &parts[0]);
  part_box(pose, scaled, cy, sy, kRightThigh, rl, rl, rl, rl, &parts[1]);
  part_box(pose, scaled, cy, sy, kLeftThigh, rl, rl, rl, rl, &parts[2]);
  part_box(pose, scaled, cy, sy, kRightShin, rl, rl, kAnkleHeightM * s, rl, &parts[3]);
  part_box(pose, scaled, cy, sy, kLeftShin, rl, rl, kAnkleHeightM * s, rl, &parts[4]);

  bound_center = Vec3(pose.pelvis_in_world.x(), pose.pelvis_in_world.y(), 0.0);
  double radius = 0.0, bottom = 1e9, top = -1e9;
  for (const YawBox& b : parts) {
    const double dx = b.center.x() - bound_center.x(), dy = b.center.y() - bound_center.y();
    const double d = std::sqrt(dx * dx + dy * dy);
    radius = std::max(radius, d + b.footprint_radius());
    bottom = std::min(bottom, b.bottom_z());
    top = std::max(top, b.top_z());
  }
  bound_radius = radius;
  bottom_z = bottom;
  top_z = top;
}

HumanGeometry HumanGeometry::from_pose(const HumanPose& pose) {
  HumanGeometry g;
  g.pose = pose;
  g.update();
  return g;
}

double HumanGeometry::sole_z() const {
  return std::min(joints[kRightAnkle].z(), joints[kLeftAnkle].z()) - kAnkleHeightM * pose.scale;
}

double HumanGeometry::seat_z() const {
  return joints[kPelvis].z() - kSeatDropM * pose.scale;
}

}  // namespace holistic
