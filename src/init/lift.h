// Lifting 2D keypoints to a 3D pose (step 4a of `holistic init`, after Tome et al.'s
// idea of a 3D pose model fitted to 2D evidence): a kinematic 17-joint skeleton whose
// bone lengths are those of a posture template (pose_library.h, stature 1.75 m) and
// whose bone directions are free, fitted by Levenberg-Marquardt (lift_solver.h) to the
// keypoints under the full perspective camera, with a Gaussian prior on each bone's
// deviation from the template. Every posture template is tried (several yaw starts
// each) and the cheapest fit, including -log p(posture) from the actions, wins.
// The person's local frame is the scene format's (+x forward, +y left, +z up, origin at
// the pelvis); the camera's rotation is known, so the frame's z is the world's.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/camera.h"
#include "init/lift_solver.h"
#include "init/pose_library.h"
#include "scene/keypoints.h"

namespace holistic {

struct LiftOptions {
  double min_confidence = 0.05;     // a keypoint counts when its confidence reaches this
  double keypoint_sigma_rel = 0.03; // keypoint noise, fraction of the 2D extent
  double prior_weight = 1.0;        // scales the bone priors' information
  double posture_prior_weight = 1.0;
  int max_iterations = 60;
  int yaw_starts = 8;
};

// The skeleton model: parameters x = [pelvis_world (3, m), yaw (rad), then per bone
// (joints 1..16, the bone from its parent) two tangent-plane coordinates (rad) of its
// direction's rotation away from the template's (exponential map on the sphere)].
class SkeletonModel {
 public:
  static constexpr int kNumBones = kNumJoints - 1;
  static constexpr int kNumParams = 4 + 2 * kNumBones;

  explicit SkeletonModel(const Joints3& template_local);
  // Person-frame joints for the bone parameters (x.tail(2 * kNumBones)).
  Joints3 local_joints(const Eigen::VectorXd& x) const;
  // World joints: pelvis + Rz(yaw) * local.
  Joints3 world_joints(const Eigen::VectorXd& x) const;
  // x with the template's bones at the given pelvis and yaw.
  Eigen::VectorXd initial(const Vec3& pelvis_world, double yaw) const;
  double bone_length(int joint) const { return length_[joint]; }
  // Derivatives of each bone's unit direction (person frame) with respect to its two
  // tangent coordinates, at x (index: the bone's child joint; 0 unused).
  void direction_derivatives(const Eigen::VectorXd& x, std::array<Vec3, kNumJoints>* d_da,
                             std::array<Vec3, kNumJoints>* d_db) const;

 private:
  Joints3 template_;
  std::array<double, kNumJoints> length_{};
  std::array<Vec3, kNumJoints> dir_, t1_, t2_;
};

// The least-squares problem of one posture: reprojection residuals of the observed
// joints (pixels over the keypoint sigma, times sqrt(confidence)) and the bones' prior
// residuals (tangent coordinates over their sigma). Exposed for tests.
class LiftProblem {
 public:
  LiftProblem(const SkeletonModel& model, const Keypoints2& keypoints, const Camera& camera,
              const LiftOptions& options);
  int observed() const { return static_cast<int>(joints_.size()); }
  int num_residuals() const { return 2 * observed() + 2 * SkeletonModel::kNumBones; }
  void residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r) const;
  // Analytic: chain rule through the projection, the yaw and the bone chain. root_only:
  // the first four columns alone (pelvis and yaw), for the rigid starts.
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J, bool root_only = false) const;
  // Where jacobian() can be nonzero (a row's root and the bones above its joint).
  const JacobianPattern& pattern() const { return pattern_; }
  // Centroid and larger side of the observed keypoints' bounding box, pixels.
  const Vec2& centroid() const { return centroid_; }
  const std::vector<int>& joints() const { return joints_; }
  const std::vector<Vec2>& uv() const { return uv_; }

 private:
  const SkeletonModel& model_;
  const Camera& camera_;
  std::vector<int> joints_;
  std::vector<Vec2> uv_;
  std::vector<double> weight_;  // sqrt(confidence) / sigma_px
  Vec2 centroid_ = Vec2::Zero();
  double prior_sqrt_weight_ = 1.0;
  JacobianPattern pattern_;
};

// Prior sigma (rad) of the bone ending at each joint (index 0 unused).
extern const std::array<double, kNumJoints> kBoneSigma;

// Posture probabilities implied by an action map (sit or sit_at -> sit, ...), normalised
// with a floor so that no posture is ruled out; uniform for an empty map.
std::array<double, kNumPostures> posture_probabilities(const std::map<std::string, double>& actions);
// The most probable hand action (read, call, hold, use_laptop) at probability >= 0.5,
// or kNumActions (arms at rest).
Action hand_action(const std::map<std::string, double>& actions);

struct LiftResult {
  bool ok = false;           // false: too few observed joints or no finite fit
  Posture posture = Posture::kStand;
  Joints3 world = zero_joints();  // fitted joints, world frame, stature 1.75 m
  Joints3 local = zero_joints();  // the same in the fitted person frame
  double yaw = 0;            // of the fitted person frame
  double cost = 0;           // data + prior + posture terms at the optimum
  double residual_px = 0;    // RMS reprojection error over observed joints
  int observed = 0;
  std::array<double, kNumPostures> posture_cost{};  // best cost per posture
};

// Fits every posture; `posture_prob` weighs them (see posture_probabilities) and
// `hands` picks the arm template (kNumActions: at rest).
LiftResult lift_pose(const Keypoints2& keypoints, const Camera& camera,
                     const std::array<double, kNumPostures>& posture_prob, Action hands,
                     const LiftOptions& options);

// RMS pixel distance between the projections of `world` joints and the observed
// keypoints (confidence >= min_confidence); 0 when none.
double reprojection_rms(const Joints3& world, const Keypoints2& keypoints, const Camera& camera,
                        double min_confidence);

}  // namespace holistic
