#include "init/lift_solver.h"

#include <algorithm>
#include <cmath>
#include <vector>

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

void normal_matrix(const Eigen::MatrixXd& J, const JacobianPattern* pattern, Eigen::MatrixXd* A) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  // A pattern of another shape than J's says nothing about it: look instead.
  if (pattern && static_cast<int>(pattern->row_start.size()) != m + 1) pattern = nullptr;
  A->setZero(n, n);
  // Row by row over each row's nonzero entries: a pose lift's rows each read the root and
  // the bones above one joint (or a single bone), about a quarter of the 36 columns, so
  // this is a small part of a dense product's work.
  // The columns found in a row without a pattern (on the stack for the lift's sizes).
  int found_small[64];
  std::vector<int> found_large;
  int* found = found_small;
  if (!pattern && n > 64) {
    found_large.resize(n);
    found = found_large.data();
  }
  double* a_data = A->data();
  for (int i = 0; i < m; ++i) {
    const int* nz;
    int k = 0;
    if (pattern) {
      nz = pattern->cols.data() + pattern->row_start[i];
      k = pattern->row_start[i + 1] - pattern->row_start[i];
    } else {
      for (int c = 0; c < n; ++c) {
        found[k] = c;
        k += J(i, c) != 0.0;
      }
      nz = found;
    }
    for (int a = 0; a < k; ++a) {
      const int ca = nz[a];
      const double ja = J(i, ca);
      double* col = a_data + static_cast<std::ptrdiff_t>(ca) * n;  // A(., ca) from row ca down
      for (int b = a; b < k; ++b) col[nz[b]] += ja * J(i, nz[b]);
    }
  }
  // One triangle was summed (rows >= columns); mirror it.
  for (int c = 0; c < n; ++c)
    for (int rr = c + 1; rr < n; ++rr) (*A)(c, rr) = (*A)(rr, c);
}

LmResult minimize_lm(const ResidualFunction& f, const Eigen::VectorXd& x0, const LmOptions& o,
                     const JacobianFunction* jacobian, const JacobianPattern* pattern) {
  LmResult out;
  out.x = x0;
  Eigen::VectorXd r;
  f(out.x, &r);
  out.cost = out.initial_cost = 0.5 * r.squaredNorm();
  double lambda = o.initial_lambda;
  bool need_jacobian = true;
  // Buffers kept across iterations: a fit runs a few dozen of them.
  Eigen::MatrixXd J, A, H;
  Eigen::VectorXd g, dx, x_new, r_new;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(x0.size());
  while (out.iterations < o.max_iterations) {
    if (need_jacobian) {
      if (jacobian) {
        (*jacobian)(out.x, &J);
      } else {
        J = numeric_jacobian(f, out.x, o.jacobian_step);
      }
      normal_matrix(J, pattern, &A);
      g.noalias() = J.transpose() * r;
      need_jacobian = false;
    }
    ++out.iterations;
    // Marquardt's scaling (damping proportional to the curvature of each parameter)
    // keeps metres and radians comparable; the floor keeps flat directions solvable.
    H = A;
    for (int i = 0; i < H.rows(); ++i) H(i, i) += lambda * std::max(A(i, i), 1e-9);
    ldlt.compute(H);
    dx = ldlt.solve(-g);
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
