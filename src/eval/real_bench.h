// The real-data benchmark (`holistic bench --real DIR`): Tables 1 and 2 with camera and
// floor errors and the ablations, on scenes nobody here generated (real_cases.h), by
// recording and overall, on two routes:
//   perturbed:    inference (`holistic infer`) from the truth perturbed as a 3D detector's
//                 output would be, with the truth's actions;
//   observations: `holistic init` on the 2D observations alone, then inference as
//                 `holistic run` does it (no actions given: the detector finds them),
//                 with the keypoints projected from the truth ("observations") and with
//                 i3DB's real LCR-Net detections ("observations_lcrnet").
// Means are over scenes (each scene's mean first), as the figures are. The Total3D
// demo photos, which have no 3D truth, are checked for 2D consistency and physical
// plausibility after `run`.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/bench.h"
#include "eval/real_cases.h"
#include "init/scene_init.h"
#include "scene/actions.h"

namespace holistic {

struct RealBenchOptions {
  std::filesystem::path data_dir;  // ../shared/data: i3db/, sunrgbd-samples/, total3d-demo/
  I3dbSceneOptions i3db;
  RealNoise noise;
  std::uint64_t seed = 1;          // case k's noise: seed + k
  // Noise seeds: the benchmark runs at seed, seed + 100, ..., seed + 100 (noise_seeds - 1)
  // and reports the means over every (scene, seed), which are the means of the runs'
  // own means (each holds the same scenes); a case's name gains "@<seed>" when there
  // are several. One seed's 28 scenes can flatter a variant by a few hundredths.
  int noise_seeds = 1;
  InferOptions infer;              // the full model; case k infers with infer.seed + k
  SceneInitOptions init;           // the observations route's init (and run's options)
  int threads = 2;
  bool perturbed = true, observations = true, total3d = true;
  // Also compare each full-model result's energy with the truth's (bench.h's diagnose).
  bool diagnose = false;
  bool keep_scenes = false;
  // The observations route with the true camera (rotation and height) given to init: what
  // the objects and people reach when the camera is right.
  bool camera_given = false;  // keep every variant's scene and the truth (SceneBench::scenes)
  // The image's line segments for init (init/manhattan.h), for cases with a photo (SUN
  // RGB-D, Total3D); empty: no line cue. The tool sets it to its image module's LSD.
  std::function<std::vector<LineSegment>(const std::string& image_path)> line_segments;
  bool validate(std::string* error) const;
};

// The per-scene means of one variant, averaged over the scenes of a group.
struct RealMetrics {
  int scenes = 0;
  // Means over scenes of each scene's mean (NaN where no scene measured it).
  double iou2d = NAN, iou3d = NAN, depth_m = NAN, depth_bias_m = NAN;
  double pose2d_px = NAN, pose3d_m = NAN, root_err_m = NAN, root_depth_bias_m = NAN;
  double pitch_err_deg = NAN, roll_err_deg = NAN, camera_height_err_m = NAN, camera_height_bias_m = NAN;
  double violation_m = NAN, collision_m3 = NAN;
  // The paper's Table 3 on these frames, per interaction type: over the truth
  // interactions of that type in the group's scenes (pooled, as Table 3 pools), how many,
  // the interacted object's 3D IoU (where it was matched) and the person's pose error (m).
  std::array<int, kNumInteractions> type_count{};
  std::array<double, kNumInteractions> type_iou3d, type_pose3d_m;
  RealMetrics() {
    type_iou3d.fill(NAN);
    type_pose3d_m.fill(NAN);
  }
};

struct RealRoute {
  std::string name;  // "perturbed", "observations", "observations_lcrnet"
  std::vector<std::string> groups;  // in case order; "all" is added by the tables
  std::vector<std::string> case_group;  // per case
  BenchResult bench;
  // [group (groups order, then all)][variant]
  std::vector<std::array<RealMetrics, kNumVariants>> metrics;
  // With diagnose, [group (then all)]: mean over scenes of (truth - result) per
  // unweighted term and of the weighted total, full model.
  std::vector<std::array<double, kNumTerms + 1>> energy_gap;
};

struct Total3dCheck {
  std::string name;  // the folder's name
  int objects = 0, unknown_category = 0, resting = 0;  // resting: on its parent within 5 cm
  double iou2d_init = 0, iou2d_run = 0;  // mean over objects against the detections
  double worst_gap_m = 0;                // after run, over the support edges (not walls)
  double outside_m3 = 0;                 // volume outside the room after run
};

struct RealBenchResult {
  std::vector<RealRoute> routes;
  std::vector<Total3dCheck> total3d;
  double seconds = 0;
};

// Runs the benchmark; progress(done, total) after each scene of each route. Throws
// std::runtime_error naming the file when the data cannot be read.
RealBenchResult run_real_bench(const RealBenchOptions& options,
                               const std::function<void(const std::string&, int, int)>& progress = {});

// Per-scene means of `sums` over `scenes` (a route's per-case results of one variant).
RealMetrics real_metrics(const std::vector<const EvalSums*>& scenes);

std::string real_bench_tables(const RealBenchResult& result);
nlohmann::json real_bench_json(const RealBenchResult& result);

// The initial state `holistic run` starts inference from: init on the observations;
// objects and people init cannot place are left out (as run does).
Scene initial_from_observations(const Scene& observations, const SceneInitOptions& options, const ImageCues& cues = {});
// run's inference options: infer's with init's walls' and yaw spreads (docs/init.md),
// unless `infer` already sets its own.
InferOptions run_infer_options(const InferOptions& infer, const SceneInitOptions& init);

}  // namespace holistic
