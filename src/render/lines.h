// lines.png: the straight lines init took the camera from (init/manhattan.h), over the
// input photo: red along gravity, green and blue along the room's two horizontal axes,
// grey the segments no direction claimed; the horizon of the scene's camera dashed in
// yellow. Pixels of the photo (the scene format's image frame).
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "scene/scene.h"

namespace holistic::render {

// The picture, or nothing when the scene's init found no frame in the lines
// (meta.init.camera.lines) or the photo is missing or not the document's image size.
// The segments are detected again (OpenCV's LSD) and assigned by the Manhattan frame
// with the default options, the same as init with defaults: deterministic.
std::optional<cv::Mat> render_lines(const Scene& scene, const cv::Mat& photo);

}  // namespace holistic::render
