// Metropolis-Hastings with simulated annealing over one scene (the paper's section 5).
// Each proposal draws a node and a dynamic, scores both directions of it, takes the
// lower-energy one with probability p_down (0.95) and the other with 1 - p_down, and
// accepts with the Metropolis-Hastings ratio of the matching reverse proposal. Only the
// terms that read the moved node are scored, and nothing is allocated per proposal.
#pragma once

#include <cstdint>
#include <vector>

#include "energy/model.h"
#include "inference/moves.h"
#include "inference/options.h"
#include "inference/rng.h"

namespace holistic {

// `from` with the camera's pitch (or roll) changed by delta (rad) and every object centre
// and pelvis turned about the camera so each stays on the ray it was on; boxes stay
// upright and the layout stays put. Sizes of `to` must match `from`.
void tilt_scene(const SceneState& from, bool roll, double delta, SceneState* to);

// One row of the annealing trace: the energy after an accepted proposal.
struct TraceRow {
  int phase = 0;
  int iteration = 0;
  double temperature = 0.0;
  double total = 0.0;
  TermValues terms{};  // unweighted
};

struct SamplerStats {
  std::int64_t proposals = 0;
  std::int64_t accepted = 0;
  std::int64_t uphill_accepted = 0;
};

class Sampler {
 public:
  // The model must be bound to (problem, *state). The sampler keeps pointers.
  Sampler(const Problem& problem, EnergyModel& model, SceneState* state, const InferOptions& options,
          Rng* rng);

  // Runs proposals [begin, end) of a phase whose whole schedule is `schedule`
  // (temperatures follow the position in the full phase).
  void run(const PhaseSchedule& schedule, int begin, int end, int phase_id);

  // Re-reads the total from scratch (after rebinding the model).
  void resync();
  double energy() const { return energy_; }
  const SamplerStats& stats() const { return stats_; }
  // When non-null, accepted proposals are appended (allocates; for --trace only).
  void set_trace(std::vector<TraceRow>* trace);

 private:
  bool step(double temperature, double step_scale);
  // The global moves, scored in full: the whole scene scaled about the camera (the camera
  // height and every depth at once, the one direction the 2D evidence cannot see), or
  // the camera's pitch or roll turned with every object and person turned along about
  // the camera, so their images barely move while the floor tilts under them: what
  // tells the camera's angle is then how well everything rests on one floor.
  bool global_step(double temperature, double step_scale);
  // The Metropolis-Hastings decision for a two-direction proposal with energy changes
  // d_plus, d_minus; `beyond(dir)` gives the change one more step along dir (computed
  // only when needed). Returns +1 or -1 for the direction accepted, 0 for rejection.
  template <typename Beyond>
  int decide(double temperature, double d_plus, double d_minus, Beyond&& beyond);

  const Problem& problem_;
  EnergyModel& model_;
  SceneState* state_;
  const InferOptions& options_;
  Rng* rng_;
  double energy_ = 0.0;
  SamplerStats stats_;
  std::vector<TraceRow>* trace_ = nullptr;
  TermValues trace_terms_{};
  NodeValue plus_, minus_, twice_;
  // Per person, the shape of its pose in the state when last translated (stale once its
  // yaw or scale changes; dropped by resync, since only the sampler's moves keep a
  // person's local joints as they are).
  std::vector<HumanShape> shapes_;
  SceneState scratch_plus_, scratch_minus_, scratch_twice_;
};

}  // namespace holistic
