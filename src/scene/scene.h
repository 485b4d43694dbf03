// The parse graph: camera, room layout, objects, humans and their relations, as held in
// memory. Mirrors the scene document (docs/scene-format.md) field for field; everything
// is in the world frame of that document (z up, camera at the origin looking along +y).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/box.h"
#include "geometry/camera.h"
#include "scene/keypoints.h"
#include "scene/skeleton.h"

namespace holistic {

struct ImageInfo {
  std::string path;  // relative to the document's folder; may be empty
  int width = 0;     // pixels
  int height = 0;
};

// How far a box given in the input may be off, as a measurement (a 3D detector's output,
// a user's start): standard deviations of its centre along world x, y, z (metres) and of
// the log of each size. 0 everywhere: the box is a guess, not evidence (what init writes
// for the boxes it estimates from the 2D observations).
struct BoxSpread {
  Vec3 center_m = Vec3::Zero();
  double size_log = 0.0;
};

// Likewise for the camera given in the input: pitch and roll (rad) and height (m).
struct CameraSpread {
  double angle_rad = 0.0;
  double height_m = 0.0;
};

struct SceneObject {
  std::string id;
  std::string label;        // lower-case category name as given
  int category = -1;        // index into CategoryTable::builtin()
  std::optional<Rect2> bbox2d;  // the detection, pixels
  double score = 1.0;       // detector confidence in [0, 1]
  std::optional<YawBox> box3d;  // world frame
  std::optional<BoxSpread> box3d_std;  // box3d as a measurement; absent: infer's default
  std::string source = "detected";  // or "top_down"
};

struct SceneHuman {
  std::string id;
  std::optional<KeypointLayout> keypoint_layout;
  std::vector<Vec3> keypoints_raw;   // [u, v, score] in keypoint_layout order
  Keypoints2 keypoints;              // mapped onto the 17 joints (confidence 0 = missing)
  std::optional<HumanPose> pose;     // from joints3d
  // The pose's pelvis as a measurement: standard deviations along world x, y, z (m);
  // absent: infer's default; zeros: not evidence.
  std::optional<Vec3> pelvis_std_m;
  std::map<std::string, double> actions;  // label -> probability in [0, 1]
};

struct SupportRelation {
  std::string child;   // object or human id
  std::string parent;  // object id, "floor" or "wall"
};
struct HoiRelation {
  std::string human;
  std::string action;
  std::string object;
};

// Most objects and people one scene may hold (docs/reliability.md, "Limits"). Real
// indoor scenes have tens (SUN RGB-D's most crowded frames under a hundred objects);
// the collision term keeps a table quadratic in the count and eval's matching is cubic,
// so the bounds keep both small (500^2 pairs, 500^3 ~ 1e8 steps). Readers refuse more.
constexpr int kMaxSceneObjects = 500;
constexpr int kMaxSceneHumans = 100;
// Largest image width or height, in pixels; anything larger is a unit mistake.
constexpr int kMaxImageSide = 1 << 20;

struct Scene {
  std::optional<ImageInfo> image;
  Camera camera;
  bool has_rotation = false;   // cam_from_world (or pitch/roll) was given
  std::optional<CameraSpread> camera_std;  // the camera as a measurement (camera.pose_std)
  std::optional<YawBox> layout;
  std::vector<SceneObject> objects;
  std::vector<SceneHuman> humans;
  std::vector<SupportRelation> support;
  std::vector<HoiRelation> hoi;
  // Written by infer: term name -> value, and the total.
  std::map<std::string, double> energy_terms;
  std::optional<double> energy_total;
  nlohmann::json meta = nlohmann::json::object();

  // The document as read, so unknown keys survive a read-write round trip.
  nlohmann::json document = nlohmann::json::object();

  int find_object(const std::string& id) const;  // index or -1
  int find_human(const std::string& id) const;   // index or -1
};

}  // namespace holistic
