// Adapters: the files people have, turned into a scene document of 2D observations
// (`holistic import`, and `holistic run` on such an input).
//
//   Total3D-style folder  img.jpg, cam_K.txt (3x3), detections.json
//                         ([{"bbox": [x1, y1, x2, y2], "class": "chair"}, ...])
//   OpenPose JSON         {"people": [{"pose_keypoints_2d": [x, y, c, ...]}]}, 18 points
//                         (COCO-18, layout openpose18) or 25 (BODY_25, layout body25)
//   COCO JSON             results ([{"image_id", "category_id", "bbox": [x, y, w, h],
//                         "score", "keypoints"?}]) or a ground-truth file ({"images",
//                         "annotations", "categories"}); people with keypoints become
//                         humans (coco17), other categories objects
//   SUN RGB-D (votenet)   calib (line 1: Rtilt, line 2: K, both 9 numbers column-major)
//                         and label (class, 2D box x y w h, centre, half sizes, heading)
//
// Sources merge into one scene: K from cam_K.txt, a K file or the SUN RGB-D calib, else
// the default below (with a warning); the image size from the image file (JPEG and PNG
// headers; other formats through set_image_size_fallback), the COCO image record or
// width/height. Category names map onto the category table (NYU-37, SUN RGB-D and COCO
// names are aliases there); unknown names keep their own label with the generic prior
// and a warning. Ids are o1, o2, ... and h1, h2, ... in reading order. Problems throw
// InputError naming the file, the JSON path (or line) and the reason.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "scene/io.h"
#include "scene/scene.h"

namespace holistic {

// The default horizontal field of view for a missing K: 60 degrees across the longer
// image side (f = max(w, h) / (2 tan 30 deg) = 0.866 max(w, h)), principal point at the
// image centre. Between SUN RGB-D's Kinect (about 62 degrees) and phone cameras (65-70).
constexpr double kDefaultFovDeg = 60.0;
Mat3 default_intrinsics(int width, int height, double fov_deg = kDefaultFovDeg);

struct ImportOptions {
  std::string total3d_dir;       // folder with img.jpg, cam_K.txt, detections.json
  std::string detections_json;   // a Total3D-style detections list on its own
  std::string openpose_json;
  std::string coco_json;
  std::optional<long long> coco_image_id;  // which image of a multi-image COCO file
  double min_score = 0.3;        // detections (COCO, OpenPose people) below this are dropped
  // Detections labelled as room structure or as nothing (NYU's and SUN RGB-D's void,
  // otherstructure, wall, floor, ceiling) are not objects: left out, with a warning, unless
  // this is set (then kept with the generic prior).
  bool keep_structure = false;
  std::string sunrgbd_calib, sunrgbd_label;
  bool sunrgbd_rotation = false; // keep the calib's Rtilt as the camera rotation
  std::string image;             // image file: its size (and image.path)
  int width = 0, height = 0;     // image size when there is no image file
  std::string intrinsics_file;   // 3x3 K as text (cam_K.txt format)
  double default_fov_deg = kDefaultFovDeg;

  bool validate(std::string* error) const;
};

struct ImportReport {
  std::vector<std::string> sources;   // what was read, one line each
  std::vector<std::string> warnings;
};

// The merged observations. `output_dir` is where the document will be written, so that
// image.path can be relative to it (empty: the current folder).
Scene import_observations(const ImportOptions& options, const std::string& output_dir,
                          ImportReport* report);

// The SUN RGB-D label's 3D boxes and the calib's rotation as a ground-truth scene (world
// turned about z so that the camera's heading is +y exactly, as the scene format asks;
// the turn is reported in meta.sunrgbd_yaw_rad). Objects in label order, ids as above.
Scene import_sunrgbd_truth(const std::string& calib_path, const std::string& label_path,
                           const ImportOptions& options);

// What a path given to `holistic run` is.
// kImage: a photo alone (.jpg, .jpeg, .png), for the photo detectors (docs/photo.md).
enum class InputKind { kScene, kTotal3dFolder, kTotal3dDetections, kOpenpose, kCoco, kSunrgbdLabel, kImage, kUnknown };
InputKind detect_input_kind(const std::string& path);
const char* input_kind_name(InputKind kind);

// Image size from a JPEG or PNG header (other formats through the fallback below, when
// one is set); false with a reason when it cannot be read.
bool read_image_size(const std::string& path, int* width, int* height, std::string* error);
// Reads the size of the other formats. The library links no image codec (so a tool that
// never reads pictures loads none); the holistic tool sets its image module here.
using ImageSizeReader = bool (*)(const std::string& path, int* width, int* height);
void set_image_size_fallback(ImageSizeReader reader);

// A 3x3 matrix written as 9 numbers (rows, whitespace or commas); throws InputError.
Mat3 read_matrix_text(const std::string& path);
// The same from text already read; `file` names the source in messages.
Mat3 parse_matrix_text(std::string text, const std::string& file);

// Object label for a detector's class name: the category's own name when the table
// knows it (e.g. "couch" -> "sofa"), else the name lower-cased with spaces as '_'.
std::string canonical_label(const std::string& name, bool* known);
// True for a canonical label (canonical_label's spelling) that names room structure or no
// object at all: void, otherstructure, wall, floor, ceiling, unlabelled.
bool is_structure_label(const std::string& label);

}  // namespace holistic
