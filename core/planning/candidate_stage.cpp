#include "core/planning/candidate_stage.hpp"

#include "core/planning/per_vehicle.hpp"
#include "core/planning/plan_check.hpp"

#include <chrono>
#include <memory>
#include <stdexcept>

namespace cti {

CandidateStage build_candidate_stage(const Scenario& s, const PlanningState& state, const Deadline& deadline) {
  using clock = std::chrono::steady_clock;
  if (state.vehicles.size() != s.vehicles.size())
    throw std::invalid_argument("planning state has the wrong number of vehicles");
  std::vector<Vec2> starts;
  for (const VehicleState& v : state.vehicles) starts.push_back(v.position);
  const auto t0 = clock::now();
  CandidateStage st{build_road_graph(s, state.known_threats, starts, deadline), {}, 0.0, 0.0};
  const auto t1 = clock::now();
  st.candidates.resize(s.vehicles.size());
  for_each_vehicle(s.vehicles.size(), [&](size_t i) {
    const auto interrupt = [&] { deadline.check("candidate paths", s.vehicles[i].id); };
    interrupt();
    st.candidates[i] = diverse_candidate_paths(st.graph, static_cast<int>(i), s.planner.k, s.planner.candidate_overlap,
                                               nullptr, interrupt);
  }, worth_parallel(s.vehicles.size(), state.known_threats.size()));
  const auto t2 = clock::now();
  st.graph_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  st.paths_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return st;
}

void total_team_cost(TeamPlan& plan) {
  plan.team_cost = 0.0;
  for (const VehiclePlan& v : plan.vehicles) plan.team_cost += v.cost;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

void finish_plan(TeamPlan& plan, CandidateStage&& stage,
                 std::vector<CoordinationFunction> coordination,
                 std::chrono::steady_clock::time_point start) {
  total_team_cost(plan);
  flag_lethal_crossings(plan);
  plan.timing.graph_ms = stage.graph_ms;
  plan.timing.paths_ms = stage.paths_ms;
  plan.candidates = std::move(stage.candidates);
  plan.graph = std::make_shared<const RoadGraph>(std::move(stage.graph));
  plan.coordination = std::move(coordination);
  plan.timing.total_ms = ms_since(start);
}

}  // namespace cti
