#include "init/scene_init.h"

#include <chrono>
#include <map>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "energy/human_volume.h"
#include "init/pose_library.h"
#include "inference/convert.h"
#include "inference/relations.h"
#include "scene/categories.h"

namespace holistic {
namespace {

double action_p(const SceneHuman& h, const char* name) {
  auto it = h.actions.find(name);
  return it == h.actions.end() ? 0.0 : it->second;
}

// The posture template standing (or sitting) on the floor under the person's keypoints,
// facing the camera unless the shoulders say the camera sees the back. For people the
// lift leaves out (too few joints); inference then fits what is seen.
bool place_template(SceneHuman* h, const Camera& camera, double floor_z) {
  constexpr double kConf = 0.05;
  const Keypoints2& k = h->keypoints;
  const bool sitting = std::max(action_p(*h, "sit"), action_p(*h, "sit_at")) >= 0.5;
  const Joints3 local = pose_template(sitting, kStand);
  const Joints3 stand = pose_template(false, kStand);
  const double ankle_h = kStandingPelvisHeightM + 0.5 * (stand[kLeftAnkle].z() + stand[kRightAnkle].z());
  const double pelvis_h = ankle_h - 0.5 * (local[kLeftAnkle].z() + local[kRightAnkle].z());
  // Anchor: a visible joint whose height above the floor the template knows, lowest
  // first (ankles on the floor are the surest).
  static constexpr int kOrder[] = {kLeftAnkle, kRightAnkle, kPelvis, kLeftHip, kRightHip, kThorax,
                                   kLeftShoulder, kRightShoulder, kNeck, kHeadTop};
  for (int j : kOrder) {
    if (k.confidence[j] < kConf) continue;
    const double z = floor_z + pelvis_h + local[j].z();
    Vec3 hit;
    if (!intersect_ray_plane_z(Vec3::Zero(), camera.ray_in_world(k.uv[j]), z, &hit)) continue;
    if (hit.head<2>().norm() > 30.0) continue;
    HumanPose pose;
    pose.joint_local = local;
    Vec2 toward = -hit.head<2>();
    toward = toward.norm() > 1e-6 ? Vec2(toward.normalized()) : Vec2(0, -1);
    pose.yaw = std::atan2(toward.y(), toward.x());
    // Facing the camera, the person's left shoulder is on the image's right.
    if (k.confidence[kLeftShoulder] >= kConf && k.confidence[kRightShoulder] >= kConf &&
        k.uv[kLeftShoulder].x() < k.uv[kRightShoulder].x())
      pose.yaw += M_PI;
    pose.yaw = std::remainder(pose.yaw, 2 * M_PI);
    // Put the anchor joint where its ray meets its height.
    pose.pelvis_in_world = Vec3::Zero();
    const Vec3 offset = pose.joint_in_world(j);
    pose.pelvis_in_world = hit - offset;
    pose.pelvis_in_world.z() = floor_z + pelvis_h;
    h->pose = pose;
    return true;
  }
  return false;
}

// Object support relations chosen by paper eq. 7 on the initialised state.
std::vector<SupportRelation> object_support(const Scene& s, double lambda) {
  Scene posed = s;
  std::erase_if(posed.humans, [](const SceneHuman& h) { return !h.pose; });
  posed.support.clear();
  posed.hoi.clear();
  const CategoryTable& table = CategoryTable::builtin();
  ConvertedScene c = to_problem(posed, table);
  InferOptions io;
  io.support_lambda = lambda;
  choose_support(c.state, io, table, &c.problem);
  std::vector<SupportRelation> out;
  for (const SupportEdge& e : c.problem.support) {
    if (!c.problem.is_object_node(e.child)) continue;
    const std::string parent = e.parent == ParentKind::kFloor  ? "floor"
                               : e.parent == ParentKind::kWall ? "wall"
                                                               : posed.objects[e.parent_object].id;
    out.push_back({posed.objects[c.problem.object_index(e.child)].id, parent});
  }
  return out;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

bool SceneInitOptions::validate(std::string* error) const {
  if (!camera.validate(error) || !objects.validate(error) || !layout.validate(error)) return false;
  std::string why;
  if (!lines.validate(&why)) {
    if (error) *error = "lines: " + why;
    return false;
  }
  if (!humans.validate(&why)) {
    if (error) *error = "human init: " + why;
    return false;
  }
  for (auto [name, v] : {std::pair{"run_layout_wall_std_m", run_layout_wall_std_m},
                         std::pair{"run_yaw_init_std_rad", run_yaw_init_std_rad},
                         std::pair{"lines_manhattan_weight", lines_manhattan_weight},
                         std::pair{"estimate_box_std.size_log", estimate_box_std.size_log},
                         std::pair{"estimate_camera_std.angle_rad", estimate_camera_std.angle_rad},
                         std::pair{"estimate_camera_std.height_m", estimate_camera_std.height_m},
                         std::pair{"estimate_box_std.center_m.x", estimate_box_std.center_m.x()},
                         std::pair{"estimate_box_std.center_m.y", estimate_box_std.center_m.y()},
                         std::pair{"estimate_box_std.center_m.z", estimate_box_std.center_m.z()}})
    if (!(v >= 0) || !std::isfinite(v)) {
      if (error) *error = std::string(name) + " must be a finite number >= 0";
      return false;
    }
  return true;
}

InitResult init_scene(const Scene& observations, const SceneInitOptions& o, const ImageCues& cues) {
  std::string why;
  if (!o.validate(&why)) throw std::invalid_argument(why);
  const auto t0 = std::chrono::steady_clock::now();
  auto lap = [last = t0]() mutable {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    return ms;
  };
  InitResult result;
  Scene& s = result.scene;
  InitReport& rep = result.report;
  s = observations;

  // 0. The image's lines: a Manhattan frame sets the priors of the camera's pitch and
  //    roll (they are sharper than the floor evidence: docs/photo.md) and the room's yaw.
  CameraInitOptions camera_options = o.camera;
  ObjectInitOptions object_options = o.objects;
  LayoutInitOptions layout_options = o.layout;
  if (cues.line_segments) {
    rep.line_source = cues.line_source;
    ManhattanFrame f;
    if (!s.image || s.image->width <= 0 || s.image->height <= 0)
      f.why = "the document gives no image size";
    else
      f = estimate_manhattan_frame(*cues.line_segments, s.camera.K, s.image->width, s.image->height, o.lines);
    if (f.found) {
      if (!s.has_rotation) {
        camera_options.pitch_prior_mean_rad = f.pitch_rad;
        camera_options.roll_prior_mean_rad = f.roll_rad;
        camera_options.pitch_prior_std_rad = camera_options.roll_prior_std_rad = o.lines.angle_std_rad;
      }
      object_options.room_yaw_rad = layout_options.room_yaw_rad = f.room_yaw_rad;
      object_options.manhattan_weight = o.lines_manhattan_weight;
    } else {
      rep.warnings.push_back("camera: the image's lines give no room frame (" + f.why +
                             "); the camera comes from the floor evidence alone");
    }
    f.assignment.clear();  // per-segment labels are for pictures, not the report
    rep.lines = std::move(f);
  }

  // The people's actions first, where the document gives none: they say who stands
  // and who sits, which the camera's height evidence needs (a standing person is the
  // best-known height in most images; without actions only a clearly long-legged
  // keypoint layout counts). On the real benchmark from 2D, half of i3DB Scene04's
  // people were left out of the camera, its pitch 2.75 degrees off there against 0.80.
  HumanInitOptions ho = o.humans;
  ho.seed = o.seed;
  const std::vector<bool> actions_detected = detect_missing_actions(&s, ho);

  // 1. Camera.
  rep.camera = estimate_camera(s, camera_options);
  if (!s.has_rotation) {
    s.camera.cam_from_world = cam_from_world_from_pitch_roll(rep.camera.pitch_rad, rep.camera.roll_rad);
    s.has_rotation = true;
  }
  double floor_z = s.layout ? s.layout->bottom_z() : -rep.camera.height_m;
  if (rep.camera.source == "prior")
    rep.warnings.push_back("camera: nothing in the image stands on the floor visibly; pitch, roll and "
                           "height are the priors'");

  rep.camera_ms += lap();

  // 2. Objects; with them placed, the camera again from their full fits, and the
  //    objects again on the refined floor.
  rep.objects = init_objects(&s, floor_z, object_options);
  rep.objects_ms += lap();
  if (rep.camera.source == "estimated" && camera_options.refine_with_objects) {
    std::vector<int> on_floor;
    for (size_t i = 0; i < rep.objects.objects.size(); ++i)
      if (rep.objects.objects[i].placed && rep.objects.objects[i].parent == "floor")
        on_floor.push_back(static_cast<int>(i));
    rep.camera = refine_camera(s, rep.camera, on_floor, camera_options, object_options);
    rep.camera_ms += lap();
    if (rep.camera.refined) {
      s.objects = observations.objects;
      s.camera.cam_from_world = cam_from_world_from_pitch_roll(rep.camera.pitch_rad, rep.camera.roll_rad);
      floor_z = s.layout ? s.layout->bottom_z() : -rep.camera.height_m;
      rep.objects = init_objects(&s, floor_z, object_options);
      rep.objects_ms += lap();
    }
  }
  rep.warnings.insert(rep.warnings.end(), rep.objects.warnings.begin(), rep.objects.warnings.end());

  // 3. People (the floor is all they need of the room).
  rep.humans = init_humans(&s, floor_z, ho, &actions_detected);
  rep.warnings.insert(rep.warnings.end(), rep.humans.warnings.begin(), rep.humans.warnings.end());
  for (size_t j = 0; j < s.humans.size(); ++j) {
    SceneHuman& h = s.humans[j];
    if (h.pose || !h.keypoint_layout) {
      if (!h.pose)
        rep.warnings.push_back("/humans/" + std::to_string(j) + " (" + h.id + "): no keypoints; left without a pose");
      continue;
    }
    const std::string note = j < rep.humans.people.size() ? rep.humans.people[j].note : "";
    int observed = 0;
    for (double c : h.keypoints.confidence) observed += c >= o.humans.min_confidence && c > 0.0;
    // Fewer joints than the lift needs is guesswork a wrong interaction would then
    // drag furniture to: such people are left out.
    if (o.template_fallback && observed >= o.humans.min_joints && place_template(&h, s.camera, floor_z)) {
      rep.template_placed.push_back(h.id);
      rep.warnings.push_back("/humans/" + std::to_string(j) + " (" + h.id + "): not lifted" +
                             (note.empty() ? "" : " (" + note + ")") + "; placed the posture template on the floor");
    } else {
      rep.warnings.push_back("/humans/" + std::to_string(j) + " (" + h.id + "): no pose" +
                             (note.empty() ? "" : " (" + note + ")"));
    }
  }

  rep.humans_ms += lap();

  // 4. The room, around everything placed.
  std::vector<int> on_wall;
  for (size_t i = 0; i < rep.objects.objects.size(); ++i)
    if (rep.objects.objects[i].parent == "wall") on_wall.push_back(static_cast<int>(i));
  s.layout = init_layout(s, floor_z, on_wall, layout_options, &rep.layout);

  // 5. Support relations of the objects the input did not relate: a placed object's is
  //    the parent it was placed on (the argmin of eq. 7's terms plus its fit, so eq. 7
  //    given the state agrees but for ties); a kept box's is eq. 7's argmin given the
  //    state (choose_support).
  if (o.write_support) {
    bool all_boxed = true;
    for (const SceneObject& obj : s.objects) all_boxed = all_boxed && obj.box3d.has_value();
    std::set<std::string> related;
    for (const SupportRelation& r : s.support) related.insert(r.child);
    std::map<std::string, std::string> placed;
    for (const ObjectInitEntry& e : rep.objects.objects)
      if (e.placed && !e.parent.empty()) placed[e.id] = e.parent;
    std::vector<SupportRelation> chosen;
    if (all_boxed) chosen = object_support(s, o.objects.support_lambda);
    for (const SceneObject& obj : s.objects) {
      if (related.count(obj.id)) continue;
      auto it = placed.find(obj.id);
      if (it != placed.end()) {
        s.support.push_back({obj.id, it->second});
        continue;
      }
      for (const SupportRelation& r : chosen)
        if (r.child == obj.id) s.support.push_back(r);
    }
  }
  // 6. What init estimated is marked with its spreads (not evidence, by default).
  for (size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].box3d && !observations.objects[i].box3d && !s.objects[i].box3d_std)
      s.objects[i].box3d_std = o.estimate_box_std;
  for (size_t j = 0; j < s.humans.size(); ++j)
    if (s.humans[j].pose && !observations.humans[j].pose && !s.humans[j].pelvis_std_m)
      s.humans[j].pelvis_std_m = Vec3::Zero();
  if (rep.camera.source != "given" && !s.camera_std) {
    CameraSpread c = o.estimate_camera_std;
    // A given rotation stays a measurement; only the height was estimated.
    if (rep.camera.source == "given_rotation") c.angle_rad = InferOptions{}.evidence.camera_angle_rad;
    else if (rep.lines && rep.lines->found) c.angle_rad = std::min(c.angle_rad, o.lines.angle_std_rad);
    s.camera_std = c;
  }
  rep.layout_ms += lap();
  rep.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  s.meta["init"] = report_json(rep);
  return result;
}

RunResult init_and_infer(const Scene& observations, const SceneInitOptions& init_options,
                         const InferOptions& infer_options, const ImageCues& cues) {
  RunResult out;
  InitResult ir = init_scene(observations, init_options, cues);
  out.init = std::move(ir.report);
  out.initial = ir.scene;
  // People without a pose and objects without a box (nothing to place them from) take
  // no part; they come back as they were.
  Scene sub = ir.scene;
  std::set<std::string> unposed, unboxed;
  for (const SceneHuman& h : sub.humans)
    if (!h.pose) unposed.insert(h.id);
  for (const SceneObject& o : sub.objects)
    if (!o.box3d) unboxed.insert(o.id);
  std::erase_if(sub.humans, [&](const SceneHuman& h) { return unposed.count(h.id) > 0; });
  std::erase_if(sub.objects, [&](const SceneObject& o) { return unboxed.count(o.id) > 0; });
  std::erase_if(sub.support, [&](const SupportRelation& r) {
    return unposed.count(r.child) || unboxed.count(r.child) || unboxed.count(r.parent);
  });
  std::erase_if(sub.hoi, [&](const HoiRelation& r) { return unposed.count(r.human) || unboxed.count(r.object); });
  InferOptions options = infer_options;
  if (options.layout_wall_std_m == InferOptions{}.layout_wall_std_m)
    options.layout_wall_std_m = init_options.run_layout_wall_std_m;
  if (options.yaw_init_std_rad == InferOptions{}.yaw_init_std_rad)
    options.yaw_init_std_rad = init_options.run_yaw_init_std_rad;
  InferResult r = infer(sub, options);
  out.infer = std::move(r.report);
  out.scene = std::move(r.scene);
  if (!unposed.empty()) {
    std::vector<SceneHuman> humans;
    size_t next = 0;
    for (const SceneHuman& h : ir.scene.humans) {
      if (unposed.count(h.id)) humans.push_back(h);
      else humans.push_back(out.scene.humans[next++]);
    }
    out.scene.humans = std::move(humans);
  }
  if (!unboxed.empty()) {
    // Inference appends objects it creates top-down after the input's.
    std::vector<SceneObject> objects;
    size_t next = 0;
    for (const SceneObject& o : ir.scene.objects) {
      if (unboxed.count(o.id)) objects.push_back(o);
      else objects.push_back(out.scene.objects[next++]);
    }
    for (; next < out.scene.objects.size(); ++next) objects.push_back(out.scene.objects[next]);
    out.scene.objects = std::move(objects);
  }
  return out;
}

nlohmann::json report_json(const InitReport& r) {
  using nlohmann::json;
  const double deg = 180.0 / M_PI;
  json j;
  j["camera"] = {{"source", r.camera.source},
                 {"pitch_deg", r.camera.pitch_rad * deg},
                 {"roll_deg", r.camera.roll_rad * deg},
                 {"height_m", r.camera.height_m},
                 {"evidence_objects", r.camera.evidence_objects},
                 {"evidence_humans", r.camera.evidence_humans}};
  if (r.lines) {
    const ManhattanFrame& f = *r.lines;
    json lj = {{"source", r.line_source}, {"found", f.found}, {"segments", f.segments_used}};
    if (f.found) {
      lj["pitch_deg"] = f.pitch_rad * deg;
      lj["roll_deg"] = f.roll_rad * deg;
      lj["room_yaw_deg"] = f.room_yaw_rad * deg;
      lj["vertical_segments"] = f.vertical_inliers;
      lj["horizontal_segments"] = {f.horizontal_inliers[0], f.horizontal_inliers[1]};
    } else {
      lj["why"] = f.why;
    }
    j["camera"]["lines"] = lj;
  }
  json objects = json::array();
  for (const ObjectInitEntry& e : r.objects.objects) {
    json oj = {{"id", e.id}, {"category", e.category}, {"given", e.given}};
    if (e.placed) {
      oj["parent"] = e.parent;
      oj["iou"] = e.iou;
      oj["yaw_deg"] = e.yaw_rad * deg;
    }
    objects.push_back(oj);
  }
  j["objects"] = objects;
  json humans = json::array();
  for (const HumanInitPerson& p : r.humans.people)
    humans.push_back({{"id", p.id}, {"posed", p.posed}, {"posture", p.posture}, {"note", p.note},
                      {"actions_detected", p.actions_detected}});
  j["humans"] = humans;
  j["template_placed"] = r.template_placed;
  j["layout"] = {{"given", r.layout.given}, {"yaw_deg", r.layout.yaw_rad * deg}, {"alignment", r.layout.alignment}};
  j["warnings"] = r.warnings;
  return j;
}

std::string describe(const InitReport& r) {
  const double deg = 180.0 / M_PI;
  std::string out = "camera: " + r.camera.source +
                    fmt(", pitch %.1f deg, roll %.1f deg, height %.2f m", r.camera.pitch_rad * deg,
                        r.camera.roll_rad * deg, r.camera.height_m) +
                    " (evidence: " + std::to_string(r.camera.evidence_objects) + " objects, " +
                    std::to_string(r.camera.evidence_humans) + " people)\n";
  if (r.lines && r.lines->found)
    out += "lines: " + std::to_string(r.lines->segments_used) + " segments, " +
           std::to_string(r.lines->vertical_inliers) + " vertical" +
           fmt(": pitch %.1f deg, roll %.1f deg, room yaw %.1f deg\n", r.lines->pitch_rad * deg,
               r.lines->roll_rad * deg, r.lines->room_yaw_rad * deg);
  int floor = 0, wall = 0, on_object = 0, given = 0, unsupported = 0;
  double iou = 0;
  for (const ObjectInitEntry& e : r.objects.objects) {
    if (e.given) {
      ++given;
      continue;
    }
    if (!e.placed) continue;
    iou += e.iou;
    (e.parent == "floor" ? floor : e.parent == "wall" ? wall : e.parent.empty() ? unsupported : on_object)++;
  }
  const int placed = floor + wall + on_object + unsupported;
  out += "objects: " + std::to_string(placed) + " placed (" + std::to_string(floor) + " on the floor, " +
         std::to_string(on_object) + " on objects, " + std::to_string(wall) + " on walls" +
         (unsupported ? ", " + std::to_string(unsupported) + " unsupported" : "") + "), " +
         std::to_string(given) + " kept" + (placed ? fmt(", mean 2D IoU %.3f", iou / placed) : "") + "\n";
  out += "people: " + std::to_string(r.humans.posed) + " lifted, " + std::to_string(r.template_placed.size()) +
         " placed from the template, of " + std::to_string(r.humans.people.size()) + "\n";
  out += "layout: " + std::string(r.layout.given ? "given" : "fitted") +
         fmt(", yaw %.1f deg (alignment %.2f)", r.layout.yaw_rad * deg, r.layout.alignment) + "\n";
  for (const std::string& w : r.warnings) out += "warning: " + w + "\n";
  return out;
}

}  // namespace holistic
