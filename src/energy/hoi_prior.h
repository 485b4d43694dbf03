// Interaction priors (paper eq. 4-5): per action, a 3D Gaussian over the offset from the
// person's key joint to the object's centre, expressed in the person's own frame
// (+x forward, +y left, +z up; metres), so it does not change when the person turns.
// Shipped as data/hoi_priors.json (compiled in); `holistic learn` can refit it.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/types.h"
#include "scene/actions.h"
#include "scene/skeleton.h"

namespace holistic {

struct HoiPrior {
  Action action = kSit;
  std::vector<int> key_joints;  // H36M joint indices
  bool nearest = false;         // true: the nearest key joint counts; false: their mean
  Vec3 mean_m = Vec3::Zero();   // offset object centre - key point, person frame
  Mat3 cov_m2 = Mat3::Identity() * 0.01;
  std::vector<std::string> categories;  // object categories the action pairs with

  // Derived from cov_m2 by finalize().
  Mat3 information = Mat3::Identity() * 100.0;
  double log_normalizer = 0.0;  // log((2 pi)^3 det cov) / 2
  void finalize();

  // -log N(offset; mean, cov) for an offset in the person frame.
  double energy(const Vec3& offset_in_person) const;
  // The interaction energy K of a person (world joints, yaw) with an object centre.
  double energy(const Joints3& joints_in_world, double person_yaw,
                const Vec3& object_center_in_world) const;
  // The object centre that minimises the energy (the mean offset placed in the world).
  Vec3 best_center(const Joints3& joints_in_world, double person_yaw) const;
};

class HoiPriors {
 public:
  static const HoiPriors& builtin();
  // Throws std::runtime_error naming the JSON path on malformed text.
  static HoiPriors from_json_text(std::string_view text);
  std::string to_json_text() const;

  bool has(Action a) const { return present_[a]; }
  const HoiPrior& operator[](Action a) const { return priors_[a]; }
  HoiPrior& mutable_prior(Action a) { present_[a] = true; return priors_[a]; }
  std::string provenance;

 private:
  std::array<HoiPrior, kNumInteractions> priors_{};
  std::array<bool, kNumInteractions> present_{};
};

}  // namespace holistic
