#include "learn/i3db_scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "energy/hoi_prior.h"
#include "geometry/polygon.h"
#include "scene/categories.h"

namespace holistic {

namespace {

namespace fs = std::filesystem;

Vec3 column3(const nlohmann::json& m, const std::string& where) {
  // [[x], [y], [z]] or [x, y, z]
  if (!m.is_array() || m.size() != 3) throw std::runtime_error(where + ": not 3 numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = m[i].is_array() ? m[i].at(0).get<double>() : m[i].get<double>();
  return v;
}

// "05_chair_leg-1" -> group "05_chair", label "chair".
bool split_part_name(const std::string& stem, std::string* group, std::string* label) {
  const auto a = stem.find('_');
  if (a == std::string::npos) return false;
  const auto b = stem.find('_', a + 1);
  *label = stem.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
  *group = stem.substr(0, b);
  return !label->empty();
}

std::array<Vec3, 8> part_corners(const I3dbPart& p) {
  std::array<Vec3, 8> out;
  int k = 0;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1})
        out[k++] = p.center_in_cam + p.axes_in_cam * Vec3(sx * 0.5 * p.size_m.x(), sy * 0.5 * p.size_m.y(),
                                                          sz * 0.5 * p.size_m.z());
  return out;
}

// i3DB's furniture names onto the category table's (by name or alias).
std::string category_label(const std::string& i3db_label) {
  const CategoryTable& t = CategoryTable::builtin();
  return t[t.find(i3db_label)].name;
}

}  // namespace

bool I3dbSceneOptions::validate(std::string* error) const {
  if (frames_per_recording < 0) *error = "frames_per_recording must be >= 0";
  else if (!(max_disagreement_px > 0)) *error = "max_disagreement_px must be > 0";
  else if (!(min_visible_fraction >= 0 && min_visible_fraction <= 1)) *error = "min_visible_fraction must be in [0, 1]";
  else if (!(seat_margin_m >= 0)) *error = "seat_margin_m must be >= 0";
  else return true;
  return false;
}

std::vector<I3dbPart> load_i3db_parts(const fs::path& dir) {
  fs::path objects_dir;
  if (fs::is_directory(dir / "gt"))
    for (const auto& e : fs::directory_iterator(dir / "gt")) {
      const std::string n = e.path().filename().string();
      if (e.is_directory() && n.rfind("skel_", 0) == 0 && n.size() > 12 &&
          n.compare(n.size() - 11, 11, "_GT_objects") == 0)
        objects_dir = e.path();
    }
  if (objects_dir.empty()) throw std::runtime_error((dir / "gt").string() + ": no skel_*_GT_objects folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(objects_dir))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<I3dbPart> parts;
  for (const fs::path& f : files) {
    std::ifstream in(f);
    if (!in) throw std::runtime_error(f.string() + ": cannot open");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
      I3dbPart p;
      p.name = f.stem().string();
      const nlohmann::json& axes = j.at("axes");
      if (!axes.is_array() || axes.size() != 3) throw std::runtime_error("/axes: not a 3x3 matrix");
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) p.axes_in_cam(r, c) = axes.at(r).at(c).get<double>();
      p.center_in_cam = column3(j.at("centroid"), "/centroid");
      p.size_m = column3(j.at("scales"), "/scales");
      if (!(p.size_m.minCoeff() > 0)) throw std::runtime_error("/scales: not positive");
      parts.push_back(p);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(f.string() + ": " + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(f.string() + ": " + e.what());
    }
  }
  return parts;
}

std::vector<I3dbObject> i3db_objects(const std::vector<I3dbPart>& parts, const I3dbFloor& floor) {
  std::map<std::string, I3dbObject> groups;
  for (const I3dbPart& p : parts) {
    std::string group, label;
    if (!split_part_name(p.name, &group, &label)) continue;
    I3dbObject& o = groups[group];
    o.group = group;
    o.i3db_label = label;
    o.parts.push_back(p);
  }
  const Mat3 world_from_cam = floor.cam_from_world.transpose();
  std::vector<I3dbObject> out;
  for (auto& [name, o] : groups) {
    // The yaw of the part with the largest footprint (seat, top, shelf bottom): its
    // most horizontal long axis.
    double best_area = -1, yaw = 0;
    for (const I3dbPart& p : o.parts) {
      const Mat3 axes = world_from_cam * p.axes_in_cam;
      int vertical = 0;
      for (int k = 1; k < 3; ++k)
        if (std::abs(axes(2, k)) > std::abs(axes(2, vertical))) vertical = k;
      const int a = (vertical + 1) % 3, b = (vertical + 2) % 3;
      const double area = p.size_m[a] * p.size_m[b];
      if (area <= best_area) continue;
      best_area = area;
      const int along = p.size_m[a] >= p.size_m[b] ? a : b;
      yaw = std::atan2(axes(1, along), axes(0, along));
    }
    // Fold into [-pi/2, pi/2): a box turned by pi is the same box.
    yaw = std::remainder(yaw, M_PI);
    const double c = std::cos(yaw), s = std::sin(yaw);
    Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
    for (const I3dbPart& p : o.parts)
      for (const Vec3& corner_in_cam : part_corners(p)) {
        const Vec3 w = world_from_cam * corner_in_cam;
        const Vec3 local(c * w.x() + s * w.y(), -s * w.x() + c * w.y(), w.z());
        lo = lo.cwiseMin(local);
        hi = hi.cwiseMax(local);
      }
    o.parts_bottom_above_floor_m = lo.z() - floor.floor_z;
    lo.z() = floor.floor_z;
    const Vec3 mid_local = 0.5 * (lo + hi);
    o.box_in_world.yaw = yaw;
    o.box_in_world.size = hi - lo;
    o.box_in_world.center = Vec3(c * mid_local.x() - s * mid_local.y(), s * mid_local.x() + c * mid_local.y(),
                                 mid_local.z());
    o.label = category_label(o.i3db_label);
    out.push_back(std::move(o));
  }
  return out;
}

double i3db_median_leg_and_trunk_m(const I3dbSequence& seq, double max_disagreement_px, int* frames) {
  std::vector<double> lengths;
  for (const I3dbFrame& f : seq.frames)
    if (f.has_gt && f.gt_2d_median_px <= max_disagreement_px) lengths.push_back(leg_and_trunk_length_m(f.gt_cam));
  if (frames) *frames = static_cast<int>(lengths.size());
  if (lengths.empty()) return 0.0;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return lengths[lengths.size() / 2];
}

double i3db_adult_scale(const I3dbSequence& seq, double max_disagreement_px) {
  const double median = i3db_median_leg_and_trunk_m(seq, max_disagreement_px);
  if (median == 0.0) return 1.0;
  return HoiPriors::builtin().stature_ratio * kReferenceLegAndTrunkM / median;
}

void scale_about_camera(double k, Scene* s) {
  auto box = [k](YawBox& b) {
    b.center *= k;
    b.size *= k;
  };
  if (s->layout) box(*s->layout);
  for (SceneObject& o : s->objects)
    if (o.box3d) box(*o.box3d);
  for (SceneHuman& h : s->humans)
    if (h.pose) {
      Joints3 j = h.pose->joints_in_world();
      for (Vec3& p : j) p *= k;
      h.pose = HumanPose::from_joints(j);
    }
}

std::vector<int> i3db_frame_choice(const I3dbSequence& seq, const I3dbSceneOptions& options) {
  std::vector<int> ok;
  for (int i = 0; i < static_cast<int>(seq.frames.size()); ++i) {
    const I3dbFrame& f = seq.frames[i];
    if (f.has_gt && f.has_2d && !f.label.empty() && f.gt_2d_median_px <= options.max_disagreement_px)
      ok.push_back(i);
  }
  const int n = static_cast<int>(ok.size());
  if (options.frames_per_recording == 0 || options.frames_per_recording >= n) return ok;
  std::vector<int> out;
  const int k = options.frames_per_recording;
  for (int i = 0; i < k; ++i) out.push_back(ok[(2 * i + 1) * n / (2 * k)]);  // the middle of k equal runs
  return out;
}

Scene i3db_truth_scene(const I3dbSequence& seq, const I3dbFloor& floor, const std::vector<I3dbObject>& objects,
                       const I3dbFrame& frame, const I3dbSceneOptions& options) {
  Scene s;
  s.image = ImageInfo{"", seq.width, seq.height};
  s.camera.K = seq.K;
  s.camera.cam_from_world = floor.cam_from_world;
  s.has_rotation = true;
  const Rect2 image{0, 0, static_cast<double>(seq.width), static_cast<double>(seq.height)};
  int next = 1;
  for (const I3dbObject& o : objects) {
    ConvexPolygon hull;
    projected_hull(o.box_in_world, s.camera, &hull);
    if (hull.empty()) continue;
    const Rect2 r = bounding_rect(hull);
    const Rect2 cut{std::max(r.x1, image.x1), std::max(r.y1, image.y1), std::min(r.x2, image.x2),
                    std::min(r.y2, image.y2)};
    if (cut.width() <= 1 || cut.height() <= 1) continue;
    if (cut.width() * cut.height() < options.min_visible_fraction * r.width() * r.height()) continue;
    SceneObject so;
    so.id = "o" + std::to_string(next++);
    so.label = o.label;
    so.category = CategoryTable::builtin().find(o.label);
    so.bbox2d = cut;
    so.box3d = o.box_in_world;
    s.objects.push_back(so);
    s.support.push_back({so.id, "floor"});
  }
  SceneHuman h;
  h.id = "h1";
  const Mat3 world_from_cam = floor.cam_from_world.transpose();
  Joints3 joints;
  for (int j = 0; j < kNumJoints; ++j) joints[j] = world_from_cam * frame.gt_cam[j];
  h.pose = HumanPose::from_joints(joints);
  h.keypoint_layout = KeypointLayout::kH36m17;
  h.keypoints_raw.assign(kNumJoints, Vec3::Zero());
  for (int j = 0; j < kNumJoints; ++j) {
    Vec2 uv;
    if (s.camera.project(joints[j], &uv) && uv.x() >= 0 && uv.y() >= 0 && uv.x() < seq.width && uv.y() < seq.height)
      h.keypoints_raw[j] = Vec3(uv.x(), uv.y(), 1.0);
  }
  h.keypoints = map_keypoints(KeypointLayout::kH36m17, h.keypoints_raw);
  const std::optional<Action> a = i3db_action(frame.label);
  const Action action = a ? *a : kStand;  // reaching: standing, reaching for a shelf
  h.actions[std::string(action_name(action))] = 1.0;
  std::string parent = "floor";
  if (action == kSit) {
    // The seat: the nearest seat-category object whose grown footprint holds the pelvis.
    const Vec3 pelvis = h.pose->pelvis_in_world;
    double best = 1e9;
    for (const SceneObject& o : s.objects) {
      if (!CategoryTable::builtin().takes_part_in(o.category, "sit")) continue;
      YawBox grown = *o.box3d;
      grown.size.head<2>() += Vec2::Constant(2 * options.seat_margin_m);
      grown.size.z() += 2.0;  // any height: the pelvis is above the seat
      if (!grown.contains(pelvis)) continue;
      const double d = (o.box3d->center.head<2>() - pelvis.head<2>()).norm();
      if (d < best) best = d, parent = o.id;
    }
    if (parent != "floor") s.hoi.push_back({h.id, "sit", parent});
  }
  s.humans.push_back(h);
  s.support.push_back({h.id, parent});
  // A room box holding the camera, the objects and the person (0.5 m margin), its
  // bottom the floor: i3DB has no walls, only the floor is truth.
  Vec2 lo(-0.5, -0.5), hi(0.5, 0.5);
  auto grow = [&](const Vec3& p) {
    lo = lo.cwiseMin(p.head<2>() - Vec2::Constant(0.5));
    hi = hi.cwiseMax(p.head<2>() + Vec2::Constant(0.5));
  };
  double top = floor.floor_z + 2.8;
  for (const SceneObject& o : s.objects) {
    for (const Vec3& c : o.box3d->corners()) grow(c);
    top = std::max(top, o.box3d->top_z() + 0.2);
  }
  for (const Vec3& j : joints) grow(j);
  YawBox room;
  room.center = Vec3(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.5 * (floor.floor_z + top));
  room.size = Vec3(hi.x() - lo.x(), hi.y() - lo.y(), top - floor.floor_z);
  s.layout = room;
  s.meta["source"] = {{"dataset", "i3db"}, {"recording", seq.name}, {"frame", frame.frame}, {"label", frame.label}};
  return s;
}

}  // namespace holistic
