// A small dense Levenberg-Marquardt solver for the 3D pose lift (and anything else with
// a few dozen parameters): minimises 0.5 * |r(x)|^2 with the caller's Jacobian or a
// central-difference one.
// Deterministic: no randomness, fixed evaluation order.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

namespace holistic {

// Fills r (resized by the callee) with the residuals at x.
using ResidualFunction = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* r)>;
// Fills J (resized by the callee; rows: residuals, columns: parameters) at x.
using JacobianFunction = std::function<void(const Eigen::VectorXd& x, Eigen::MatrixXd* J)>;

struct LmOptions {
  int max_iterations = 100;
  double initial_lambda = 1e-3;   // damping, relative to diag(J^T J)
  double max_lambda = 1e10;       // giving up: no step lowers the cost
  double cost_tolerance = 1e-12;  // stop when an accepted step lowers the cost by less
                                  // than this fraction
  double absolute_cost_tolerance = 0;  // ... or by less than this (cost units)
  double step_tolerance = 1e-10;  // stop when |dx| < this * (|x| + this)
  double jacobian_step = 1e-6;    // central-difference step, relative to 1 + |x_i|
};

struct LmResult {
  Eigen::VectorXd x;
  double cost = 0;        // 0.5 * |r(x)|^2 at x
  double initial_cost = 0;
  int iterations = 0;     // accepted + rejected steps
  bool converged = false; // a tolerance was met (false: ran out of iterations or lambda)
};

// Central-difference Jacobian of f at x (rows: residuals, columns: parameters).
Eigen::MatrixXd numeric_jacobian(const ResidualFunction& f, const Eigen::VectorXd& x,
                                 double relative_step = 1e-6);

// Where a Jacobian can be nonzero: row i's columns are cols[row_start[i] ..
// row_start[i + 1]), ascending. Entries outside it must be zero.
struct JacobianPattern {
  std::vector<int> row_start{0};
  std::vector<int> cols;
};

// A = J^T J summed over each row's nonzero entries (the lift's Jacobian is mostly zeros),
// found by `pattern` or, when it is null or not of J's rows, by looking. Each entry is
// summed over the rows in order, as the dense product sums it, and the zeros left out
// add nothing; so the result is the dense product's, and the same with or without a
// pattern.
void normal_matrix(const Eigen::MatrixXd& J, const JacobianPattern* pattern, Eigen::MatrixXd* A);

// `jacobian` null: central differences of f. `pattern`: the Jacobian's nonzeros, if known.
LmResult minimize_lm(const ResidualFunction& f, const Eigen::VectorXd& x0,
                     const LmOptions& options = {}, const JacobianFunction* jacobian = nullptr,
                     const JacobianPattern* pattern = nullptr);

}  // namespace holistic
