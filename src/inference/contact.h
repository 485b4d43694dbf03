// The end of inference (infer.h, after the last phase): every object that rests on
// something touches it.
#pragma once

#include "energy/model.h"
#include "energy/state.h"
#include "inference/options.h"

namespace holistic {

// Contact made exact. The chain leaves an object near its parent, not on it: the support
// energy is soft, and the 2D term may hold a box decimetres off (one cut by the image
// border, say). In order, parents first:
//  - an object with no support edge and in nobody's hands gets one: the highest box
//    below it whose footprint overlaps its own, else the floor when a slide within
//    options.max_slide_factor reaches it (over nothing detected it stays);
//  - each object on the floor or an object is put on its parent's top by the cheapest
//    under `model` of nine slides about the camera (none, up to the one that alone would
//    rest it), each followed by a vertical move; on a wall, likewise, by a move along
//    the nearest wall's normal, a thin panel (a picture, a mirror) first turned flat to
//    the wall. Two of three passes may close a gap from the other side instead, when
//    cheaper: the parent's height stretched up to the child, or the wall moved to it;
//  - then a pattern search over the box's footprint position and sizes re-fits it with
//    contact kept.
// A move that raises a box's 2D likelihood by more than options.contact_max_image_cost
// (the child's, or the parent's when stretched) is not made: when the cheapest way onto
// the support takes the box out of its own 2D box, it stays where the chain left it (a
// parent the chain placed wrong is not reached at the image's expense). In the last pass
// such a box refused by an object rests on the floor instead when a slide within reach
// puts it there within the same cap (its support edge then names the floor).
// Gaps within 5 mm are kept. problem->support may grow (the model is then rebound);
// `model` is told of every move, so it stays bound to *state.
struct ContactReport {
  int moved = 0;           // objects moved onto their parents
  int supports_added = 0;  // objects that had none and now rest on the box below
  double max_shift_m = 0;  // largest distance a box's centre moved
};
ContactReport rest_on_supports(const InferOptions& options, EnergyModel& model, Problem* problem,
                               SceneState* state);

}  // namespace holistic
