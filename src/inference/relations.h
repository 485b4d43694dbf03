// Choosing the relations of the parse graph between sampling runs:
//  - support (paper eq. 7): each object's parent is the argmin over the floor, the walls
//    and the objects below it of E_o + E_height - lambda_s log p_spt(child, parent),
//    each parent also scored where a slide would rest the child on it, the prior
//    divided by the average object's p(parent)^support_prior_lift, and no parent when
//    even the best scores above support_none_score (docs/inference.md);
//    a person stands on the floor, or sits on the seat of their `sit` interaction; an
//    object held in a `read`, `call` or `hold` interaction has no support edge;
//  - interactions (phase 2): each confident interaction action of a person is matched to
//    the compatible object of least interaction energy, or to none when even that is
//    beyond the gate;
//  - top-down sampling (phase 4): a confident interaction left without an object gets
//    one created where the interaction energy is least, sized by the category table.
#pragma once

#include <string>
#include <vector>

#include "energy/hoi_prior.h"
#include "energy/model.h"
#include "energy/state.h"
#include "inference/options.h"
#include "scene/categories.h"

namespace holistic {

// The slide of `box` (a scaling about the camera, which leaves its projection unchanged)
// that brings its bottom to height z (world frame, m); 1 when none does (bottom or z at
// or above the camera).
double slide_factor_to(const YawBox& box, double z);
// `box` with centre and size multiplied by `factor`.
YawBox slid(const YawBox& box, double factor);
// A slide by `factor` is within options.max_slide_factor (either way).
bool slide_in_reach(double factor, const InferOptions& options);
// Per object: in someone's hands (a read, call or hold interaction), resting on nothing.
std::vector<bool> held_objects(const Problem& problem);

// Re-chooses problem->support for every object and human. Each candidate parent is
// scored both where the child is and where a slide within options.max_slide_factor
// would rest it on the parent (E_height then 0, plus the change of the size prior).
// Returns true when any parent changed.
bool choose_support(const SceneState& state, const InferOptions& options,
                    const CategoryTable& categories, Problem* problem);

// Slides each object onto its floor or object parent (within options.max_slide_factor)
// when that lowers the energy of `model`, which must be bound to problem and *state.
// Returns the number of objects moved.
int settle_on_supports(const Problem& problem, const InferOptions& options, EnergyModel& model,
                       SceneState* state);

// Phase 2: replaces the automatically matched edges of problem->hoi (those from index
// `fixed_edges` on; the first `fixed_edges` came with the input and are kept).
// Returns the number of matched edges.
int match_interactions(const SceneState& state, const InferOptions& options,
                       const HoiPriors& priors, const CategoryTable& categories,
                       int fixed_edges, Problem* problem);

// A created object, for the caller to add to its scene document.
struct TopDownObject {
  int object_index = -1;  // in problem/state
  int human = -1;
  Action action = kSit;
};

// Phase 4: appends an object to problem and state for each confident interaction with
// no matched object, and the HOI edge for it. Returns what was created.
std::vector<TopDownObject> sample_top_down(const InferOptions& options, const HoiPriors& priors,
                                           const CategoryTable& categories, SceneState* state,
                                           Problem* problem);

}  // namespace holistic
