#include "solvers/least_squares.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>

namespace cti {

namespace {

// The whole parameter vector is one Ceres block; the Jacobian layout the problem's callback
// writes (row-major, residuals x parameters) is exactly Ceres' layout for one block.
class CallbackCostFunction final : public ceres::CostFunction {
 public:
  CallbackCostFunction(const BoundedLeastSquaresProblem& problem, std::string* error)
      : problem_(problem), error_(error) {
    set_num_residuals(problem.num_residuals);
    mutable_parameter_block_sizes()->push_back(problem.num_parameters);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double* jacobian = (jacobians != nullptr) ? jacobians[0] : nullptr;
    try {
      problem_.evaluate(parameters[0], residuals, jacobian);
    } catch (const std::exception& e) {
      // Exceptions must not cross Ceres; the text is reported after the solve.
      if (error_->empty()) *error_ = e.what();
      return false;
    }
    return true;
  }

 private:
  const BoundedLeastSquaresProblem& problem_;
  std::string* error_;
};

SolverStatus map_termination(const ceres::Solver::Summary& summary) {
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return SolverStatus::Converged;
    case ceres::NO_CONVERGENCE:
      return SolverStatus::MaxIterations;
    case ceres::FAILURE:
      return SolverStatus::NumericalFailure;
    case ceres::USER_FAILURE:
      return SolverStatus::Failed;
  }
  return SolverStatus::Failed;
}

}  // namespace

bool BoundedLeastSquaresProblem::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (num_parameters <= 0)
    return fail(fmt::format("num_parameters = {} must be positive", num_parameters));
  if (num_residuals <= 0)
    return fail(fmt::format("num_residuals = {} must be positive", num_residuals));
  if (!evaluate) return fail("evaluate callback is empty");
  const auto n = static_cast<size_t>(num_parameters);
  if (!lower.empty() && lower.size() != n)
    return fail(fmt::format("lower has {} entries, expected {} or none", lower.size(), n));
  if (!upper.empty() && upper.size() != n)
    return fail(fmt::format("upper has {} entries, expected {} or none", upper.size(), n));
  for (size_t i = 0; i < n; ++i) {
    const double lo = lower.empty() ? -HUGE_VAL : lower[i];
    const double hi = upper.empty() ? HUGE_VAL : upper[i];
    if (std::isnan(lo) || std::isnan(hi) || lo > hi)
      return fail(fmt::format("bounds of parameter {} are [{}, {}]", i, lo, hi));
  }
  return true;
}

bool LeastSquaresOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (max_iterations <= 0)
    return fail(fmt::format("max_iterations = {} must be positive", max_iterations));
  if (!(function_tolerance >= 0.0))
    return fail(fmt::format("function_tolerance = {} must be >= 0", function_tolerance));
  if (!(gradient_tolerance >= 0.0))
    return fail(fmt::format("gradient_tolerance = {} must be >= 0", gradient_tolerance));
  if (!(parameter_tolerance >= 0.0))
    return fail(fmt::format("parameter_tolerance = {} must be >= 0", parameter_tolerance));
  return true;
}

SolverReport solve_least_squares(const BoundedLeastSquaresProblem& problem, std::vector<double>& x,
                                 const LeastSquaresOptions& options) {
  SolverReport report;
  report.solver = "ceres";
  std::string why;
  if (!problem.IsValid(&why) || !options.IsValid(&why)) {
    report.status = SolverStatus::InvalidInput;
    report.message = why;
    return report;
  }
  if (x.size() != static_cast<size_t>(problem.num_parameters)) {
    report.status = SolverStatus::InvalidInput;
    report.message = fmt::format("x has {} entries, problem has {} parameters", x.size(),
                                 problem.num_parameters);
    return report;
  }

  // Ceres rejects a start outside the bounds.
  const size_t n = x.size();
  auto lower = [&](size_t i) { return problem.lower.empty() ? -HUGE_VAL : problem.lower[i]; };
  auto upper = [&](size_t i) { return problem.upper.empty() ? HUGE_VAL : problem.upper[i]; };
  for (size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower(i), upper(i));

  ceres::Solver::Options ceres_options;
  ceres_options.linear_solver_type = ceres::DENSE_QR;
  ceres_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  ceres_options.max_num_iterations = options.max_iterations;
  ceres_options.function_tolerance = options.function_tolerance;
  ceres_options.gradient_tolerance = options.gradient_tolerance;
  ceres_options.parameter_tolerance = options.parameter_tolerance;
  ceres_options.logging_type = ceres::SILENT;
  ceres_options.minimizer_progress_to_stdout = false;
  ceres_options.num_threads = 1;

  // Ceres keeps bounds by projecting each step, so a step computed as if a bounded
  // coordinate could move is cut short for all the others, and the solve can stall next to
  // the optimum. Active-set rounds fix that: coordinates a bound holds (gradient pointing
  // out) are held constant through a SubsetManifold, so the step is computed without them,
  // and released again when the gradient turns inward.
  std::string callback_error;
  std::vector<int> held;
  std::vector<std::vector<int>> seen{held};
  std::vector<double> residuals(static_cast<size_t>(problem.num_residuals));
  std::vector<double> jacobian(residuals.size() * n);
  int iterations = 0;
  double seconds = 0.0;
  ceres::Solver::Summary summary;
  for (int round = 0; round < 10; ++round) {
    if (held.size() == n) break;   // every coordinate sits on a bound it pushes against
    ceres::Problem ceres_problem;  // owns the cost function and the manifold
    ceres_problem.AddResidualBlock(new CallbackCostFunction(problem, &callback_error), nullptr,
                                   x.data());
    for (size_t i = 0; i < n; ++i) {
      const int k = static_cast<int>(i);
      if (std::isfinite(lower(i))) ceres_problem.SetParameterLowerBound(x.data(), k, lower(i));
      if (std::isfinite(upper(i))) ceres_problem.SetParameterUpperBound(x.data(), k, upper(i));
    }
    if (!held.empty())
      ceres_problem.SetManifold(x.data(), new ceres::SubsetManifold(static_cast<int>(n), held));
    ceres::Solve(ceres_options, &ceres_problem, &summary);
    // iterations[0] is the start point, not an iteration.
    if (!summary.iterations.empty()) iterations += static_cast<int>(summary.iterations.size()) - 1;
    seconds += summary.total_time_in_seconds;
    if (!callback_error.empty() || !summary.IsSolutionUsable()) break;

    // Gradient of 0.5 |r|^2 at the solution: J^T r.
    try {
      problem.evaluate(x.data(), residuals.data(), jacobian.data());
    } catch (const std::exception& e) {
      callback_error = e.what();
      break;
    }
    std::vector<int> now_held;
    for (size_t i = 0; i < n; ++i) {
      double g = 0.0;
      for (size_t r = 0; r < residuals.size(); ++r) g += jacobian[r * n + i] * residuals[r];
      if ((x[i] <= lower(i) && g > 0.0) || (x[i] >= upper(i) && g < 0.0))
        now_held.push_back(static_cast<int>(i));
    }
    // Stop at a fixed point, and on a cycle (a set seen before: the solves that led to it
    // did not converge well enough for the gradient signs to settle).
    if (now_held == held || std::find(seen.begin(), seen.end(), now_held) != seen.end()) break;
    seen.push_back(now_held);
    held = now_held;
  }

  report.status = map_termination(summary);
  report.message = summary.message;
  if (!callback_error.empty()) {
    report.status = SolverStatus::NumericalFailure;
    report.message = fmt::format("evaluate failed: {} ({})", callback_error, summary.message);
  }
  if (!summary.IsSolutionUsable() && report.status == SolverStatus::Converged)
    report.status = SolverStatus::Failed;
  report.iterations = iterations;
  report.objective = summary.final_cost;
  report.constraint_violation = 0.0;  // bounds are kept by the solver
  report.time_ms = seconds * 1e3;
  return report;
}

}  // namespace cti
