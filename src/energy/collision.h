// Collision energy (paper eq. 3), in m^3:
//   sum over objects and humans of their volume outside the room (below its floor not
//   for the objects the floor supports)
// + sum over object-human pairs not linked by an interaction of their overlap volume
// + sum over object pairs where neither can be a container of their overlap volume.
// A human's volume is its five body boxes (human_volume.h); a person's overlap with an
// object counts Problem::human_collision_fraction of its volume (the boxes are a rough
// envelope of a body that leans over tables and reaches into shelves).
//
// An object on the floor (a support edge to the floor) meets the floor through that edge
// alone, which holds its bottom on the floor from both sides: counting its volume below
// the floor as well made the floor a wall as stiff as the object is wide, which held
// every floor move and tilt of the scene against the widest resting box (on the
// real-data benchmark over six noise seeds, from a perturbed start: 3D IoU 0.459 ->
// 0.477, depth 0.212 -> 0.203 m; from 2D: 0.221 -> 0.229, 0.463 -> 0.441 m;
// docs/benchmark.md). Walls and ceiling hold it as before, and people keep the floor
// too: their body boxes start at the ankles, so theirs is a small backstop, not a wall.
//
// local() finds the overlapping neighbours of the moved node from a list kept per entity
// (the Verlet lists of molecular dynamics): each entity has its bounds grown by a margin,
// and its list holds every entity whose grown bounds meet its own. A query whose bounds
// lie within the entity's grown bounds (a proposal's small step) only tests that list; a
// larger one, and the lists' upkeep when an entity's bounds leave its grown bounds, use a
// uniform grid of the grown bounds on the floor plane (cells about as wide as the mean
// entity). Either way the cost depends on the crowd around the node, not on the number
// of objects in the room. Either way it sums the pairs in ascending order of the
// neighbour, so a value does not depend on the order in which entities entered the
// grid's cells. value() finds overlapping pairs by sorting the bounds along x (a sweep),
// not by testing all of them, in rooms of more than a couple of dozen entities.
#pragma once

#include <cstdint>
#include <vector>

#include "energy/term.h"

namespace holistic {

class CollisionTerm final : public EnergyTerm {
 public:
  std::string_view name() const override { return "collision"; }
  void bind(const Problem& problem, const SceneState& state) override;
  double value(const StateView& view) const override;
  double local(const StateView& view, NodeId node) const override;
  // One neighbour query (the union of both views' bounds) for the two views.
  void local_pair(const StateView& a, const StateView& b, NodeId node, double* value_a,
                  double* value_b) const override;
  bool reads(NodeId node) const override;
  void commit(const SceneState& state, NodeId node) override;
  // The entity itself, the layout (its local() sums every outside volume) and the
  // entities whose bounds meet the entity's before or after the move; every entity when
  // the layout moves.
  void forget_dependents(const SceneState& state, NodeId node, std::uint8_t* fresh,
                         int num_nodes) const override;

  // Overlap volume between entity a and entity b (entities: objects 0..n-1, then
  // humans), 0 when the pair is exempt (containers, interacting pairs, two humans).
  double pair_volume(const StateView& view, int a, int b) const;
  double outside_volume(const StateView& view, int entity) const;

 private:
  struct Bounds { double x0, y0, x1, y1; };
  Bounds entity_bounds(const StateView& view, int entity) const;
  void cell_range(const Bounds& b, int* i0, int* j0, int* i1, int* j1) const;
  // The grid of grown bounds: `entity` in (out of) the cells its grown bounds span.
  void insert(int entity);
  void remove(int entity);
  // New grown bounds around `b` for `entity`, its list rebuilt from the grid, and the
  // other lists told (each list stays the set of entities whose grown bounds meet).
  void regrow(int entity, const Bounds& b);
  // Into neighbours_, ascending: the entities other than `entity` whose grown bounds (the
  // grid's) meet `b`, and, when `stored_too`, whose stored bounds meet it as well.
  int grid_query(const Bounds& b, int entity, bool stored_too) const;
  int entity_of(NodeId node) const;
  // `room` reaching kBelowFloorM below its floor: its walls and ceiling alone.
  static YawBox without_floor(const YawBox& room);
  static constexpr double kBelowFloorM = 1000.0;
  // Writes into neighbours_, in ascending order, the entities other than `entity` whose
  // stored bounds meet `b`; returns how many.
  int find_neighbours(const Bounds& b, int entity) const;

  const Problem* problem_ = nullptr;
  int num_entities_ = 0;
  std::vector<std::uint8_t> exempt_;  // num_entities^2: 1 when the pair is not penalised
  std::vector<std::uint8_t> on_floor_;  // per entity: 1 for an object a support edge puts on the floor
  bool plain_value_ = false;  // few entities: value() sums every pair, no sweep
  // Grid over the floor plane.
  double origin_x_ = 0, origin_y_ = 0, cell_m_ = 1.0, inv_cell_m_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;      // entity ids per cell, capacity reserved
  std::vector<Bounds> stored_bounds_;        // bounds each entity was last told of
  std::vector<Bounds> grown_;                // stored bounds grown by the margin, when regrown
  std::vector<std::vector<int>> lists_;      // per entity, ascending; capacity reserved
  mutable std::vector<int> neighbours_;
  mutable std::vector<std::uint32_t> stamp_; // de-duplicates neighbours across cells
  mutable std::uint32_t query_ = 0;
  mutable std::vector<Bounds> sweep_bounds_;  // value()'s scratch, sized in bind()
  mutable std::vector<int> sweep_order_;
};

}  // namespace holistic
