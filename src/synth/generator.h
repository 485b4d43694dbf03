// The synthetic benchmark's scenes (the paper's "Synthetic SUN RGB-D" recipe on generated
// rooms): a room from a size prior, furniture from the category table with support
// relations, people doing actions placed by the interaction and physics priors, a
// SUN RGB-D-like camera, and from that truth the noisy 2D detections and a rough 3D state.
// World frame and units as in the scene format (metres, radians, pixels; z up, camera at
// the origin looking along +y).
#pragma once

#include <cstdint>
#include <string>

#include "scene/scene.h"

namespace holistic {

// The detector the observations pretend to come from.
struct DetectionNoise {
  double box_jitter = 0.04;       // std of each box edge, as a fraction of the box's width/height
  double miss_large = 0.03;       // miss probability of a box at least large_px across
  double miss_small = 0.45;       // ... of a box at most small_px across (sqrt of area);
  double small_px = 24.0;         //     linear in between
  double large_px = 120.0;
  double false_positives = 0.3;   // expected number of spurious boxes per scene
  double keypoint_px = 3.0;       // std of each keypoint coordinate, pixels
  double keypoint_missing = 0.05; // probability that a visible joint is not reported
  double action_noise = 0.05;     // probability that a true action is missed (p < 0.5),
                                  // and, per person, that a wrong interaction is reported
  // Modal boxes, as real detectors report them: each box bounds the object's visible part
  // (what no nearer object or person covers, sampled on a 24 x 24 grid over its image),
  // and an object less than min_visible_fraction visible is missed. Off: amodal boxes,
  // the whole projection (the published benchmark).
  bool modal = false;
  double min_visible_fraction = 0.1;
  bool validate(std::string* error) const;
};

// The rough 3D state of init.json: the truth perturbed (stds).
struct InitNoise {
  double object_translate_m = 0.15;  // each coordinate
  double object_depth_m = 0.25;      // extra, along the viewing ray
  double object_yaw_rad = 0.15;
  double object_scale_log = 0.12;
  double human_translate_m = 0.12;
  double human_depth_m = 0.25;
  double human_yaw_rad = 0.2;
  double human_scale_log = 0.04;
  double joint_m = 0.02;             // each joint of the local pose (pose-lifting error)
  double camera_height_m = 0.1;
  double camera_angle_rad = 0.02;    // pitch and roll
  double wall_m = 0.2;               // each wall of the layout
  double layout_yaw_rad = 0.03;
  bool validate(std::string* error) const;
};

// Where the generated world's sizes, camera heights and people come from.
//   kModelPriors: from the model's own tables: object sizes from the category table
//     (data/categories.json, the size prior), camera heights 1.0-1.8 m (around the
//     camera-height prior's 1.3 m), poses from init's pose library with 1.2 cm jitter,
//     people 1.75 m +- 5 %. The published benchmark; its scenes never change.
//   kShifted: from the generator's own tables (synth/world.h), which the model never
//     sees: per-category sizes with shifted means and 1.5-2x the spreads (office
//     armchairs, tall bookshelves, beds with headboards, low coffee tables ...), absolute
//     seat heights, cameras from 0.8 to 2.3 m with a wider pitch and roll, statures
//     1.50-1.95 m with their own limb proportions, and postures built from joint angles
//     and hand targets instead of the pose library. No inverse crime: the model must cope
//     with scenes its priors did not make.
enum class SynthWorld : int { kModelPriors = 0, kShifted = 1 };
// "model-priors" / "shifted" (the --world flag's values).
const char* synth_world_name(SynthWorld world);
// The world of a name above; false for anything else.
bool parse_synth_world(const std::string& name, SynthWorld* world);

struct SynthOptions {
  std::uint64_t seed = 1;  // scene i of a run is the scene of seed + i: ranges compose
  SynthWorld world = SynthWorld::kModelPriors;
  int min_humans = 1, max_humans = 3;
  double min_visible = 0.75;   // fraction of each object's projected box inside the image
  double hoi_spread = 0.5;     // placements vary by this fraction of the HOI prior's std
  DetectionNoise detection;
  InitNoise init;
  bool validate(std::string* error) const;
};

struct SynthScene {
  std::string name;    // "scene_<seed>", seed zero-padded to 6 digits
  std::uint64_t seed = 0;
  Scene truth;         // gt.json: the full parse graph with relations
  Scene observations;  // obs.json: K, image size, detections, keypoints, actions only
  Scene initial;       // init.json: the observations plus the perturbed 3D state
  // The three documents as write_synth_scene writes them; the scenes above are these
  // texts parsed, so a scene from memory and the same scene read from its files agree
  // bit for bit (a document keeps world joints only, and re-deriving a person's yaw and
  // scale from them is not exactly idempotent).
  std::string truth_text, observations_text, initial_text;
};

// Scene number `index` of a run (its seed is options.seed + index). Deterministic: the
// same options and index give the same scene, on any platform.
SynthScene generate_scene(const SynthOptions& options, int index);

// Writes dir/<name>/obs.json, init.json and gt.json (atomically, creating folders).
// Throws std::runtime_error naming the path on failure.
void write_synth_scene(const std::string& dir, const SynthScene& scene);

}  // namespace holistic
