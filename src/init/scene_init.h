// `holistic init` and `holistic run` as library calls: from a scene document holding 2D
// observations (detections with labels, keypoints, K and the image size) to a first 3D
// parse graph, and from there through joint inference.
//
//   1. camera pitch, roll and height (camera_init.h) unless given;
//   2. a 3D box per detection on its support (object_init.h); then the camera's second
//      pass from those boxes, and the boxes again on its floor;
//   3. people: 3D poses and missing actions (human_init.h, the other half of init); a
//      well-seen person it cannot lift gets the posture template on the floor, one with
//      too few joints is left without a pose (warnings say so);
//   4. the room around everything placed (layout_init.h);
//   5. support relations for the objects: the parent each was placed on (paper eq. 7's
//      terms plus the fit); for boxes the input kept, eq. 7's argmin given the state
//      (inference/relations.h choose_support).
// What the input already has (box3d, joints3d, actions, camera rotation, layout) is kept.
// No randomness: the same input and options give the same output, bit for bit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "init/camera_init.h"
#include "init/human_init.h"
#include "init/layout_init.h"
#include "init/manhattan.h"
#include "init/object_init.h"
#include "inference/infer.h"
#include "scene/scene.h"

namespace holistic {

struct SceneInitOptions {
  std::uint64_t seed = 1;  // handed to the human step; the scene steps are deterministic
  CameraInitOptions camera;
  ObjectInitOptions objects;
  LayoutInitOptions layout;
  HumanInitOptions humans;
  // Place people the lift leaves out, though they show at least humans.min_joints joints,
  // with the posture template on the floor.
  bool template_fallback = true;
  bool write_support = true;      // write the objects' support relations
  // init_and_infer only: the walls' prior spread inference uses (unless its options set
  // another). init's layout is the smallest room that holds init's objects, a bound
  // rather than a sighting of the walls; infer's default (0.3 m, for a layout from a
  // layout estimator or the user) would hold the objects inside it.
  double run_layout_wall_std_m = 1.0;
  // Likewise the objects' yaw prior: init picks each yaw among hypotheses by the 2D fit,
  // and inference is left free to revise it (infer's default, 0.3 rad, held init's
  // yaws and its depth error rose from 0.123 to 0.158 m on the synthetic scenes).
  double run_yaw_init_std_rad = 0.0;
  // The spreads init writes for what it estimated (box3d_std of each box it placed,
  // camera.pose_std of a camera it estimated; docs/scene-format.md, "3D evidence"), so
  // that `holistic infer` on init's output (as `run` does) holds them as loosely as a 3D
  // detector's. They come from the same 2D observations inference scores, but also from
  // what init weighed that the chain sees only one state at a time (every yaw and support
  // hypothesis fitted); left free (zeros), inference drifted where the energy is flat and
  // made the real benchmark's 3D worse than init's (3D IoU 0.206 -> 0.159; held: 0.208).
  BoxSpread estimate_box_std{Vec3(0.5, 0.5, 0.15), 0.2};
  CameraSpread estimate_camera_std{0.05, 0.15};
  // The image's lines (when init_scene is given them): their Manhattan frame sets the
  // camera's pitch and roll priors (lines.angle_std_rad their spread) and the room yaw
  // of the objects and the layout.
  ManhattanOptions lines;
  // The objects' Manhattan prior (ObjectInitOptions::manhattan_weight) when the lines
  // found the room frame: that frame is good to a fraction of a degree (docs/photo.md),
  // the furniture's own vote is not, so it weighs more: 8, so that a box 10 degrees off
  // the room's axes costs about a nat (0.94; at the vote's weight of 1, 0.12). Measured
  // 2026-12-18 on the four SUN RGB-D rooms with lines, weights 1 / 4 / 8 / 16: init's 3D
  // IoU from 2D 0.167 / 0.163 / 0.198 / 0.202, run's 0.178 / 0.174 / 0.223 / 0.213, the
  // camera's mean roll error 1.20 / 1.30 / 1.41 / 1.61 deg (the floor objects' squared
  // fits move it). The third Total3D photo's cabinet, 32 degrees off without the lines,
  // ends square.
  double lines_manhattan_weight = 8.0;

  bool validate(std::string* error) const;
};

// What init may take from the image itself, beside the document's observations.
struct ImageCues {
  // Straight segments in the image's pixels (the image module's LSD, or the user's);
  // absent: no line cue.
  std::optional<std::vector<LineSegment>> line_segments;
  std::string line_source;  // where they came from, for meta.init ("lsd", a file name)
};

struct InitReport {
  CameraEstimate camera;
  ObjectInitReport objects;
  HumanInitReport humans;
  LayoutInitReport layout;
  // The image's Manhattan frame, when lines were given (found or not, and why).
  std::optional<ManhattanFrame> lines;
  std::string line_source;
  std::vector<std::string> template_placed;  // ids of people given a template pose
  std::vector<std::string> warnings;         // everything a user should read
  double milliseconds = 0.0;                 // wall time of the whole init
  // Wall time per stage (ms): camera (both passes), objects (both placements), people
  // (lift and actions), room and relations.
  double camera_ms = 0, objects_ms = 0, humans_ms = 0, layout_ms = 0;
};

struct InitResult {
  Scene scene;
  InitReport report;
};

// Throws std::invalid_argument when the options do not validate.
InitResult init_scene(const Scene& observations, const SceneInitOptions& options, const ImageCues& cues = {});

struct RunResult {
  Scene scene;     // after inference; people init could not place are carried through
  Scene initial;   // as init left it
  InitReport init;
  InferReport infer;
};

// init_scene, then infer. People without a pose after init (no usable keypoints) take no
// part in inference and come back unchanged.
RunResult init_and_infer(const Scene& observations, const SceneInitOptions& init_options,
                         const InferOptions& infer_options, const ImageCues& cues = {});

// A short human-readable summary of the report (one line per stage, then warnings).
std::string describe(const InitReport& report);

// The report as JSON for the output's meta.init (no timings: the output stays
// identical from run to run).
nlohmann::json report_json(const InitReport& report);

}  // namespace holistic
