// overlay.png: the 3D parse graph projected onto the input image (pixels, the scene
// format's image frame: (0,0) at the top-left corner, u right, v down).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "scene/scene.h"

namespace holistic::render {

// The size of the picture: the document's image width x height, or, when it has none,
// twice the principal point (cx, cy) of K.
cv::Size overlay_size(const Scene& scene);

// The canvas drawn on when there is no input image: a dark neutral grey, so every
// category colour stands out and nothing is mistaken for a photo.
cv::Mat neutral_canvas(cv::Size size);

// Clips the world segment a..b to its part in front of the plane z_cam = near_m and
// projects that part to pixels. False when the whole segment is behind the plane. A
// segment crossing the plane ends where it meets it, never at the mirrored pixels the
// division by a negative depth would give.
bool project_segment(const Camera& camera, const Vec3& a_world, const Vec3& b_world, Vec2* a_px,
                     Vec2* b_px, double near_m = Camera::kNearM);

// A photo detector's box of a class the category table has no category for, as
// `holistic detect` records it in meta.detect.left_out_boxes (docs/scene-format.md).
struct LeftOutBox {
  std::string label;
  Rect2 box;  // pixels
};
// Those of `scene`; entries that are not {"class": string, "bbox": [x1, y1, x2, y2]} with
// finite, ordered corners are skipped.
std::vector<LeftOutBox> left_out_boxes(const Scene& scene);

struct OverlayOptions {
  const Scene* truth = nullptr;   // --compare: drawn dashed in kTruthColour
  bool observations = true;       // the detected 2D boxes and keypoints, faintly
  bool layout = true;             // the room's edges (and, on a blank canvas, a floor grid)
};

// Draws the scene over `background` (8-bit BGR; resized to overlay_size when its size
// differs). An empty background gives neutral_canvas. Objects without a box3d and people
// without joints3d show only their observations.
cv::Mat render_overlay(const Scene& scene, const cv::Mat& background, const OverlayOptions& options = {});

}  // namespace holistic::render
