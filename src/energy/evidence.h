// 3D evidence: the state inference started from, where it was measured (a 3D detector's
// boxes, a pose estimator's skeleton, a calibrated camera, a user's scene), held as a
// Gaussian measurement instead of a guess to be thrown away (the paper's setting: a 3D
// network gives the initial boxes):
//   objects: 0.5 * sum_k ((c_k - c0_k) / std_k)^2 over world x, y, z of the centre, plus
//            0.5 * sum_k (log(s_k / s0_k) / std_size)^2 over the sizes, taking the better
//            of the two width/depth assignments (a box turned 90 degrees);
//   humans:  0.5 * sum_k ((p_k - p0_k) / std_k)^2 over the pelvis;
//   camera:  0.5 ((pitch - pitch0) / std)^2 + 0.5 ((roll - roll0) / std)^2 on the camera
//            node, 0.5 ((height - height0) / std_height)^2 on the layout node.
// Which nodes carry evidence and their spreads are in the Problem (ObjectObservation::
// box_evidence, HumanObservation::pelvis_evidence, Problem::camera_evidence). Units:
// metres, log units, radians; world frame (x across the camera's heading, y along it,
// z up).
#pragma once

#include "energy/term.h"

namespace holistic {

class EvidenceTerm final : public FactorTerm {
 public:
  std::string_view name() const override { return "evidence"; }
  void bind(const Problem& problem, const SceneState& state) override;

  // The objects' part for one box against its measurement.
  static double box_energy(const YawBox& box, const BoxEvidence& evidence);
  // The same with the logs of the measured sizes given (bind computes them once: three
  // of the six logs of a proposal's evaluation).
  static double box_energy(const YawBox& box, const BoxEvidence& evidence, const Vec3& log_size0);

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  enum class Kind : std::uint8_t { kCamera, kHeight, kObject, kHuman };
  struct Part {
    Kind kind;
    int index;
  };
  const Problem* problem_ = nullptr;
  std::vector<Part> parts_;
  std::vector<Vec3> log_size0_;  // per object: logs of its measured box's sizes
};

}  // namespace holistic
