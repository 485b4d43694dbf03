// 2D keypoint layouts of the scene format and their mapping onto the 17 H36M joints.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "geometry/types.h"
#include "scene/skeleton.h"

namespace holistic {

enum class KeypointLayout { kH36m17, kCoco17, kOpenpose18, kBody25, kMpii16 };

// "h36m17", "coco17", "openpose18", "body25", "mpii16"; nullopt for anything else.
std::optional<KeypointLayout> parse_keypoint_layout(std::string_view name);
std::string_view keypoint_layout_name(KeypointLayout layout);
// Number of points the layout has (17, 17, 18, 25, 16).
int keypoint_count(KeypointLayout layout);

// Observed 2D keypoints in pixels; confidence 0 marks a missing point.
struct Keypoints2 {
  std::array<Vec2, kNumJoints> uv = [] {
    std::array<Vec2, kNumJoints> a;
    a.fill(Vec2::Zero());
    return a;
  }();
  std::array<double, kNumJoints> confidence{};  // 0 = missing
};

// Maps points ([u, v, score] in `layout` order) onto the H36M joints. Joints with a
// direct counterpart take its point and score. Joints that are midpoints in H36M
// (pelvis = mid-hips, thorax = mid-shoulders, spine = between them, neck) are averaged
// when both sources are present, with the lower score. A joint with no reliable
// counterpart in the layout (head_top in COCO-style layouts) is left missing.
Keypoints2 map_keypoints(KeypointLayout layout, const std::vector<Vec3>& points);

}  // namespace holistic
