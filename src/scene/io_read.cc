// Validating reader of the scene document: every problem is an InputError naming the
// file, the JSON path and what is wrong, so a user can fix the input without a debugger.
#include <Eigen/LU>  // determinant(), for the rotation message
#include <cmath>
#include <set>

#include "scene/categories.h"
#include "scene/io.h"
#include "scene/io_internal.h"

namespace holistic {

namespace {

using io_detail::format_number;
using io_detail::path_join;
using nlohmann::json;

constexpr double kRotationTol = 1e-3;

std::string kind(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_null()) return "null";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return v.type_name();
}

// The checks, bound to one file name so each call reads like the rule it enforces.
class Checker {
 public:
  explicit Checker(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw InputError(file_, path, reason);
  }

  // An optional field; null counts as absent (some writers emit null for "not known").
  const json* optional(const json& obj, const char* key) const {
    auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) return nullptr;
    return &*it;
  }
  const json& required(const json& obj, const std::string& path, const char* key) const {
    const json* v = optional(obj, key);
    if (v == nullptr) fail(path_join(path, key), "missing required field");
    return *v;
  }

  const json& object(const json& v, const std::string& path) const {
    if (!v.is_object()) fail(path, "expected an object, got " + kind(v));
    return v;
  }
  const json& array(const json& v, const std::string& path, std::size_t length = 0) const {
    if (!v.is_array()) fail(path, "expected an array, got " + kind(v));
    if (length != 0 && v.size() != length) {
      fail(path,
           "expected " + std::to_string(length) + " elements, got " + std::to_string(v.size()));
    }
    return v;
  }

  double number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "expected a number, got " + kind(v));
    const double x = v.get<double>();
    // Documents built in memory (parse_scene_json) may hold NaN or infinity.
    if (!std::isfinite(x)) fail(path, "number is not finite");
    return x;
  }
  double unit_interval(const json& v, const std::string& path) const {
    const double x = number(v, path);
    if (x < 0.0 || x > 1.0) fail(path, "must be in [0, 1], got " + format_number(x));
    return x;
  }
  int positive_int(const json& v, const std::string& path) const {
    const double x = number(v, path);
    if (x != std::floor(x)) fail(path, "expected a whole number, got " + format_number(x));
    if (x < 1 || x > kMaxImageSide) {
      fail(path,
           "must be between 1 and " + std::to_string(kMaxImageSide) + ", got " + format_number(x));
    }
    return static_cast<int>(x);
  }

  std::string string(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "expected a string, got " + kind(v));
    return v.get<std::string>();
  }
  std::string nonempty_string(const json& v, const std::string& path) const {
    std::string s = string(v, path);
    if (s.empty()) fail(path, "must not be empty");
    return s;
  }

  Vec3 vec3(const json& v, const std::string& path) const {
    array(v, path, 3);
    return Vec3(number(v[0], path_join(path, 0)), number(v[1], path_join(path, 1)),
                number(v[2], path_join(path, 2)));
  }
  Mat3 mat3(const json& v, const std::string& path) const {
    array(v, path, 3);
    Mat3 m;
    for (int r = 0; r < 3; ++r) m.row(r) = vec3(v[r], path_join(path, r)).transpose();
    return m;
  }

  YawBox box3d(const json& v, const std::string& path) const {
    object(v, path);
    YawBox b;
    b.center = vec3(required(v, path, "center"), path_join(path, "center"));
    const std::string size_path = path_join(path, "size");
    b.size = vec3(required(v, path, "size"), size_path);
    for (int i = 0; i < 3; ++i) {
      if (b.size[i] <= 0.0) {
        fail(path_join(size_path, i),
             "box extents must be positive, got " + format_number(b.size[i]));
      }
    }
    b.yaw = number(required(v, path, "yaw"), path_join(path, "yaw"));
    return b;
  }

  double spread(const json& v, const std::string& path) const {
    const double x = number(v, path);
    if (x < 0.0) fail(path, "a standard deviation must be >= 0, got " + format_number(x));
    return x;
  }
  Vec3 spread3(const json& v, const std::string& path) const {
    array(v, path, 3);
    return Vec3(spread(v[0], path_join(path, 0)), spread(v[1], path_join(path, 1)), spread(v[2], path_join(path, 2)));
  }
  BoxSpread box_spread(const json& v, const std::string& path) const {
    object(v, path);
    BoxSpread s;
    s.center_m = spread3(required(v, path, "center_m"), path_join(path, "center_m"));
    s.size_log = spread(required(v, path, "size_log"), path_join(path, "size_log"));
    return s;
  }

  Rect2 bbox2d(const json& v, const std::string& path) const {
    array(v, path, 4);
    Rect2 r{number(v[0], path_join(path, 0)), number(v[1], path_join(path, 1)),
            number(v[2], path_join(path, 2)), number(v[3], path_join(path, 3))};
    if (!(r.x1 < r.x2)) {
      fail(path,
           "x1 (" + format_number(r.x1) + ") must be less than x2 (" + format_number(r.x2) + ")");
    }
    if (!(r.y1 < r.y2)) {
      fail(path,
           "y1 (" + format_number(r.y1) + ") must be less than y2 (" + format_number(r.y2) + ")");
    }
    return r;
  }

 private:
  const std::string& file_;
};

void read_camera(const Checker& c, const json& doc, Scene* scene) {
  const json& cam = c.object(c.required(doc, "", "camera"), "/camera");
  const Mat3 K = c.mat3(c.required(cam, "/camera", "K"), "/camera/K");
  if (!(K(0, 0) > 0.0))
    c.fail("/camera/K/0/0", "fx must be positive, got " + format_number(K(0, 0)));
  if (!(K(1, 1) > 0.0))
    c.fail("/camera/K/1/1", "fy must be positive, got " + format_number(K(1, 1)));
  // The projection u = fx*x/z + cx has no skew; a K with other entries would be
  // silently misread, so only the documented form is accepted.
  auto zero = [](double x) { return std::abs(x) <= 1e-9; };
  const bool pinhole = zero(K(0, 1)) && zero(K(1, 0)) && zero(K(2, 0)) && zero(K(2, 1)) &&
                       zero(K(2, 2) - 1.0);
  if (!pinhole) c.fail("/camera/K", "expected the form [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  scene->camera.K = K;

  const json* pitch = c.optional(cam, "pitch");
  const json* roll = c.optional(cam, "roll");
  const double pitch_rad = pitch ? c.number(*pitch, "/camera/pitch") : 0.0;
  const double roll_rad = roll ? c.number(*roll, "/camera/roll") : 0.0;
  if (const json* r = c.optional(cam, "cam_from_world")) {
    const Mat3 R = c.mat3(*r, "/camera/cam_from_world");
    if (!is_rotation(R, kRotationTol)) {
      const double err = (R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
      c.fail("/camera/cam_from_world", "not a rotation: max |R R^T - I| = " + format_number(err) +
                                           ", det = " + format_number(R.determinant()) +
                                           " (tolerance " + format_number(kRotationTol) + ")");
    }
    scene->camera.cam_from_world = R;
    scene->has_rotation = true;
  } else if (pitch || roll) {
    scene->camera.cam_from_world = cam_from_world_from_pitch_roll(pitch_rad, roll_rad);
    scene->has_rotation = true;
  } else {
    scene->camera.cam_from_world = level_cam_from_world();
    scene->has_rotation = false;
  }
  if (const json* sd = c.optional(cam, "pose_std")) {
    c.object(*sd, "/camera/pose_std");
    CameraSpread s;
    s.angle_rad = c.spread(c.required(*sd, "/camera/pose_std", "angle_rad"), "/camera/pose_std/angle_rad");
    s.height_m = c.spread(c.required(*sd, "/camera/pose_std", "height_m"), "/camera/pose_std/height_m");
    scene->camera_std = s;
  }
}

void read_image(const Checker& c, const json& doc, Scene* scene) {
  const json* im = c.optional(doc, "image");
  if (im == nullptr) return;
  c.object(*im, "/image");
  ImageInfo info;
  if (const json* p = c.optional(*im, "path")) info.path = c.string(*p, "/image/path");
  info.width = c.positive_int(c.required(*im, "/image", "width"), "/image/width");
  info.height = c.positive_int(c.required(*im, "/image", "height"), "/image/height");
  scene->image = info;
}

// Ids name objects and humans in relations, so they are unique across both lists, and
// "floor" / "wall" are parents of their own.
void claim_id(const Checker& c, const std::string& id, const std::string& path,
              std::set<std::string>* ids) {
  if (id == "floor" || id == "wall") c.fail(path, "\"" + id + "\" is reserved for the room");
  if (!ids->insert(id).second) c.fail(path, "duplicate id \"" + id + "\"");
}

void read_objects(const Checker& c, const json& doc, Scene* scene, std::set<std::string>* ids,
                  std::string* first_2d) {
  const json* list = c.optional(doc, "objects");
  if (list == nullptr) return;
  c.array(*list, "/objects");
  if (list->size() > static_cast<std::size_t>(kMaxSceneObjects))
    c.fail("/objects", "more than " + std::to_string(kMaxSceneObjects) + " objects (" +
                           std::to_string(list->size()) + "); a scene holds at most " +
                           std::to_string(kMaxSceneObjects));
  const CategoryTable& table = CategoryTable::builtin();
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string path = path_join("/objects", i);
    const json& e = c.object((*list)[i], path);
    SceneObject o;
    o.id = c.nonempty_string(c.required(e, path, "id"), path_join(path, "id"));
    claim_id(c, o.id, path_join(path, "id"), ids);
    o.label = c.nonempty_string(c.required(e, path, "label"), path_join(path, "label"));
    o.category = table.find(o.label);
    if (const json* b = c.optional(e, "bbox2d")) {
      o.bbox2d = c.bbox2d(*b, path_join(path, "bbox2d"));
      if (first_2d->empty()) *first_2d = path_join(path, "bbox2d");
    }
    if (const json* s = c.optional(e, "score"))
      o.score = c.unit_interval(*s, path_join(path, "score"));
    if (const json* b = c.optional(e, "box3d")) o.box3d = c.box3d(*b, path_join(path, "box3d"));
    if (const json* b = c.optional(e, "box3d_std")) o.box3d_std = c.box_spread(*b, path_join(path, "box3d_std"));
    if (const json* s = c.optional(e, "source")) {
      o.source = c.string(*s, path_join(path, "source"));
      if (o.source != "detected" && o.source != "top_down") {
        c.fail(path_join(path, "source"),
               "expected \"detected\" or \"top_down\", got \"" + o.source + "\"");
      }
    }
    scene->objects.push_back(std::move(o));
  }
}

void read_keypoints(const Checker& c, const json& kp, const std::string& path, SceneHuman* h) {
  c.object(kp, path);
  const std::string layout_path = path_join(path, "layout");
  const std::string name = c.string(c.required(kp, path, "layout"), layout_path);
  const auto layout = parse_keypoint_layout(name);
  if (!layout) {
    c.fail(layout_path, "unknown keypoint layout \"" + name +
                            "\" (known: h36m17, coco17, openpose18, body25, mpii16)");
  }
  const std::string points_path = path_join(path, "points");
  const json& points = c.required(kp, path, "points");
  c.array(points, points_path);
  const int count = keypoint_count(*layout);
  if (points.size() != static_cast<std::size_t>(count)) {
    c.fail(points_path, "layout " + name + " has " + std::to_string(count) + " points, got " +
                            std::to_string(points.size()));
  }
  for (int i = 0; i < count; ++i) {
    const std::string p = path_join(points_path, i);
    const Vec3 uvs = c.vec3(points[i], p);
    if (uvs.z() < 0.0 || uvs.z() > 1.0) {
      c.fail(path_join(p, 2), "score must be in [0, 1], got " + format_number(uvs.z()));
    }
    h->keypoints_raw.push_back(uvs);
  }
  h->keypoint_layout = layout;
  h->keypoints = map_keypoints(*layout, h->keypoints_raw);
}

void read_humans(const Checker& c, const json& doc, Scene* scene, std::set<std::string>* ids,
                 std::string* first_2d) {
  const json* list = c.optional(doc, "humans");
  if (list == nullptr) return;
  c.array(*list, "/humans");
  if (list->size() > static_cast<std::size_t>(kMaxSceneHumans))
    c.fail("/humans", "more than " + std::to_string(kMaxSceneHumans) + " people (" +
                          std::to_string(list->size()) + "); a scene holds at most " +
                          std::to_string(kMaxSceneHumans));
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string path = path_join("/humans", i);
    const json& e = c.object((*list)[i], path);
    SceneHuman h;
    h.id = c.nonempty_string(c.required(e, path, "id"), path_join(path, "id"));
    claim_id(c, h.id, path_join(path, "id"), ids);
    if (const json* kp = c.optional(e, "keypoints2d")) {
      read_keypoints(c, *kp, path_join(path, "keypoints2d"), &h);
      if (first_2d->empty()) *first_2d = path_join(path, "keypoints2d");
    }
    if (const json* j = c.optional(e, "joints3d")) {
      const std::string jp = path_join(path, "joints3d");
      c.array(*j, jp, kNumJoints);
      Joints3 joints;
      for (int k = 0; k < kNumJoints; ++k) joints[k] = c.vec3((*j)[k], path_join(jp, k));
      h.pose = HumanPose::from_joints(joints);
    }
    if (const json* p = c.optional(e, "pelvis_std_m")) h.pelvis_std_m = c.spread3(*p, path_join(path, "pelvis_std_m"));
    if (const json* a = c.optional(e, "actions")) {
      const std::string ap = path_join(path, "actions");
      c.object(*a, ap);
      // Labels outside the spec's list are kept: the action vocabulary may grow, and
      // an unknown label is data for a later stage, not a malformed document.
      for (const auto& [label, value] : a->items()) {
        h.actions[label] = c.unit_interval(value, path_join(ap, label));
      }
    }
    scene->humans.push_back(std::move(h));
  }
}

void read_relations(const Checker& c, const json& doc, Scene* scene) {
  const json* rel = c.optional(doc, "relations");
  if (rel == nullptr) return;
  c.object(*rel, "/relations");
  if (const json* list = c.optional(*rel, "support")) {
    c.array(*list, "/relations/support");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string path = path_join("/relations/support", i);
      const json& e = c.object((*list)[i], path);
      SupportRelation s;
      s.child = c.nonempty_string(c.required(e, path, "child"), path_join(path, "child"));
      s.parent = c.nonempty_string(c.required(e, path, "parent"), path_join(path, "parent"));
      if (scene->find_object(s.child) < 0 && scene->find_human(s.child) < 0) {
        c.fail(path_join(path, "child"), "unknown id \"" + s.child + "\"");
      }
      if (s.parent != "floor" && s.parent != "wall" && scene->find_object(s.parent) < 0) {
        c.fail(path_join(path, "parent"),
               scene->find_human(s.parent) >= 0
                   ? "\"" + s.parent + "\" is a human; a parent is an object, floor or wall"
                   : "unknown id \"" + s.parent + "\" (expected an object id, floor or wall)");
      }
      if (s.child == s.parent) c.fail(path, "\"" + s.child + "\" cannot support itself");
      scene->support.push_back(std::move(s));
    }
  }
  if (const json* list = c.optional(*rel, "hoi")) {
    c.array(*list, "/relations/hoi");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string path = path_join("/relations/hoi", i);
      const json& e = c.object((*list)[i], path);
      HoiRelation r;
      r.human = c.nonempty_string(c.required(e, path, "human"), path_join(path, "human"));
      r.action = c.nonempty_string(c.required(e, path, "action"), path_join(path, "action"));
      r.object = c.nonempty_string(c.required(e, path, "object"), path_join(path, "object"));
      if (scene->find_human(r.human) < 0) {
        c.fail(path_join(path, "human"), scene->find_object(r.human) >= 0
                                             ? "\"" + r.human + "\" is an object, not a human"
                                             : "unknown id \"" + r.human + "\"");
      }
      if (scene->find_object(r.object) < 0) {
        c.fail(path_join(path, "object"), scene->find_human(r.object) >= 0
                                              ? "\"" + r.object + "\" is a human, not an object"
                                              : "unknown id \"" + r.object + "\"");
      }
      scene->hoi.push_back(std::move(r));
    }
  }
}

void read_energy_meta(const Checker& c, const json& doc, Scene* scene) {
  if (const json* en = c.optional(doc, "energy")) {
    c.object(*en, "/energy");
    if (const json* t = c.optional(*en, "total"))
      scene->energy_total = c.number(*t, "/energy/total");
    if (const json* terms = c.optional(*en, "terms")) {
      c.object(*terms, "/energy/terms");
      for (const auto& [name, value] : terms->items()) {
        scene->energy_terms[name] = c.number(value, path_join("/energy/terms", name));
      }
    }
  }
  if (const json* meta = c.optional(doc, "meta")) scene->meta = c.object(*meta, "/meta");
}

}  // namespace

Scene parse_scene_json(const json& doc, const std::string& file) {
  const Checker c(file);
  if (!doc.is_object()) c.fail("", "the document must be a JSON object, got " + kind(doc));

  // Required, so a file of another kind (a detections list, a category table) is
  // refused up front instead of failing later on some missing field.
  const std::string format = c.string(c.required(doc, "", "format"), "/format");
  if (format != kSceneFormat) {
    c.fail("/format", "unknown format \"" + format + "\" (this reader understands " +
                          std::string(kSceneFormat) + ")");
  }

  Scene scene;
  read_camera(c, doc, &scene);
  read_image(c, doc, &scene);
  if (const json* layout = c.optional(doc, "layout")) {
    c.object(*layout, "/layout");
    scene.layout = c.box3d(c.required(*layout, "/layout", "box3d"), "/layout/box3d");
  }
  std::set<std::string> ids;
  std::string first_2d;  // the first 2D quantity, which makes image size required
  read_objects(c, doc, &scene, &ids, &first_2d);
  read_humans(c, doc, &scene, &ids, &first_2d);
  if (!first_2d.empty() && !scene.image) {
    c.fail("/image", "missing required field (image width and height are needed because " +
                         first_2d + " is present)");
  }
  read_relations(c, doc, &scene);
  read_energy_meta(c, doc, &scene);
  scene.document = doc;
  return scene;
}

}  // namespace holistic
