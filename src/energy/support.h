// Support energy (paper eq. 2): for each support edge (child on parent),
//   E_o = 1 - area(child ∩ parent) / area(child) in the xy-plane   (0 on the floor)
//   E_height = |bottom of child - top of parent|                     (0 on a wall)
// Humans: a standing person's soles rest on the floor; a sitting person's seat surface
// (pelvis minus kSeatDropM) rests on the seat surface (the box top, or lower for seats
// with a backrest: ObjectObservation::seat_height_fraction), with a 0.3 m square contact
// patch under the pelvis as the child's footprint. A wall-supported object scores the
// distance from its footprint's side nearest a wall to that wall instead of E_o.
#pragma once

#include "energy/term.h"

namespace holistic {

class SupportTerm final : public FactorTerm {
 public:
  std::string_view name() const override { return "support"; }
  void bind(const Problem& problem, const SceneState& state) override;

  // The unweighted energy of one edge in `view` (also used to choose parents).
  static double edge_energy(const Problem& problem, const SupportEdge& edge, const StateView& view);

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  const Problem* problem_ = nullptr;
};

// Distance (m) from the footprint of `box` to the nearest wall of `layout`: the mean
// distance to that wall of the two corners of the box's side facing it (0 only when the
// whole side is on it).
double distance_to_nearest_wall(const YawBox& box, const YawBox& layout);

}  // namespace holistic
