#pragma once
// The team-optimal time-over-target: theta* = argmin over the team-feasible set of
// sum_i phi_i(theta).
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "solvers/scalar_minimizer.hpp"
#include "solvers/solver_report.hpp"

namespace cti {

enum class TotMethod {
  Exact,  // closed form: breakpoints where a vehicle's cheapest piece may change, then the
          // convex minimum of each cell (with w_F = 0: the best interval left end)
  NLopt,  // bounded NLopt solves between interval ends (for comparison)
};

struct TotSolution {
  double theta = 0.0;
  double team_cost = 0.0;
  std::vector<int> active_pieces;  // per vehicle, index of the piece achieving phi_i(theta)
  std::vector<Interval> feasible_set;
  SolverReport report;             // solver "exact" or "nlopt:<algorithm>"
  int subintervals = 0;            // breakpoint intervals searched
};

// The team-feasible set: intersection over vehicles of each one's union of intervals.
std::vector<Interval> team_feasible_set(const std::vector<CoordinationFunction>& functions);

// Sum of the coordination functions at theta (+infinity outside the team-feasible set).
double team_cost(const std::vector<CoordinationFunction>& functions, double theta);

// Solves for theta*. The feasible set must be non-empty (throws PlanningError otherwise,
// naming the vehicles whose ranges do not overlap, by `names` when given); a solver failure is
// returned in the report.
TotSolution solve_team_tot(const std::vector<CoordinationFunction>& functions, TotMethod method,
                           const ScalarMinimizerOptions& nlopt = {}, const std::vector<std::string>& names = {});

// Where the exact method looks for theta* on one vehicle's account: its pieces' finite
// interval ends and every time where two of its pieces cost the same (its cheapest piece may
// change there), sorted, without repeats. Between consecutive points of the union over the
// team every phi_i is one fixed piece. A vehicle computes it alone: the consensus protocol
// agrees on the union.
std::vector<double> local_breakpoints(const CoordinationFunction& f);

// The minimum on [lo, hi] of the sum of the pieces `active` (vehicle i's with start time
// t0[i]): a sum of convex terms b tau + c / tau^2, so its derivative only increases; bisected.
double minimise_convex_cell(const std::vector<const CoordinationPiece*>& active, const std::vector<double>& t0,
                            double lo, double hi);

// A readable account of why the team-feasible set is empty: each vehicle's TOT ranges and the
// pair of vehicles whose ranges do not overlap. `names` are the vehicles' ids (indices when
// empty). What the user could change is the caller's to say.
std::string describe_infeasibility(const std::vector<CoordinationFunction>& functions,
                                   const std::vector<std::string>& names);

const char* to_string(TotMethod m);

}  // namespace cti
