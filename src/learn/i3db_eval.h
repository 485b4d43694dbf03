// Figures on the i3DB recordings (i3db.h): the 3D pose error of `init_humans` from the
// LCR-Net 2D detections against the GT skeletons, and the action detector's accuracy on
// the frames labelled sitting, walking and standing.
#pragma once

#include <array>

#include "init/action_detector.h"
#include "init/human_init.h"
#include "learn/i3db.h"

namespace holistic {

struct I3dbPoseOptions {
  // Frames whose GT and detection disagree by more (median px) are skipped; infinity
  // keeps every frame with both.
  double max_disagreement_px = std::numeric_limits<double>::infinity();
  HumanInitOptions init;
  // true: the person's action from actions.txt is given to init (as if detected
  // perfectly); false: the action detector runs.
  bool give_actions = false;
};

// Errors in metres over the 16 MPII joints' H36M counterparts except the neck and head
// (defined differently by LCR-Net/MPII and H36M; they would measure the convention, not
// the lift): 14 joints. Camera frame of the recording.
struct I3dbPoseErrors {
  int frames = 0;
  double mpjpe_m = 0;          // absolute: the person placed in the scene
  double root_relative_m = 0;  // both pelvises at the origin (local-frame shape and yaw)
  double pelvis_m = 0;         // pelvis position
  double depth_bias_m = 0;     // mean signed pelvis depth error (estimate - truth)
  double median_mpjpe_m = 0;
  double fit_residual_px = 0;  // mean of init's RMS reprojection residual
};
I3dbPoseErrors evaluate_i3db_poses(const I3dbSequence& sequence, const I3dbFloor& floor,
                                   const I3dbPoseOptions& options);

struct I3dbActionAccuracy {
  // Index: 0 sit, 1 stand, 2 walk (the labelled postures).
  std::array<int, 3> frames{}, correct{};
  int total = 0, total_correct = 0;
  double accuracy() const { return total ? static_cast<double>(total_correct) / total : 0.0; }
};
// A frame is right when the detector's most probable posture (of sit, stand, walk,
// bend, lie) is its label's.
I3dbActionAccuracy evaluate_i3db_actions(const I3dbSequence& sequence, const ActionDetector& detector,
                                         double max_disagreement_px = std::numeric_limits<double>::infinity());

}  // namespace holistic
