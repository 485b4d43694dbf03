#include "init/lift_solver.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace holistic {

Eigen::MatrixXd numeric_jacobian(const ResidualFunction& f, const Eigen::VectorXd& x,
                                 double relative_step) {
  Eigen::VectorXd r0;
  f(x, &r0);
  Eigen::MatrixXd J(r0.size(), x.size());
  Eigen::VectorXd xp = x, rp, rm;
  for (int i = 0; i < x.size(); ++i) {
    const double h = relative_step * (1.0 + std::abs(x[i]));
    xp[i] = x[i] + h;
    f(xp, &rp);
    xp[i] = x[i] - h;
    f(xp, &rm);
    xp[i] = x[i];
    J.col(i) = (rp - rm) / (2.0 * h);
  }
  return J;
}

LmResult minimize_lm(const ResidualFunction& f, const Eigen::VectorXd& x0, const LmOptions& o,
                     const JacobianFunction* jacobian) {
  LmResult out;
  out.x = x0;
  Eigen::VectorXd r;
  f(out.x, &r);
  out.cost = out.initial_cost = 0.5 * r.squaredNorm();
  double lambda = o.initial_lambda;
  bool need_jacobian = true;
  Eigen::MatrixXd J, A;
  Eigen::VectorXd g, x_new, r_new;
  while (out.iterations < o.max_iterations) {
    if (need_jacobian) {
      if (jacobian) {
        (*jacobian)(out.x, &J);
      } else {
        J = numeric_jacobian(f, out.x, o.jacobian_step);
      }
      A = J.transpose() * J;
      g = J.transpose() * r;
      need_jacobian = false;
    }
    ++out.iterations;
    // Marquardt's scaling (damping proportional to the curvature of each parameter)
    // keeps metres and radians comparable; the floor keeps flat directions solvable.
    Eigen::MatrixXd H = A;
    for (int i = 0; i < H.rows(); ++i) H(i, i) += lambda * std::max(A(i, i), 1e-9);
    const Eigen::VectorXd dx = H.ldlt().solve(-g);
    if (!dx.allFinite()) {
      lambda *= 10;
      if (lambda > o.max_lambda) break;
      continue;
    }
    if (dx.norm() < o.step_tolerance * (out.x.norm() + o.step_tolerance)) {
      out.converged = true;
      break;
    }
    x_new = out.x + dx;
    f(x_new, &r_new);
    const double cost_new = 0.5 * r_new.squaredNorm();
    if (std::isfinite(cost_new) && cost_new < out.cost) {
      const double decrease = out.cost - cost_new;
      out.x = x_new;
      r = r_new;
      out.cost = cost_new;
      lambda = std::max(lambda * 0.3, 1e-12);
      need_jacobian = true;
      if (decrease < o.cost_tolerance * std::max(out.cost, 1e-300) || decrease < o.absolute_cost_tolerance ||
          out.cost == 0.0) {
        out.converged = true;
        break;
      }
    } else {
      lambda *= 10;
      if (lambda > o.max_lambda) {
        out.converged = true;  // no descent direction left: a (local) minimum
        break;
      }
    }
  }
  return out;
}

}  // namespace holistic
