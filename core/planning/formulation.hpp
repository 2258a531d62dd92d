#pragma once
// A team planner: from a scenario and the team's current state, a plan for every vehicle.
// Implementations are found by name in a FormulationRegistry (formulations/builtin.hpp
// lists the built-in ones).
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/graph/candidate_paths.hpp"
#include "core/coordination/coordination_function.hpp"
#include "core/graph/road_graph.hpp"
#include "core/model/scenario.hpp"
#include "core/planning/plan_properties.hpp"
#include "core/planning/vehicle_plan.hpp"
#include "solvers/solver_report.hpp"

namespace cti {

// The team's situation when (re)planning.
struct PlanningState {
  double time = 0.0;                  // s; TOT intervals are offset by it
  std::vector<VehicleState> vehicles; // one per Scenario::vehicles entry
  std::vector<Threat> known_threats;

  static PlanningState initial(const Scenario& s);
};

struct PlanTiming {
  double graph_ms = 0.0;
  double paths_ms = 0.0;
  double coordination_ms = 0.0;  // coordination functions and TOT (or the joint solve)
  double trajectory_ms = 0.0;
  double check_ms = 0.0;  // the plan checked on its trajectories (enforce_plan_invariants)
  double total_ms = 0.0;  // everything, the check included
  // The team-level step alone, within coordination_ms: the team TOT from the received
  // coordination functions (decoupled), the search over combinations of pieces
  // (centralized-enum), the warm start's TOT and the joint NLP (centralized-trajectory).
  // Apart from the stages every coordinated formulation shares, so the cost of the team-level
  // step itself shows. NaN: the formulation has no such step.
  double search_ms = std::numeric_limits<double>::quiet_NaN();
};

struct TeamPlan {
  std::string formulation;
  double tot = 0.0;               // common time-over-target (independent: the latest arrival)
  double team_cost = 0.0;         // sum of the vehicles' costs of the plan as flown
  std::vector<Interval> feasible_tot;
  std::vector<VehiclePlan> vehicles;
  PlanTiming timing;
  size_t communication_bytes = 0;
  int solver_calls = 0;
  std::vector<SolverReport> solver_reports;
  // What the formulation reports about how it planned, by name: the properties its class
  // declares (Formulation::plan_properties), e.g. the decoupled method's agreement rounds.
  PlanProperties properties;
  // Kept for figures and inspection.
  std::shared_ptr<const RoadGraph> graph;
  std::vector<std::vector<CandidatePath>> candidates;
  std::vector<CoordinationFunction> coordination;
  std::string notes;              // what had to give (extension used, waypoints removed, ...)
  // Network time, s, until every vehicle that adopts this plan holds it (the vehicles agreed
  // on their TOTs over the scenario's network); 0 for a plan made in one place. A replan
  // takes over this long after it is computed. Vehicles may then fly to different TOTs (each
  // its own VehiclePlan::tot; `tot` is the latest), and one with VehiclePlan::adopted false
  // keeps its previous plan.
  double agreement_s = 0.0;
  // Some vehicle's trajectory enters a known lethal radius: only with
  // planner.allow_lethal_crossing, and named in the notes.
  bool lethal_crossing = false;
};

class Formulation {
 public:
  virtual ~Formulation() = default;
  virtual std::string name() const = 0;
  // Throws PlanningError when no plan exists or a solver fails (with its status), InputError
  // for options that make no sense.
  virtual TeamPlan plan(const Scenario& s, const PlanningState& state) const = 0;
  // The properties a formulation's plans may carry (TeamPlan::properties); a formulation
  // class that reports some hides this with its own.
  static std::vector<PlanPropertyDeclaration> plan_properties() { return {}; }
};


}  // namespace cti
