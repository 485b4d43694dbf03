// Size and height priors, the terms that hold depth where the 2D likelihood cannot
// (scaling a box and moving it along its viewing ray leave its projection unchanged):
//   objects: sum_k rho(z_k), z_k = (size_k - mean_k) / std_k from the category table,
//            taking the better of the two width/depth assignments (a box turned 90
//            degrees); rho(z) = (nu / 2) log(1 + z^2 / nu), nu = problem.size_prior_nu:
//            the Gaussian's z^2 / 2 near the mean and a log tail beyond a few spreads
//            (exp(-rho) is a Student-t of nu - 1 degrees of freedom in
//            z sqrt((nu - 1) / nu)), as real furniture strays from its category's mean
//            more often than a Gaussian allows (a footstool filed as a stool, a bench
//            as a sofa); nu = 0: the
//            Gaussian, 0.5 * sum_k z_k^2;
//            plus, when the object has an initial yaw, (1 - cos(4 (yaw - yaw0))) / (16 s^2),
//            s = problem.yaw_init_std_rad: 0.5 ((yaw - yaw0) / s)^2 for small turns, and
//            periodic in 90 degrees, as a box turned a quarter with its width and depth
//            swapped is the same box;
//   humans:  0.5 * ((stature - 1) / kHumanScaleStd)^2, stature = scale / reference_scale:
//            the person's leg and trunk length over the prior's (the template's
//            times HoiPriors::stature_ratio, measured on real skeletons;
//            HumanObservation::reference_scale, scene/skeleton.h);
//   camera:  0.5 * ((height - kCameraHeightMeanM) / kCameraHeightStdM)^2 on the layout
//            node, height = -floor z;
//   walls:   0.5 * sum_walls ((offset - observed offset) / problem.layout_wall_std_m)^2
//            when the problem has a layout observation, offsets along the observed
//            room's axes.
#pragma once

#include "energy/term.h"

namespace holistic {

constexpr double kHumanScaleStd = 0.07;
constexpr double kCameraHeightMeanM = 1.3;
constexpr double kCameraHeightStdM = 0.4;

class PriorTerm final : public FactorTerm {
 public:
  std::string_view name() const override { return "prior"; }
  void bind(const Problem& problem, const SceneState& state) override;

  // The Gaussian form (what init's box fit and the prior training score with).
  static double size_energy(const Vec3& size, const Vec3& mean, const Vec3& std);
  // The form the energy scores with: the log-tailed rho above for nu > 0, size_energy's
  // Gaussian for nu = 0.
  static double size_energy(const Vec3& size, const Vec3& mean, const Vec3& std, double nu);
  // The walls part: `layout` against `observed`, both world frame.
  static double wall_energy(const YawBox& layout, const YawBox& observed, double std_m);

 protected:
  double factor_value(int f, const StateView& view) const override;

 private:
  const Problem* problem_ = nullptr;
  struct SinCos { double s, c; };
  std::vector<SinCos> yaw_init_sincos_;  // per object: of 4 yaw_init_rad
};

}  // namespace holistic
