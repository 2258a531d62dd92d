#include "solvers/solver_report.hpp"

#include <fmt/format.h>

namespace cti {

const char* to_string(SolverStatus s) {
  switch (s) {
    case SolverStatus::Converged: return "Converged";
    case SolverStatus::MaxIterations: return "MaxIterations";
    case SolverStatus::Infeasible: return "Infeasible";
    case SolverStatus::NumericalFailure: return "NumericalFailure";
    case SolverStatus::InvalidInput: return "InvalidInput";
    case SolverStatus::Failed: return "Failed";
  }
  return "Unknown";
}

std::string SolverReport::BriefReport() const {
  return fmt::format("{}: {} ({}), {} iterations, f = {:.10g}, viol = {:.3g}, {:.3f} ms", solver,
                     to_string(status), message, iterations, objective, constraint_violation,
                     time_ms);
}

}  // namespace cti
