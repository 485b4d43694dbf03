#include "energy/evidence.h"

#include <algorithm>
#include <cmath>

namespace holistic {

double EvidenceTerm::box_energy(const YawBox& box, const BoxEvidence& e) {
  return box_energy(box, e, Vec3(std::log(e.box.size.x()), std::log(e.box.size.y()), std::log(e.box.size.z())));
}

double EvidenceTerm::box_energy(const YawBox& box, const BoxEvidence& e, const Vec3& log_size0) {
  auto sq = [](double x) { return x * x; };
  double centre = 0;
  for (int k = 0; k < 3; ++k) centre += sq((box.center[k] - e.box.center[k]) / e.center_std_m[k]);
  const double inv = 1.0 / e.size_log_std;
  // A degenerate (zero) size scores a large finite value, as the other terms do.
  auto log_size = [](double s) { return std::log(std::max(s, 1e-6)); };
  const double lx = log_size(box.size.x()), ly = log_size(box.size.y()), lz = log_size(box.size.z());
  const double ex = log_size0.x(), ey = log_size0.y(), ez = log_size0.z();
  const double straight = sq((lx - ex) * inv) + sq((ly - ey) * inv);
  const double turned = sq((lx - ey) * inv) + sq((ly - ex) * inv);
  return 0.5 * (centre + sq((lz - ez) * inv) + std::min(straight, turned));
}

void EvidenceTerm::bind(const Problem& problem, const SceneState&) {
  problem_ = &problem;
  clear_factors(problem.num_nodes());
  parts_.clear();
  log_size0_.assign(problem.num_objects(), Vec3::Zero());
  const CameraEvidence& c = problem.camera_evidence;
  if (c.angle_std_rad > 0) {
    add_factor(kCameraNode);
    parts_.push_back({Kind::kCamera, 0});
  }
  if (c.height_std_m > 0) {
    add_factor(kLayoutNode);
    parts_.push_back({Kind::kHeight, 0});
  }
  for (int i = 0; i < problem.num_objects(); ++i)
    if (problem.objects[i].box_evidence.present()) {
      add_factor(problem.object_node(i));
      parts_.push_back({Kind::kObject, i});
      const Vec3& s0 = problem.objects[i].box_evidence.box.size;
      log_size0_[i] = Vec3(std::log(s0.x()), std::log(s0.y()), std::log(s0.z()));
    }
  for (int j = 0; j < problem.num_humans(); ++j)
    if (problem.humans[j].pelvis_evidence.present()) {
      add_factor(problem.human_node(j));
      parts_.push_back({Kind::kHuman, j});
    }
  finish_factors();
}

double EvidenceTerm::factor_value(int f, const StateView& view) const {
  auto sq = [](double x) { return x * x; };
  const Part& p = parts_[f];
  const CameraEvidence& c = problem_->camera_evidence;
  switch (p.kind) {
    case Kind::kCamera: {
      const CameraState& cam = view.camera();
      return 0.5 * (sq((cam.pitch_rad - c.pitch_rad) / c.angle_std_rad) +
                    sq((cam.roll_rad - c.roll_rad) / c.angle_std_rad));
    }
    case Kind::kHeight:
      return 0.5 * sq((-view.floor_z() - c.height_m) / c.height_std_m);
    case Kind::kObject:
      return box_energy(view.object(p.index), problem_->objects[p.index].box_evidence, log_size0_[p.index]);
    case Kind::kHuman: {
      const PelvisEvidence& e = problem_->humans[p.index].pelvis_evidence;
      const Vec3 d = view.human(p.index).pose.pelvis_in_world - e.pelvis_in_world;
      return 0.5 * (sq(d.x() / e.std_m.x()) + sq(d.y() / e.std_m.y()) + sq(d.z() / e.std_m.z()));
    }
  }
  return 0.0;
}

}  // namespace holistic
