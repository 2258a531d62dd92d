#pragma once
// What every solver adapter returns besides its solution: how it ended, in its own words.
#include <string>

namespace cti {

enum class SolverStatus {
  Converged,           // met its optimality / tolerance test
  MaxIterations,       // stopped on an iteration or evaluation limit
  Infeasible,          // the solver proved or detected infeasibility
  NumericalFailure,    // NaN, restoration failure, bad derivatives, ...
  InvalidInput,        // options or problem rejected before solving
  Failed,              // any other failure
};

const char* to_string(SolverStatus s);

struct SolverReport {
  std::string solver;          // "nlopt:LN_BOBYQA", "ipopt", "ceres", "exact"
  SolverStatus status = SolverStatus::Failed;
  std::string message;         // the solver's own status text
  int iterations = 0;          // iterations or function evaluations, as the solver counts
  double objective = 0.0;
  double constraint_violation = 0.0;
  double time_ms = 0.0;

  bool ok() const { return status == SolverStatus::Converged; }
  // One line: "ipopt: Converged (Solve_Succeeded), 12 iterations, f = 1.23, viol = 1e-12, 3.4 ms".
  std::string BriefReport() const;
};

}  // namespace cti
