// Writer of the scene document: the document as read, with every field the scene knows
// overwritten, so keys this version does not understand travel through unchanged.
#include <cmath>
#include <map>
#include <stdexcept>

#include "scene/io.h"
#include "scene/io_internal.h"

namespace holistic {

namespace {

using io_detail::path_join;
using nlohmann::json;

json vec_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json mat_json(const Mat3& m) {
  json out = json::array();
  for (int r = 0; r < 3; ++r) out.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return out;
}

// parent[key] as an object, replacing whatever non-object was there.
json& object_at(json& parent, const char* key) {
  json& slot = parent[key];
  if (!slot.is_object()) slot = json::object();
  return slot;
}

void put_box(json& parent, const char* key, const YawBox& box) {
  json& b = object_at(parent, key);
  b["center"] = vec_json(box.center);
  b["size"] = vec_json(box.size);
  b["yaw"] = box.yaw;
}

// The original entries of a list by id, so an object keeps its unknown keys and a new
// one starts empty. Entries without a string id cannot be matched and are dropped with
// the rest of the old list.
std::map<std::string, json> entries_by_id(const json& doc, const char* key) {
  std::map<std::string, json> out;
  auto it = doc.find(key);
  if (it == doc.end() || !it->is_array()) return out;
  for (const json& e : *it) {
    if (e.is_object() && e.contains("id") && e["id"].is_string()) {
      out.emplace(e["id"].get<std::string>(), e);
    }
  }
  return out;
}

json take(std::map<std::string, json>* entries, const std::string& id) {
  auto it = entries->find(id);
  if (it == entries->end()) return json::object();
  json e = std::move(it->second);
  entries->erase(it);
  return e;
}

// Relation entries are matched on their content: the first unused original entry with
// the same fields supplies the unknown keys.
json relation_entry(std::vector<json>* originals, const json& fields) {
  for (json& o : *originals) {
    if (!o.is_object()) continue;
    bool same = true;
    for (const auto& [k, v] : fields.items()) same = same && o.contains(k) && o[k] == v;
    if (same) {
      json e = std::move(o);
      o = nullptr;  // used
      e.update(fields);
      return e;
    }
  }
  return fields;
}

std::vector<json> list_of(const json& parent, const char* key) {
  auto it = parent.find(key);
  if (it == parent.end() || !it->is_array()) return {};
  return std::vector<json>(it->begin(), it->end());
}

// A non-finite number would be written as null and rejected by the next reader; refuse
// it here, naming where it is.
void check_finite(const json& v, const std::string& path) {
  if (v.is_number_float() && !std::isfinite(v.get<double>())) {
    throw std::invalid_argument("scene_to_json: " + path + ": number is not finite");
  }
  if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) check_finite(v[i], path_join(path, i));
  } else if (v.is_object()) {
    for (const auto& [k, child] : v.items()) check_finite(child, path_join(path, k));
  }
}

void write_camera(const Scene& scene, json* out) {
  json& cam = object_at(*out, "camera");
  cam["K"] = mat_json(scene.camera.K);
  // Without a known rotation the camera is assumed level; writing that assumption down
  // would turn it into a measurement for the next reader.
  if (scene.has_rotation) {
    cam["cam_from_world"] = mat_json(scene.camera.cam_from_world);
    double pitch = 0.0, roll = 0.0;
    pitch_roll_from_cam_from_world(scene.camera.cam_from_world, &pitch, &roll);
    cam["pitch"] = pitch;
    cam["roll"] = roll;
  } else {
    cam.erase("cam_from_world");
    cam.erase("pitch");
    cam.erase("roll");
  }
  if (scene.camera_std)
    cam["pose_std"] = {{"angle_rad", scene.camera_std->angle_rad}, {"height_m", scene.camera_std->height_m}};
  else
    cam.erase("pose_std");
}

void write_objects(const Scene& scene, json* out) {
  if (scene.objects.empty() && !out->contains("objects")) return;
  auto originals = entries_by_id(*out, "objects");
  json list = json::array();
  for (const SceneObject& o : scene.objects) {
    json e = take(&originals, o.id);
    e["id"] = o.id;
    e["label"] = o.label;
    if (o.bbox2d) {
      e["bbox2d"] = json::array({o.bbox2d->x1, o.bbox2d->y1, o.bbox2d->x2, o.bbox2d->y2});
    } else {
      e.erase("bbox2d");
    }
    // Defaults (score 1, source "detected") that were absent stay absent, so a round
    // trip does not turn an assumption into a stated value.
    if (e.contains("score") || o.score != 1.0) e["score"] = o.score;
    if (o.box3d) {
      put_box(e, "box3d", *o.box3d);
    } else {
      e.erase("box3d");
    }
    if (o.box3d_std)
      e["box3d_std"] = {{"center_m", vec_json(o.box3d_std->center_m)}, {"size_log", o.box3d_std->size_log}};
    else
      e.erase("box3d_std");
    if (e.contains("source") || o.source != "detected") e["source"] = o.source;
    list.push_back(std::move(e));
  }
  (*out)["objects"] = std::move(list);
}

void write_humans(const Scene& scene, json* out) {
  if (scene.humans.empty() && !out->contains("humans")) return;
  auto originals = entries_by_id(*out, "humans");
  json list = json::array();
  for (const SceneHuman& h : scene.humans) {
    json e = take(&originals, h.id);
    e["id"] = h.id;
    if (h.keypoint_layout) {
      json& kp = object_at(e, "keypoints2d");
      kp["layout"] = std::string(keypoint_layout_name(*h.keypoint_layout));
      json points = json::array();
      for (const Vec3& p : h.keypoints_raw) points.push_back(vec_json(p));
      kp["points"] = std::move(points);
    } else {
      e.erase("keypoints2d");
    }
    if (h.pose) {
      json joints = json::array();
      for (const Vec3& j : h.pose->joints_in_world()) joints.push_back(vec_json(j));
      e["joints3d"] = std::move(joints);
    } else {
      e.erase("joints3d");
    }
    if (h.pelvis_std_m) e["pelvis_std_m"] = vec_json(*h.pelvis_std_m);
    else e.erase("pelvis_std_m");
    if (!h.actions.empty() || e.contains("actions")) e["actions"] = h.actions;
    list.push_back(std::move(e));
  }
  (*out)["humans"] = std::move(list);
}

void write_relations(const Scene& scene, json* out) {
  if (scene.support.empty() && scene.hoi.empty() && !out->contains("relations")) return;
  json& rel = object_at(*out, "relations");
  std::vector<json> old_support = list_of(rel, "support");
  std::vector<json> old_hoi = list_of(rel, "hoi");
  if (!scene.support.empty() || rel.contains("support")) {
    json list = json::array();
    for (const SupportRelation& s : scene.support) {
      list.push_back(relation_entry(&old_support, {{"child", s.child}, {"parent", s.parent}}));
    }
    rel["support"] = std::move(list);
  }
  if (!scene.hoi.empty() || rel.contains("hoi")) {
    json list = json::array();
    for (const HoiRelation& r : scene.hoi) {
      list.push_back(relation_entry(
          &old_hoi, {{"human", r.human}, {"action", r.action}, {"object", r.object}}));
    }
    rel["hoi"] = std::move(list);
  }
}

void write_energy_meta(const Scene& scene, json* out) {
  if (scene.energy_total || !scene.energy_terms.empty() || out->contains("energy")) {
    json& en = object_at(*out, "energy");
    if (scene.energy_total) {
      en["total"] = *scene.energy_total;
    } else {
      en.erase("total");
    }
    if (!scene.energy_terms.empty() || en.contains("terms")) en["terms"] = scene.energy_terms;
  }
  if (!scene.meta.empty() || out->contains("meta")) (*out)["meta"] = scene.meta;
}

}  // namespace

json scene_to_json(const Scene& scene) {
  json out = scene.document.is_object() ? scene.document : json::object();
  out["format"] = kSceneFormat;
  if (scene.image) {
    json& im = object_at(out, "image");
    if (!scene.image->path.empty() || im.contains("path")) im["path"] = scene.image->path;
    im["width"] = scene.image->width;
    im["height"] = scene.image->height;
  } else {
    out.erase("image");
  }
  write_camera(scene, &out);
  if (scene.layout) {
    put_box(object_at(out, "layout"), "box3d", *scene.layout);
  } else {
    out.erase("layout");
  }
  write_objects(scene, &out);
  write_humans(scene, &out);
  write_relations(scene, &out);
  write_energy_meta(scene, &out);
  check_finite(out, "");
  return out;
}

}  // namespace holistic
