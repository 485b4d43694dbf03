// Reading the iMapper i3DB recordings in ../shared/data/i3db (see its README): per frame
// the ground-truth 3D skeleton (camera frame: x right, y down, z forward, metres; MPII-16
// order, mapped here onto the 17 H36M joints), the LCR-Net 2D detection (pixels of the
// frame scaled to 368 px height, rescaled here to full resolution) and the action label.
// Real 3D poses for training the action detector and real 2D detections to measure the
// lift and the detector against.
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "learn/action_training.h"
#include "scene/actions.h"
#include "scene/keypoints.h"

namespace holistic {

struct I3dbFrame {
  int frame = 0;         // the JSON key ("00017" -> 17); actions.txt line of the same number
  std::string label;     // actions.txt label ("walking", "sitting", ...); empty when none
  bool has_gt = false;
  Joints3 gt_cam = zero_joints();  // H36M order, camera frame (y down), metres
  bool has_2d = false;
  // LCR-Net, H36M-mapped, full-resolution pixels, confidence 1; the thorax is the
  // shoulders' midpoint and the neck missing (see load_i3db).
  Keypoints2 detected;
  // Median pixel distance between the GT skeleton projected with K and the detection
  // over the 16 MPII joints (the README's agreement test); infinity without both.
  double gt_2d_median_px = std::numeric_limits<double>::infinity();
};

struct I3dbSequence {
  std::string name;  // the folder's name (Scene04, Scene13)
  Mat3 K = Mat3::Identity();
  int width = 1920, height = 1080;
  double ground_y = 0;  // the GT json's `ground` translation y (floor below the camera)
  std::vector<I3dbFrame> frames;  // by frame number
};

// Reads <dir>/intrinsics.json, <dir>/gt/actions.txt, <dir>/gt/skel_*_GT.json and
// <dir>/skel_*_2d_00.json. Throws std::runtime_error naming the file and the problem.
I3dbSequence load_i3db(const std::filesystem::path& dir);

// MPII-16 (0 r_ankle 1 r_knee 2 r_hip 3 l_hip 4 l_knee 5 l_ankle 6 pelvis 7 thorax
// 8 neck 9 head 10 r_wrist 11 r_elbow 12 r_shoulder 13 l_shoulder 14 l_elbow 15 l_wrist)
// onto H36M: the same correspondences as map_keypoints(kMpii16), spine the midpoint of
// pelvis and thorax.
Joints3 mpii16_to_h36m(const std::array<Vec3, 16>& mpii);

// The action of an i3DB label: walking -> walk, sitting -> sit, standing(from sitting)
// -> stand; nullopt for the rest (reaching).
std::optional<Action> i3db_action(const std::string& label);

// The world frame of the scene format for a recording: the floor plane fitted to the
// lower GT ankle of every walking or standing frame whose GT agrees with the detection
// (least squares, refitted without points beyond 2.5 sigma), the floor `ankle_height_m` below that plane; world z is the
// plane's up normal, world y the camera's forward direction levelled (yaw 0).
struct I3dbFloor {
  Mat3 cam_from_world = level_cam_from_world();
  double floor_z = 0;   // metres (negative: the camera's height above the floor)
  double pitch_rad = 0, roll_rad = 0;
  double rms_m = 0;     // residual of the ankles about the plane
  int points = 0;       // ankles used
};
I3dbFloor estimate_i3db_floor(const I3dbSequence& sequence, double ankle_height_m = 0.08,
                              double max_disagreement_px = 60.0);

// Labelled 3D poses for action training from the frames whose GT skeleton agrees with
// the detection (median distance <= max_disagreement_px; Scene04's other frames hold a
// placeholder skeleton) and whose label maps to an action (i3db_action).
std::vector<LabelledPose> i3db_training_poses(const I3dbSequence& sequence, const I3dbFloor& floor,
                                              double max_disagreement_px = 60.0);

}  // namespace holistic
