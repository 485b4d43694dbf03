#include "energy/human_2d.h"

#include <cmath>

namespace holistic {

namespace {

// Two joints per step: GCC/Clang vector extensions, whose + - * / and compares are the
// scalar IEEE operations lane by lane (SSE2 on x86-64), as is SSE2's square root.
typedef double Pair __attribute__((vector_size(16)));

inline Pair pair_sqrt(Pair x) {
#if defined(__SSE2__)
  return __builtin_ia32_sqrtpd(x);
#else
  return Pair{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}

}  // namespace

namespace {

// The distances of the joints to their keypoints (pixels) and whether each is in front
// of the near plane. `upper` is K's usual shape, its second and third rows (0, k11, k12) and
// (0, 0, 1): the products with those zeros and that one are left out, which changes no
// distance of a finite joint (x + 0 y is x, up to the sign of a zero that the squares
// drop).
template <bool upper>
[[gnu::always_inline]] inline void joint_distances(const Joints3& joints, const Mat3& R, const Mat3& K,
                                                   const Keypoints2& kp, double* dist, long long* front) {
  for (int j = 0; j < kNumJoints; j += 2) {
    const int k = j + 1 < kNumJoints ? j + 1 : j;
    const Pair x = {joints[j].x(), joints[k].x()}, y = {joints[j].y(), joints[k].y()},
               z = {joints[j].z(), joints[k].z()};
    const Pair cx = R(0, 0) * x + R(0, 1) * y + R(0, 2) * z;
    const Pair cy = R(1, 0) * x + R(1, 1) * y + R(1, 2) * z;
    const Pair cz = R(2, 1) * y + R(2, 2) * z + R(2, 0) * x;
    const auto ahead = cz > Camera::kNearM;
    const Pair qx = K(0, 0) * cx + K(0, 1) * cy + K(0, 2) * cz;
    const Pair qy = upper ? K(1, 1) * cy + K(1, 2) * cz : K(1, 0) * cx + K(1, 1) * cy + K(1, 2) * cz;
    const Pair qz = upper ? cz : K(2, 1) * cy + K(2, 2) * cz + K(2, 0) * cx;
    const Pair du = qx / qz - Pair{kp.uv[j].x(), kp.uv[k].x()};
    const Pair dv = qy / qz - Pair{kp.uv[j].y(), kp.uv[k].y()};
    const Pair d = pair_sqrt(du * du + dv * dv);
    dist[j] = d[0];
    dist[j + 1] = d[1];
    front[j] = ahead[0];
    front[j + 1] = ahead[1];
  }
}

}  // namespace

double Human2dTerm::pixel_error(const Joints3& joints, const Camera& camera,
                                const Keypoints2& kp, double behind_penalty_px) {
  // Each distance is computed as Camera::project and Eigen's norm compute it, with the
  // same operations in the same order (mul3's sums, then the two divisions), so it is
  // bit for bit the scalar one (tests/energy_test.cc compares them); the sums stay in
  // joint order. A proposal that moves a person projects all 17 joints.
  const Mat3& R = camera.cam_from_world;
  const Mat3& K = camera.K;
  double dist[kNumJoints + 1];
  long long front[kNumJoints + 1];
  if (K(1, 0) == 0 && K(2, 0) == 0 && K(2, 1) == 0 && K(2, 2) == 1)
    joint_distances<true>(joints, R, K, kp, dist, front);
  else
    joint_distances<false>(joints, R, K, kp, dist, front);
  double sum = 0.0, weight = 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    const double c = kp.confidence[j];
    if (c <= 0.0) continue;
    sum += c * (front[j] ? dist[j] : behind_penalty_px);
    weight += c;
  }
  return weight > 0.0 ? sum / weight : 0.0;
}

double Human2dTerm::pixel_error_plain(const Joints3& joints, const Camera& camera,
                                      const Keypoints2& kp, double behind_penalty_px) {
  double sum = 0.0, weight = 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    const double c = kp.confidence[j];
    if (c <= 0.0) continue;
    Vec2 uv;
    const double d = camera.project(joints[j], &uv) ? (uv - kp.uv[j]).norm() : behind_penalty_px;
    sum += c * d;
    weight += c;
  }
  return weight > 0.0 ? sum / weight : 0.0;
}

void Human2dTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  behind_penalty_px_ = std::hypot(std::max(problem.image_width, 1), std::max(problem.image_height, 1));
  clear_factors(problem.num_nodes());
  human_of_factor_.clear();
  for (int j = 0; j < problem.num_humans(); ++j) {
    if (!problem.humans[j].has_keypoints) continue;
    add_factor(problem.human_node(j), kCameraNode);
    human_of_factor_.push_back(j);
  }
  finish_factors();
}

double Human2dTerm::factor_value(int f, const StateView& view) const {
  const int j = human_of_factor_[f];
  return pixel_error(view.human(j).joints, view.camera().camera, problem_->humans[j].keypoints,
                     behind_penalty_px_);
}

}  // namespace holistic
