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
  if (num_parameters <= 0) return fail(fmt::format("num_parameters = {} must be positive", num_parameters));
  if (num_residuals <= 0) return fail(fmt::format("num_residuals = {} must be positive", num_residuals));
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
  if (max_iterations <= 0) return fail(fmt::format("max_iterations = {} must be positive", max_iterations));
  if (!(function_tolerance >= 0.0)) return fail(fmt::format("function_tolerance = {} must be >= 0", function_tolerance));
  if (!(gradient_tolerance >= 0.0)) return fail(fmt::format("gradient_tolerance = {} must be >= 0", gradient_tolerance));
  if (!(parameter_tolerance >= 0.0)) return fail(fmt::format("parameter_tolerance = {} must be >= 0", parameter_tolerance));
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
    report.message = fmt::format("x has {} entries, problem has {} parameters", x.size(), problem.num_parameters);
    return report;
  }

  // Ceres rejects a start outside the bounds.
  for (size_t i = 0; i < x.size(); ++i) {
    if (!problem.lower.empty()) x[i] = std::max(x[i], problem.lower[i]);
    if (!problem.upper.empty()) x[i] = std::min(x[i], problem.upper[i]);
  }

  std::string callback_error;
  ceres::Problem ceres_problem;  // owns the cost function
  ceres_problem.AddResidualBlock(new CallbackCostFunction(problem, &callback_error), nullptr, x.data());
  for (int i = 0; i < problem.num_parameters; ++i) {
    const auto k = static_cast<size_t>(i);
    if (!problem.lower.empty() && std::isfinite(problem.lower[k]))
      ceres_problem.SetParameterLowerBound(x.data(), i, problem.lower[k]);
    if (!problem.upper.empty() && std::isfinite(problem.upper[k]))
      ceres_problem.SetParameterUpperBound(x.data(), i, problem.upper[k]);
  }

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

  ceres::Solver::Summary summary;
  ceres::Solve(ceres_options, &ceres_problem, &summary);

  report.status = map_termination(summary);
  report.message = summary.message;
  if (!callback_error.empty()) {
    report.status = SolverStatus::NumericalFailure;
    report.message = fmt::format("evaluate failed: {} ({})", callback_error, summary.message);
  }
  if (!summary.IsSolutionUsable() && report.status == SolverStatus::Converged)
    report.status = SolverStatus::Failed;
  // iterations[0] is the start point, not an iteration.
  report.iterations = summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
  report.objective = summary.final_cost;
  report.constraint_violation = 0.0;  // bounds are kept by the solver
  report.time_ms = summary.total_time_in_seconds * 1e3;
  return report;
}

}  // namespace cti
