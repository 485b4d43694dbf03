// Between the scene document's parse graph (scene/scene.h) and the sampler's problem and
// state (energy/state.h).
#pragma once

#include <stdexcept>
#include <string>

#include "energy/hoi_prior.h"
#include "energy/state.h"
#include "inference/options.h"
#include "scene/categories.h"
#include "scene/scene.h"

namespace holistic {

// Raised when a scene lacks what inference needs (e.g. an object without box3d); the
// message names the JSON path. The CLI maps it to exit code 2.
class SceneNotReady : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ConvertedScene {
  Problem problem;
  SceneState state;
  bool support_given = false;  // the scene listed support relations for every node
  int fixed_hoi_edges = 0;     // HOI edges that came with the input
};

// Fills an observation's category-derived fields (container, size prior, seat height).
void set_category_priors(const Category& category, ObjectObservation* observation);

// Builds the problem and the initial state. A missing layout becomes the smallest room
// (with a 0.5 m margin) around the objects and people, its floor at their lowest point.
// People's stature prior is centred on `priors.stature_ratio`.
ConvertedScene to_problem(const Scene& scene, const CategoryTable& categories,
                          const HoiPriors& priors = HoiPriors::builtin());

// The input state as a measurement (energy/evidence.h): every object's box, every
// person's pelvis and the camera (its height only when the scene has a layout), with
// `spreads`. Call on the scene `converted` was made from, before sampling.
void set_evidence(const Scene& scene, const EvidenceSpreads& spreads, ConvertedScene* converted);

// Writes the state and the relations back into `scene` (objects created top-down must
// already have been appended to scene->objects, in the problem's order).
void from_state(const SceneState& state, const Problem& problem, Scene* scene);

}  // namespace holistic
