#include "inference/convert.h"

#include <algorithm>
#include <cmath>

#include "energy/prior.h"

namespace holistic {
namespace {

double wrap_angle(double a) { return std::remainder(a, 2.0 * M_PI); }

YawBox room_around(const SceneState& s) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const YawBox& b : s.objects)
    for (const Vec3& c : b.corners()) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  for (const HumanGeometry& h : s.humans)
    for (const YawBox& b : h.parts)
      for (const Vec3& c : b.corners()) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
  // The camera is inside the room too.
  lo = lo.cwiseMin(Vec3::Zero());
  hi = hi.cwiseMax(Vec3::Zero());
  if (s.objects.empty() && s.humans.empty()) lo.z() = -kCameraHeightMeanM;
  const double margin = 0.5;
  YawBox room;
  const double floor = lo.z();
  const double ceiling = std::max(hi.z() + margin, floor + 2.4);
  room.center = Vec3(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.5 * (floor + ceiling));
  room.size = Vec3(hi.x() - lo.x() + 2 * margin, hi.y() - lo.y() + 2 * margin, ceiling - floor);
  return room;
}

}  // namespace

void set_category_priors(const Category& c, ObjectObservation* obs) {
  obs->container = c.container;
  obs->size_mean_m = c.size_mean_m;
  obs->size_std_m = c.size_std_m;
  // From the table (data/categories.json, measured on i3DB's furniture for chairs, sofas
  // and stools): below 1 where the box holds a backrest above the seat.
  obs->seat_height_fraction = c.seat_height_fraction;
}

ConvertedScene to_problem(const Scene& scene, const CategoryTable& categories, const HoiPriors& priors) {
  ConvertedScene out;
  Problem& P = out.problem;
  SceneState& S = out.state;
  P.K = scene.camera.K;
  if (scene.image) {
    P.image_width = scene.image->width;
    P.image_height = scene.image->height;
  }
  double pitch = 0, roll = 0;
  pitch_roll_from_cam_from_world(scene.camera.cam_from_world, &pitch, &roll);
  S.camera.set(scene.camera.K, pitch, roll);

  // The documented limits (scene/scene.h) bound the collision term's pair table and the
  // cost of every proposal; the reader enforces them, scenes built in memory meet them here.
  if (scene.objects.size() > static_cast<std::size_t>(kMaxSceneObjects))
    throw SceneNotReady("/objects: more than " + std::to_string(kMaxSceneObjects) + " objects (" +
                        std::to_string(scene.objects.size()) + ")");
  if (scene.humans.size() > static_cast<std::size_t>(kMaxSceneHumans))
    throw SceneNotReady("/humans: more than " + std::to_string(kMaxSceneHumans) + " people (" +
                        std::to_string(scene.humans.size()) + ")");
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    if (!o.box3d)
      throw SceneNotReady("/objects/" + std::to_string(i) + "/box3d: missing; `holistic infer` " +
                          "needs a 3D state (run `holistic init` first, or `holistic run`)");
    ObjectObservation obs;
    obs.bbox2d = o.bbox2d;
    obs.score = o.score;
    obs.category = o.category >= 0 ? o.category : categories.find(o.label);
    set_category_priors(categories[obs.category], &obs);
    obs.yaw_init_rad = o.box3d->yaw;
    P.objects.push_back(obs);
    S.objects.push_back(*o.box3d);
  }
  for (size_t j = 0; j < scene.humans.size(); ++j) {
    const SceneHuman& h = scene.humans[j];
    if (!h.pose)
      throw SceneNotReady("/humans/" + std::to_string(j) + "/joints3d: missing; `holistic infer` " +
                          "needs a 3D pose (run `holistic init` first, or `holistic run`)");
    HumanObservation obs;
    obs.has_keypoints = h.keypoint_layout.has_value();
    obs.keypoints = h.keypoints;
    for (const auto& [label, p] : h.actions)
      if (auto a = parse_action(label)) obs.actions[*a] = p;
    const double local_m = leg_and_trunk_length_m(h.pose->joint_local);
    obs.reference_scale = priors.stature_ratio * (local_m > 0.1 ? kReferenceLegAndTrunkM / local_m : 1.0);
    P.humans.push_back(obs);
    S.humans.push_back(HumanGeometry::from_pose(*h.pose));
  }
  S.layout = scene.layout ? *scene.layout : room_around(S);
  P.has_layout_observation = true;
  P.layout_observed = S.layout;

  // Relations given in the input.
  auto node_of = [&](const std::string& id) -> NodeId {
    const int o = scene.find_object(id);
    if (o >= 0) return P.object_node(o);
    const int h = scene.find_human(id);
    return h >= 0 ? P.human_node(h) : -1;
  };
  std::vector<bool> has_parent(P.num_nodes(), false);
  for (const SupportRelation& r : scene.support) {
    SupportEdge e;
    e.child = node_of(r.child);
    if (e.child < 0) continue;
    if (r.parent == "floor") e.parent = ParentKind::kFloor;
    else if (r.parent == "wall") e.parent = ParentKind::kWall;
    else {
      e.parent = ParentKind::kObject;
      e.parent_object = scene.find_object(r.parent);
      if (e.parent_object < 0) continue;
    }
    has_parent[e.child] = true;
    P.support.push_back(e);
  }
  out.support_given = !P.support.empty() &&
                      std::all_of(has_parent.begin() + kFirstObjectNode, has_parent.end(),
                                  [](bool b) { return b; });
  for (const HoiRelation& r : scene.hoi) {
    const int h = scene.find_human(r.human), o = scene.find_object(r.object);
    const auto a = parse_action(r.action);
    if (h < 0 || o < 0 || !a || !is_interaction(*a)) continue;
    P.hoi.push_back({h, *a, o});
  }
  out.fixed_hoi_edges = static_cast<int>(P.hoi.size());
  P.reset_movable();
  return out;
}

void set_evidence(const Scene& scene, const EvidenceSpreads& e, ConvertedScene* c) {
  Problem& P = c->problem;
  const SceneState& S = c->state;
  // The document's own spreads where it gives them.
  for (int i = 0; i < P.num_objects(); ++i) {
    BoxEvidence& b = P.objects[i].box_evidence;
    const auto& given = scene.objects[i].box3d_std;
    b.box = S.objects[i];
    b.center_std_m = given ? given->center_m : Vec3(e.object_x_m, e.object_y_m, e.object_z_m);
    b.size_log_std = given ? given->size_log : e.object_size_log;
  }
  for (int j = 0; j < P.num_humans(); ++j) {
    PelvisEvidence& p = P.humans[j].pelvis_evidence;
    const auto& given = scene.humans[j].pelvis_std_m;
    p.pelvis_in_world = S.humans[j].pose.pelvis_in_world;
    p.std_m = given ? *given : Vec3(e.human_x_m, e.human_y_m, e.human_z_m);
  }
  CameraEvidence& cam = P.camera_evidence;
  cam.pitch_rad = S.camera.pitch_rad;
  cam.roll_rad = S.camera.roll_rad;
  const auto& given = scene.camera_std;
  cam.angle_std_rad = !scene.has_rotation ? 0.0 : given ? given->angle_rad : e.camera_angle_rad;
  cam.height_m = -S.layout.bottom_z();
  cam.height_std_m = !scene.layout ? 0.0 : given ? given->height_m : e.camera_height_m;
}

void from_state(const SceneState& S, const Problem& P, Scene* scene) {
  scene->camera.K = S.camera.camera.K;
  scene->camera.cam_from_world = S.camera.camera.cam_from_world;
  scene->has_rotation = true;
  scene->layout = S.layout;
  for (int i = 0; i < P.num_objects(); ++i) {
    YawBox b = S.objects[i];
    b.yaw = wrap_angle(b.yaw);
    scene->objects[i].box3d = b;
  }
  for (int j = 0; j < P.num_humans(); ++j) {
    HumanPose pose = S.humans[j].pose;
    pose.yaw = wrap_angle(pose.yaw);
    scene->humans[j].pose = pose;
  }
  auto id_of = [&](NodeId n) {
    return P.is_object_node(n) ? scene->objects[P.object_index(n)].id
                               : scene->humans[P.human_index(n)].id;
  };
  scene->support.clear();
  for (const SupportEdge& e : P.support) {
    std::string parent = e.parent == ParentKind::kFloor  ? "floor"
                         : e.parent == ParentKind::kWall ? "wall"
                                                         : scene->objects[e.parent_object].id;
    scene->support.push_back({id_of(e.child), parent});
  }
  scene->hoi.clear();
  for (const HoiEdge& e : P.hoi)
    scene->hoi.push_back({scene->humans[e.human].id, std::string(action_name(e.action)),
                          scene->objects[e.object].id});
}

}  // namespace holistic
