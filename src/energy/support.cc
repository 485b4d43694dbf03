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
  double best = 1e9;
  // Per wall, the corner nearest to it decides the gap (negative when through the wall).
  double gap[4] = {1e9, 1e9, 1e9, 1e9};
  for (int k = 0; k < fp.n; ++k) {
    const double dx = fp.v[k].x() - layout.center.x(), dy = fp.v[k].y() - layout.center.y();
    const double lx = c * dx - s * dy, ly = s * dx + c * dy;
    gap[0] = std::min(gap[0], 0.5 * layout.size.x() - lx);
    gap[1] = std::min(gap[1], lx + 0.5 * layout.size.x());
    gap[2] = std::min(gap[2], 0.5 * layout.size.y() - ly);
    gap[3] = std::min(gap[3], ly + 0.5 * layout.size.y());
  }
  for (double g : gap) best = std::min(best, std::abs(g));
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
