#include "energy/human_volume.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {
namespace {

// Bounding box, in the person's frame scaled to metres, of the listed joints grown by
// (rx, ry) sideways and by (down, up) vertically; then placed in the world.
YawBox part_box(const HumanPose& pose, double cy, double sy, std::initializer_list<int> joints,
                double rx, double ry, double down, double up) {
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (int j : joints) {
    const Vec3 p = pose.scale * pose.joint_local[j];
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Component by component (a Vec3 of scalars added as a packet is stored and reloaded
  // through memory, a forwarding stall).
  lo = Vec3(lo.x() - rx, lo.y() - ry, lo.z() - down);
  hi = Vec3(hi.x() + rx, hi.y() + ry, hi.z() + up);
  const Vec3 c = 0.5 * (lo + hi);
  YawBox box;
  const Vec3& pelvis = pose.pelvis_in_world;
  box.center = Vec3(pelvis.x() + (cy * c.x() - sy * c.y()), pelvis.y() + (sy * c.x() + cy * c.y()),
                    pelvis.z() + c.z());
  box.size = hi - lo;
  box.yaw = pose.yaw;
  return box;
}

}  // namespace

void HumanGeometry::update() {
  joints = pose.joints_in_world();
  const double s = pose.scale;
  const double rt = kTorsoRadiusM * s, rl = kLimbRadiusM * s;
  // Memoised: most moves of a person (translations, scaling) keep the yaw.
  double cy, sy;
  cached_sincos(pose.yaw, &sy, &cy);
  parts[0] = part_box(pose, cy, sy, {kPelvis, kRightHip, kLeftHip, kSpine, kThorax, kNeck, kHeadTop,
                             kLeftShoulder, kRightShoulder},
                      rt, 0.05 * s, kSeatDropM * s, 0.0);
  parts[1] = part_box(pose, cy, sy, {kRightHip, kRightKnee}, rl, rl, rl, rl);
  parts[2] = part_box(pose, cy, sy, {kLeftHip, kLeftKnee}, rl, rl, rl, rl);
  parts[3] = part_box(pose, cy, sy, {kRightKnee, kRightAnkle}, rl, rl, kAnkleHeightM * s, rl);
  parts[4] = part_box(pose, cy, sy, {kLeftKnee, kLeftAnkle}, rl, rl, kAnkleHeightM * s, rl);

  bound_center = Vec3(pose.pelvis_in_world.x(), pose.pelvis_in_world.y(), 0.0);
  bound_radius = 0.0;
  bottom_z = 1e9;
  top_z = -1e9;
  for (const YawBox& b : parts) {
    const double dx = b.center.x() - bound_center.x(), dy = b.center.y() - bound_center.y();
    const double d = std::sqrt(dx * dx + dy * dy);
    bound_radius = std::max(bound_radius, d + b.footprint_radius());
    bottom_z = std::min(bottom_z, b.bottom_z());
    top_z = std::max(top_z, b.top_z());
  }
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
