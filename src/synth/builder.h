// Scenes with ground truth, built in code: the office scene of the tests and the demo,
// random rooms for benchmarks, the 2D observations a perfect detector would report, and
// perturbed 3D states to start inference from. World frame and units as in the scene
// format; the camera sits at the origin.
#pragma once

#include <cstdint>

#include "scene/scene.h"

namespace holistic {

struct OfficeSceneOptions {
  double camera_height_m = 1.4;
  double pitch_rad = -0.28;          // looking down
  bool with_second_chair = true;     // a farther, empty chair (tests HOI matching)
  bool with_standing_person = false; // a second person, standing and calling
  int image_width = 640, image_height = 480;
  double focal_px = 530.0;
};

// Desk with a laptop, a chair with a person sitting on it and using the laptop, and
// (optionally) a second, empty chair and a standing person. Support and HOI relations,
// actions and the layout are filled in; 2D observations are projected (noise-free).
Scene make_office_scene(const OfficeSceneOptions& options = {});

// A room with `num_objects` objects (furniture on the floor, small objects on tables)
// and `num_humans` people (sitting on chairs, standing), all relations filled in.
Scene make_random_scene(int num_objects, int num_humans, std::uint64_t seed);

// Fills each object's bbox2d (the bounding rectangle of its projected hull, clipped to the
// image) and each person's keypoints2d (h36m17, score 1 for joints in the image) from
// the 3D truth. Objects wholly behind the camera or outside the image get no bbox2d.
void project_observations(Scene* scene);

struct PerturbOptions {
  std::uint64_t seed = 1;
  double object_translate_m = 0.15;  // std of each coordinate
  double object_depth_m = 0.25;      // extra std along the viewing ray
  double object_yaw_rad = 0.15;
  double object_scale_log = 0.12;
  double human_translate_m = 0.12;
  double human_depth_m = 0.25;
  double human_yaw_rad = 0.2;
  double human_scale_log = 0.04;
  double camera_height_m = 0.1;
  double camera_angle_rad = 0.02;
  bool keep_relations = false;  // false: drop support and HOI, inference re-finds them
};

// A copy of `truth` with its 3D state perturbed (the rough 3D state inference starts
// from); 2D observations, actions and image are kept.
Scene perturb_scene(const Scene& truth, const PerturbOptions& options);

// What a detector and a keypoint detector would give of `truth`: its 2D boxes, keypoints
// and actions (the pipeline treats actions as detector output), K and the image size;
// no 3D state, no relations, a level camera. Objects without a 2D box are dropped.
Scene observations_only(const Scene& truth);

}  // namespace holistic
