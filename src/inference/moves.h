// The Markov chain dynamics of the paper (section 5): each proposes a new value for one
// node, x (+) k*step in a parametrisation where moves add up, so applying the move with
// -step undoes it exactly (the reverse move MH needs).
//   objects: q1 translate along world x, y, z or the camera ray through the centre;
//            q2 rotate (yaw); q3 scale about the centre (all axes, or one).
//   humans:  q1 translate along x, y, z or the ray through the pelvis; q2 rotate about
//            the pelvis; q3 scale about the pelvis.
//   both:    slide, scaling the node about the camera centre (position and size by the
//            same factor). The projection does not change, so this is the move along
//            the direction the 2D likelihood cannot see: support, collision, interaction
//            and size priors decide it alone, without first undoing a 2D misfit.
//   layout:  q1 move one wall toward or away from the room centre; q2 move the floor
//            (the camera height).
//   camera:  pitch or roll (the camera stays at the origin).
#pragma once

#include "energy/state.h"
#include "inference/options.h"
#include "inference/rng.h"

namespace holistic {

enum class Dynamic : int {
  kTranslateX, kTranslateY, kTranslateZ, kTranslateDepth, kRotate, kScale, kScaleAxis,
  kSlide, kWall, kFloor, kPitch, kRoll
};

struct Move {
  NodeId node = -1;
  Dynamic dynamic = Dynamic::kTranslateX;
  int axis = 0;       // kScaleAxis: box axis 0..2; kWall: 0 +x, 1 -x, 2 +y, 3 -y (room frame)
  double step = 0.0;  // metres, radians or log-scale
};

// Moves of the camera (every 2D term), the layout (every floor edge and room collision)
// and of the whole scene (every term) cost time in
// proportion to the scene; their probabilities are scaled by this factor,
// min(1, 10 / (objects + humans)), so the mean cost of a proposal stays nearly flat.
double crowd_factor(const Problem& problem);

// Draws a node (the camera, the layout or one of problem.movable) and a dynamic for it,
// with a step scaled by `step_scale` in (0, 1].
Move draw_move(const Problem& problem, const InferOptions& options, double step_scale, Rng& rng);
// The two halves of draw_move: which node, then which dynamic and step for it.
NodeId draw_node(const Problem& problem, const InferOptions& options, Rng& rng);
Move draw_dynamic(const Problem& problem, NodeId node, const InferOptions& options, double step_scale,
                  Rng& rng);

// Writes into *out the value of move.node after applying the move `multiple` times
// (multiple = +1, -1 or +2). `out` must hold the node's current value on entry; of a
// person only the pose is read (joints, parts and bounds are rebuilt from it). A person
// whose moved pose `shape` fits (a translation keeps yaw and scale) is placed from the
// shape instead of rebuilt: the same value, bit for bit, when the shape was made from
// this person.
void apply_move(const Problem& problem, const Move& move, double multiple, NodeValue* out,
                const HumanShape* shape = nullptr);

// Loads the current value of `node` from the state into *out.
void load_node(const SceneState& state, const Problem& problem, NodeId node, NodeValue* out);
// Stores *value as the new value of `node`.
void store_node(const NodeValue& value, const Problem& problem, NodeId node, SceneState* state);

}  // namespace holistic
