// The observations of a synthetic scene (what a 2D detector, a keypoint detector and an
// action detector would report) and the rough 3D state inference starts from.
//
// Every object, person and noise source draws from its own random stream (seed, source,
// index), with a fixed number of draws whatever the outcome, so changing one noise
// setting, or missing one object, does not reshuffle the noise of the others.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "scene/actions.h"
#include "synth/room.h"

namespace holistic::synth_detail {
namespace {

enum Stream : std::uint64_t { kBoxes = 1, kFalsePositives, kKeypoints, kActions, kObjectInit, kHumanInit, kCameraInit };

Rng stream(std::uint64_t seed, Stream source, std::uint64_t index) {
  return Rng(seed * 0x9e3779b97f4a7c15ULL ^ (static_cast<std::uint64_t>(source) << 48) ^
             (index * 0xc2b2ae3d27d4eb4fULL));
}

double round3(double x) { return std::round(x * 1000.0) / 1000.0; }

Rect2 clip(const Rect2& r, int w, int h) {
  return {std::max(r.x1, 0.0), std::max(r.y1, 0.0), std::min(r.x2, double(w)), std::min(r.y2, double(h))};
}

int poisson(double mean, Rng& rng) {
  const double limit = std::exp(-mean);
  double p = rng.uniform();
  int k = 0;
  while (p > limit && k < 20) {
    p *= rng.uniform();
    ++k;
  }
  return k;
}

// Distance along the ray (origin at the camera, unit direction d, world frame) at which
// it enters `box`, or infinity when it misses it.
double ray_entry(const Vec3& d, const YawBox& box) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Vec3 o = -box.center;  // the camera, relative to the centre
  const Vec3 ol(c * o.x() + s * o.y(), -s * o.x() + c * o.y(), o.z());
  const Vec3 dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  double t0 = 0.0, t1 = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const double half = 0.5 * box.size[k];
    if (std::abs(dl[k]) < 1e-12) {
      if (std::abs(ol[k]) > half) return INFINITY;
      continue;
    }
    double a = (-half - ol[k]) / dl[k], b = (half - ol[k]) / dl[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return INFINITY;
  }
  return t0;
}

// What occludes: every object's box but a table's or desk's, whose legs hide little, so
// only their top slab counts; objects inside a container (a book on a shelf) are seen
// through its open front; and every person's body boxes.
struct Occluders {
  std::vector<YawBox> boxes;
  std::vector<int> owner;  // object index, or -1 for a person
};

Occluders occluders_of(const Scene& truth) {
  static const std::set<std::string> kOpenBelow = {"table", "desk", "coffee_table", "dining_table"};
  Occluders o;
  for (int i = 0; i < static_cast<int>(truth.objects.size()); ++i) {
    if (!truth.objects[i].box3d) continue;
    YawBox b = *truth.objects[i].box3d;
    if (kOpenBelow.count(truth.objects[i].label) && b.size.z() > 0.1) {
      b.center.z() = b.top_z() - 0.05;
      b.size.z() = 0.1;
    }
    o.boxes.push_back(b);
    o.owner.push_back(i);
  }
  for (const SceneHuman& h : truth.humans) {
    if (!h.pose) continue;
    for (const YawBox& part : HumanGeometry::from_pose(*h.pose).parts) {
      o.boxes.push_back(part);
      o.owner.push_back(-1);
    }
  }
  return o;
}

// The bounding rectangle of the part of object i's image (`amodal`, clipped to the
// image) that nothing nearer covers, or nothing when less than `min_fraction` is seen.
std::optional<Rect2> visible_rect(const Scene& truth, const Occluders& occ, int i, const Rect2& amodal,
                                  double min_fraction) {
  constexpr int kGrid = 24;
  const YawBox& box = *truth.objects[i].box3d;
  const double cw = amodal.width() / kGrid, ch = amodal.height() / kGrid;
  Rect2 seen{INFINITY, INFINITY, -INFINITY, -INFINITY};
  int hits = 0, visible = 0;
  for (int v = 0; v < kGrid; ++v) {
    for (int u = 0; u < kGrid; ++u) {
      const Vec2 px(amodal.x1 + (u + 0.5) * cw, amodal.y1 + (v + 0.5) * ch);
      const Vec3 d = truth.camera.ray_in_world(px).normalized();
      const double t = ray_entry(d, box);
      if (!std::isfinite(t)) continue;  // inside the rectangle, outside the hull
      ++hits;
      bool hidden = false;
      for (size_t k = 0; k < occ.boxes.size() && !hidden; ++k) {
        if (occ.owner[k] == i) continue;
        if (occ.owner[k] >= 0 && truth.objects[occ.owner[k]].box3d->contains(box.center)) continue;
        hidden = ray_entry(d, occ.boxes[k]) < t;
      }
      if (hidden) continue;
      ++visible;
      seen = {std::min(seen.x1, px.x() - 0.5 * cw), std::min(seen.y1, px.y() - 0.5 * ch),
              std::max(seen.x2, px.x() + 0.5 * cw), std::max(seen.y2, px.y() + 0.5 * ch)};
    }
  }
  if (hits == 0 || visible < min_fraction * hits) return std::nullopt;
  return Rect2{std::max(seen.x1, amodal.x1), std::max(seen.y1, amodal.y1), std::min(seen.x2, amodal.x2),
               std::min(seen.y2, amodal.y2)};
}

// The 2D detection of one object, or nothing when it is missed.
std::optional<Rect2> detect(const Rect2& truth, const DetectionNoise& n, int w, int h, Rng& rng,
                            double* score) {
  const double u = rng.uniform();
  const double e[4] = {rng.normal(), rng.normal(), rng.normal(), rng.normal()};
  const double s = rng.normal();
  const double a = std::sqrt(truth.area());
  const double t = std::clamp((a - n.small_px) / std::max(n.large_px - n.small_px, 1e-9), 0.0, 1.0);
  const double p_miss = n.miss_small + (n.miss_large - n.miss_small) * t;
  if (u < p_miss) return std::nullopt;
  const double jw = n.box_jitter * truth.width(), jh = n.box_jitter * truth.height();
  const Rect2 r = clip({truth.x1 + jw * e[0], truth.y1 + jh * e[1], truth.x2 + jw * e[2], truth.y2 + jh * e[3]}, w, h);
  if (r.width() < 2.0 || r.height() < 2.0) return std::nullopt;
  // Detectors are surer of large objects.
  *score = round3(std::clamp(0.6 + 0.35 * t + 0.05 * s, 0.3, 0.99));
  return Rect2{round3(r.x1), round3(r.y1), round3(r.x2), round3(r.y2)};
}

std::map<std::string, double> detect_actions(const std::map<std::string, double>& truth,
                                             const DetectionNoise& n, Rng& rng) {
  std::map<std::string, double> out;
  for (int a = 0; a < kNumActions; ++a) {
    const double u = rng.uniform(), p_true = rng.uniform(0.7, 0.98), p_missed = rng.uniform(0.15, 0.45),
                 p_false = rng.uniform(0.0, 0.15);
    const std::string name(action_name(a));
    double p = truth.count(name) ? (u < n.action_noise ? p_missed : p_true) : p_false;
    if (p >= 0.05) out[name] = round3(p);
  }
  // Now and then a confident interaction the person is not doing.
  const double u = rng.uniform(), p = rng.uniform(0.55, 0.8);
  const std::string wrong(action_name(rng.index(kNumInteractions)));
  if (u < n.action_noise && !truth.count(wrong)) out[wrong] = round3(p);
  return out;
}

}  // namespace

void make_observations(const Scene& truth, const SynthOptions& options, std::uint64_t seed,
                       Scene* observations, Scene* initial) {
  const DetectionNoise& dn = options.detection;
  const InitNoise& in = options.init;
  const CategoryTable& cats = CategoryTable::builtin();
  const int w = truth.image->width, h = truth.image->height;

  Scene obs;
  obs.image = truth.image;
  obs.camera.K = truth.camera.K;
  obs.has_rotation = false;  // pitch and roll are for init to find, from the 2D evidence
  Scene init = obs;

  const Occluders occ = dn.modal ? occluders_of(truth) : Occluders{};
  for (int i = 0; i < static_cast<int>(truth.objects.size()); ++i) {
    const SceneObject& t = truth.objects[i];
    Rng rb = stream(seed, kBoxes, i), ri = stream(seed, kObjectInit, i);
    if (!t.bbox2d) continue;  // out of view: no detector sees it
    SceneObject o;
    o.id = t.id;
    o.label = t.label;
    o.category = t.category;
    const std::optional<Rect2> seen =
        dn.modal ? visible_rect(truth, occ, i, *t.bbox2d, dn.min_visible_fraction) : t.bbox2d;
    o.bbox2d = detect(seen.value_or(*t.bbox2d), dn, w, h, rb, &o.score);  // the same draws either way
    if (!seen) o.bbox2d.reset();
    if (!o.bbox2d) continue;
    obs.objects.push_back(o);
    YawBox b = *t.box3d;
    const Vec3 ray = b.center.normalized();
    const Vec3 d = normal_vector<Vec3>(ri) * in.object_translate_m;
    b.center += d + ray * (in.object_depth_m * ri.normal());
    b.yaw += in.object_yaw_rad * ri.normal();
    b.size *= std::exp(in.object_scale_log * ri.normal());
    o.box3d = b;
    init.objects.push_back(o);
  }

  // False positives, with a 3D guess at the depth their box height suggests.
  Rng rf = stream(seed, kFalsePositives, 0);
  static const char* kLabels[] = {"chair", "cabinet", "box", "bag", "lamp", "picture", "book", "cup", "pillow", "bottle"};
  const int fps = poisson(dn.false_positives, rf);
  for (int k = 0; k < fps; ++k) {
    SceneObject o;
    o.id = "fp" + std::to_string(k + 1);
    o.label = kLabels[rf.index(10)];
    o.category = cats.find(o.label);
    const double bw = rf.uniform(30, 150), bh = bw * rf.uniform(0.6, 1.6);
    const double x1 = rf.uniform(0, std::max(1.0, w - bw)), y1 = rf.uniform(0, std::max(1.0, h - bh));
    o.bbox2d = clip({round3(x1), round3(y1), round3(x1 + bw), round3(y1 + bh)}, w, h);
    o.score = round3(rf.uniform(0.3, 0.6));
    const double yaw = rf.uniform(-M_PI, M_PI);
    obs.objects.push_back(o);
    const Vec3 size = cats[o.category].size_mean_m;
    const double depth = std::clamp(truth.camera.K(1, 1) * size.z() / o.bbox2d->height(), 1.0, 8.0);
    const Vec2 centre(0.5 * (o.bbox2d->x1 + o.bbox2d->x2), 0.5 * (o.bbox2d->y1 + o.bbox2d->y2));
    YawBox b;
    b.center = truth.camera.ray_in_world(centre) * depth;
    b.size = size;
    b.yaw = yaw;
    o.box3d = b;
    init.objects.push_back(o);
  }

  for (int j = 0; j < static_cast<int>(truth.humans.size()); ++j) {
    const SceneHuman& t = truth.humans[j];
    Rng rk = stream(seed, kKeypoints, j), ra = stream(seed, kActions, j), ri = stream(seed, kHumanInit, j);
    SceneHuman o;
    o.id = t.id;
    o.keypoint_layout = KeypointLayout::kH36m17;
    o.keypoints_raw.assign(kNumJoints, Vec3::Zero());
    for (int k = 0; k < kNumJoints; ++k) {
      const double u = rk.uniform(), du = rk.normal(), dv = rk.normal(), c = rk.uniform(0.6, 1.0);
      const Vec3& p = t.keypoints_raw[k];
      if (p.z() <= 0 || u < dn.keypoint_missing) continue;
      const double x = std::clamp(p.x() + dn.keypoint_px * du, 0.0, w - 1e-3);
      const double y = std::clamp(p.y() + dn.keypoint_px * dv, 0.0, h - 1e-3);
      o.keypoints_raw[k] = Vec3(round3(x), round3(y), round3(c));
    }
    o.keypoints = map_keypoints(KeypointLayout::kH36m17, o.keypoints_raw);
    o.actions = detect_actions(t.actions, dn, ra);
    obs.humans.push_back(o);
    HumanPose p = *t.pose;
    const Vec3 d = normal_vector<Vec3>(ri) * in.human_translate_m;
    p.pelvis_in_world += d + p.pelvis_in_world.normalized() * (in.human_depth_m * ri.normal());
    p.yaw += in.human_yaw_rad * ri.normal();
    p.scale *= std::exp(in.human_scale_log * ri.normal());
    for (int k = 1; k < kNumJoints; ++k) p.joint_local[k] += normal_vector<Vec3>(ri) * in.joint_m;
    o.pose = p;
    init.humans.push_back(o);
  }

  // Camera and layout of the rough state.
  Rng rc = stream(seed, kCameraInit, 0);
  double pitch, roll;
  pitch_roll_from_cam_from_world(truth.camera.cam_from_world, &pitch, &roll);
  const double dp = rc.normal(), dr = rc.normal(), dh = rc.normal(), dyaw = rc.normal();
  const double e[4] = {rc.normal(), rc.normal(), rc.normal(), rc.normal()};
  init.camera.cam_from_world =
      cam_from_world_from_pitch_roll(pitch + in.camera_angle_rad * dp, roll + in.camera_angle_rad * dr);
  init.has_rotation = true;
  YawBox L = *truth.layout;
  const double floor_drop = in.camera_height_m * dh;
  L.size.z() += floor_drop;
  L.center.z() -= 0.5 * floor_drop;
  const double ex0 = in.wall_m * e[0], ex1 = in.wall_m * e[1], ey0 = in.wall_m * e[2], ey1 = in.wall_m * e[3];
  L.size.x() = std::max(1.0, L.size.x() + ex0 + ex1);
  L.size.y() = std::max(1.0, L.size.y() + ey0 + ey1);
  L.center += rotate_z(Vec3(0.5 * (ex0 - ex1), 0.5 * (ey0 - ey1), 0), L.yaw);
  L.yaw += in.layout_yaw_rad * dyaw;
  init.layout = L;

  *observations = std::move(obs);
  *initial = std::move(init);
}

}  // namespace holistic::synth_detail
