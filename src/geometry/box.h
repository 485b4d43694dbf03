// Gravity-aligned boxes that may turn about the world z axis (yaw), in the world frame
// (metres; z up). Used for objects, the room layout and the volumes of people.
#pragma once

#include <array>
#include <cmath>

#include "geometry/polygon.h"
#include "geometry/types.h"

namespace holistic {

struct YawBox {
  Vec3 center = Vec3::Zero();  // world frame, metres
  Vec3 size = Vec3::Ones();    // full extents along the box's own x, y, z, metres
  double yaw = 0.0;            // rotation about world +z from world +x to the box's +x, rad

  double volume() const { return size.x() * size.y() * size.z(); }
  double bottom_z() const { return center.z() - 0.5 * size.z(); }
  double top_z() const { return center.z() + 0.5 * size.z(); }
  // Radius of the smallest vertical cylinder about the centre containing the box.
  // (sqrt, not hypot: sizes are far from overflow and hypot is several times slower.)
  double footprint_radius() const { return 0.5 * std::sqrt(size.x() * size.x() + size.y() * size.y()); }

  // The 8 corners in the scene format's order: bottom face first (0..3 counter-clockwise
  // seen from above, starting at local (-sx/2, -sy/2)), then the top face 4..7.
  std::array<Vec3, 8> corners() const;
  // The bottom face projected on the xy-plane, counter-clockwise (same order as 0..3).
  ConvexPolygon footprint() const;
  // True when the world point lies inside or on the box.
  bool contains(const Vec3& point_in_world) const;
  // Horizontal distance (m) from the world point to the footprint; 0 over it.
  double footprint_distance(const Vec3& point_in_world) const;
};

// Area (m^2) of the intersection of the two footprints in the xy-plane.
double footprint_intersection_area(const YawBox& a, const YawBox& b);

// Volume (m^3) of the intersection of two yaw boxes: footprint overlap times z overlap
// (exact, since both are prisms along z).
double intersection_volume(const YawBox& a, const YawBox& b);

// Volume (m^3) of `box` lying outside `container` (e.g. an object outside the room).
double volume_outside(const YawBox& box, const YawBox& container);

// The wall of `room` (its four vertical sides) nearest to the far side of `box`: the
// wall's outward normal (world xy), its offset along that normal and the box's farthest
// reach along it (m; reach == offset when the box touches the wall from inside), and the
// room axis (0: the room's x, 1: its y) the wall is across.
struct NearestWall {
  Vec2 normal = Vec2::UnitX();
  double offset_m = 0.0, reach_m = 0.0;
  int axis = 0;
  double gap_m() const { return std::abs(offset_m - reach_m); }
};
NearestWall nearest_wall(const YawBox& box, const YawBox& room);

// area(child ∩ parent) / area(child) in the xy-plane, in [0, 1]; 0 for a flat child.
double xy_overlap_ratio(const YawBox& child, const YawBox& parent);

// The two above without their shortcut for a box well inside (decided from the outer
// box's angle alone): the same values bit for bit, kept for the tests that say so.
double volume_outside_plain(const YawBox& box, const YawBox& container);
double xy_overlap_ratio_plain(const YawBox& child, const YawBox& parent);

// 3D IoU in [0, 1].
double iou3d(const YawBox& a, const YawBox& b);

}  // namespace holistic
