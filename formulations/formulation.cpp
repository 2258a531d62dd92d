#include "formulations/formulation.hpp"

#include <chrono>
#include <stdexcept>

#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/decoupled.hpp"
#include "formulations/independent.hpp"

namespace cti {

PlanningState PlanningState::initial(const Scenario& s) {
  PlanningState st;
  st.time = 0.0;
  for (const VehicleSpec& v : s.vehicles) st.vehicles.push_back({v.start, v.start_heading});
  st.known_threats = s.known_threats();
  return st;
}

const FormulationRegistry& FormulationRegistry::builtin() {
  static const FormulationRegistry registry = [] {
    FormulationRegistry r;
    r.add("decoupled",
          "coordination functions: each vehicle sends phi_i(theta), the team minimises their sum",
          [] { return std::make_unique<DecoupledFormulation>(); });
    r.add("independent",
          "no coordination: each vehicle flies its cheapest path at its reference speed",
          [] { return std::make_unique<IndependentFormulation>(); });
    r.add("centralized-enum",
          "one planner, every combination of candidate paths, Ipopt for the TOT and speeds",
          [] { return std::make_unique<CentralizedEnumFormulation>(); });
    r.add("centralized-trajectory",
          "one planner, Ipopt over all waypoints, speeds and the TOT, from the decoupled plan",
          [] { return std::make_unique<CentralizedTrajectoryFormulation>(); });
    return r;
  }();
  return registry;
}

void FormulationRegistry::add(std::string name, std::string summary, Factory make) {
  if (contains(name)) throw std::invalid_argument("formulation '" + name + "' is registered twice");
  entries_.push_back({std::move(name), std::move(summary), std::move(make)});
}

bool FormulationRegistry::contains(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return true;
  return false;
}

std::unique_ptr<Formulation> FormulationRegistry::create(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e.make();
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument("unknown formulation '" + name + "' (known: " + known + ")");
}

CandidateStage build_candidate_stage(const Scenario& s, const PlanningState& state) {
  using clock = std::chrono::steady_clock;
  if (state.vehicles.size() != s.vehicles.size())
    throw std::invalid_argument("planning state has the wrong number of vehicles");
  std::vector<Vec2> starts;
  for (const VehicleState& v : state.vehicles) starts.push_back(v.position);
  const auto t0 = clock::now();
  CandidateStage st{build_road_graph(s, state.known_threats, starts), {}, 0.0, 0.0};
  const auto t1 = clock::now();
  for (size_t i = 0; i < s.vehicles.size(); ++i)
    st.candidates.push_back(candidate_paths(st.graph, static_cast<int>(i), s.planner.k));
  const auto t2 = clock::now();
  st.graph_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  st.paths_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return st;
}

void total_team_cost(TeamPlan& plan) {
  plan.team_cost = 0.0;
  for (const VehiclePlan& v : plan.vehicles) plan.team_cost += v.cost;
}

}  // namespace cti
