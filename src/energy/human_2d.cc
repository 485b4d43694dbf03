#include "energy/human_2d.h"

#include <cmath>

namespace holistic {

double Human2dTerm::pixel_error(const Joints3& joints, const Camera& camera,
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
