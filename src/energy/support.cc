#include "energy/support.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {
namespace {

constexpr double kSeatPatchM = 0.3;

YawBox seat_patch(const HumanGeometry& h) {
  YawBox patch;
  const double s = h.pose.scale;
  patch.center = Vec3(h.joints[kPelvis].x(), h.joints[kPelvis].y(), h.seat_z());
  patch.size = Vec3(kSeatPatchM * s, kSeatPatchM * s, 0.01);
  patch.yaw = h.pose.yaw;
  return patch;
}

}  // namespace

double distance_to_nearest_wall(const YawBox& box, const YawBox& layout) {
  double c, s;
  cached_sincos(-layout.yaw, &s, &c);
  const ConvexPolygon fp = box.footprint();
  // Footprint corners in the room's frame.
  Vec2 p[4];
  for (int k = 0; k < 4; ++k) {
    const double dx = fp.v[k].x() - layout.center.x(), dy = fp.v[k].y() - layout.center.y();
    p[k] = Vec2(c * dx - s * dy, s * dx + c * dy);
  }
  // Per wall (outward normal n, offset h), the box's side facing it (the footprint edge
  // whose outward normal is nearest n) decides: the mean distance of its two corners,
  // negative ones (through the wall) counted by their size. Resting against a wall is a
  // whole side's, so a panel turned off the wall with one corner on it still pays for
  // the other.
  const Vec2 normals[4] = {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1), Vec2(0, -1)};
  const double offsets[4] = {0.5 * layout.size.x(), 0.5 * layout.size.x(), 0.5 * layout.size.y(),
                             0.5 * layout.size.y()};
  double best = 1e9;
  for (int w = 0; w < 4; ++w) {
    int side = 0;
    double facing = -INFINITY;
    for (int k = 0; k < 4; ++k) {
      const Vec2 e = p[(k + 1) % 4] - p[k];
      const double f = normals[w].dot(Vec2(e.y(), -e.x())) / std::max(e.norm(), 1e-12);  // CCW: outward
      if (f > facing) {
        facing = f;
        side = k;
      }
    }
    const double g0 = offsets[w] - normals[w].dot(p[side]), g1 = offsets[w] - normals[w].dot(p[(side + 1) % 4]);
    best = std::min(best, 0.5 * (std::abs(g0) + std::abs(g1)));
  }
  return best;
}

void SupportTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  clear_factors(problem.num_nodes());
  for (const SupportEdge& e : problem.support) {
    const NodeId parent =
        e.parent == ParentKind::kObject ? problem.object_node(e.parent_object) : kLayoutNode;
    add_factor(e.child, parent);
  }
  finish_factors();
}

double SupportTerm::factor_value(int f, const StateView& view) const {
  return edge_energy(*problem_, problem_->support[f], view);
}

double SupportTerm::edge_energy(const Problem& problem, const SupportEdge& e,
                                const StateView& view) {
  if (problem.is_object_node(e.child)) {
    const YawBox& child = view.object(problem.object_index(e.child));
    switch (e.parent) {
      case ParentKind::kFloor:
        return std::abs(child.bottom_z() - view.floor_z());
      case ParentKind::kWall:
        return distance_to_nearest_wall(child, view.layout());
      case ParentKind::kObject: {
        const YawBox& parent = view.object(e.parent_object);
        return 1.0 - xy_overlap_ratio(child, parent) + std::abs(child.bottom_z() - parent.top_z());
      }
    }
  }
  if (problem.is_human_node(e.child)) {
    const HumanGeometry& h = view.human(problem.human_index(e.child));
    switch (e.parent) {
      case ParentKind::kFloor:
        return std::abs(h.sole_z() - view.floor_z());
      case ParentKind::kWall:
        return 0.0;
      case ParentKind::kObject: {
        const YawBox& seat = view.object(e.parent_object);
        const double seat_top =
            seat.bottom_z() + problem.objects[e.parent_object].seat_height_fraction * seat.size.z();
        return 1.0 - xy_overlap_ratio(seat_patch(h), seat) + std::abs(h.seat_z() - seat_top);
      }
    }
  }
  return 0.0;
}

}  // namespace holistic
