#pragma once
// Bounded minimisation of a scalar function of one variable with NLopt: the continuous TOT
// solver of the decoupled method (core/coordination/team_tot.hpp), which minimises a sum of minima of
// smooth pieces between consecutive breakpoints.
#include <functional>
#include <string>

#include "solvers/solver_report.hpp"

namespace cti {

struct ScalarMinimizerOptions {
  // An NLopt algorithm name as nlopt_algorithm_to_string spells it: "LN_BOBYQA", "LN_COBYLA",
  // "LD_MMA", "GN_DIRECT_L", ... LD_* algorithms need the derivative from the objective.
  std::string algorithm = "LN_BOBYQA";
  double xtol_rel = 1e-12;  // 0 disables
  double ftol_rel = 0.0;    // 0 disables
  int max_evaluations = 2000;

  bool IsValid(std::string* why) const;
};

struct ScalarMinimum {
  double x = 0.0;
  double f = 0.0;
  SolverReport report;  // iterations = objective evaluations
};

// f(x, dfdx) returns the objective at x and, when dfdx is not null, stores df/dx there
// (dfdx is null for derivative-free algorithms).
using ScalarObjective = std::function<double(double x, double* dfdx)>;

// Minimises f over [lo, hi] starting from x0 (clamped into [lo, hi]). Never throws on bad
// input or solver failure: non-finite lo/hi/x0, lo > hi or invalid options give an
// InvalidInput report; an exception thrown by f stops the solve and gives Failed with its
// message. lo == hi evaluates f(lo) once and reports Converged. The returned (x, f) is the
// best finite point evaluated.
ScalarMinimum minimize_scalar(const ScalarObjective& f, double lo, double hi, double x0,
                              const ScalarMinimizerOptions& options = {});

// Local solves from `starts` evenly spaced points of [lo, hi] (both ends included when
// starts >= 2, the midpoint when starts == 1); returns the lowest minimum found with its own
// status and message (among minima equal to a relative 1e-12, a Converged one), the
// evaluations of all solves summed in report.iterations and the total time in
// report.time_ms. A failure of any solve (InvalidInput, Failed) is returned at
// once, since it would repeat for every start. starts < 1 gives InvalidInput.
ScalarMinimum minimize_scalar_multistart(const ScalarObjective& f, double lo, double hi,
                                         int starts,
                                         const ScalarMinimizerOptions& options = {});

}  // namespace cti
