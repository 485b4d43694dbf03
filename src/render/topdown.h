// topdown.png: the floor plan seen from above, to scale, with a metre grid.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "geometry/types.h"
#include "scene/scene.h"

namespace holistic::render {

// World (x, y) in metres to floor-plan pixels: x to the right, y (the camera's forward)
// up the picture. px_per_m and the origin are whole numbers, so every metre line of the
// grid falls on a pixel column or row exactly.
struct PlanMap {
  int px_per_m = 100;
  cv::Point origin_px;  // the pixel of world (0, 0), the camera's position
  Vec2 to_px(const Vec2& xy_m) const {
    return Vec2(origin_px.x + xy_m.x() * px_per_m, origin_px.y - xy_m.y() * px_per_m);
  }
  Vec2 to_m(const Vec2& px) const {
    return Vec2((px.x() - origin_px.x) / px_per_m, (origin_px.y - px.y()) / px_per_m);
  }
};

struct TopdownOptions {
  const Scene* truth = nullptr;  // --compare: outlines dashed in kTruthColour
  std::string title;             // shown in the header strip, e.g. the scene's file name
  int max_side_px = 1100;        // the plan's longer side is at most this (plus margins)
};

struct TopdownPicture {
  cv::Mat image;  // 8-bit BGR
  PlanMap map;
};

// The plan covers the layout, every object and person (and the truth's, when compared)
// and the camera, with half a metre to spare.
TopdownPicture render_topdown(const Scene& scene, const TopdownOptions& options = {});

}  // namespace holistic::render
