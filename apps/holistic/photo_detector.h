// The photo stage's 2D detectors: photo/detect.mjs under Node (`make photo-deps` installs
// its npm packages: TensorFlow.js with the WASM backend and the models), run as a child
// process. Objects come back as boxes with COCO class names, people as COCO-17
// keypoints, both in the image's pixels (docs/photo.md). Offline; optional: without the
// packages the commands that need it exit 2 and say how to install them.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "init/adapters.h"

namespace holistic::cli {

// Where detect.mjs is: $HOLISTIC_PHOTO_DIR, else the source tree's photo/ (compiled in),
// else <binary>/../share/holistic/photo.
std::string photo_dir();

// True when Node and the installed packages are there; else false with what to do.
bool photo_detector_available(std::string* why);

struct PhotoDetections {
  nlohmann::json output;  // detect.mjs's JSON, its timings ("ms") removed
  double seconds = 0;     // wall time of the child process
};

// Runs the detectors on `image`. Throws InputError naming the image for an image the
// detector cannot read (its exit code 2) and for a missing installation, and
// std::runtime_error for any other failure of the child (its stderr in the message).
PhotoDetections run_photo_detector(const std::string& image, bool objects, bool people);

// The observations of a photo from its detections: the objects through the Total3D
// detections reader, the people through the COCO results reader (so they obey the same
// checks and min_score), the image's size and K as `holistic import` finds them.
// `import` supplies --K, --fov, --min-score, --keep-structure; `output_dir` as for
// import_observations. meta.detect records the models and counts.
Scene observations_from_detections(const std::string& image, const PhotoDetections& detections,
                                   const ImportOptions& import, const std::string& output_dir,
                                   ImportReport* report);

}  // namespace holistic::cli
