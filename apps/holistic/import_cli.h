// The adapter options shared by `holistic import` and `holistic run` (init/adapters.h).
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "init/adapters.h"
#include "photo_detector.h"
#include "scene/io.h"

namespace holistic::cli {

struct ImportArgs {
  ImportOptions options;
  std::string size;  // "WxH"
  long long coco_image_id = -1;
  // The image's straight lines as a camera cue (init/manhattan.h): "auto" (when the
  // observations' image file is there), "on" (it must be) or "off".
  std::string lines = "auto";
};

inline void add_import_options(CLI::App& app, const std::shared_ptr<ImportArgs>& a) {
  ImportOptions& o = a->options;
  app.add_option("--total3d", o.total3d_dir, "Total3D-style folder: img.jpg, cam_K.txt, detections.json");
  app.add_option("--detections", o.detections_json, "Total3D-style detections.json on its own");
  app.add_option("--openpose", o.openpose_json, "OpenPose JSON (pose_keypoints_2d, COCO-18 or BODY_25)");
  app.add_option("--coco", o.coco_json, "COCO results or annotation JSON (boxes; people with keypoints)");
  app.add_option("--coco-image-id", a->coco_image_id, "Which image of a multi-image COCO file");
  app.add_option("--sunrgbd-calib", o.sunrgbd_calib, "SUN RGB-D calib file (Rtilt and K, column-major)");
  app.add_option("--sunrgbd-label", o.sunrgbd_label, "SUN RGB-D votenet-style label file (2D boxes are used)");
  app.add_flag("--sunrgbd-rotation", o.sunrgbd_rotation, "Keep the calib's Rtilt as the camera rotation");
  app.add_option("--image", o.image, "Image file: its size (JPEG, PNG) and image.path");
  app.add_option("--size", a->size, "Image size WxH when there is no image file");
  app.add_option("--K", o.intrinsics_file, "Intrinsics: a 3x3 matrix as text (cam_K.txt format)");
  app.add_option("--fov", o.default_fov_deg,
                 "Field of view (degrees, longer side) assumed when no K is given (default 60)");
  app.add_option("--min-score", o.min_score, "Drop detections below this score (default 0.3)");
  app.add_option("--lines", a->lines,
                 "The image's straight lines as a camera cue (pitch, roll, the room's yaw): auto (default: "
                 "when the image file is there), on (the image must be readable) or off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_flag("--keep-structure", o.keep_structure,
               "Keep detections labelled void, otherstructure, wall, floor or ceiling as objects of unknown "
               "category (by default they are left out: they are room structure or unlabelled, not objects)");
}

// Completes the options after parsing; false with a reason on bad values.
inline bool finish_import_args(ImportArgs* a, std::string* error) {
  if (a->coco_image_id >= 0) a->options.coco_image_id = a->coco_image_id;
  if (!a->size.empty()) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(a->size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w <= 0 ||
        h <= 0) {
      *error = "--size: expected WxH with positive whole numbers, e.g. 640x480, got \"" + a->size + "\"";
      return false;
    }
    a->options.width = w;
    a->options.height = h;
  }
  return true;
}

inline bool any_import_source(const ImportOptions& o) {
  return !o.total3d_dir.empty() || !o.detections_json.empty() || !o.openpose_json.empty() ||
         !o.coco_json.empty() || !o.sunrgbd_label.empty();
}

inline std::string folder_of(const std::string& path) {
  const std::filesystem::path p = std::filesystem::path(path).parent_path();
  return p.empty() ? "." : p.string();
}

// The observations of `input` for init and run: a scene document as it is, or an
// adapter's file or folder (by its kind) merged with the import sources in `a`.
// image.path is made relative to the folder of `output`. Throws InputError.
inline Scene load_observations(const std::string& input, ImportArgs* a, const std::string& output,
                               ImportReport* report) {
  namespace fs = std::filesystem;
  std::string why;
  if (!finish_import_args(a, &why)) throw InputError("options", "", why);
  std::error_code exists_ec;
  if (!fs::exists(input, exists_ec)) throw InputError(input, "", "no such file or folder");
  ImportOptions& o = a->options;
  const InputKind kind = detect_input_kind(input);
  std::error_code ec;
  auto sibling = [&](const fs::path& p) { return fs::exists(p, ec) ? p.string() : std::string(); };
  if (kind == InputKind::kScene) {
    if (any_import_source(o))
      throw InputError(input, "", "a scene document takes no further import sources; run `holistic import` first");
    Scene s = read_scene_file(input);
    if (s.image && !s.image->path.empty() && fs::path(s.image->path).is_relative()) {
      const fs::path image = fs::absolute(fs::path(input).parent_path() / s.image->path, ec);
      s.image->path = fs::proximate(image, fs::absolute(folder_of(output), ec), ec).generic_string();
    }
    return s;
  }
  const fs::path in(input);
  if (kind == InputKind::kImage) {
    // A photo alone: its objects and people from the photo detectors.
    if (any_import_source(o))
      throw InputError(input, "", "a photo takes no further import sources: its detections come from the photo "
                                  "detectors (or import them with `holistic import --image` and run the document)");
    return observations_from_detections(input, run_photo_detector(input, true, true), o, folder_of(output), report);
  }
  switch (kind) {
    case InputKind::kTotal3dFolder: o.total3d_dir = input; break;
    case InputKind::kTotal3dDetections:
      o.detections_json = input;
      if (o.intrinsics_file.empty()) o.intrinsics_file = sibling(in.parent_path() / "cam_K.txt");
      if (o.image.empty()) o.image = sibling(in.parent_path() / "img.jpg");
      break;
    case InputKind::kOpenpose: o.openpose_json = input; break;
    case InputKind::kCoco: o.coco_json = input; break;
    case InputKind::kSunrgbdLabel:
      // votenet's layout: label/N.txt beside calib/N.txt and image/N.jpg.
      o.sunrgbd_label = input;
      if (o.sunrgbd_calib.empty()) o.sunrgbd_calib = sibling(in.parent_path().parent_path() / "calib" / in.filename());
      if (o.image.empty())
        o.image = sibling(in.parent_path().parent_path() / "image" / (in.stem().string() + ".jpg"));
      if (o.sunrgbd_calib.empty())
        throw InputError(input, "", "a SUN RGB-D label needs its calib file (--sunrgbd-calib; looked in ../calib/)");
      break;
    default:
      throw InputError(input, "", "not a scene document, Total3D folder or detections, OpenPose, COCO or SUN RGB-D "
                                  "label file, or a photo (.jpg, .jpeg, .png)");
  }
  return import_observations(o, folder_of(output), report);
}

}  // namespace holistic::cli
