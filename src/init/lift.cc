#include "init/lift.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "init/lift_solver.h"

namespace holistic {

// Loose for limbs (arms do anything), tight where the skeleton is nearly rigid (hips,
// shoulders, spine): the 2D evidence then moves limbs, not the torso's shape.
const std::array<double, kNumJoints> kBoneSigma = {
    0.0,                     // pelvis (no bone)
    0.10, 0.35, 0.35,        // right hip, thigh, shin
    0.10, 0.35, 0.35,        // left
    0.15, 0.15, 0.20, 0.30,  // spine, thorax, neck, head
    0.15, 0.60, 0.70,        // left shoulder, upper arm, forearm
    0.15, 0.60, 0.70,        // right
};

namespace {

constexpr double kPi = std::numbers::pi;

Vec3 rotate_z(const Vec3& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

// Residuals far outside any fit, for joints behind the camera: LM rejects such steps.
constexpr double kBehindResidual = 1e3;

double wrap_angle(double a) { return std::remainder(a, 2.0 * kPi); }

struct Fit {
  Eigen::VectorXd x;
  double cost = std::numeric_limits<double>::infinity();
};

// Rigid starts, then a full fit from the two best distinct headings (front and back
// views of a symmetric-looking pose are the usual pair of minima).
Fit fit_posture(const SkeletonModel& model, const Joints3& tmpl, const LiftProblem& prob,
                const Camera& camera, const LiftOptions& opt) {
  const std::vector<int>& joints = prob.joints();
  // Depth guess from the spread of the observed joints: 3D spread (template, viewed from
  // an arbitrary side: sqrt(2/3) of it) against the 2D spread, times the focal length.
  Vec3 c3 = Vec3::Zero();
  for (int j : joints) c3 += tmpl[j];
  c3 /= static_cast<double>(joints.size());
  double s3 = 0, s2 = 0;
  for (size_t i = 0; i < joints.size(); ++i) {
    s3 += (tmpl[joints[i]] - c3).squaredNorm();
    s2 += (prob.uv()[i] - prob.centroid()).squaredNorm();
  }
  const double focal = 0.5 * (camera.K(0, 0) + camera.K(1, 1));
  double depth = s2 > 0 ? focal * std::sqrt(s3 * 2.0 / 3.0 / s2) : 3.0;
  depth = std::clamp(depth, 0.5, 50.0);
  const Vec3 ray = camera.ray_in_world(prob.centroid());

  // Tolerances for pixels, not for digits: a relative decrease of 1e-6 is far below the
  // keypoints' noise, and stopping there halves the lift's time.
  LmOptions rigid_lm;
  rigid_lm.max_iterations = 25;
  rigid_lm.cost_tolerance = 1e-4;
  rigid_lm.absolute_cost_tolerance = 1e-3;
  std::vector<Fit> rigid;
  Eigen::VectorXd full;
  Eigen::VectorXd x_rigid;  // the two functions' buffer, reused call to call
  const ResidualFunction rigid_f = [&](const Eigen::VectorXd& x4, Eigen::VectorXd* r) {
    x_rigid = full;
    x_rigid.head<4>() = x4;
    prob.residuals(x_rigid, r);
  };
  const JacobianFunction rigid_j = [&](const Eigen::VectorXd& x4, Eigen::MatrixXd* J) {
    x_rigid = full;
    x_rigid.head<4>() = x4;
    prob.jacobian(x_rigid, J, /*root_only=*/true);
  };
  for (int k = 0; k < opt.yaw_starts; ++k) {
    const double yaw = wrap_angle(2.0 * kPi * k / opt.yaw_starts);
    full = model.initial(depth * ray - rotate_z(c3, yaw), yaw);
    const LmResult res = minimize_lm(rigid_f, full.head<4>(), rigid_lm, &rigid_j);
    full.head<4>() = res.x;
    full[3] = wrap_angle(full[3]);
    rigid.push_back({full, res.cost});
  }
  std::stable_sort(rigid.begin(), rigid.end(), [](const Fit& a, const Fit& b) { return a.cost < b.cost; });
  std::vector<const Fit*> starts = {&rigid[0]};
  for (size_t i = 1; i < rigid.size() && starts.size() < 2; ++i)
    if (std::abs(wrap_angle(rigid[i].x[3] - rigid[0].x[3])) > 0.5) starts.push_back(&rigid[i]);

  LmOptions full_lm;
  full_lm.max_iterations = opt.max_iterations;
  full_lm.cost_tolerance = 1e-6;
  full_lm.absolute_cost_tolerance = 1e-4;
  const ResidualFunction f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* r) { prob.residuals(x, r); };
  const JacobianFunction jf = [&](const Eigen::VectorXd& x, Eigen::MatrixXd* J) { prob.jacobian(x, J); };
  Fit best;
  for (const Fit* s : starts) {
    const LmResult res = minimize_lm(f, s->x, full_lm, &jf, &prob.pattern());
    if (std::isfinite(res.cost) && res.cost < best.cost) best = {res.x, res.cost};
  }
  return best;
}

}  // namespace

SkeletonModel::SkeletonModel(const Joints3& template_local) : template_(template_local) {
  for (int j = 1; j < kNumJoints; ++j) {
    const Vec3 bone = template_[j] - template_[kJointParent[j]];
    length_[j] = bone.norm();
    dir_[j] = length_[j] > 1e-9 ? Vec3(bone / length_[j]) : Vec3::UnitZ();
    // Any basis of the tangent plane will do; this one avoids the pole of each bone.
    Vec3 t1 = dir_[j].cross(Vec3::UnitZ());
    if (t1.norm() < 1e-6) t1 = dir_[j].cross(Vec3::UnitX());
    t1_[j] = t1.normalized();
    t2_[j] = dir_[j].cross(t1_[j]);
  }
  dir_[0] = t1_[0] = t2_[0] = Vec3::Zero();
}

Joints3 SkeletonModel::local_joints(const Eigen::VectorXd& x) const {
  Joints3 out = zero_joints();
  for (int j = 1; j < kNumJoints; ++j) {  // parents precede children in H36M order
    const double a = x[4 + 2 * (j - 1)], b = x[4 + 2 * (j - 1) + 1];
    const Vec3 w = a * t1_[j] + b * t2_[j];
    const double theta = std::sqrt(a * a + b * b);
    const Vec3 d = theta > 1e-12 ? Vec3(std::cos(theta) * dir_[j] + (std::sin(theta) / theta) * w)
                                 : Vec3(dir_[j] + w);
    out[j] = out[kJointParent[j]] + length_[j] * d;
  }
  return out;
}

Joints3 SkeletonModel::world_joints(const Eigen::VectorXd& x) const {
  const Joints3 local = local_joints(x);
  const Vec3 pelvis(x[0], x[1], x[2]);
  Joints3 out;
  for (int j = 0; j < kNumJoints; ++j) out[j] = pelvis + rotate_z(local[j], x[3]);
  return out;
}

Eigen::VectorXd SkeletonModel::initial(const Vec3& pelvis_world, double yaw) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumParams);
  x.head<3>() = pelvis_world;
  x[3] = yaw;
  return x;
}

namespace {

// d/dw of cos|w| d0 + sin|w| / |w| w along the tangent direction t (w = a t1 + b t2,
// `component` is w's coordinate along t).
Vec3 exp_map_derivative(const Vec3& d0, const Vec3& w, double theta, const Vec3& t, double component) {
  if (theta < 1e-8) return t;
  const double s = std::sin(theta), c = std::cos(theta);
  const double sinc = s / theta, dsinc = (theta * c - s) / (theta * theta);
  return -s * (component / theta) * d0 + sinc * t + dsinc * (component / theta) * w;
}

}  // namespace

void SkeletonModel::direction_derivatives(const Eigen::VectorXd& x, std::array<Vec3, kNumJoints>* d_da,
                                          std::array<Vec3, kNumJoints>* d_db) const {
  (*d_da)[0] = (*d_db)[0] = Vec3::Zero();
  for (int j = 1; j < kNumJoints; ++j) {
    const double a = x[4 + 2 * (j - 1)], b = x[4 + 2 * (j - 1) + 1];
    const Vec3 w = a * t1_[j] + b * t2_[j];
    const double theta = std::sqrt(a * a + b * b);
    (*d_da)[j] = exp_map_derivative(dir_[j], w, theta, t1_[j], a);
    (*d_db)[j] = exp_map_derivative(dir_[j], w, theta, t2_[j], b);
  }
}

LiftProblem::LiftProblem(const SkeletonModel& model, const Keypoints2& kp, const Camera& camera,
                         const LiftOptions& o)
    : model_(model), camera_(camera), prior_sqrt_weight_(std::sqrt(o.prior_weight)) {
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (int j = 0; j < kNumJoints; ++j) {
    if (!(kp.confidence[j] >= o.min_confidence) || !kp.uv[j].allFinite()) continue;
    joints_.push_back(j);
    uv_.push_back(kp.uv[j]);
    lo = lo.cwiseMin(kp.uv[j]);
    hi = hi.cwiseMax(kp.uv[j]);
    centroid_ += kp.uv[j];
  }
  if (!joints_.empty()) {
    centroid_ /= static_cast<double>(joints_.size());
    // The noise scales with the person's size in the image (detectors err in fractions
    // of the body), with a floor of a pixel.
    const double sigma = std::max(o.keypoint_sigma_rel * std::max((hi - lo).maxCoeff(), 1.0), 1.0);
    for (int j : joints_) weight_.push_back(std::sqrt(std::min(kp.confidence[j], 1.0)) / sigma);
  }
  auto end_row = [&] { pattern_.row_start.push_back(static_cast<int>(pattern_.cols.size())); };
  for (int j : joints_) {
    std::vector<int> cols = {0, 1, 2, 3};
    for (int b = j; b > 0; b = kJointParent[b]) {
      cols.push_back(4 + 2 * (b - 1));
      cols.push_back(4 + 2 * (b - 1) + 1);
    }
    std::sort(cols.begin(), cols.end());
    for (int row = 0; row < 2; ++row) {
      pattern_.cols.insert(pattern_.cols.end(), cols.begin(), cols.end());
      end_row();
    }
  }
  for (int c = 4; c < SkeletonModel::kNumParams; ++c) {
    pattern_.cols.push_back(c);
    end_row();
  }
}

void LiftProblem::residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r) const {
  const int n = observed();
  r->resize(num_residuals());
  const Joints3 world = model_.world_joints(x);
  for (int i = 0; i < n; ++i) {
    const Vec3 pc = camera_.to_cam(world[joints_[i]]);
    if (pc.z() <= Camera::kNearM) {
      (*r)[2 * i] = (*r)[2 * i + 1] = kBehindResidual;
      continue;
    }
    const Vec2 d = camera_.project_cam(pc) - uv_[i];
    (*r)[2 * i] = weight_[i] * d.x();
    (*r)[2 * i + 1] = weight_[i] * d.y();
  }
  for (int b = 0; b < SkeletonModel::kNumBones; ++b) {
    const double s = prior_sqrt_weight_ / kBoneSigma[b + 1];
    (*r)[2 * n + 2 * b] = s * x[4 + 2 * b];
    (*r)[2 * n + 2 * b + 1] = s * x[4 + 2 * b + 1];
  }
}

void LiftProblem::jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J, bool root_only) const {
  const int n = observed();
  J->setZero(num_residuals(), root_only ? 4 : SkeletonModel::kNumParams);
  const Joints3 local = model_.local_joints(x);
  std::array<Vec3, kNumJoints> d_da, d_db;
  if (!root_only) model_.direction_derivatives(x, &d_da, &d_db);
  const double yaw = x[3], c = std::cos(yaw), s = std::sin(yaw);
  Mat3 rz, drz;
  rz << c, -s, 0, s, c, 0, 0, 0, 1;
  drz << -s, -c, 0, c, -s, 0, 0, 0, 0;
  const Mat3 kr = camera_.K * camera_.cam_from_world;
  const Vec3 pelvis(x[0], x[1], x[2]);
  for (int i = 0; i < n; ++i) {
    const int j = joints_[i];
    const Vec3 world = pelvis + rz * local[j];
    if (camera_.to_cam(world).z() <= Camera::kNearM) continue;  // constant residual
    // Pixel = (h0 / h2, h1 / h2) with h = K R world.
    const Vec3 h = kr * world;
    Eigen::Matrix<double, 2, 3> dpx_dh;
    dpx_dh << 1 / h.z(), 0, -h.x() / (h.z() * h.z()), 0, 1 / h.z(), -h.y() / (h.z() * h.z());
    const Eigen::Matrix<double, 2, 3> dpx_dw = weight_[i] * dpx_dh * kr;
    J->block<2, 3>(2 * i, 0) = dpx_dw;
    J->block<2, 1>(2 * i, 3) = dpx_dw * (drz * local[j]);
    if (root_only) continue;
    const Eigen::Matrix<double, 2, 3> dpx_dl = dpx_dw * rz;
    for (int b = j; b > 0; b = kJointParent[b]) {  // the bones from the pelvis to j
      const double len = model_.bone_length(b);
      J->block<2, 1>(2 * i, 4 + 2 * (b - 1)) = dpx_dl * (len * d_da[b]);
      J->block<2, 1>(2 * i, 4 + 2 * (b - 1) + 1) = dpx_dl * (len * d_db[b]);
    }
  }
  if (root_only) return;
  for (int b = 0; b < SkeletonModel::kNumBones; ++b) {
    const double w = prior_sqrt_weight_ / kBoneSigma[b + 1];
    (*J)(2 * n + 2 * b, 4 + 2 * b) = w;
    (*J)(2 * n + 2 * b + 1, 4 + 2 * b + 1) = w;
  }
}

std::array<double, kNumPostures> posture_probabilities(
const std::map<std::string, double>& actions) {
  std::array<double, kNumPostures> p;
  p.fill(1.0 / kNumPostures);
  if (actions.empty()) return p;
  auto get = [&](Action a) {
    const auto it = actions.find(std::string(action_name(a)));
    return it == actions.end() ? 0.0 : std::clamp(it->second, 0.0, 1.0);
  };
  for (int k = 0; k < kNumPostures; ++k) p[k] = get(posture_action(static_cast<Posture>(k)));
  p[static_cast<int>(Posture::kSit)] = std::max(get(kSit), get(kSitAt));
  // A floor: an action map may name no posture at all (only "read"), and detectors are
  // wrong at times; the 2D fit must still be able to overrule.
  constexpr double kFloor = 0.05;
  double sum = 0;
  for (double& v : p) sum += (v = v + kFloor);
  for (double& v : p) v /= sum;
  return p;
}

Action hand_action(const std::map<std::string, double>& actions) {
  Action best = kNumActions;
  double best_p = 0.5;
  for (Action a : {kRead, kCall, kHold, kUseLaptop}) {
    const auto it = actions.find(std::string(action_name(a)));
    if (it != actions.end() && it->second >= best_p) {
      best = a;
      best_p = it->second;
    }
  }
  return best;
}

double reprojection_rms(const Joints3& world, const Keypoints2& kp, const Camera& camera,
                        double min_confidence) {
  double sum = 0;
  int n = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!(kp.confidence[j] >= min_confidence)) continue;
    Vec2 px;
    if (!camera.project(world[j], &px)) return std::numeric_limits<double>::infinity();
    sum += (px - kp.uv[j]).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : 0.0;
}

LiftResult lift_pose(const Keypoints2& keypoints, const Camera& camera,
                     const std::array<double, kNumPostures>& posture_prob, Action hands,
                     const LiftOptions& opt) {
  LiftResult out;
  out.observed = 0;
  for (int j = 0; j < kNumJoints; ++j)
    out.observed += keypoints.confidence[j] >= opt.min_confidence && keypoints.uv[j].allFinite();
  out.posture_cost.fill(std::numeric_limits<double>::infinity());
  if (out.observed < 2) return out;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kNumPostures; ++k) {
    const Posture posture = static_cast<Posture>(k);
    const Joints3 tmpl = posture_template(posture, hands);
    const SkeletonModel model(tmpl);
    const LiftProblem problem(model, keypoints, camera, opt);
    const Fit fit = fit_posture(model, tmpl, problem, camera, opt);
    const double cost =
        fit.cost - opt.posture_prior_weight * std::log(std::max(posture_prob[k], 1e-6));
    out.posture_cost[k] = cost;
    if (!(cost < best)) continue;  // ties keep the earlier posture: deterministic
    best = cost;
    out.ok = true;
    out.posture = posture;
    out.cost = cost;
    out.world = model.world_joints(fit.x);
    out.local = model.local_joints(fit.x);
    out.yaw = fit.x[3];
  }
  if (out.ok) out.residual_px = reprojection_rms(out.world, keypoints, camera, opt.min_confidence);
  return out;
}

}  // namespace holistic
