#pragma once
// Bounded nonlinear least squares, min 0.5 * |r(x)|^2 s.t. lower <= x <= upper, behind a
// plain-vector interface. The implementation uses Ceres (trust-region Levenberg-Marquardt,
// dense QR); no Ceres type appears here.
#include <functional>
#include <string>
#include <vector>

#include "solvers/solver_report.hpp"

namespace cti {

struct BoundedLeastSquaresProblem {
  int num_parameters = 0;
  int num_residuals = 0;
  // Either empty (unbounded) or num_parameters entries; +-infinity is allowed per entry.
  std::vector<double> lower, upper;
  // Fills residuals[num_residuals]; when jacobian_row_major is not null also fills the
  // num_residuals x num_parameters Jacobian, row-major. May throw: the solve then fails with
  // the exception's text in the report.
  std::function<void(const double* x, double* residuals, double* jacobian_row_major)> evaluate;

  bool IsValid(std::string* why) const;
};

struct LeastSquaresOptions {
  int max_iterations = 200;
  double function_tolerance = 1e-14;
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-14;

  bool IsValid(std::string* why) const;
};

// Solves in place: x holds the start on entry (moved into the bounds if outside) and the
// solution on exit. report.objective is the final 0.5 * |r|^2; report.solver is "ceres".
// Invalid problems or options give status InvalidInput and leave x unchanged.
SolverReport solve_least_squares(const BoundedLeastSquaresProblem& problem, std::vector<double>& x,
                                 const LeastSquaresOptions& options = {});

}  // namespace cti
