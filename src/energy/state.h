// What the energy reads: the fixed observations and relations of one scene (Problem) and
// the variables being optimised (SceneState), both in the scene format's world frame
// (metres, radians, z up, camera at the origin).
//
// Nodes are numbered: 0 the camera (pitch, roll), 1 the layout (walls and floor, so
// also the camera height), then one per object, then one per human.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <vector>

#include "energy/human_volume.h"
#include "geometry/box.h"
#include "geometry/camera.h"
#include "scene/actions.h"
#include "scene/keypoints.h"
#include "scene/skeleton.h"

namespace holistic {

using NodeId = int;
constexpr NodeId kCameraNode = 0;
constexpr NodeId kLayoutNode = 1;
constexpr NodeId kFirstObjectNode = 2;

enum class ParentKind { kFloor, kWall, kObject };

// A support edge: `child` (object or human node) rests on the floor, hangs on a wall or
// stands on the top face of object `parent_object`.
struct SupportEdge {
  NodeId child = -1;
  ParentKind parent = ParentKind::kFloor;
  int parent_object = -1;  // object index when parent == kObject
};

// An interaction: human `human` does `action` with object `object`.
struct HoiEdge {
  int human = -1;
  Action action = kSit;
  int object = -1;
};

// A measured 3D box (evidence.h): the box and its spreads; absent when a spread is 0.
struct BoxEvidence {
  YawBox box;                              // world frame, metres
  Vec3 center_std_m = Vec3::Zero();        // world x, y, z
  double size_log_std = 0.0;               // of each size
  bool present() const { return center_std_m.minCoeff() > 0 && size_log_std > 0; }
};

// A measured pelvis position (world frame, metres); absent when a spread is 0.
struct PelvisEvidence {
  Vec3 pelvis_in_world = Vec3::Zero();
  Vec3 std_m = Vec3::Zero();
  bool present() const { return std_m.minCoeff() > 0; }
};

// A measured camera: pitch and roll (rad) and height above the floor (m); each part
// absent when its spread is 0.
struct CameraEvidence {
  double pitch_rad = 0, roll_rad = 0, angle_std_rad = 0;
  double height_m = 0, height_std_m = 0;
};

struct ObjectObservation {
  std::optional<Rect2> bbox2d;  // detection, pixels
  double score = 1.0;
  int category = -1;            // CategoryTable::builtin() index
  bool container = false;
  Vec3 size_mean_m = Vec3(0.5, 0.5, 0.5);
  Vec3 size_std_m = Vec3(0.25, 0.25, 0.25);
  // Height of the seat surface as a fraction of the box height: below 1 for seats with a
  // backrest (chairs, sofas), whose box top is the backrest, not where one sits.
  double seat_height_fraction = 1.0;
  // The yaw (rad) of the box inference started from, or NaN. A bounding box says little
  // about yaw, so the prior term holds it near this estimate (Problem::yaw_init_std_rad).
  double yaw_init_rad = std::numeric_limits<double>::quiet_NaN();
  BoxEvidence box_evidence;  // the input box as a measurement (evidence.h), if it is one
};

struct HumanObservation {
  bool has_keypoints = false;
  Keypoints2 keypoints;                           // pixels, 17 joints, confidence 0 = missing
  std::array<double, kNumActions> actions{};      // probabilities
  PelvisEvidence pelvis_evidence;                 // the input pose as a measurement, if it is one
  // The scale at which this person's local pose has the prior's size (HoiPriors::
  // stature_ratio x kReferenceLegAndTrunkM over the local pose's leg and trunk length): the prior term
  // holds the person's stature, scale / reference_scale, near 1. A document keeps only
  // world joints (read back at scale 1, their size in the local offsets), so the stature
  // is measured from the bones: `run` and `init` then `infer` agree.
  double reference_scale = 1.0;
};

// Everything the energy holds fixed while sampling.
struct Problem {
  Mat3 K = Mat3::Identity();
  int image_width = 0, image_height = 0;
  std::vector<ObjectObservation> objects;
  std::vector<HumanObservation> humans;
  std::vector<SupportEdge> support;
  std::vector<HoiEdge> hoi;
  // The layout estimate inference starts from (from `holistic init`, a layout network or
  // the input document), world frame, metres. The prior term keeps the walls near it:
  // nothing in the image sees a wall, so without it walls random-walk outward.
  bool has_layout_observation = false;
  YawBox layout_observed;
  double layout_wall_std_m = 0.3;  // how far (1 sigma) a wall may stray from it
  double yaw_init_std_rad = 0.3;   // how far (1 sigma) an object's yaw may stray from
                                   // ObjectObservation::yaw_init_rad (0: no such prior)
  double size_prior_nu = 4.0;      // the objects' size prior's tail (prior.h; 0: Gaussian)
  // Nats above its Gaussian's minimum at which an interaction factor levels off (0: the
  // paper's pure Gaussian); see hoi.h. 4.5 nats is 3 standard deviations.
  double hoi_outlier_nats = 4.5;
  CameraEvidence camera_evidence;  // the input camera as a measurement, if it is one
  // Share of a person's overlap volume with an object that the collision term counts
  // (collision.h).
  double human_collision_fraction = 1.0;
  // Object and human nodes the sampler may move (all of them unless a phase holds some
  // still); see reset_movable().
  std::vector<NodeId> movable;

  // Makes every object and human movable.
  void reset_movable();
  int num_objects() const { return static_cast<int>(objects.size()); }
  int num_humans() const { return static_cast<int>(humans.size()); }
  int num_nodes() const { return kFirstObjectNode + num_objects() + num_humans(); }
  NodeId object_node(int i) const { return kFirstObjectNode + i; }
  NodeId human_node(int j) const { return kFirstObjectNode + num_objects() + j; }
  bool is_object_node(NodeId n) const { return n >= kFirstObjectNode && n < human_node(0); }
  bool is_human_node(NodeId n) const { return n >= human_node(0) && n < num_nodes(); }
  int object_index(NodeId n) const { return n - kFirstObjectNode; }
  int human_index(NodeId n) const { return n - human_node(0); }
  // True when human j and object i are linked by an interaction edge.
  bool interacts(int human, int object) const;
};

// The camera variables: pitch and roll (the camera sits at the origin, yaw 0).
struct CameraState {
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  Camera camera;  // K and cam_from_world, kept in sync by set()
  void set(const Mat3& K, double pitch, double roll);
};

// The variables of one scene.
struct SceneState {
  CameraState camera;
  YawBox layout;  // floor at layout.bottom_z() = -(camera height)
  std::vector<YawBox> objects;
  std::vector<HumanGeometry> humans;  // pose plus derived joints and volume
};

// The value of a single node, for proposals: only the member matching the node is used.
struct NodeValue {
  CameraState camera;
  YawBox box;           // layout or object
  HumanGeometry human;
};

// A state seen with at most one node replaced by a proposed value; this lets terms
// score a proposal without copying the state.
class StateView {
 public:
  explicit StateView(const SceneState& base) : base_(&base) {}
  StateView(const SceneState& base, const Problem& problem, NodeId moved, const NodeValue& value)
      : base_(&base), moved_(moved), value_(&value),
        moved_object_(problem.is_object_node(moved) ? problem.object_index(moved) : -1),
        moved_human_(problem.is_human_node(moved) ? problem.human_index(moved) : -1) {}

  const CameraState& camera() const {
    return moved_ == kCameraNode ? value_->camera : base_->camera;
  }
  const YawBox& layout() const { return moved_ == kLayoutNode ? value_->box : base_->layout; }
  double floor_z() const { return layout().bottom_z(); }
  const YawBox& object(int i) const { return i == moved_object_ ? value_->box : base_->objects[i]; }
  const HumanGeometry& human(int j) const {
    return j == moved_human_ ? value_->human : base_->humans[j];
  }
  int num_objects() const { return static_cast<int>(base_->objects.size()); }
  int num_humans() const { return static_cast<int>(base_->humans.size()); }
  NodeId moved() const { return moved_; }
  // True when the view shows `state` itself with no node replaced (what caches of the
  // bound state's values may answer).
  bool shows(const SceneState& state) const { return moved_ < 0 && base_ == &state; }

 private:
  const SceneState* base_;
  NodeId moved_ = -1;
  const NodeValue* value_ = nullptr;
  int moved_object_ = -1, moved_human_ = -1;
};

}  // namespace holistic
