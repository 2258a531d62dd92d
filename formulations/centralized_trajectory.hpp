#pragma once
// Centralized continuous optimisation: Ipopt over all vehicles' waypoint positions jointly,
// their speeds and the common TOT, initialised from the decoupled plan.
//
// The NLP, for vehicles i with fixed start and target and free interior waypoints w_i:
//   min over (theta, v_i, w_i) of
//     sum_i J_i = w_L l_i + w_T E_i v_ref / v_i + w_F l_i (v_i / v_ref)^2
//   s.t. l_i(w_i) = v_i (theta - t0),  v_min <= v_i <= v_max,  waypoints in the field,
//        |p - c_j| >= r_j for the quadrature samples p near threat j (generated rows),
// where l_i = polyline length (smoothed, see model_length) + d_i, d_i the start turn's and
// fillets' extra length (held fixed during a solve and refreshed between solves), and E_i the
// exposure by a FIXED composite Gauss-Legendre rule per segment (smooth, so the derivatives
// are exact: gradient, Jacobian and Hessian are analytic). The plan returned is evaluated like
// every other (the scenario's exposure rule, the true trajectory length, speeds fixed by
// realise_vehicle_plan so that each true length is flown in theta - t0); when no solve gives a
// plan cheaper than the decoupled plan it started from, that plan is returned instead, and the
// notes say so.
#include <string>
#include <vector>

#include "core/planning/formulation.hpp"
#include "core/planning/option_table.hpp"

namespace cti {

struct CentralizedTrajectoryOptions {
  // Fixed Gauss-Legendre points per panel; each segment of the starting paths is cut into
  // panels no longer than twice its distance to the nearest threat (at most 16).
  int quadrature_points = 8;
  int max_iterations = 300;  // per Ipopt solve
  int subdivisions = 0;      // waypoints added evenly on each segment of the starting paths
  // Keep-out rows |p - c_j| >= r_j for quadrature samples and waypoints p. Rows are generated:
  // the first solve has those whose sample starts within keep_out_range r_j of threat j, each
  // further solve adds those the previous solution violated (the exposure, growing as 1/d^4,
  // keeps paths from crossing a threat, so only nearby threats can be reached). One row per
  // sample and threat from the start would leave Ipopt's barrier dominated by thousands of
  // inactive rows, and it does not converge.
  bool lethal_radius_constraints = true;
  double keep_out_range = 3.0;
  // A trust region: each solve may move a waypoint at most this fraction of the field's larger
  // side per coordinate (and tau by 10%); solves repeat from the result while something ends
  // on that limit. 0: no limit (the default; the composite quadrature made it unnecessary).
  double move_limit = 0.0;
  int max_passes = 12;  // solves, refreshing the start-turn / fillet extra length, the
                        // keep-out rows and the move-limit boxes between them
  double tol = 1e-8;    // Ipopt tol (exact Hessian)

  // Every field above as a declared option of the same name (defaults from this struct).
  static const OptionTable<CentralizedTrajectoryOptions>& table();
  bool IsValid(std::string* why) const;
};

class CentralizedTrajectoryFormulation : public Formulation {
 public:
  explicit CentralizedTrajectoryFormulation(CentralizedTrajectoryOptions o = {}) : options_(o) {}
  using Options = CentralizedTrajectoryOptions;
  static constexpr const char* kName = "centralized-trajectory";
  std::string name() const override { return kName; }
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;

 private:
  CentralizedTrajectoryOptions options_;
};

}  // namespace cti
