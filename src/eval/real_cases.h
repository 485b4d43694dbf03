// The real-data benchmark's cases (real_bench.h): truth scenes from real recordings and
// photos in ../shared/data, the 2D observations a detector would give of them, and the
// perturbed 3D states inference starts from. All in the scene format's world frame.
//
//   i3DB (learn/i3db_scene.h): real skeletons with actions and real furniture; no images,
//     so the 2D boxes are the truth projected with edge jitter, and the keypoints either
//     the truth projected with pixel noise or the real LCR-Net detections it ships.
//   SUN RGB-D samples: real 3D boxes and cameras, their own annotated 2D boxes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "learn/i3db_scene.h"
#include "scene/scene.h"

namespace holistic {

// Detector-like noise on the truth's 2D evidence and the perturbation of its 3D state
// (the start a 3D detector or a user would give). Defaults: the recipe of the real-scenes
// issue (docs/benchmark.md, "Real data").
struct RealNoise {
  double box_jitter = 0.04;    // std of each 2D box edge, fraction of the box's width/height
  double keypoint_px = 6.0;    // std of each keypoint coordinate, pixels
  double pitch_rad = 3.0 * M_PI / 180;  // camera pitch
  double roll_rad = 0.0;                // camera roll
  double floor_m = 0.10;                // floor height (the camera height)
  Vec3 object_translate_m = Vec3(0.25, 0.35, 0.08);  // along world x, y, z
  double object_scale_min = 0.85, object_scale_max = 1.15;  // each size, uniform
  double object_yaw_rad = 15.0 * M_PI / 180;
  Vec3 human_translate_m = Vec3(0.25, 0.35, 0.05);
  double human_yaw_rad = 15.0 * M_PI / 180;
  double human_scale_min = 0.9, human_scale_max = 1.1;  // about the pelvis, uniform
  bool validate(std::string* error) const;
};

enum class KeypointSource { kTruthProjected, kDetected };

// One real scene: its truth and the observations (2D only: K, image size, jittered boxes,
// keypoints; no camera rotation, layout, 3D state, relations or actions).
struct RealCase {
  std::string group;  // "i3db/Scene13", "sunrgbd"
  std::string name;   // unique, e.g. "i3db/Scene13/00021"
  Scene truth;
  Scene observations;
  std::string image_path;  // the photo, where there is one (SUN RGB-D); empty for i3DB
};

// i3DB recordings under `i3db_dir` (each subfolder with gt/actions.txt), `options`
// choosing the frames; case k's noise is drawn with seed + k. With kDetected the
// keypoints are the recording's LCR-Net detections (frames where they exist).
std::vector<RealCase> i3db_cases(const std::filesystem::path& i3db_dir, const I3dbSceneOptions& options,
                                 const RealNoise& noise, KeypointSource keypoints, std::uint64_t seed);

// The SUN RGB-D samples under `dir` (calib/, label/, image/): truth from the labels, the
// observations their 2D boxes (as annotated, no jitter).
std::vector<RealCase> sunrgbd_cases(const std::filesystem::path& dir);

// The observations of `truth`: boxes with their edges jittered (clipped to the image),
// keypoints (truth projected, h36m17) with pixel noise, or the given `detected` ones;
// without actions (a detector would have to find them).
Scene jittered_observations(const Scene& truth, const RealNoise& noise, std::uint64_t seed);

// The start of the perturbed route: `observations` with the truth's 3D state perturbed
// as `noise` says, the truth's actions (probability 1) and no relations.
Scene perturbed_start(const Scene& truth, const Scene& observations, const RealNoise& noise, std::uint64_t seed);

}  // namespace holistic
