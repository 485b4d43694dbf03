// A small library of 17-joint poses (H36M order) in the person's own frame (+x forward,
// +y left, +z up, metres, pelvis at the origin) for an adult of 1.75 m, one per action.
// Bone lengths follow common anthropometric proportions (thigh 0.245 H, shin 0.246 H,
// upper arm 0.186 H, forearm 0.146 H, with H the stature).
#pragma once

#include "inference/rng.h"
#include "scene/actions.h"
#include "scene/skeleton.h"

namespace holistic {

// Height of the pelvis joint above the floor for standing poses (soles on the floor).
constexpr double kStandingPelvisHeightM = 0.95;
// Height of the pelvis joint above the seat surface when sitting.
constexpr double kSittingPelvisAboveSeatM = 0.10;

// The template pose for a set of actions: the posture comes from the body action (sit,
// stand, walk, bend, lie; sit when sit or sit_at is present) and the arms from the hand
// action (use_laptop, read, call, hold).
Joints3 pose_template(bool sitting, Action hands);
// The template with joint-angle-like variation: each joint offset jittered by
// N(0, sigma_m) (pelvis fixed), for pose libraries and action-detector training.
Joints3 pose_variation(bool sitting, Action hands, double sigma_m, Rng& rng);

}  // namespace holistic
