#pragma once
// "The plan is the flight", checked on the output: every vehicle's trajectory is walked and
// measured, not its plan's bookkeeping. A plan that a formulation returns has passed it.
#include <string>
#include <vector>

#include "core/planning/formulation.hpp"

namespace cti {

struct PlanViolation {
  int vehicle = -1;  // index into Scenario::vehicles; -1: the team
  std::string what;
};

struct PlanCheckOptions {
  double time_rel_tol = 1e-9;     // arrival vs the plan's TOT, relative to theta - t0
  double position_tol_rel = 1e-9; // start and end points, relative to the field's diagonal
  double heading_tol = 1e-6;      // rad: start heading and joins between segments
  double cost_rel_tol = 1e-9;     // team cost vs the sum of the vehicles'
  bool simultaneous = true;       // false for formulations that do not coordinate
};

struct PlanCheck {
  std::vector<PlanViolation> violations;
  bool ok() const { return violations.empty(); }
  // "vehicle B: arrives at 81.4 s, not at theta* = 58.4 s; vehicle C: ..."
  std::string summary(const Scenario& s) const;
};

// Checks each vehicle's trajectory: it starts at the state's position and heading, ends at its
// target, is continuous in position and heading, flies every arc at a radius of at least
// v / psi_dot_max, at a speed in [v_min, v_max], arrives at length / speed after t0 equal to
// the plan's TOT (when `simultaneous`), and stays out of every known lethal radius (unless the
// vehicle's plan is flagged lethal_crossing, which planner.allow_lethal_crossing permits);
// and that the team cost is the sum of the vehicles' costs.
PlanCheck check_plan(const Scenario& s, const PlanningState& state, const TeamPlan& plan,
                     const PlanCheckOptions& options = {});

// Sets plan.lethal_crossing and names, in the notes, every vehicle whose trajectory enters a
// known lethal radius (only planner.allow_lethal_crossing lets such a plan through).
void flag_lethal_crossings(TeamPlan& plan);

// Throws PlanningError with the summary when check_plan finds a violation. Records the
// check's time in plan.timing.check_ms and adds it to total_ms.
void enforce_plan_invariants(const Scenario& s, const PlanningState& state, TeamPlan& plan,
                             const PlanCheckOptions& options = {});

}  // namespace cti
