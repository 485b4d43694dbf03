// Steps 4 and 5 of `holistic init` (paper section 5, "3D Human Pose Initialization" and
// "Concurrent Action Detection"): per person with 2D keypoints,
//   (a) lift the keypoints to a 3D pose in the person's local frame (origin at the pelvis,
//       z up) by fitting a kinematic 17-joint skeleton with per-posture joint-angle priors
//       (lift.h), under the full perspective camera;
//   (b) place it in the world with the paper's pinhole equation alpha [v2D; 1] = K R v3D
//       for one visible anchor joint at an assumed world height h0 (the fitted pose
//       standing with its lower ankle on the floor, or sitting/lying with the pelvis at
//       the posture's height; the joint whose h0 pins the depth best), and align the
//       lifted pose to it: scaled about the camera (which keeps the 2D fit) by the
//       anchor's depth ratio fused with the stature prior, then shifted onto its ray;
//   (c) write scene->humans[i].pose;
//   (d) detect actions with the action MLP (action_detector.h) when the person has none;
//       actions already present are kept. Actions (given or detected) also weigh the
//       posture templates of the lift.
// Frames: the scene format's world (z up, camera at the origin looking along +y), the
// floor at z = floor_z (metres, negative: the camera is above it).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "energy/hoi_prior.h"
#include "scene/actions.h"
#include "scene/scene.h"

namespace holistic {

struct HumanInitOptions {
  // A joint counts as observed when its confidence is at least this.
  double min_confidence = 0.05;
  // People with fewer observed joints keep their pose (or get none) and a warning.
  int min_joints = 5;
  // Detector noise on keypoints as a fraction of the person's 2D height: the weight of
  // the reprojection residuals against the joint-angle priors.
  double keypoint_sigma_rel = 0.03;
  // Weight of the joint-angle priors (1 = the priors' own sigmas).
  double prior_weight = 1.0;
  // Weight of -log p(posture | actions) when choosing among posture templates.
  double posture_prior_weight = 1.0;
  int max_iterations = 60;  // Levenberg-Marquardt iterations per start
  int yaw_starts = 8;       // rigid starts spread over the full turn, per posture
  // Anchor heights h0 above the floor (metres) for an adult of 1.75 m at scale 1:
  double ankle_height_m = 0.08;    // ankle joint of a foot on the floor
  // The anchor's plane must lie at least this far below/above the camera (m); nearer,
  // alpha is ill-conditioned and another joint anchors.
  double min_anchor_drop_m = 0.25;
  // Relative spread of stature (and so of the lift's depth from bone lengths), fused
  // with the anchor's depth by inverse variance.
  double stature_sigma_rel = 0.06;
  // People's size as a scale of the pose library template (an adult of 1.75 m): the
  // stature prior's mean the anchor's depth is fused with. By default the prior table's,
  // measured on real skeletons (energy/hoi_prior.h HoiPriors::stature_ratio).
  double stature_ratio = HoiPriors::builtin().stature_ratio;
  // The align step's scale (stature / 1.75 m) is clamped to this range times stature_ratio.
  double min_scale = 0.8, max_scale = 1.2;
  // A placed body with a joint nearer the camera than min_joint_range_m, or whose lowest
  // joint is more than max_lowest_joint_m above the floor, is no body a person takes: the
  // lift is tried again without its posture (the first placement stands if none other
  // fits).
  double min_joint_range_m = 0.3;
  double max_lowest_joint_m = 0.8;
  bool detect_actions = true;   // false: leave empty action maps empty
  // Detected actions below this probability are left out of the person's map.
  double action_min_probability = 0.05;
  bool overwrite_pose = false;  // true: lift people whose pose was given too
  std::uint64_t seed = 1;       // reserved: the lift is deterministic (multi-start, no sampling)

  bool validate(std::string* error) const;
};

struct HumanInitPerson {
  std::string id;
  bool posed = false;          // a pose was written
  std::string note;            // why not, or what fell back (empty when all went well)
  int observed_joints = 0;
  std::string posture;         // template the lift settled on: stand, walk, sit, bend, lie
  int anchor_joint = -1;       // Joint placed at h0 by the pinhole equation; -1: none
  double anchor_height_m = 0;  // its h0 above the floor
  double anchor_scale = 1.0;   // depth ratio the anchor alone asks for
  double scale = 1.0;          // the align step's scale (fused with the stature prior, clamped)
  double fit_residual_px = 0;  // RMS reprojection error over observed joints, final pose
  double lift_residual_px = 0; // the same for the lift alone (before anchoring)
  bool actions_detected = false;            // false: the input's actions were kept
  std::map<std::string, double> actions;    // the person's actions after init
};

struct HumanInitReport {
  std::vector<HumanInitPerson> people;  // one per scene->humans entry, same order
  int posed = 0;
  std::vector<std::string> warnings;
};

// Runs (a)-(d) on every person of `scene` with keypoints. The camera is scene->camera
// (K and cam_from_world). Same scene, floor and options -> identical output.
// `detected`, when given, says per person that its actions were detected before this
// call (detect_missing_actions): the report says so as if this call had.
HumanInitReport init_humans(Scene* scene, double floor_z, const HumanInitOptions& options,
                            const std::vector<bool>* detected = nullptr);

// Step (d) alone, for what comes before the people: detects the actions of every person
// whose actions map is empty and who has the keypoints init_humans would lift (the same
// maps it would write), and writes them into the scene. Returns, per person, whether it
// did. Camera init reads the postures they imply (a standing person's height evidence).
std::vector<bool> detect_missing_actions(Scene* scene, const HumanInitOptions& options);

}  // namespace holistic
