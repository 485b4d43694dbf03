#include "eval/real_cases.h"

#include <algorithm>
#include <cmath>

#include "init/adapters.h"
#include "inference/rng.h"
#include "scene/io.h"

namespace holistic {

namespace {

namespace fs = std::filesystem;

// A document as `holistic` reads it back from its file: the cases must equal what the
// command line would see in the documents `bench --save` writes.
Scene round_trip(const Scene& s, const std::string& name) { return parse_scene_text(scene_to_text(s), name); }

Rect2 clip(const Rect2& r, double w, double h) {
  return {std::clamp(r.x1, 0.0, w), std::clamp(r.y1, 0.0, h), std::clamp(r.x2, 0.0, w), std::clamp(r.y2, 0.0, h)};
}

}  // namespace

bool RealNoise::validate(std::string* error) const {
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!nonneg(box_jitter) || !nonneg(keypoint_px) || !nonneg(pitch_rad) || !nonneg(roll_rad) || !nonneg(floor_m) ||
      !nonneg(object_yaw_rad) || !nonneg(human_yaw_rad) || !(object_translate_m.array() >= 0).all() ||
      !(human_translate_m.array() >= 0).all())
    *error = "noise spreads must be finite and >= 0";
  else if (!(object_scale_min > 0 && object_scale_min <= object_scale_max) ||
           !(human_scale_min > 0 && human_scale_min <= human_scale_max))
    *error = "scale ranges must be positive with min <= max";
  else return true;
  return false;
}

Scene jittered_observations(const Scene& truth, const RealNoise& noise, std::uint64_t seed) {
  Rng rng(seed);
  Scene s = truth;
  const double w = s.image ? s.image->width : 0, h = s.image ? s.image->height : 0;
  std::erase_if(s.objects, [](const SceneObject& o) { return !o.bbox2d; });
  for (SceneObject& o : s.objects) {
    o.box3d.reset();
    const Rect2 r = *o.bbox2d;
    const double x1 = rng.normal(), y1 = rng.normal(), x2 = rng.normal(), y2 = rng.normal();
    Rect2 j{r.x1 + noise.box_jitter * r.width() * x1, r.y1 + noise.box_jitter * r.height() * y1,
            r.x2 + noise.box_jitter * r.width() * x2, r.y2 + noise.box_jitter * r.height() * y2};
    if (w > 0 && h > 0) j = clip(j, w, h);
    // A jitter that inverts a thin box keeps the box as it was.
    if (j.x2 - j.x1 > 1 && j.y2 - j.y1 > 1) o.bbox2d = j;
  }
  for (SceneHuman& hu : s.humans) {
    hu.pose.reset();
    hu.actions.clear();
    for (Vec3& p : hu.keypoints_raw) {
      const double du = rng.normal(), dv = rng.normal();
      if (p.z() <= 0) continue;
      p.x() += noise.keypoint_px * du;
      p.y() += noise.keypoint_px * dv;
      if (w > 0 && h > 0 && (p.x() < 0 || p.y() < 0 || p.x() >= w || p.y() >= h)) p = Vec3::Zero();
    }
    if (hu.keypoint_layout) hu.keypoints = map_keypoints(*hu.keypoint_layout, hu.keypoints_raw);
  }
  s.layout.reset();
  s.support.clear();
  s.hoi.clear();
  s.has_rotation = false;
  s.camera.cam_from_world = level_cam_from_world();
  s.meta = nlohmann::json::object();
  if (truth.meta.contains("source")) s.meta["source"] = truth.meta["source"];
  return s;
}

Scene perturbed_start(const Scene& truth, const Scene& observations, const RealNoise& noise, std::uint64_t seed) {
  Rng rng(seed);
  Scene s = observations;
  s.has_rotation = true;
  double pitch = 0, roll = 0;
  pitch_roll_from_cam_from_world(truth.camera.cam_from_world, &pitch, &roll);
  pitch += noise.pitch_rad * rng.normal();
  roll += noise.roll_rad * rng.normal();
  s.camera.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
  if (truth.layout) {
    YawBox room = *truth.layout;
    const double dz = noise.floor_m * rng.normal();  // the floor moves; the ceiling stays
    room.center.z() += 0.5 * dz;
    room.size.z() -= dz;
    s.layout = room;
  }
  for (SceneObject& o : s.objects) {
    const int t = truth.find_object(o.id);
    if (t < 0 || !truth.objects[t].box3d) continue;
    YawBox b = *truth.objects[t].box3d;
    const Vec3 d = normal_vector<Vec3>(rng);
    b.center += d.cwiseProduct(noise.object_translate_m);
    for (int k = 0; k < 3; ++k) b.size[k] *= rng.uniform(noise.object_scale_min, noise.object_scale_max);
    b.yaw += noise.object_yaw_rad * rng.normal();
    o.box3d = b;
  }
  for (SceneHuman& h : s.humans) {
    const int t = truth.find_human(h.id);
    if (t < 0 || !truth.humans[t].pose) continue;
    HumanPose p = *truth.humans[t].pose;
    const Vec3 d = normal_vector<Vec3>(rng);
    p.pelvis_in_world += d.cwiseProduct(noise.human_translate_m);
    p.yaw += noise.human_yaw_rad * rng.normal();
    p.scale *= rng.uniform(noise.human_scale_min, noise.human_scale_max);
    h.pose = p;
    h.actions = truth.humans[t].actions;
  }
  // As `holistic infer` would read the document: a pose's scale is baked into its joints.
  return round_trip(s, "perturbed start");
}

std::vector<RealCase> i3db_cases(const fs::path& i3db_dir, const I3dbSceneOptions& options, const RealNoise& noise,
                                 KeypointSource keypoints, std::uint64_t seed) {
  std::vector<fs::path> recordings;
  for (const auto& e : fs::directory_iterator(i3db_dir))
    if (e.is_directory() && fs::exists(e.path() / "gt" / "actions.txt")) recordings.push_back(e.path());
  std::sort(recordings.begin(), recordings.end());
  std::vector<RealCase> out;
  for (const fs::path& dir : recordings) {
    const I3dbSequence seq = load_i3db(dir);
    const I3dbFloor floor = estimate_i3db_floor(seq, 0.08, options.max_disagreement_px);
    const std::vector<I3dbObject> objects = i3db_objects(load_i3db_parts(dir), floor);
    const double scale = options.scale_to_adult ? i3db_adult_scale(seq, options.max_disagreement_px) : 1.0;
    for (int index : i3db_frame_choice(seq, options)) {
      const I3dbFrame& f = seq.frames[index];
      RealCase c;
      c.group = "i3db/" + seq.name;
      char frame[16];
      std::snprintf(frame, sizeof frame, "%05d", f.frame);
      c.name = c.group + "/" + frame;
      Scene truth = i3db_truth_scene(seq, floor, objects, f, options);
      if (scale != 1.0) {
        scale_about_camera(scale, &truth);
        truth.meta["source"]["scale_to_adult"] = scale;
      }
      c.truth = round_trip(truth, c.name);
      Scene obs = jittered_observations(c.truth, noise, seed + out.size());
      if (keypoints == KeypointSource::kDetected) {
        SceneHuman& h = obs.humans.at(0);
        h.keypoint_layout = KeypointLayout::kH36m17;
        h.keypoints_raw.assign(kNumJoints, Vec3::Zero());
        for (int j = 0; j < kNumJoints; ++j)
          if (f.detected.confidence[j] > 0)
            h.keypoints_raw[j] = Vec3(f.detected.uv[j].x(), f.detected.uv[j].y(), f.detected.confidence[j]);
        h.keypoints = map_keypoints(KeypointLayout::kH36m17, h.keypoints_raw);
      }
      c.observations = round_trip(obs, c.name);
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::vector<RealCase> sunrgbd_cases(const fs::path& dir) {
  std::vector<std::string> ids;
  for (const auto& e : fs::directory_iterator(dir / "label"))
    if (e.path().extension() == ".txt") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  std::vector<RealCase> out;
  for (const std::string& id : ids) {
    ImportOptions o;
    o.sunrgbd_calib = (dir / "calib" / (id + ".txt")).string();
    o.sunrgbd_label = (dir / "label" / (id + ".txt")).string();
    if (fs::exists(dir / "image" / (id + ".jpg"))) o.image = (dir / "image" / (id + ".jpg")).string();
    RealCase c;
    c.group = "sunrgbd";
    c.name = "sunrgbd/" + id;
    c.image_path = o.image;
    Scene obs = import_observations(o, "", nullptr);
    obs.image->path.clear();  // the bench reads no pixels; a path would be relative to nothing
    c.observations = round_trip(obs, c.name);
    Scene truth = import_sunrgbd_truth(o.sunrgbd_calib, o.sunrgbd_label, o);
    if (truth.image) truth.image->path.clear();
    c.truth = round_trip(truth, c.name);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace holistic
