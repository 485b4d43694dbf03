// Step 1 of `holistic init`: the camera's pitch, roll and height above the floor from 2D
// observations alone, after "Putting objects in perspective" (Hoiem, Efros and Hebert,
// CVPR 2006). Things standing on the floor (people; furniture that the category table
// says usually rests on the floor) touch the floor at the bottom of their 2D extent, and
// their heights follow a prior. For a camera hypothesis each one implies a height (the
// bottom pixel's ray meets the floor, a vertical line there reaches the top pixel's ray);
// the camera whose implied heights are most typical, under a robust loss and weak priors
// on pitch, roll and height, wins. With no evidence the priors alone decide.
//
// Frames and units: the scene format's (world z up, camera at the origin looking along
// +y; pitch positive looks up, roll about the forward axis, radians; heights in metres).
#pragma once

#include <string>
#include <vector>

#include "energy/hoi_prior.h"
#include "geometry/types.h"
#include "scene/scene.h"

namespace holistic {

struct ObjectInitOptions;  // object_init.h

struct CameraInitOptions {
  // Priors, used alone when nothing in the image says otherwise. Indoor photos look
  // slightly down from about head height (SUN RGB-D: pitch mostly -5 to -25 degrees;
  // hand-held shots roll by up to about 12 degrees). The height prior is the energy's
  // (energy/prior.h).
  double pitch_prior_mean_rad = -10.0 * M_PI / 180.0;
  double pitch_prior_std_rad = 20.0 * M_PI / 180.0;
  double roll_prior_std_rad = 5.0 * M_PI / 180.0;
  // The image's lines (init/manhattan.h) replace the means and spreads with their own.
  double roll_prior_mean_rad = 0.0;
  double height_prior_mean_m = 1.3;
  double height_prior_std_m = 0.4;
  // Search range and resolution.
  double pitch_min_rad = -50.0 * M_PI / 180.0;
  double pitch_max_rad = 25.0 * M_PI / 180.0;
  double roll_max_rad = 20.0 * M_PI / 180.0;
  double coarse_step_rad = 2.0 * M_PI / 180.0;
  double fine_step_rad = 0.05 * M_PI / 180.0;  // the pattern search stops below this
  double min_height_m = 0.3, max_height_m = 4.0;
  // Evidence selection: objects whose p(floor | category) is at least this count.
  double min_floor_probability = 0.5;
  // Robust loss: Cauchy with this scale, in units of each item's height spread, so a
  // chair standing on a table or a mislabelled box costs little.
  double robust_scale = 1.0;
  // Floors on the relative height spread (std / mean): the category table's spreads are
  // for typical objects; detections add a few pixels of their own.
  double min_object_height_rel_std = 0.12;
  double human_height_rel_std = 0.08;
  // Correlation of the size errors of objects of one category in one image: a room's
  // chairs or shelves are often one model, so that four of them say about as much about
  // the camera as one, not four times as much (i3DB's Scene13: four shelves 2.04-2.06 m
  // high and three of its four chairs 0.73-0.76 m, against the table's 1.2 and 0.86 m).
  // The n objects of a category weigh n / (1 + (n - 1) rho) together; 0: independent.
  double same_category_correlation = 1.0;
  // People's size as a scale of the pose library template (an adult of 1.75 m); by
  // default the prior table's, measured on real skeletons (HoiPriors::stature_ratio).
  double stature_ratio = HoiPriors::builtin().stature_ratio;
  double min_box_height_px = 8.0;  // smaller detections say little about height
  double border_px = 2.0;          // a box this close to an image side is cut by it
  bool use_objects = true;
  bool use_humans = true;
  // Leave out objects whose bottom edge lies inside another detection that reaches lower
  // (an occluder in front may cut it, so it need not be the floor contact).
  bool skip_hidden_bottoms = false;
  // Known camera height above the floor (m); 0: unknown, estimated. A layout in the
  // scene gives it too.
  double known_height_m = 0.0;
  // Second pass (refine_camera): once the objects are placed, each floor object's full
  // box fit, its yaw kept, scores a camera instead of its height alone, so widths and
  // depths count too. Robust scale in the fit's own units (sqrt of twice its cost).
  bool refine_with_objects = true;
  double refine_robust_scale = 3.0;
  int refine_max_evaluations = 300;

  bool validate(std::string* error) const;
};

// One thing standing on the floor, as the estimator sees it.
struct HeightEvidence {
  bool human = false;
  int index = -1;           // into scene.objects or scene.humans
  Vec2 foot_px;             // pixel of the floor contact (box bottom centre, mid-ankles)
  Vec2 top_px;              // pixel of the reference top (box top centre, head joint)
  double contact_height_m = 0.0;  // height of the contact point above the floor
  double top_height_m = 1.0;      // expected height of the top point above the floor
  double rel_std = 0.1;           // spread of log height
  // An object's depth extent over its height: when the camera sees the top face, the
  // image top is the box's far top edge, not the near one.
  double depth_ratio = 0.0;
  bool top_cut = false;     // the top is cut by the image border: a lower bound only
  double weight = 1.0;
};

struct CameraEstimate {
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double height_m = 1.3;
  // "given" (the input had rotation and floor), "estimated" (from evidence), "prior"
  // (no evidence) or "given_rotation" (height estimated, rotation kept).
  std::string source;
  int evidence_objects = 0, evidence_humans = 0;
  double energy = 0.0;  // the minimum of the estimator's objective
  bool refined = false;        // the second pass (refine_camera) ran
  int refine_evaluations = 0;  // cameras it scored
  // Implied height (m) of each evidence item at the estimate, in evidence order.
  std::vector<HeightEvidence> evidence;
  std::vector<double> implied_height_m;
};

// The floor evidence of a scene (objects by category and box, people by keypoints and
// posture: actions when present, else leg length against torso length in the image).
std::vector<HeightEvidence> collect_height_evidence(const Scene& scene, const CameraInitOptions& options);

// Pitch, roll and height. A rotation present in the scene (scene.has_rotation) is kept
// and only the height is estimated; a layout present gives the height.
CameraEstimate estimate_camera(const Scene& scene, const CameraInitOptions& options);

// The second pass: pitch, roll and height re-estimated from the objects placed on the
// floor (`floor_objects`: indices into scene.objects, each with bbox2d and box3d) by a
// pattern search from `first`, each camera scored by re-fitting those boxes on its floor
// (object_init.h fit_box, warm-started, yaw kept) plus the people's height evidence and
// the priors. Returns `first` when there is nothing to refine with.
CameraEstimate refine_camera(const Scene& scene, const CameraEstimate& first,
                             const std::vector<int>& floor_objects, const CameraInitOptions& options,
                             const ObjectInitOptions& object_options);

// The implied height (m above the floor) of an item's top for a camera; NaN when the
// camera cannot see the contact on the floor (its ray points above the horizon).
double implied_height(const HeightEvidence& item, const Mat3& K, const Mat3& cam_from_world,
                      double camera_height_m);

}  // namespace holistic
