// Scene documents from the iMapper i3DB recordings (i3db.h): per chosen frame the truth
// parse graph in the scene format's world frame (the floor fitted to the walking frames'
// ankles), with the recording's furniture as amodal boxes and the frame's skeleton, action
// and interactions. A recording's camera is fixed, so its furniture is the same in every
// frame; only the person changes.
//
// Furniture is annotated as parts (oriented boxes in camera coordinates: `axes` holds the
// part's axes as columns, `scales` full extents, `centroid` its centre). An object's
// amodal box is the gravity-aligned box of all its parts, turned to the yaw of its largest
// part, its bottom on the floor: tables are annotated by their top alone and couches
// without legs, so their parts stop above the floor, and legs that reach below the ankle
// floor (0.1-0.2 m in Scene13) are cut at it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "learn/i3db.h"
#include "scene/scene.h"

namespace holistic {

struct I3dbPart {
  std::string name;  // the part file's stem, e.g. "05_chair_leg-1"
  Mat3 axes_in_cam = Mat3::Identity();  // columns: the part's axes, camera frame
  Vec3 center_in_cam = Vec3::Zero();    // metres
  Vec3 size_m = Vec3::Ones();           // full extents along the three axes
};

struct I3dbObject {
  std::string group;       // the parts' common prefix, e.g. "05_chair"
  std::string i3db_label;  // the recording's name for it: "chair", "couch", "table", ...
  std::string label;       // the category table's name (couch -> sofa)
  std::vector<I3dbPart> parts;
  YawBox box_in_world;     // amodal, bottom on the floor (see above)
  double parts_bottom_above_floor_m = 0;  // lowest part corner above the floor (signed)
};

// Reads every part of <dir>/gt/skel_*_GT_objects/*.json and groups them by the prefix
// "NN_label". Throws std::runtime_error naming the file on malformed input.
std::vector<I3dbPart> load_i3db_parts(const std::filesystem::path& dir);

// The amodal object boxes of the parts in `floor`'s world frame.
std::vector<I3dbObject> i3db_objects(const std::vector<I3dbPart>& parts, const I3dbFloor& floor);

struct I3dbSceneOptions {
  // Frames used per recording, spread evenly over the frames that qualify (GT skeleton,
  // LCR-Net detection agreeing within max_disagreement_px, a label); 0: all of them.
  int frames_per_recording = 12;
  double max_disagreement_px = 60.0;
  // Objects whose projected box has less than this fraction of its area inside the image
  // are out of view and left out.
  double min_visible_fraction = 0.5;
  // A sitter's seat: the seat category object whose footprint, grown by this margin, holds
  // the pelvis, nearest first.
  double seat_margin_m = 0.25;
  // i3DB's 3D is monocular (iMapper fits LCR-Net's 3D poses), so its absolute scale is a
  // choice: its people's legs and trunks measure 0.91-0.94 of the pose library template's,
  // and over the floor fitted to their ankles its chairs stand 0.73 m and its couches
  // 0.69-0.81 m high. true: each recording is scaled about the camera (which leaves every
  // image as it is) so that its people's median leg and trunk length is the stature
  // prior's (i3db_adult_scale; the prior is measured on these recordings, so the factors
  // are near 1). false (the default, the real-scenes issue's frames): as recorded.
  bool scale_to_adult = false;
  bool validate(std::string* error) const;
};

// The factor that gives a recording's people (the GT skeletons of its frames that agree
// with the detection) the stature prior's median leg and trunk length
// (HoiPriors::stature_ratio x scene/skeleton.h kReferenceLegAndTrunkM).
double i3db_adult_scale(const I3dbSequence& sequence, double max_disagreement_px = 60.0);

// The median leg and trunk length (m, scene/skeleton.h) of a recording's GT skeletons
// over the frames that agree with the detection; 0 when none does. `frames`, if given,
// receives how many were measured.
double i3db_median_leg_and_trunk_m(const I3dbSequence& sequence, double max_disagreement_px = 60.0,
                                   int* frames = nullptr);

// The scene scaled by `factor` about the camera (every position and size; angles and the
// image stay), e.g. a monocular dataset's arbitrary scale set to another.
void scale_about_camera(double factor, Scene* scene);

// The frames `options` picks from a recording, in frame order.
std::vector<int> i3db_frame_choice(const I3dbSequence& sequence, const I3dbSceneOptions& options);

// The truth scene of one frame: camera (K, the floor's rotation), the floor as the
// layout's bottom (a room box holding everything, 0.5 m margin: i3DB has no wall truth),
// the objects in view with their projected boxes (bbox2d, clipped to the image), the
// person (joints3d, keypoints2d the GT projected, h36m17; actions: walking -> walk,
// sitting -> sit, standing -> stand, reaching -> stand), support (objects and standing
// people on the floor, a sitter on the seat) and a sit interaction for sitters.
Scene i3db_truth_scene(const I3dbSequence& sequence, const I3dbFloor& floor, const std::vector<I3dbObject>& objects,
                       const I3dbFrame& frame, const I3dbSceneOptions& options = {});

}  // namespace holistic
