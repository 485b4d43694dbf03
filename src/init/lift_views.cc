#include "init/lift_views.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace holistic {

double library_pelvis_height(Posture posture, const Joints3& local, Rng& rng) {
  switch (posture) {
    case Posture::kSit: {
      // Feet on the floor when the seat that implies is a plausible one, else a random
      // seat with the feet off the floor (tucked or stretched legs).
      const double seat = rng.uniform(0.38, 0.55);
      const double feet = 0.08 - std::min(local[kRightAnkle].z(), local[kLeftAnkle].z());
      const double feet_seat = feet - kSittingPelvisAboveSeatM;
      return feet_seat > 0.35 && feet_seat < 0.60 ? feet : seat + kSittingPelvisAboveSeatM;
    }
    case Posture::kLie:
      return rng.uniform() < 0.7 ? rng.uniform(0.40, 0.65) : rng.uniform(0.10, 0.20);
    default: {
      const double lowest = std::min(local[kRightAnkle].z(), local[kLeftAnkle].z());
      return 0.08 - lowest;  // kStandingPelvisHeightM - 0.87 for the template
    }
  }
}

PersonView random_person_view(const Joints3& local, double pelvis_height_m, Rng& rng,
                              const ViewOptions& o) {
  PersonView v;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double focal = rng.uniform(o.min_focal_px, o.max_focal_px);
    const double cam_h = rng.uniform(o.min_camera_height_m, o.max_camera_height_m);
    const double dist = rng.uniform(o.min_distance_m, o.max_distance_m);
    const double half_fov = std::atan(0.5 * o.width / focal);
    const double azimuth = rng.uniform(-0.7, 0.7) * half_fov;
    const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double pitch_jitter = o.pitch_jitter_rad * rng.normal();
    const double roll = rng.uniform(-o.max_roll_rad, o.max_roll_rad);
    v.floor_z = -cam_h;
    const double middle_z = v.floor_z + std::max(pelvis_height_m, 0.5);
    const double pitch = std::clamp(std::atan2(middle_z, dist) + pitch_jitter, -1.0, 0.4);
    v.camera.K << focal, 0, 0.5 * o.width, 0, focal, 0.5 * o.height, 0, 0, 1;
    v.camera.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
    v.truth = HumanPose{};
    v.truth.joint_local = local;
    v.truth.yaw = yaw;
    v.truth.pelvis_in_world =
        Vec3(dist * std::sin(azimuth), dist * std::cos(azimuth), v.floor_z + pelvis_height_m);
    Vec2 pelvis_px;
    if (v.camera.project(v.truth.pelvis_in_world, &pelvis_px) && pelvis_px.x() >= 0 &&
        pelvis_px.y() >= 0 && pelvis_px.x() < o.width && pelvis_px.y() < o.height)
      break;
  }
  const Joints3 world = v.truth.joints_in_world();
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (int j = 0; j < kNumJoints; ++j) {
    Vec2 uv;
    if (!v.camera.project(world[j], &uv)) continue;
    lo = lo.cwiseMin(uv);
    hi = hi.cwiseMax(uv);
    if (uv.x() < 0 || uv.y() < 0 || uv.x() >= o.width || uv.y() >= o.height) continue;
    v.clean.uv[j] = uv;
    v.clean.confidence[j] = 1.0;
  }
  const double extent = std::max((hi - lo).maxCoeff(), 1.0);
  v.keypoints = v.clean;
  const bool coco = rng.uniform() < o.coco_probability;
  const bool legs_hidden = rng.uniform() < o.legs_hidden_probability;
  const double layout = rng.uniform();  // after coco: openpose, then neck-less
  const bool openpose = !coco && layout < o.openpose_probability;
  const bool neckless = !coco && !openpose && layout < o.openpose_probability + o.neck_missing_probability;
  for (int j = 0; j < kNumJoints; ++j) {
    // Draw every number for every joint so the stream does not depend on which joints
    // were visible (a view's corruption then varies smoothly with the options).
    const double nx = rng.normal(), ny = rng.normal(), drop = rng.uniform();
    if (v.keypoints.confidence[j] <= 0) continue;
    v.keypoints.uv[j] += Vec2(nx, ny) * (o.keypoint_noise_rel * extent);
    const bool leg = j == kRightKnee || j == kRightAnkle || j == kLeftKnee || j == kLeftAnkle;
    const bool layout_drop = (coco && (j == kHeadTop || j == kNeck)) || (openpose && j == kHeadTop) ||
                             (neckless && j == kNeck);
    if (drop < o.drop_probability || layout_drop || (legs_hidden && leg)) {
      v.keypoints.uv[j] = Vec2::Zero();
      v.keypoints.confidence[j] = 0.0;
    }
  }
  if (openpose && v.keypoints.confidence[kNeck] > 0 && v.keypoints.confidence[kLeftShoulder] > 0 &&
      v.keypoints.confidence[kRightShoulder] > 0)
    v.keypoints.uv[kNeck] = 0.5 * (v.keypoints.uv[kLeftShoulder] + v.keypoints.uv[kRightShoulder]);
  return v;
}

}  // namespace holistic
