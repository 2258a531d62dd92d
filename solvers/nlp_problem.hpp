#pragma once
// A smooth nonlinear program, described without any solver's headers:
//   min f(x)  s.t.  x_lo <= x <= x_hi,  g_lo <= g(x) <= g_hi,
// with a sparse constraint Jacobian and, optionally, the sparse Hessian of the Lagrangian.
// The centralized joint formulations (formulations/centralized_*.hpp) implement it; solve_with_ipopt
// (solvers/ipopt_solver.hpp) solves it.
#include <Eigen/Core>

#include <utility>
#include <vector>

namespace cti {

class NlpProblem {
 public:
  virtual ~NlpProblem() = default;

  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;

  // Sized by the caller to num_variables() / num_constraints(). Use
  // +-std::numeric_limits<double>::infinity() for a missing bound; g_lo == g_hi is an equality.
  virtual void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
                      Eigen::VectorXd& g_hi) const = 0;
  virtual void initial_point(Eigen::VectorXd& x0) const = 0;

  virtual double objective(const Eigen::VectorXd& x) const = 0;
  virtual void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const = 0;
  virtual void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const = 0;

  // Nonzeros (row = constraint, col = variable) of dg/dx; a repeated entry is summed.
  virtual std::vector<std::pair<int, int>> jacobian_structure() const = 0;
  // Values in jacobian_structure() order.
  virtual void jacobian_values(const Eigen::VectorXd& x, Eigen::VectorXd& values) const = 0;

  // When false, Ipopt approximates the Hessian with limited-memory BFGS.
  virtual bool has_hessian() const { return false; }
  // Lower triangle (row >= col) of the Hessian of
  //   L = obj_factor * f(x) + sum_j lambda_j g_j(x).
  virtual std::vector<std::pair<int, int>> hessian_structure() const { return {}; }
  virtual void hessian_values(const Eigen::VectorXd& /*x*/, double /*obj_factor*/,
                              const Eigen::VectorXd& /*lambda*/,
                              Eigen::VectorXd& /*values*/) const {}
};

// Largest violation of the bounds on x and on g(x) at x, in the problem's own units (0 when
// feasible, +infinity when x or g(x) holds a NaN). Throws std::invalid_argument when x has
// the wrong size.
double max_constraint_violation(const NlpProblem& problem, const Eigen::VectorXd& x);

// Agreement of the analytic derivatives with central differences at x. Each error is
// max |analytic - numeric| / max(1, |numeric|) over all entries of the dense gradient,
// Jacobian (so a nonzero missing from jacobian_structure() counts) and, when has_hessian(),
// the Hessian of the Lagrangian with obj_factor = 1 and every lambda_j = 1 (otherwise 0).
// The step for variable i is h * max(1, |x_i|).
struct DerivativeCheck {
  double max_grad_rel_err = 0.0;
  double max_jac_rel_err = 0.0;
  double max_hess_rel_err = 0.0;
};
DerivativeCheck check_derivatives(const NlpProblem& problem, const Eigen::VectorXd& x,
                                  double h = 1e-6);

}  // namespace cti
