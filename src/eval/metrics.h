// The paper's evaluation metrics (section 6) between a predicted scene and its ground
// truth, both scene documents in the world frame of the scene format (metres, degrees
// where named, pixels in 2D).
//
// Matching. An object (person) whose id appears in both documents is matched by id.
// The rest are assigned on 3D IoU (Hungarian, maximum total IoU, IoU > 0; people on
// mean joint distance below 1 m); a truth object still unmatched then takes the nearest
// unmatched prediction of its category (or any small category when it is small) whose
// centre lies within `match_radius_m`: thin objects (a phone, a sheet of paper) found a
// few centimetres off never overlap their truth, yet they were found.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/actions.h"
#include "scene/scene.h"

namespace holistic {

struct EvalOptions {
  double match_radius_m = 0.3;    // centre distance that still finds an object (see above)
  double human_match_m = 1.0;     // largest mean joint distance of a person assignment
  bool validate(std::string* error) const;
};

enum class MatchKind { kNone, kId, kIou, kDistance };

struct SceneMatching {
  std::vector<int> object_of_truth;   // per truth object: prediction index or -1
  std::vector<MatchKind> object_kind;  // how
  std::vector<int> human_of_truth;    // per truth person: prediction index or -1
  std::vector<MatchKind> human_kind;
};

// Throws std::invalid_argument for a scene beyond the documented limits (scene/scene.h).
SceneMatching match_scenes(const Scene& pred, const Scene& truth, const EvalOptions& options);

// A running mean. NaN when empty.
struct Mean {
  double sum = 0.0;
  long n = 0;
  void add(double v) {
    sum += v;
    ++n;
  }
  void merge(const Mean& o) {
    sum += o.sum;
    n += o.n;
  }
  double value() const { return n > 0 ? sum / n : NAN; }
  // This mean without the values of `part`, a mean over a subset of the same values.
  Mean without(const Mean& part) const { return {sum - part.sum, n - part.n}; }
};

// Sums of every metric, over one scene or many (merge), so a folder and the benchmark
// average the same way: per object, per person, per interaction, per scene.
struct EvalSums {
  int scenes = 0;
  Mean iou2d;        // per matched truth object with a 2D box: IoU of the bounding rectangle
                     // of the predicted box's projection (predicted camera, clipped to the
                     // image) with the truth's 2D box, in [0, 1]
  Mean iou3d;        // per matched truth object, [0, 1]
  Mean depth_m;      // per matched truth object: | |c_pred| - |c_truth| |, camera at the origin
  // The same three over the truth objects matched to a prediction sampled top-down
  // (source "top_down": missed by the detector, found by inference); detected() has the
  // rest, the set an initial state and its result share, so the two compare like with like.
  Mean top_down_iou2d, top_down_iou3d, top_down_depth_m;
  Mean pose3d_m;     // per matched person: mean joint distance, world frame, no alignment
  Mean pose2d_px;    // per matched person: mean pixel distance of the predicted joints
                     // (predicted camera) to the truth's (truth camera), joints in view
  Mean miss;         // per truth interaction (person, action, object): 1 when the object
                     // has no match, in [0, 1]
  Mean violation_m;  // per truth support edge of an object on the floor or an object, both
                     // ends matched: |bottom of child - top of supporter| in the prediction
  Mean collision_m3; // per scene: overlap volume of object pairs (neither a container) and
                     // of people with objects they do not interact with (truth relations)
  Mean layout_iou;   // per scene with both layouts, [0, 1]
  // Per scene with both layouts: the camera height (floor below the camera) predicted
  // minus true, and its absolute value; metres.
  Mean camera_height_bias_m, camera_height_err_m;
  // Per matched truth object: |c_pred| - |c_truth| (positive: placed too far); metres.
  Mean depth_bias_m;
  // Per matched person: pelvis distance, and |pelvis_pred| - |pelvis_truth| (positive:
  // placed too far from the camera); metres.
  Mean root_err_m, root_depth_bias_m;
  Mean pitch_err_deg, roll_err_deg;  // per scene with a predicted rotation
  // Table 3: per interaction type, over the truth interactions of that type.
  std::array<Mean, kNumInteractions> type_iou3d, type_pose3d_m, type_miss;
  // How objects were matched, and what was left over.
  long matched_id = 0, matched_iou = 0, matched_distance = 0;
  long truth_objects = 0, pred_objects = 0, truth_humans = 0, matched_humans = 0;

  void merge(const EvalSums& other);
  // iou2d, iou3d and depth_m over the detected objects only (without the top-down ones).
  struct ObjectMeans {
    Mean iou2d, iou3d, depth_m;
  };
  ObjectMeans detected() const {
    return {iou2d.without(top_down_iou2d), iou3d.without(top_down_iou3d), depth_m.without(top_down_depth_m)};
  }
};

// Scores one prediction against its truth.
EvalSums evaluate_scene(const Scene& pred, const Scene& truth, const EvalOptions& options = {});

// The flat JSON object of the issue: iou2d, iou3d, depth_m, pose3d_m, pose2d_px,
// miss_rate, violation_m, collision_m3, layout_iou, pitch_err_deg, roll_err_deg (IoUs and
// the miss rate as fractions; null where nothing was measured), and iou2d_detected,
// iou3d_detected, depth_detected_m (the same over the detected objects alone) with
// objects_top_down (how many matches were sampled top-down).
nlohmann::json summary_json(const EvalSums& sums);
// The same as a readable table, with the matching counts and the per-type breakdown.
std::string summary_table(const EvalSums& sums);

}  // namespace holistic
