// Choosing the relations of the parse graph between sampling runs:
//  - support (paper eq. 7): each object's parent is the argmin over the floor, the walls
//    and the objects below it of E_o + E_height - lambda_s log p_spt(child, parent);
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
#include "energy/state.h"
#include "inference/options.h"
#include "scene/categories.h"

namespace holistic {

// Re-chooses problem->support for every object and human. Returns true when any parent
// changed.
bool choose_support(const SceneState& state, const InferOptions& options,
                    const CategoryTable& categories, Problem* problem);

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
