#include "eval/metrics.h"

#include <algorithm>
#include <cstdio>

#include "energy/human_volume.h"
#include "geometry/camera.h"
#include "scene/categories.h"

namespace holistic {
namespace {

constexpr double kDeg = 180.0 / M_PI;

Rect2 image_frame(const Scene& pred, const Scene& truth) {
  const ImageInfo* im = truth.image ? &*truth.image : pred.image ? &*pred.image : nullptr;
  return im ? Rect2{0, 0, double(im->width), double(im->height)} : Rect2{0, 0, 1e9, 1e9};
}

Rect2 clip(const Rect2& r, const Rect2& f) {
  return {std::max(r.x1, f.x1), std::max(r.y1, f.y1), std::min(r.x2, f.x2), std::min(r.y2, f.y2)};
}

// The bounding rectangle of the box's projection clipped to the image (invalid when the
// box is behind the camera or out of the image).
Rect2 projected_rect(const YawBox& box, const Camera& camera, const Rect2& frame) {
  ConvexPolygon hull;
  projected_hull(box, camera, &hull);
  if (hull.empty()) return {};
  return clip(bounding_rect(hull), frame);
}

bool in_frame(const Vec2& p, const Rect2& f) { return p.x() >= f.x1 && p.y() >= f.y1 && p.x() < f.x2 && p.y() < f.y2; }

}  // namespace

void EvalSums::merge(const EvalSums& o) {
  scenes += o.scenes;
  for (auto [a, b] : {std::pair{&iou2d, &o.iou2d}, {&iou3d, &o.iou3d}, {&depth_m, &o.depth_m},
                      {&pose3d_m, &o.pose3d_m}, {&pose2d_px, &o.pose2d_px}, {&miss, &o.miss},
                      {&violation_m, &o.violation_m}, {&collision_m3, &o.collision_m3},
                      {&layout_iou, &o.layout_iou}, {&pitch_err_deg, &o.pitch_err_deg},
                      {&roll_err_deg, &o.roll_err_deg},
                      {&camera_height_bias_m, &o.camera_height_bias_m},
                      {&camera_height_err_m, &o.camera_height_err_m}, {&depth_bias_m, &o.depth_bias_m},
                      {&root_err_m, &o.root_err_m}, {&root_depth_bias_m, &o.root_depth_bias_m},
                      {&top_down_iou2d, &o.top_down_iou2d}, {&top_down_iou3d, &o.top_down_iou3d},
                      {&top_down_depth_m, &o.top_down_depth_m}})
    a->merge(*b);
  for (int t = 0; t < kNumInteractions; ++t) {
    type_iou3d[t].merge(o.type_iou3d[t]);
    type_pose3d_m[t].merge(o.type_pose3d_m[t]);
    type_miss[t].merge(o.type_miss[t]);
  }
  matched_id += o.matched_id;
  matched_iou += o.matched_iou;
  matched_distance += o.matched_distance;
  truth_objects += o.truth_objects;
  pred_objects += o.pred_objects;
  truth_humans += o.truth_humans;
  matched_humans += o.matched_humans;
}

EvalSums evaluate_scene(const Scene& pred, const Scene& truth, const EvalOptions& options) {
  const CategoryTable& cats = CategoryTable::builtin();
  const SceneMatching m = match_scenes(pred, truth, options);
  const Rect2 frame = image_frame(pred, truth);
  EvalSums s;
  s.scenes = 1;
  s.truth_objects = static_cast<long>(truth.objects.size());
  s.pred_objects = static_cast<long>(pred.objects.size());
  s.truth_humans = static_cast<long>(truth.humans.size());

  // Objects.
  std::vector<double> object_iou(truth.objects.size(), NAN);
  for (size_t i = 0; i < truth.objects.size(); ++i) {
    const int j = m.object_of_truth[i];
    if (j < 0) continue;
    s.matched_id += m.object_kind[i] == MatchKind::kId;
    s.matched_iou += m.object_kind[i] == MatchKind::kIou;
    s.matched_distance += m.object_kind[i] == MatchKind::kDistance;
    const auto& t = truth.objects[i].box3d;
    const auto& p = pred.objects[j].box3d;
    if (!t || !p) continue;
    const bool top_down = pred.objects[j].source == "top_down";
    object_iou[i] = iou3d(*p, *t);
    const double depth = std::abs(p->center.norm() - t->center.norm());
    s.iou3d.add(object_iou[i]);
    s.depth_m.add(depth);
    s.depth_bias_m.add(p->center.norm() - t->center.norm());
    if (top_down) {
      s.top_down_iou3d.add(object_iou[i]);
      s.top_down_depth_m.add(depth);
    }
    const Rect2 truth_box = truth.objects[i].bbox2d ? *truth.objects[i].bbox2d
                                                     : projected_rect(*t, truth.camera, frame);
    if (!truth_box.valid()) continue;
    const double iou = rect_iou(projected_rect(*p, pred.camera, frame), truth_box);
    s.iou2d.add(iou);
    if (top_down) s.top_down_iou2d.add(iou);
  }

  // People.
  std::vector<double> human_err(truth.humans.size(), NAN);
  for (size_t i = 0; i < truth.humans.size(); ++i) {
    const int j = m.human_of_truth[i];
    if (j < 0 || !truth.humans[i].pose || !pred.humans[j].pose) continue;
    ++s.matched_humans;
    const Joints3 jt = truth.humans[i].pose->joints_in_world(), jp = pred.humans[j].pose->joints_in_world();
    double d3 = 0, d2 = 0;
    int n2 = 0;
    for (int k = 0; k < kNumJoints; ++k) {
      d3 += (jt[k] - jp[k]).norm();
      Vec2 ut, up;
      if (truth.camera.project(jt[k], &ut) && in_frame(ut, frame) && pred.camera.project(jp[k], &up)) {
        d2 += (ut - up).norm();
        ++n2;
      }
    }
    human_err[i] = d3 / kNumJoints;
    s.root_err_m.add((jp[kPelvis] - jt[kPelvis]).norm());
    s.root_depth_bias_m.add(jp[kPelvis].norm() - jt[kPelvis].norm());
    s.pose3d_m.add(human_err[i]);
    if (n2 > 0) s.pose2d_px.add(d2 / n2);
  }

  // Interactions of the truth, per type.
  for (const HoiRelation& r : truth.hoi) {
    const auto a = parse_action(r.action);
    const int o = truth.find_object(r.object), h = truth.find_human(r.human);
    if (!a || !is_interaction(*a) || o < 0 || h < 0) continue;
    const bool found = m.object_of_truth[o] >= 0;
    s.miss.add(found ? 0.0 : 1.0);
    s.type_miss[*a].add(found ? 0.0 : 1.0);
    if (found && !std::isnan(object_iou[o])) s.type_iou3d[*a].add(object_iou[o]);
    if (!std::isnan(human_err[h])) s.type_pose3d_m[*a].add(human_err[h]);
  }

  // Physics, on the truth's support edges carried over to the prediction.
  for (const SupportRelation& r : truth.support) {
    const int c = truth.find_object(r.child);
    if (c < 0 || m.object_of_truth[c] < 0 || r.parent == "wall") continue;
    const auto& child = pred.objects[m.object_of_truth[c]].box3d;
    if (!child) continue;
    if (r.parent == "floor") {
      if (pred.layout) s.violation_m.add(std::abs(child->bottom_z() - pred.layout->bottom_z()));
      continue;
    }
    const int p = truth.find_object(r.parent);
    if (p < 0 || m.object_of_truth[p] < 0) continue;
    const auto& parent = pred.objects[m.object_of_truth[p]].box3d;
    if (parent) s.violation_m.add(std::abs(child->bottom_z() - parent->top_z()));
  }
  // Interacting pairs of the truth, in prediction indices, are exempt from collision.
  std::vector<std::pair<int, int>> exempt;  // (pred human, pred object)
  for (const HoiRelation& r : truth.hoi) {
    const int o = truth.find_object(r.object), h = truth.find_human(r.human);
    if (o >= 0 && h >= 0 && m.object_of_truth[o] >= 0 && m.human_of_truth[h] >= 0)
      exempt.emplace_back(m.human_of_truth[h], m.object_of_truth[o]);
  }
  for (const HoiRelation& r : pred.hoi) exempt.emplace_back(pred.find_human(r.human), pred.find_object(r.object));
  double volume = 0;
  auto container = [&](const SceneObject& o) { return cats[o.category >= 0 ? o.category : cats.find(o.label)].container; };
  for (size_t a = 0; a < pred.objects.size(); ++a) {
    if (!pred.objects[a].box3d || container(pred.objects[a])) continue;
    for (size_t b = a + 1; b < pred.objects.size(); ++b)
      if (pred.objects[b].box3d && !container(pred.objects[b]))
        volume += intersection_volume(*pred.objects[a].box3d, *pred.objects[b].box3d);
  }
  for (size_t h = 0; h < pred.humans.size(); ++h) {
    if (!pred.humans[h].pose) continue;
    const HumanGeometry g = HumanGeometry::from_pose(*pred.humans[h].pose);
    for (size_t o = 0; o < pred.objects.size(); ++o) {
      if (!pred.objects[o].box3d) continue;
      if (std::find(exempt.begin(), exempt.end(), std::pair<int, int>(int(h), int(o))) != exempt.end()) continue;
      for (const YawBox& part : g.parts) volume += intersection_volume(part, *pred.objects[o].box3d);
    }
  }
  s.collision_m3.add(volume);

  if (pred.layout && truth.layout) {
    s.layout_iou.add(iou3d(*pred.layout, *truth.layout));
    // The floor is z = -(camera height).
    const double bias = truth.layout->bottom_z() - pred.layout->bottom_z();
    s.camera_height_bias_m.add(bias);
    s.camera_height_err_m.add(std::abs(bias));
  }
  if (pred.has_rotation && truth.has_rotation) {
    double pp, pr, tp, tr;
    pitch_roll_from_cam_from_world(pred.camera.cam_from_world, &pp, &pr);
    pitch_roll_from_cam_from_world(truth.camera.cam_from_world, &tp, &tr);
    s.pitch_err_deg.add(std::abs(pp - tp) * kDeg);
    s.roll_err_deg.add(std::abs(pr - tr) * kDeg);
  }
  return s;
}

nlohmann::json summary_json(const EvalSums& s) {
  auto num = [](const Mean& m) { return std::isnan(m.value()) ? nlohmann::json() : nlohmann::json(m.value()); };
  return {{"iou2d", num(s.iou2d)},           {"iou3d", num(s.iou3d)},
          {"depth_m", num(s.depth_m)},       {"pose3d_m", num(s.pose3d_m)},
          {"pose2d_px", num(s.pose2d_px)},   {"miss_rate", num(s.miss)},
          {"violation_m", num(s.violation_m)}, {"collision_m3", num(s.collision_m3)},
          {"layout_iou", num(s.layout_iou)}, {"pitch_err_deg", num(s.pitch_err_deg)},
          {"roll_err_deg", num(s.roll_err_deg)},
          {"camera_height_err_m", num(s.camera_height_err_m)},
          {"camera_height_bias_m", num(s.camera_height_bias_m)},
          {"depth_bias_m", num(s.depth_bias_m)},
          {"root_err_m", num(s.root_err_m)},
          {"root_depth_bias_m", num(s.root_depth_bias_m)},
          {"iou2d_detected", num(s.detected().iou2d)},
          {"iou3d_detected", num(s.detected().iou3d)},
          {"depth_detected_m", num(s.detected().depth_m)},
          {"objects_top_down", s.top_down_iou3d.n}};
}

std::string summary_table(const EvalSums& s) {
  std::string out;
  char line[256];
  auto add = [&](const char* name, const Mean& m, double scale, const char* unit) {
    if (m.n == 0) std::snprintf(line, sizeof line, "  %-26s %10s\n", name, "-");
    else std::snprintf(line, sizeof line, "  %-26s %10.3f %-4s (n=%ld)\n", name, m.value() * scale, unit, m.n);
    out += line;
  };
  std::snprintf(line, sizeof line,
                "%d scene(s); objects matched: %ld by id, %ld by 3D IoU, %ld by centre distance, %ld of %ld "
                "truth objects unmatched; %ld of %ld people matched\n",
                s.scenes, s.matched_id, s.matched_iou, s.matched_distance,
                s.truth_objects - s.matched_id - s.matched_iou - s.matched_distance, s.truth_objects,
                s.matched_humans, s.truth_humans);
  out += line;
  add("objects: 2D IoU", s.iou2d, 100, "%");
  add("objects: 3D IoU", s.iou3d, 100, "%");
  add("objects: depth error", s.depth_m, 1, "m");
  if (s.top_down_iou3d.n > 0) {  // the detector missed these; the rest compare with an initial state
    add("  sampled top-down: 2D IoU", s.top_down_iou2d, 100, "%");
    add("  sampled top-down: 3D IoU", s.top_down_iou3d, 100, "%");
    add("  sampled top-down: depth", s.top_down_depth_m, 1, "m");
  }
  add("people: 3D pose error", s.pose3d_m, 1, "m");
  add("people: 2D pose error", s.pose2d_px, 1, "px");
  add("interactions: miss rate", s.miss, 100, "%");
  add("physical violation", s.violation_m, 1, "m");
  add("collision volume / scene", s.collision_m3, 1, "m3");
  add("layout 3D IoU", s.layout_iou, 100, "%");
  add("camera pitch error", s.pitch_err_deg, 1, "deg");
  add("camera roll error", s.roll_err_deg, 1, "deg");
  add("camera height error", s.camera_height_err_m, 1, "m");
  add("camera height bias", s.camera_height_bias_m, 1, "m");
  add("objects: depth bias", s.depth_bias_m, 1, "m");
  add("people: pelvis error", s.root_err_m, 1, "m");
  add("people: pelvis depth bias", s.root_depth_bias_m, 1, "m");
  bool any = false;
  for (int t = 0; t < kNumInteractions; ++t) any = any || s.type_miss[t].n > 0;
  if (any) {
    out += "  per interaction      n   object 3D IoU   pose 3D (m)   miss rate\n";
    for (int t = 0; t < kNumInteractions; ++t) {
      if (s.type_miss[t].n == 0) continue;
      auto f = [](double v, const char* format) {
        char b[32];
        if (std::isnan(v)) return std::string("-");
        std::snprintf(b, sizeof b, format, v);
        return std::string(b);
      };
      std::snprintf(line, sizeof line, "  %-14s %6ld   %13s   %11s   %9s\n", std::string(action_name(t)).c_str(),
                    s.type_miss[t].n, f(100 * s.type_iou3d[t].value(), "%.1f%%").c_str(),
                    f(s.type_pose3d_m[t].value(), "%.3f").c_str(), f(100 * s.type_miss[t].value(), "%.1f%%").c_str());
      out += line;
    }
  }
  return out;
}

}  // namespace holistic
