#include "energy/human_volume.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {
namespace {

// Bounding box, in the person's frame scaled to metres, of the listed joints (`scaled`:
// scale * joint_local) grown by (rx, ry) sideways and by (down, up) vertically, turned to
// world axes: its centre's offset from the pelvis and its size.
template <size_t N>
void part_box(const Vec3* scaled, double cy, double sy, const int (&joints)[N], double rx, double ry,
              double down, double up, Vec3* offset, Vec3* size) {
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
  *offset = Vec3(cy * c.x() - sy * c.y(), sy * c.x() + cy * c.y(), c.z());
  *size = hi - lo;
}

constexpr int kTorsoJoints[] = {kPelvis, kRightHip, kLeftHip, kSpine, kThorax, kNeck, kHeadTop,
                                kLeftShoulder, kRightShoulder};
constexpr int kRightThigh[] = {kRightHip, kRightKnee}, kLeftThigh[] = {kLeftHip, kLeftKnee};
constexpr int kRightShin[] = {kRightKnee, kRightAnkle}, kLeftShin[] = {kLeftKnee, kLeftAnkle};

}  // namespace

HumanShape HumanShape::of(const HumanPose& pose) {
  HumanShape shape;
  shape.yaw = pose.yaw;
  shape.scale = pose.scale;
  const double s = pose.scale;
  // Memoised: most moves of a person (translations, scaling) keep the yaw.
  double cy, sy;
  cached_sincos(pose.yaw, &sy, &cy);
  const double c = cy * s, sn = sy * s;
  for (int j = 0; j < kNumJoints; ++j) {
    const Vec3& l = pose.joint_local[j];
    shape.joint_offset[j] = Vec3(c * l.x() - sn * l.y(), sn * l.x() + c * l.y(), s * l.z());
  }
  const double rt = kTorsoRadiusM * s, rl = kLimbRadiusM * s;
  // The joints the boxes take, scaled once (each box took its own before).
  Vec3 scaled[kNumJoints];
  for (int j = 0; j <= kRightShoulder; ++j) scaled[j] = s * pose.joint_local[j];
  Vec3* off = shape.part_offset.data();
  Vec3* size = shape.part_size.data();
  part_box(scaled, cy, sy, kTorsoJoints, rt, 0.05 * s, kSeatDropM * s, 0.0, &off[0], &size[0]);
  part_box(scaled, cy, sy, kRightThigh, rl, rl, rl, rl, &off[1], &size[1]);
  part_box(scaled, cy, sy, kLeftThigh, rl, rl, rl, rl, &off[2], &size[2]);
  part_box(scaled, cy, sy, kRightShin, rl, rl, kAnkleHeightM * s, rl, &off[3], &size[3]);
  part_box(scaled, cy, sy, kLeftShin, rl, rl, kAnkleHeightM * s, rl, &off[4], &size[4]);
  for (int k = 0; k < kNumBodyParts; ++k) {
    YawBox b;
    b.size = size[k];
    shape.part_radius[k] = b.footprint_radius();
  }
  return shape;
}

void HumanGeometry::update() { place(HumanShape::of(pose)); }

void HumanGeometry::place(const HumanShape& shape) {
  // Component by component: `pelvis + offset` as packets was stored and reloaded through
  // memory, a forwarding stall per joint.
  const double px = pose.pelvis_in_world.x(), py = pose.pelvis_in_world.y(), pz = pose.pelvis_in_world.z();
  for (int j = 0; j < kNumJoints; ++j) {
    const Vec3& o = shape.joint_offset[j];
    joints[j] = Vec3(px + o.x(), py + o.y(), pz + o.z());
  }
  for (int k = 0; k < kNumBodyParts; ++k) {
    const Vec3& o = shape.part_offset[k];
    parts[k].center = Vec3(px + o.x(), py + o.y(), pz + o.z());
    parts[k].size = shape.part_size[k];
    parts[k].yaw = pose.yaw;
  }
  bound_center = Vec3(px, py, 0.0);
  double radius = 0.0, bottom = 1e9, top = -1e9;
  for (int k = 0; k < kNumBodyParts; ++k) {
    const YawBox& b = parts[k];
    const double dx = b.center.x() - bound_center.x(), dy = b.center.y() - bound_center.y();
    const double d = std::sqrt(dx * dx + dy * dy);
    radius = std::max(radius, d + shape.part_radius[k]);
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
