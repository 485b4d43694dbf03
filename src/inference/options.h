// Options of joint inference (the paper's section 5): annealing schedule per phase, step
// sizes of the dynamics, relation thresholds, term weights and the seed. Every field has
// a default; validate() says what is wrong in a sentence.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "energy/model.h"

namespace holistic {

// Geometric cooling from t_start to t_end over `iterations` proposals.
struct PhaseSchedule {
  int iterations = 8000;
  double t_start = 1.0;
  double t_end = 0.01;
};

// Base step of each dynamic at the start of a phase; steps shrink with the temperature
// down to `min_step_fraction` of the base.
struct StepSizes {
  double object_translate_m = 0.08;
  double object_rotate_rad = 0.12;
  double object_scale_log = 0.06;     // log of the scale factor
  double human_translate_m = 0.08;
  double human_rotate_rad = 0.12;
  double human_scale_log = 0.02;
  double wall_m = 0.15;
  double floor_m = 0.04;
  double slide_log = 0.04;        // one node scaled about the camera (log of the factor)
  double scene_scale_log = 0.03;  // the global move: the whole scene scaled about the camera
  double camera_rad = 0.01;
  double min_step_fraction = 0.15;
};

// Spreads of the input state as a measurement (energy/evidence.h): the input's boxes,
// pelvises and camera are held near where they were with these standard deviations,
// unless the document gives its own (docs/scene-format.md, "3D evidence"). World x is
// across the camera's heading, y along it, z up; metres, log units, radians. 0 turns a
// part off.
//
// Objects: a box from a 3D detector or a user is off by a few decimetres, least in height
// (it stands on something). People: off by default, as the 2D keypoints, the floor and
// the interactions place a person better than a rough start does (on the real-data
// benchmark the pelvis evidence raised the pose error). Camera: a few degrees and
// centimetres.
struct EvidenceSpreads {
  double object_x_m = 0.5, object_y_m = 0.5, object_z_m = 0.15;
  double object_size_log = 0.2;
  double human_x_m = 0.0, human_y_m = 0.0, human_z_m = 0.0;
  double camera_angle_rad = 0.05;
  double camera_height_m = 0.15;
};

// Largest proposal count of one phase, and of support_reselect_every: 10 million
// proposals are about 10 s of one phase at the measured 1 M proposals/s; more is a typo
// (or a float like 1e12) rather than a schedule.
constexpr int kMaxIterations = 10'000'000;

struct InferOptions {
  std::uint64_t seed = 1;
  bool use_hoi = true;      // false: the paper's "w/o HOI" ablation
  bool use_physics = true;  // false: the paper's "w/o physics" ablation (support, collision)
  EnergyWeights weights;
  EvidenceSpreads evidence;

  PhaseSchedule phase1{8000, 0.3, 0.005};  // physics + likelihood, no interactions
  PhaseSchedule phase3{8000, 0.1, 0.005};  // full energy
  PhaseSchedule phase4{2000, 0.1, 0.005};  // refinement after top-down sampling
  StepSizes steps;

  double downhill_probability = 0.95;  // of taking the lower-energy direction
  double layout_move_probability = 0.05;
  double camera_move_probability = 0.03;  // 0 keeps pitch and roll fixed

  double support_lambda = 1.0;       // lambda_s in the support choice
  double support_none_score = 2.5;   // an object whose best parent scores above this
                                     // (E_o + E_height - lambda_s log p) gets none
  double support_prior_lift = 0.5;   // exponent of the average object's p(parent) the
                                     // support prior is divided by (0: the raw prior)
  double max_slide_factor = 2.0;     // farthest slide (about the camera) the support
                                     // choice considers, as a factor of the distance
  int support_reselect_every = 2000; // proposals between support re-choices (0: never)
  double hoi_action_threshold = 0.5; // action probability for phase 2 matching
  double hoi_match_radius_m = 1.0;   // farthest object anchor (a seat: its footprint)
                                     // from the prior's best place that a match
                                     // accepts ("or none")
  double top_down_threshold = 0.6;   // action probability for phase 4 sampling
  // Where an interaction factor levels off, in nats above its minimum (0: the paper's
  // pure Gaussian; 4.5: at 3 standard deviations); see energy/hoi.h.
  double hoi_outlier_nats = 4.5;

  // Share of a person's overlap with an object that counts as collision (energy/collision.h).
  // 0.25: a person standing among real furniture overlaps its amodal boxes with the
  // body's boxes (reaching into a shelf, knees under a table) by several litres.
  double human_collision_fraction = 0.25;
  double layout_wall_std_m = 0.3;  // walls' prior spread about the input layout (0: none)
  double yaw_init_std_rad = 0.3;   // objects' yaw prior spread about the input (0: none)
  // The tail of the objects' size prior (energy/prior.h): (nu / 2) log(1 + z^2 / nu) per
  // size, a Student-t's log tail beyond a few spreads; 0: the Gaussian. Of the 87 sizes of
  // the 29 real objects in ../shared/data (i3DB, SUN RGB-D), 18 % lie over 2 spreads from
  // their category's mean and 3 % over 3, where a Gaussian puts 4.6 and 0.3 % and this
  // form at nu = 4 puts 18 and 8 % (docs/priors.md).
  double size_prior_nu = 4.0;
  double scene_scale_probability = 0.01;  // of the global moves (scale, tilt)
  // Share of the global moves that turn pitch or roll with the whole scene, the rest
  // scale it (0: none). A pitch move alone shifts every projection and is refused; with
  // the scene turned the images hold and the floor's fit judges the angle
  // (docs/inference.md).
  double tilt_move_fraction = 0.5;
  // After the last phase, put every object exactly on its support (contact.h,
  // rest_on_supports); off with use_physics.
  bool rest_on_supports = true;
  // Largest rise of the 2D likelihood (weighted nats of objects_2d) that the contact step
  // accepts to rest a box; above it the box stays where the chain left it. A parent that
  // the evidence puts elsewhere (a phone seen in front of the cabinet it lies on, whose
  // depth the chain got short) is not reached by dropping the phone out of its own 2D
  // box: at weight 4, 1 nat is a GIoU 0.25 lower.
  double contact_max_image_cost = 1.0;
  bool objects_2d_hull = false;  // true: the paper's hull IoU (biased, see object_2d.h)
  bool record_trace = false;

  // Errors name the option by its JSON pointer ("/phase1/iterations: ...").
  bool validate(std::string* error) const;
  // Reads options from a JSON object; unknown keys are errors. Counts (iterations,
  // support_reselect_every) must be whole numbers (10.0 is, 10.7 is not) in
  // [0, kMaxIterations]; the seed an unsigned 64-bit integer. Throws std::runtime_error
  // "<json pointer>: <reason>".
  void update_from_json(const nlohmann::json& config);
  // The --config file: parsed with the scene documents' limits (scene/io.h: nesting
  // depth, size, duplicate keys are errors), then read as update_from_json does.
  // Throws InputError naming the file, the JSON path and the reason.
  void update_from_config_text(const std::string& text, const std::string& file);
  void update_from_config_file(const std::string& path);
  nlohmann::json to_json() const;

 private:
  template <typename Fail>
  void apply_json(const nlohmann::json& config, Fail&& fail);
};

}  // namespace holistic
