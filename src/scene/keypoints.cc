#include "scene/keypoints.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace holistic {

namespace {

// Where each H36M joint comes from in a layout. `direct` is the layout's index of the
// same joint (-1 when the layout has none); the midpoint joints fall back to pairs.
struct LayoutMap {
  std::string_view name;
  int count;
  std::array<int, kNumJoints> direct;
  int l_hip, r_hip, l_shoulder, r_shoulder;
};

constexpr int kNone = -1;

// Direct counterparts in H36M joint order: pelvis, r_hip, r_knee, r_ankle, l_hip,
// l_knee, l_ankle, spine, thorax, neck, head_top, l_sho, l_elb, l_wri, r_sho, r_elb,
// r_wri. COCO-style layouts have no head_top (nose and ears sit well below it) and no
// neck, so both stay missing rather than being guessed from the face.
// clang-format off
constexpr std::array<LayoutMap, 5> kLayouts = {{
    {"h36m17", 17, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}, 4, 1, 11, 14},
    {"coco17", 17,
     {kNone, 12, 14, 16, 11, 13, 15, kNone, kNone, kNone, kNone, 5, 7, 9, 6, 8, 10},
     11, 12, 5, 6},
    {"openpose18", 18,
     {kNone, 8, 9, 10, 11, 12, 13, kNone, kNone, 1, kNone, 5, 6, 7, 2, 3, 4},
     11, 8, 5, 2},
    {"body25", 25,
     {8, 9, 10, 11, 12, 13, 14, kNone, kNone, 1, kNone, 5, 6, 7, 2, 3, 4},
     12, 9, 5, 2},
    {"mpii16", 16,
     {6, 2, 1, 0, 3, 4, 5, kNone, 7, 8, 9, 13, 14, 15, 12, 11, 10},
     3, 2, 13, 12},
}};
// clang-format on

const LayoutMap& layout_map(KeypointLayout layout) { return kLayouts[static_cast<int>(layout)]; }

}  // namespace

std::optional<KeypointLayout> parse_keypoint_layout(std::string_view name) {
  for (int i = 0; i < static_cast<int>(kLayouts.size()); ++i) {
    if (kLayouts[i].name == name) return static_cast<KeypointLayout>(i);
  }
  return std::nullopt;
}

std::string_view keypoint_layout_name(KeypointLayout layout) { return layout_map(layout).name; }

int keypoint_count(KeypointLayout layout) { return layout_map(layout).count; }

Keypoints2 map_keypoints(KeypointLayout layout, const std::vector<Vec3>& points) {
  const LayoutMap& m = layout_map(layout);
  if (static_cast<int>(points.size()) != m.count) {
    throw std::invalid_argument("map_keypoints: layout " + std::string(m.name) + " has " +
                                std::to_string(m.count) + " points, got " +
                                std::to_string(points.size()));
  }
  Keypoints2 out;
  auto set_direct = [&](int joint, int index) {
    out.uv[joint] = points[index].head<2>();
    out.confidence[joint] = std::clamp(points[index].z(), 0.0, 1.0);
  };
  // A midpoint is only as trustworthy as its weaker end, and is missing when either
  // end is (half a pair would put the joint at one hip).
  auto set_mid = [&](int joint, const Vec2& a, double ca, const Vec2& b, double cb) {
    if (ca > 0.0 && cb > 0.0) {
      out.uv[joint] = 0.5 * (a + b);
      out.confidence[joint] = std::min(ca, cb);
    } else {
      out.uv[joint] = Vec2::Zero();
      out.confidence[joint] = 0.0;
    }
  };
  for (int j = 0; j < kNumJoints; ++j) {
    if (m.direct[j] != kNone) set_direct(j, m.direct[j]);
  }
  auto pt = [&](int i) { return Vec2(points[i].head<2>()); };
  auto sc = [&](int i) { return std::clamp(points[i].z(), 0.0, 1.0); };
  if (m.direct[kPelvis] == kNone) {
    set_mid(kPelvis, pt(m.l_hip), sc(m.l_hip), pt(m.r_hip), sc(m.r_hip));
  }
  if (m.direct[kThorax] == kNone) {
    set_mid(kThorax, pt(m.l_shoulder), sc(m.l_shoulder), pt(m.r_shoulder), sc(m.r_shoulder));
  }
  if (m.direct[kSpine] == kNone) {
    set_mid(kSpine, out.uv[kPelvis], out.confidence[kPelvis], out.uv[kThorax],
            out.confidence[kThorax]);
  }
  return out;
}

}  // namespace holistic
