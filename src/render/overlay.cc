#include "render/overlay.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/style.h"
#include "scene/skeleton.h"

namespace holistic::render {
namespace {

constexpr std::array<std::array<int, 2>, 12> kBoxEdges = {{{0, 1}, {1, 2}, {2, 3}, {3, 0},
                                                           {4, 5}, {5, 6}, {6, 7}, {7, 4},
                                                           {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

struct Pens {
  int box, bone, thin;  // px
  double font;
};

Pens pens_for(cv::Size size) {
  // Lines and text grow with the picture so a 4K photo looks like a VGA one.
  const double diag = std::hypot(size.width, size.height);
  const double k = std::max(1.0, diag / 800.0);
  // Bones a pixel wider than box edges: a skeleton inside a chair's wireframe stays visible.
  return {static_cast<int>(std::lround(2 * k)), static_cast<int>(std::lround(3 * k)),
          std::max(1, static_cast<int>(std::lround(k))), 0.45 * k};
}

cv::Point px(const Vec2& p) { return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))); }

void wireframe(cv::Mat& img, const Camera& cam, const YawBox& box, const cv::Scalar& colour, int thickness,
               bool dashed) {
  const auto c = box.corners();
  for (const auto& e : kBoxEdges) {
    Vec2 a, b;
    if (!project_segment(cam, c[e[0]], c[e[1]], &a, &b)) continue;
    if (dashed) draw_dashed_line(img, a, b, colour, thickness, 7.0);
    else draw_line(img, a, b, colour, thickness);
  }
}

void skeleton(cv::Mat& img, const Camera& cam, const Joints3& j, const Rgb& colour, int thickness,
              bool dashed) {
  for (const Bone& bone : skeleton_bones()) {
    Vec2 a, b;
    if (!project_segment(cam, j[bone.parent], j[bone.child], &a, &b)) continue;
    // Left limbs lighter, right limbs darker: a mirrored pose is visible at a glance.
    const Rgb c = bone.side > 0 ? colour.scaled(1.45) : bone.side < 0 ? colour.scaled(0.7) : colour;
    if (dashed) draw_dashed_line(img, a, b, c.bgr(), thickness, 6.0);
    else draw_line(img, a, b, c.bgr(), thickness);
  }
  if (dashed) return;
  for (int k = 0; k < kNumJoints; ++k) {
    Vec2 p;
    if (!cam.project(j[k], &p)) continue;
    cv::circle(img, px(p), thickness + 1, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
    cv::circle(img, px(p), thickness + 1, colour.scaled(0.5).bgr(), 1, cv::LINE_AA);
  }
}

void floor_grid(cv::Mat& img, const Camera& cam, const YawBox& room, int thickness) {
  const Rect2 r = bounding_rect(room.footprint());
  const double z = room.bottom_z();
  const cv::Scalar colour(95, 95, 95);
  for (double x = std::ceil(r.x1); x <= r.x2; x += 1.0) {
    Vec2 a, b;
    if (project_segment(cam, Vec3(x, r.y1, z), Vec3(x, r.y2, z), &a, &b)) draw_line(img, a, b, colour, thickness);
  }
  for (double y = std::ceil(r.y1); y <= r.y2; y += 1.0) {
    Vec2 a, b;
    if (project_segment(cam, Vec3(r.x1, y, z), Vec3(r.x2, y, z), &a, &b)) draw_line(img, a, b, colour, thickness);
  }
}

}  // namespace

std::vector<LeftOutBox> left_out_boxes(const Scene& scene) {
  std::vector<LeftOutBox> out;
  const nlohmann::json& meta = scene.meta;
  if (!meta.is_object() || !meta.contains("detect") || !meta["detect"].is_object()) return out;
  const nlohmann::json& d = meta["detect"];
  if (!d.contains("left_out_boxes") || !d["left_out_boxes"].is_array()) return out;
  for (const nlohmann::json& e : d["left_out_boxes"]) {
    if (!e.is_object() || !e.contains("class") || !e["class"].is_string() || !e.contains("bbox")) continue;
    const nlohmann::json& b = e["bbox"];
    if (!b.is_array() || b.size() != 4) continue;
    double v[4];
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      ok = ok && b[k].is_number() && std::isfinite(b[k].get<double>());
      v[k] = ok ? b[k].get<double>() : 0.0;
    }
    if (!ok || !(v[0] <= v[2] && v[1] <= v[3])) continue;
    out.push_back({e["class"].get<std::string>(), Rect2{v[0], v[1], v[2], v[3]}});
  }
  return out;
}

cv::Size overlay_size(const Scene& scene) {
  if (scene.image && scene.image->width > 0 && scene.image->height > 0)
    return cv::Size(scene.image->width, scene.image->height);
  const int w = static_cast<int>(std::lround(2 * scene.camera.K(0, 2)));
  const int h = static_cast<int>(std::lround(2 * scene.camera.K(1, 2)));
  // A K without a sensible principal point still gets a picture.
  return cv::Size(std::clamp(w, 16, 8192), std::clamp(h, 16, 8192));
}

cv::Mat neutral_canvas(cv::Size size) { return cv::Mat(size, CV_8UC3, cv::Scalar(58, 54, 50)); }

bool project_segment(const Camera& camera, const Vec3& a_world, const Vec3& b_world, Vec2* a_px,
                     Vec2* b_px, double near_m) {
  Vec3 a = camera.to_cam(a_world), b = camera.to_cam(b_world);
  if (a.z() < near_m && b.z() < near_m) return false;
  if (a.z() < near_m) a = a + (near_m - a.z()) / (b.z() - a.z()) * (b - a);
  else if (b.z() < near_m) b = b + (near_m - b.z()) / (a.z() - b.z()) * (a - b);
  *a_px = camera.project_cam(a);
  *b_px = camera.project_cam(b);
  return true;
}

cv::Mat render_overlay(const Scene& scene, const cv::Mat& background, const OverlayOptions& opt) {
  const cv::Size size = overlay_size(scene);
  cv::Mat img;
  const bool blank = background.empty();
  if (blank) img = neutral_canvas(size);
  else if (background.size() != size) cv::resize(background, img, size, 0, 0, cv::INTER_AREA);
  else img = background.clone();
  if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);

  const Camera& cam = scene.camera;
  const Pens pen = pens_for(size);

  // The room and, on a blank canvas, the floor grid: context, drawn first and faint.
  if (opt.layout && scene.layout) {
    cv::Mat layer = img.clone();
    if (blank) floor_grid(layer, cam, *scene.layout, 1);
    wireframe(layer, cam, *scene.layout, cv::Scalar(235, 235, 235), pen.thin, false);
    blend_over(img, layer, 0.55);
  }

  // What the detectors saw, faintly, to compare with the 3D estimate drawn over it.
  if (opt.observations) {
    cv::Mat layer = img.clone();
    for (const SceneObject& o : scene.objects) {
      if (!o.bbox2d) continue;
      const Rect2& r = *o.bbox2d;
      draw_line(layer, {r.x1, r.y1}, {r.x2, r.y1}, category_colour(o.category).bgr(), pen.thin);
      draw_line(layer, {r.x2, r.y1}, {r.x2, r.y2}, category_colour(o.category).bgr(), pen.thin);
      draw_line(layer, {r.x2, r.y2}, {r.x1, r.y2}, category_colour(o.category).bgr(), pen.thin);
      draw_line(layer, {r.x1, r.y2}, {r.x1, r.y1}, category_colour(o.category).bgr(), pen.thin);
    }
    // The photo detectors' boxes of classes the category table lacks (meta.detect),
    // dashed grey: what was seen and not used.
    for (const LeftOutBox& b : left_out_boxes(scene)) {
      const Rect2& r = b.box;
      const cv::Scalar grey = kLeftOutColour.bgr();
      draw_dashed_line(layer, {r.x1, r.y1}, {r.x2, r.y1}, grey, pen.thin);
      draw_dashed_line(layer, {r.x2, r.y1}, {r.x2, r.y2}, grey, pen.thin);
      draw_dashed_line(layer, {r.x2, r.y2}, {r.x1, r.y2}, grey, pen.thin);
      draw_dashed_line(layer, {r.x1, r.y2}, {r.x1, r.y1}, grey, pen.thin);
    }
    for (size_t i = 0; i < scene.humans.size(); ++i) {
      const Keypoints2& k = scene.humans[i].keypoints;
      const cv::Scalar c = human_colour(static_cast<int>(i)).scaled(1.3).bgr();
      for (const Bone& b : skeleton_bones())
        if (k.confidence[b.parent] > 0 && k.confidence[b.child] > 0)
          draw_line(layer, k.uv[b.parent], k.uv[b.child], c, 1);
      for (int j = 0; j < kNumJoints; ++j)
        if (k.confidence[j] > 0) cv::circle(layer, px(k.uv[j]), pen.thin + 2, c, 1, cv::LINE_AA);
    }
    blend_over(img, layer, 0.5);
  }

  if (opt.truth) {
    const Scene& t = *opt.truth;
    for (const SceneObject& o : t.objects)
      if (o.box3d) wireframe(img, cam, *o.box3d, kTruthColour.bgr(), pen.thin, true);
    for (const SceneHuman& h : t.humans)
      if (h.pose) skeleton(img, cam, h.pose->joints_in_world(), kTruthColour, pen.thin, true);
  }

  // Objects far to near, so nearer wireframes are drawn over farther ones; each with a
  // light fill of its projected outline so the volume reads as a solid.
  std::vector<int> order;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].box3d) order.push_back(static_cast<int>(i));
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return cam.to_cam(scene.objects[a].box3d->center).z() > cam.to_cam(scene.objects[b].box3d->center).z();
  });
  struct Caption {
    std::string text;
    cv::Point at;
    Rgb colour;
  };
  std::vector<Caption> captions;
  for (int i : order) {
    const SceneObject& o = scene.objects[i];
    const Rgb colour = category_colour(o.category);
    ConvexPolygon hull;
    projected_hull(*o.box3d, cam, &hull);
    if (!hull.empty()) {
      std::vector<cv::Point> pts;
      for (int k = 0; k < hull.n; ++k) {
        // Clamped: a hull cut at the near plane can reach far outside the picture.
        const Vec2 p = hull.v[k].cwiseMax(Vec2(-1e5, -1e5)).cwiseMin(Vec2(1e5, 1e5));
        pts.push_back(px(p));
      }
      fill_translucent(img, pts, colour.bgr(), 0.18);
    }
    wireframe(img, cam, *o.box3d, colour.bgr(), pen.box, false);
    if (!hull.empty()) {
      const Rect2 r = bounding_rect(hull);
      captions.push_back({object_caption(o), cv::Point(static_cast<int>(r.x1), static_cast<int>(r.y1) - 18), colour});
    }
  }
  if (opt.observations)
    for (const LeftOutBox& b : left_out_boxes(scene))
      captions.push_back({b.label + " (left out)", cv::Point(static_cast<int>(b.box.x1), static_cast<int>(b.box.y1) - 18),
                          kLeftOutColour});
  for (const SceneObject& o : scene.objects)
    if (!o.box3d && o.bbox2d)
      captions.push_back({object_caption(o) + " (2D only)",
                          cv::Point(static_cast<int>(o.bbox2d->x1), static_cast<int>(o.bbox2d->y1) - 18),
                          category_colour(o.category).scaled(0.8)});

  for (size_t i = 0; i < scene.humans.size(); ++i) {
    const SceneHuman& h = scene.humans[i];
    if (!h.pose) continue;
    const Joints3 j = h.pose->joints_in_world();
    skeleton(img, cam, j, human_colour(static_cast<int>(i)), pen.bone, false);
    Vec2 head;
    if (cam.project(j[kHeadTop], &head)) {
      const std::string acts = likely_actions(h);
      captions.push_back({h.id + (acts.empty() ? "" : ": " + acts),
                          cv::Point(static_cast<int>(head.x()) - 20, static_cast<int>(head.y()) - 26),
                          human_colour(static_cast<int>(i))});
    }
  }

  // Interactions: a dashed line from the person's hips or hand to the object's centre.
  for (const HoiRelation& e : scene.hoi) {
    const int hi = scene.find_human(e.human), oi = scene.find_object(e.object);
    if (hi < 0 || oi < 0 || !scene.humans[hi].pose || !scene.objects[oi].box3d) continue;
    const Vec3 target = scene.objects[oi].box3d->center;
    Vec2 a, b;
    if (!project_segment(cam, interaction_anchor(scene.humans[hi], e.action, target), target, &a, &b)) continue;
    draw_dashed_line(img, a, b, kInteractionColour.bgr(), pen.thin + 1, 6.0);
    cv::circle(img, px(b), pen.thin + 2, kInteractionColour.bgr(), cv::FILLED, cv::LINE_AA);
    captions.push_back({e.action, px(0.5 * (a + b)), kInteractionColour});
  }

  // Captions last, so no line crosses a label, and moved off each other.
  std::vector<cv::Rect> taken;
  for (const Caption& c : captions) draw_label(img, c.text, c.at, c.colour, &taken, pen.font);

  if (opt.truth) {
    const int y = img.rows - 10;
    draw_label(img, "estimate: solid", cv::Point(8, y - 40), Rgb{230, 230, 230}, &taken, pen.font);
    draw_label(img, "truth: dashed", cv::Point(8, y - 18), kTruthColour, &taken, pen.font);
  }
  return img;
}

}  // namespace holistic::render
