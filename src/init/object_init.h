// Step 2 of `holistic init`: a 3D box per detection, from its 2D box, its category's size
// prior and its support. Under each hypothesis (support: the floor, a wall, or the top of
// another object; yaw: one of a few angles) a small Levenberg-Marquardt fit moves the box
// on its support plane and scales it so that its projection (the bounding rectangle of
// the projected corners, clipped to the image as a detector's box is) matches the
// detection, with the size prior as a regulariser. The hypotheses are then compared the
// way the energy would compare them: objects_2d (1 - IoU, energy/object_2d.h), prior
// (size, energy/prior.h) and support (E_o - lambda_s log p_spt, paper eq. 7), with the
// energy's weights. The winner is refined with its yaw free.
//
// Frames and units: the scene format's world frame (metres, radians; camera at the
// origin, z up); pixels for detections.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "energy/model.h"
#include "geometry/box.h"
#include "geometry/camera.h"
#include "scene/categories.h"
#include "scene/scene.h"

namespace holistic {

struct ObjectInitOptions {
  int yaw_hypotheses = 12;          // evenly over [0, pi): a box turned by pi is the same box
  // Detection noise, the weight of the 2D residuals against the size prior in each fit:
  // this many pixels plus this fraction of the box diagonal.
  double pixel_sigma_px = 1.0;
  double pixel_sigma_rel = 0.02;
  int max_iterations = 30;          // Levenberg-Marquardt iterations per fit
  double support_lambda = 1.0;      // lambda_s of the support choice (InferOptions' default)
  EnergyWeights weights;            // objects_2d, prior and support weigh the hypotheses
  // Parents less likely than this are not tried. 0 tries every object under the child in
  // the image: the prior gives pairs it never saw 1e-3, which costs but does not forbid.
  double min_parent_probability = 0.0;
  double wall_min_probability = 0.05;     // categories hung on walls this often also get
                                          // a free-depth hypothesis
  int support_passes = 2;           // rounds of re-choosing object parents (stacks)
  // An object is tried as a parent only when the child's bottom edge ray meets its top
  // within this distance (m) of its footprint.
  double parent_reach_m = 0.5;
  // Hypotheses whose projection overlaps the detection less than this are not
  // placements; an object without any is placed unsupported at its size's distance.
  double min_fit_iou = 0.3;
  // Manhattan prior on yaw: manhattan_weight * sin^2(2 (yaw - room yaw)), once the
  // placed furniture agrees on a room direction (resultant length >= min_alignment).
  double manhattan_weight = 1.0;
  double min_alignment = 0.3;
  // The room direction when known beforehand (the image's Manhattan frame,
  // init/manhattan.h): used from the start, instead of the furniture's vote. NaN: none.
  double room_yaw_rad = NAN;
  // How sharply an object's yaw profile votes for the room direction: hypotheses within
  // this much of its best cost count about as much as the best.
  double yaw_vote_temperature = 0.05;
  // A floor or wall hypothesis that puts a box wholly behind another object whose image
  // contains the bottom of its detection (so that its bottom would be hidden) pays this.
  double occlusion_penalty = 3.0;
  // A detection whose bottom lies inside another detection reaching lower may be cut by
  // that occluder: it also gets a floor hypothesis with its bottom hidden, at this cost.
  bool hidden_bottoms = false;
  double hidden_bottom_penalty = 0.5;
  bool keep_given_boxes = true;     // objects that come with box3d keep it

  bool validate(std::string* error) const;
};

// What decides a box: the camera, the detection, the category's size, the support.
struct FitRequest {
  const Camera* camera = nullptr;
  int image_width = 0, image_height = 0;  // pixels; 0 = no clipping
  Rect2 detection;
  Vec3 size_mean_m = Vec3(0.5, 0.5, 0.5), size_std_m = Vec3(0.25, 0.25, 0.25);
  std::optional<double> support_z;  // height of the bottom face; none: free depth
  double yaw = 0.0;                 // start (and, unless free_yaw, fixed) yaw, rad
  bool free_yaw = false;
  // The detection's bottom edge is where an occluder in front of the object cuts it, not
  // the object's own: the projection may reach below it (and is compared clipped there).
  bool bottom_hidden = false;
  std::optional<YawBox> start;      // the only start when given (warm start)
};

struct BoxFit {
  YawBox box;
  double iou = 0.0;          // detection vs the projection clipped to the image
  double size_energy = 0.0;  // PriorTerm::size_energy
  double fit_cost = INFINITY;  // the energy's weighting of the two, before support
  double ls_cost = INFINITY;   // the fit's own objective: half the squared residuals
                               // (pixels over their noise, sizes over their spread)
  bool ok = false;
};

// The projection's bounding rectangle clipped to the image (when its size is known);
// false when the box is wholly behind the camera.
bool projected_rect(const YawBox& box, const Camera& camera, int image_width, int image_height,
                    Rect2* rect);

BoxFit fit_box(const FitRequest& request, const ObjectInitOptions& options);

struct ObjectInitEntry {
  std::string id, label;
  std::string category;       // the category table's name it mapped to
  bool known_category = true;
  bool given = false;         // kept the input's box3d
  bool placed = false;        // init fitted its box3d
  std::string parent;         // support used for placement: "floor", "wall", an object id
                              // or empty (nothing explained the detection: unsupported)
  bool bottom_hidden = false; // placed with its bottom behind an occluder
  double yaw_rad = 0.0;
  double iou = 0.0;           // detection vs projection (clipped to the image)
  double size_energy = 0.0;
  double cost = 0.0;          // the chosen hypothesis' score
  int fits = 0;               // fits tried
};

struct ObjectInitReport {
  std::vector<ObjectInitEntry> objects;  // scene order
  std::vector<std::string> warnings;
};

// Fills box3d of every object with a bbox2d (and without box3d, unless
// keep_given_boxes is false), the floor at floor_z (m). Support relations listed in the
// scene for an object restrict its support to that parent. Deterministic.
ObjectInitReport init_objects(Scene* scene, double floor_z, const ObjectInitOptions& options);

}  // namespace holistic
