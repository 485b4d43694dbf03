// Synthetic views of library poses (pose_library.h) from random cameras: the 2D
// keypoints a detector would report for a person of known 3D pose, with noise, missing
// joints, COCO-style layouts (no head top, no neck) and hidden legs. Used to measure the
// lift (tests) and to train the action detector as the paper does ("we project the 3D
// human poses ... into 2D poses with random camera poses"). World frame and camera as in
// the scene format: camera at the origin, z up, the floor at z = floor_z.
#pragma once

#include "geometry/camera.h"
#include "init/pose_library.h"
#include "scene/keypoints.h"

namespace holistic {

struct ViewOptions {
  double min_distance_m = 1.5, max_distance_m = 7.0;  // horizontal, camera to pelvis
  double min_camera_height_m = 0.6, max_camera_height_m = 2.6;
  double pitch_jitter_rad = 0.12;  // around the pitch that looks at the person's middle
  double max_roll_rad = 0.04;
  double min_focal_px = 450, max_focal_px = 1800;
  int width = 1280, height = 720;
  double keypoint_noise_rel = 0.015;  // 2D noise sigma, fraction of the person's 2D extent
  double drop_probability = 0.04;     // each joint independently missing
  double coco_probability = 0.35;     // head_top and neck missing (COCO-style detectors)
  // OpenPose-style: head_top missing and the neck at the shoulders' midpoint (OpenPose's
  // "neck" is there, 0.1 m below H36M's).
  double openpose_probability = 0.15;
  double neck_missing_probability = 0.10;  // the neck alone missing (i3DB's MPII)
  double legs_hidden_probability = 0.08;  // knees and ankles missing (behind furniture)
};

struct PersonView {
  Camera camera;
  double floor_z = 0;
  HumanPose truth;        // world frame, scale 1
  Keypoints2 clean;       // exact projections (joints outside the image missing)
  Keypoints2 keypoints;   // with noise and missing joints
};

// Pelvis height above the floor for a library pose of `posture` (feet on the floor for
// standing postures: the lowest ankle at the ankle height; a random seat for sitting; a
// random bed or floor height for lying).
double library_pelvis_height(Posture posture, const Joints3& local, Rng& rng);

// A view of `local` (person frame, scale 1) standing with its pelvis `pelvis_height_m`
// above the floor. Draws the camera, the person's place and yaw, then the 2D corruption;
// retries (a bounded number of times) until the pelvis projects inside the image.
PersonView random_person_view(const Joints3& local, double pelvis_height_m, Rng& rng,
                              const ViewOptions& options = {});

}  // namespace holistic
