#pragma once
// A team planner: from a scenario and the team's current state, a plan for every vehicle.
// Implementations are found by name in the FormulationRegistry.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/candidate_paths.hpp"
#include "core/coordination_function.hpp"
#include "core/road_graph.hpp"
#include "core/scenario.hpp"
#include "core/vehicle_plan.hpp"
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
  double total_ms = 0.0;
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
  // Kept for figures and inspection.
  std::shared_ptr<const RoadGraph> graph;
  std::vector<std::vector<CandidatePath>> candidates;
  std::vector<CoordinationFunction> coordination;
  std::string notes;              // what had to give (extension used, clamped speeds, ...)
};

class Formulation {
 public:
  virtual ~Formulation() = default;
  virtual std::string name() const = 0;
  // Throws PlanningError when no plan exists or a solver fails (with its status), InputError
  // for options that make no sense.
  virtual TeamPlan plan(const Scenario& s, const PlanningState& state) const = 0;
};

class FormulationRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Formulation>()>;
  struct Entry {
    std::string name;
    std::string summary;
    Factory make;
  };

  // The registry with every built-in formulation.
  static const FormulationRegistry& builtin();

  void add(std::string name, std::string summary, Factory make);
  // Throws std::invalid_argument naming the known formulations when `name` is not one.
  std::unique_ptr<Formulation> create(const std::string& name) const;
  bool contains(const std::string& name) const;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

// The shared front of every formulation: road graph and k best candidate paths per vehicle.
struct CandidateStage {
  RoadGraph graph;
  std::vector<std::vector<CandidatePath>> candidates;
  double graph_ms = 0.0;
  double paths_ms = 0.0;
};
CandidateStage build_candidate_stage(const Scenario& s, const PlanningState& state);

// Sums the vehicles' costs into the plan and checks every plan is finite.
void total_team_cost(TeamPlan& plan);

}  // namespace cti
