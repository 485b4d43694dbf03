#include "init/human_init.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/LU>

#include "init/action_detector.h"
#include "init/lift.h"

namespace holistic {

bool HumanInitOptions::validate(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(min_confidence >= 0 && min_confidence <= 1)) return fail("min_confidence must be in [0, 1]");
  if (min_joints < 2 || min_joints > kNumJoints) return fail("min_joints must be in [2, 17]");
  if (!(keypoint_sigma_rel > 0)) return fail("keypoint_sigma_rel must be positive");
  if (!(prior_weight >= 0)) return fail("prior_weight must be non-negative");
  if (!(posture_prior_weight >= 0)) return fail("posture_prior_weight must be non-negative");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (yaw_starts < 1) return fail("yaw_starts must be at least 1");
  if (!(ankle_height_m >= 0)) return fail("ankle_height_m must be non-negative");
  if (!(min_anchor_drop_m >= 0)) return fail("min_anchor_drop_m must be non-negative");
  if (!(stature_sigma_rel > 0)) return fail("stature_sigma_rel must be positive");
  if (!(stature_ratio >= 0.5 && stature_ratio <= 1.5)) return fail("stature_ratio must lie in [0.5, 1.5]");
  if (!(min_scale > 0 && max_scale >= min_scale)) return fail("need 0 < min_scale <= max_scale");
  if (!(min_joint_range_m >= 0) || !(max_lowest_joint_m > 0)) return fail("need min_joint_range_m >= 0 and max_lowest_joint_m > 0");
  if (!(action_min_probability >= 0 && action_min_probability <= 1))
    return fail("action_min_probability must be in [0, 1]");
  return true;
}

namespace {

struct Anchor {
  int joint = -1;
  double height = 0;  // h0 above the floor, metres
  double sigma = 0;   // its uncertainty, metres
};

bool feet_on_floor(Posture p) { return p != Posture::kLie; }

// One candidate per observed joint, its h0 from the fitted pose hanging from a support:
// for postures with the feet on the floor, the lower fitted ankle at the ankle height
// (any other joint that far above it); for sitting without seen feet and for lying, the
// pelvis at the posture's height. The uncertainty grows with the distance from the
// support along the body (pose and stature errors).
std::vector<Anchor> anchor_candidates(const LiftResult& lift, const Keypoints2& kp,
                                      const HumanInitOptions& opt) {
  auto seen = [&](int j) { return kp.confidence[j] >= opt.min_confidence; };
  const double ankle_z = std::min(lift.local[kRightAnkle].z(), lift.local[kLeftAnkle].z());
  const bool sit = lift.posture == Posture::kSit;
  // A sitter's feet are on the floor only if the seat that implies is a chair's (feet
  // on a footrest or legs tucked up otherwise): then the seat rule anchors.
  const double feet_seat = opt.ankle_height_m - ankle_z - kSittingPelvisAboveSeatM;
  const bool feet_plausible = !sit || ((seen(kRightAnkle) || seen(kLeftAnkle)) &&
                                       feet_seat > 0.30 && feet_seat < 0.65);
  const bool use_feet = feet_on_floor(lift.posture) && feet_plausible;
  std::vector<Anchor> out;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!seen(j)) continue;
    Anchor a;
    a.joint = j;
    if (use_feet) {
      const double dz = lift.local[j].z() - ankle_z;
      a.height = opt.ankle_height_m + dz;
      a.sigma = (sit ? 0.05 : 0.02) + 0.04 * std::abs(dz);
    } else {
      const double dz = lift.local[j].z();
      a.height = posture_pelvis_height(lift.posture) + dz;
      a.sigma = 0.07 + 0.04 * std::abs(dz);
    }
    out.push_back(a);
  }
  return out;
}

// The paper's pinhole equation alpha [v2D; 1] = K R v3D with v3D's world height known:
// v3D = alpha * R^T K^-1 [v2D; 1], alpha from the z row. False when the ray meets the
// plane behind the camera or farther than `max_range_m`.
bool solve_pinhole(const Camera& cam, const Vec2& v2d, double z_world, double max_range_m, Vec3* v3d) {
  const Vec3 dir = cam.cam_from_world.transpose() * (cam.K.inverse() * Vec3(v2d.x(), v2d.y(), 1.0));
  if (std::abs(dir.z()) < 1e-12) return false;
  const double alpha = z_world / dir.z();
  if (!(alpha > 0)) return false;
  *v3d = alpha * dir;
  return v3d->norm() <= max_range_m;
}

std::string format(const char* fmt, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

// Whether a placed body is one a person can take: every joint at least
// opt.min_joint_range_m from the camera, and the lowest within
// opt.max_lowest_joint_m of the floor (a person stands, sits or lies on something).
bool plausible_placement(const Joints3& world, double floor_z, const HumanInitOptions& opt) {
  double lowest = INFINITY;
  for (const Vec3& j : world) {
    if (!(j.norm() >= opt.min_joint_range_m)) return false;
    lowest = std::min(lowest, j.z());
  }
  return lowest - floor_z <= opt.max_lowest_joint_m;
}

constexpr const char* kNoAnchorNote = "no anchor joint usable: depth from the template's bone lengths";

// (b) place: the anchor joint whose h0 pins the depth best goes through the pinhole
// equation; its depth ratio to the lift (scale about the camera, which keeps the 2D fit)
// is fused with the lift's own depth from the template's bone lengths. The placed joints
// (world frame); the scale, the anchor and what fell back go into *p.
Joints3 place_lift(const LiftResult& lift, const Keypoints2& kp, const Camera& cam, double floor_z,
                   const HumanInitOptions& opt, HumanInitPerson* p) {
  constexpr double kMaxRangeM = 100.0;
  const double stature = opt.stature_ratio;
  Joints3 world = lift.world;
  const Anchor* best = nullptr;
  Vec3 best_v3d = Vec3::Zero();
  double best_rel = std::numeric_limits<double>::infinity();
  const std::vector<Anchor> anchors =
      std::isfinite(floor_z) ? anchor_candidates(lift, kp, opt) : std::vector<Anchor>{};
  double extent_px = 1.0;
  {
    Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
    for (int j = 0; j < kNumJoints; ++j) {
      if (kp.confidence[j] < opt.min_confidence) continue;
      lo = lo.cwiseMin(kp.uv[j]);
      hi = hi.cwiseMax(kp.uv[j]);
    }
    extent_px = std::max((hi - lo).maxCoeff(), 1.0);
  }
  const double focal = 0.5 * (cam.K(0, 0) + cam.K(1, 1));
  for (const Anchor& a : anchors) {
    const double z = floor_z + a.height;
    if (std::abs(z) < opt.min_anchor_drop_m) continue;  // plane too near the camera
    Vec3 v3d;
    if (!solve_pinhole(cam, kp.uv[a.joint], z, kMaxRangeM, &v3d)) continue;
    if (lift.world[a.joint].norm() < 1e-6) continue;
    // Relative depth error of this anchor: h0's own uncertainty and the keypoint's
    // noise (in metres at the person's distance) over the drop below the camera.
    const double noise_m = opt.keypoint_sigma_rel * extent_px * lift.world[a.joint].norm() / focal;
    const double rel = std::hypot(a.sigma, noise_m) / std::abs(z);
    if (rel < best_rel) {
      best_rel = rel;
      best = &a;
      best_v3d = v3d;
    }
  }
  if (best) {
    const Vec3& fitted = lift.world[best->joint];
    const double s_anchor = best_v3d.norm() / fitted.norm();
    // Inverse-variance fusion in log depth: the anchor's against the stature prior's
    // (the prior table's stature: the template's size times stature_ratio).
    const double wa = 1.0 / (best_rel * best_rel);
    const double wb = 1.0 / (opt.stature_sigma_rel * opt.stature_sigma_rel);
    const double fused = std::exp((wa * std::log(s_anchor) + wb * std::log(stature)) / (wa + wb));
    p->scale = std::clamp(fused, stature * opt.min_scale, stature * opt.max_scale);
    p->anchor_scale = s_anchor;
    if (p->scale != fused) p->note = format("align scale %.3f clamped to %.3f", fused, p->scale);
    // Scaled about the camera, then shifted along with the anchor's observed ray.
    const Vec3 shift = best_v3d / s_anchor - fitted;
    for (int j = 0; j < kNumJoints; ++j) world[j] = p->scale * (lift.world[j] + shift);
    p->anchor_joint = best->joint;
    p->anchor_height_m = best->height;
  } else {
    p->scale = stature;
    for (Vec3& j : world) j *= stature;  // about the camera: the 2D fit stays
    p->note = kNoAnchorNote;
  }
  return world;
}

}  // namespace

namespace {

int observed_joints(const SceneHuman& h, const HumanInitOptions& opt) {
  int n = 0;
  for (int j = 0; j < kNumJoints; ++j) n += h.keypoints.confidence[j] >= opt.min_confidence;
  return n;
}

// Step (d) for one person: their actions from their keypoints, when the document gives
// none and the detector has weights. Returns whether it wrote them.
bool detect_actions_of(SceneHuman* h, const HumanInitOptions& opt) {
  const ActionDetector& detector = ActionDetector::builtin();
  if (!h->actions.empty() || !opt.detect_actions || !detector.ready()) return false;
  h->actions = action_map(detector.detect(h->keypoints, opt.min_confidence), opt.action_min_probability);
  return true;
}

}  // namespace

std::vector<bool> detect_missing_actions(Scene* scene, const HumanInitOptions& opt) {
  std::vector<bool> detected(scene->humans.size(), false);
  for (size_t j = 0; j < scene->humans.size(); ++j) {
    SceneHuman& h = scene->humans[j];
    if (observed_joints(h, opt) >= opt.min_joints) detected[j] = detect_actions_of(&h, opt);
  }
  return detected;
}

HumanInitReport init_humans(Scene* scene, double floor_z, const HumanInitOptions& opt,
                            const std::vector<bool>* detected) {
  HumanInitReport report;
  const ActionDetector& detector = ActionDetector::builtin();
  if (opt.detect_actions && !detector.ready())
    report.warnings.push_back("the action detector has no weights (placeholder file): actions not detected");
  LiftOptions lift_opt;
  lift_opt.min_confidence = opt.min_confidence;
  lift_opt.keypoint_sigma_rel = opt.keypoint_sigma_rel;
  lift_opt.prior_weight = opt.prior_weight;
  lift_opt.posture_prior_weight = opt.posture_prior_weight;
  lift_opt.max_iterations = opt.max_iterations;
  lift_opt.yaw_starts = opt.yaw_starts;
  const Camera& cam = scene->camera;

  for (size_t index = 0; index < scene->humans.size(); ++index) {
    SceneHuman& h = scene->humans[index];
    HumanInitPerson p;
    p.id = h.id;
    p.observed_joints = observed_joints(h, opt);
    p.actions_detected = detected && index < detected->size() && (*detected)[index];
    if (p.observed_joints < opt.min_joints) {
      p.note = "too few keypoints (" + std::to_string(p.observed_joints) + "): not posed";
      report.warnings.push_back("human " + h.id + ": " + p.note);
      p.actions = h.actions;
      report.people.push_back(std::move(p));
      continue;
    }
    // (d) first: the actions weigh the lift's postures.
    if (detect_actions_of(&h, opt)) p.actions_detected = true;
    p.actions = h.actions;
    if (h.pose && !opt.overwrite_pose) {
      p.note = "pose kept from the input";
      report.people.push_back(std::move(p));
      continue;
    }
    // (a) lift, (b) place; again without the posture when the placed body is one no
    // body takes (a joint at the lens, or floating over the floor): jumbled keypoints
    // (a detector's left and right swapped) are best explained by a pose seen end on,
    // a person lying along the line of sight, that the anchors then place at the camera.
    std::array<double, kNumPostures> posture_prob = posture_probabilities(h.actions);
    const HumanInitPerson before = p;
    HumanInitPerson first;
    Joints3 world, first_world;
    bool lifted = false;
    for (int attempt = 0; attempt < 2; ++attempt) {
      p = before;
      const LiftResult lift = lift_pose(h.keypoints, cam, posture_prob, hand_action(h.actions), lift_opt);
      if (!lift.ok) {
        if (attempt > 0) p = first, world = first_world;  // the first placement stands
        break;
      }
      lifted = true;
      p.posture = std::string(posture_name(lift.posture));
      p.lift_residual_px = lift.residual_px;
      world = place_lift(lift, h.keypoints, cam, floor_z, opt, &p);
      if (attempt > 0) {
        p.note = (p.note.empty() ? "" : p.note + "; ") + "lifted again without " + first.posture +
                 ", whose fit was placed where no body can be";
        break;
      }
      if (!std::isfinite(floor_z) || plausible_placement(world, floor_z, opt)) break;
      first = p;
      first_world = world;
      first.note = (p.note.empty() ? "" : p.note + "; ") + "placed where no body can be, and no other posture fits";
      posture_prob[static_cast<int>(lift.posture)] = 0.0;
    }
    if (!lifted) {
      p = before;
      p.note = "the lift found no finite fit: not posed";
      report.warnings.push_back("human " + h.id + ": " + p.note);
      report.people.push_back(std::move(p));
      continue;
    }
    if (p.anchor_joint < 0) report.warnings.push_back("human " + h.id + ": " + kNoAnchorNote);
    // (c) the scene's parametrisation: canonical yaw from hips and shoulders, local
    // offsets at scale 1.
    HumanPose pose = HumanPose::from_joints(world);
    pose.scale = p.scale;
    for (Vec3& l : pose.joint_local) l /= p.scale;
    h.pose = pose;
    p.posed = true;
    p.fit_residual_px = reprojection_rms(pose.joints_in_world(), h.keypoints, cam, opt.min_confidence);
    ++report.posed;
    report.people.push_back(std::move(p));
  }
  return report;
}

}  // namespace holistic
