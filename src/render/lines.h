// lines.png: the straight lines init took the camera from (init/manhattan.h), over the
// input photo: red along gravity, green and blue along the room's two horizontal axes,
// grey the segments no direction claimed; the horizon of the scene's camera dashed in
// yellow. Pixels of the photo (the scene format's image frame).
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "init/manhattan.h"
#include "scene/scene.h"

namespace holistic::render {

// The photo's straight segments (OpenCV's LSD on its grey levels; 8-bit BGR, BGRA or
// grey), pixels. The one detector of the tool: init's camera cue (through the image
// module) and this picture both use it, so lines.png shows the segments init used.
std::vector<LineSegment> detect_line_segments(const cv::Mat& photo);

// The picture, or nothing when the scene's init found no frame in the lines
// (meta.init.camera.lines) or the photo is missing or not the document's image size.
// The segments are detected again (OpenCV's LSD) and assigned by the Manhattan frame
// with the default options, the same as init with defaults: deterministic.
std::optional<cv::Mat> render_lines(const Scene& scene, const cv::Mat& photo);

}  // namespace holistic::render
