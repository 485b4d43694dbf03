// A small library of 17-joint poses (H36M order) in the person's own frame (+x forward,
// +y left, +z up, metres, pelvis at the origin) for an adult of 1.75 m, one per action.
// Bone lengths follow common anthropometric proportions (thigh 0.245 H, shin 0.246 H,
// upper arm 0.186 H, forearm 0.146 H, with H the stature).
//
// Two uses: the posture templates are the priors of the 3D lift (lift.h), and random
// poses around them, projected from random cameras, train the action detector
// (learn/action_training.h). Variation is kinematic (rotations of joint subtrees about
// their parent joint), so bone lengths are those of the template.
#pragma once

#include <array>
#include <string_view>

#include "inference/rng.h"
#include "scene/actions.h"
#include "scene/skeleton.h"

namespace holistic {

// Height of the pelvis joint above the floor for standing poses (soles on the floor).
constexpr double kStandingPelvisHeightM = 0.95;
// Height of the pelvis joint above the seat surface in the sitting templates (init's lift
// and the action detector's training poses). The energy's (kSeatDropM, 0.12 m with the
// i3DB sitters) is a little higher; the shipped action weights were trained with this.
constexpr double kSittingPelvisAboveSeatM = 0.10;
// Seat height assumed when nothing else is known (chairs, sofas), metres above floor.
constexpr double kTypicalSeatHeightM = 0.45;
// Pelvis height of a person lying on a bed or sofa (mattress top ~0.4 m + 0.1 m).
constexpr double kLyingPelvisHeightM = 0.50;

// The template pose for a set of actions: the posture comes from the body action (sit,
// stand, walk, bend, lie; sit when sit or sit_at is present) and the arms from the hand
// action (use_laptop, read, call, hold).
Joints3 pose_template(bool sitting, Action hands);
// The template with joint-angle-like variation: each joint offset jittered by
// N(0, sigma_m) (pelvis fixed), for pose libraries and action-detector training.
Joints3 pose_variation(bool sitting, Action hands, double sigma_m, Rng& rng);

// The body postures, each with its own template and variation. Hand actions combine
// with any posture.
enum class Posture : int { kStand = 0, kWalk, kSit, kBend, kLie };
constexpr int kNumPostures = 5;
std::string_view posture_name(Posture posture);
// The action label of a posture (sit -> kSit, ...).
Action posture_action(Posture posture);
// Pelvis height above the floor (m) of the posture's template: standing with soles on
// the floor, sitting on a typical seat, lying on a bed.
double posture_pelvis_height(Posture posture);

// The template of a posture with the arms of `hands` (kNumActions or any non-hand
// action: arms at rest). kStand and kSit equal pose_template(false/true, hands).
Joints3 posture_template(Posture posture, Action hands);

// A random pose of the posture: structured variation (walking phase, bending angle,
// torso lean, knee angles) plus N(0, amount * sigma_joint) rotations of every joint's
// subtree about its parent, root first. amount = 0 gives the template (walking at full
// stride).
Joints3 random_pose(Posture posture, Action hands, double amount, Rng& rng);

// True when `joint` is `root` or below it in kJointParent's tree.
bool in_subtree(int joint, int root);
// Rotates `root`'s subtree (root included) about the position of root's parent joint.
void rotate_subtree(Joints3* joints, int root, const Mat3& rotation);

// Rotations about the person-frame axes (right-handed, angle in radians).
Mat3 rot_x(double angle);
Mat3 rot_y(double angle);
Mat3 rot_z(double angle);

}  // namespace holistic
