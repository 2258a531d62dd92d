// The centralized joint formulations against the decoupled method: plan time as the team
// grows (N = 2..6 vehicles, k = 5 and 10 candidates each), and on the MAGICC lab scenario the
// continuous trajectory optimisation's cost and time against the decoupled plan it starts from.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "core/model/planning_error.hpp"
#include "core/model/random_scenario.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/planning/team_coordination.hpp"
#include "core/model/scenario_io.hpp"
#include "core/coordination/team_tot.hpp"
#include "formulations/centralized_common.hpp"
#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/decoupled.hpp"

namespace {

// N vehicles crossing a 100 m x 100 m field west to east through 30 threats (the one random
// mission generator); fixed seed, so every run plans the same missions.
const cti::Scenario& team_scenario(int vehicles, int k) {
  static std::map<std::pair<int, int>, std::unique_ptr<cti::Scenario>> cache;
  std::unique_ptr<cti::Scenario>& slot = cache[{vehicles, k}];
  if (!slot) {
    cti::RandomScenarioParams p;
    p.threats = 30;
    p.vehicles = vehicles;
    p.k = k;
    p.v_min = 1.0, p.v_max = 1.4;
    p.w_L = 1.0;
    p.w_T = 200.0;
    cti::Scenario s = cti::random_scenario(p, 7u, fmt::format("team-{}-k{}", vehicles, k));
    cti::validate_scenario(s);
    slot = std::make_unique<cti::Scenario>(std::move(s));
  }
  return *slot;
}

void set_plan_counters(benchmark::State& state, const cti::TeamPlan& plan) {
  state.counters["team_cost"] = plan.team_cost;
  state.counters["coord_ms"] = plan.timing.coordination_ms;
  state.counters["solver_calls"] = plan.solver_calls;
  state.counters["bytes"] = static_cast<double>(plan.communication_bytes);
}

// Whole plans (road graph, k best paths, coordination, trajectories) by each formulation.
void BM_CentralizedScaling_DecoupledPlan(benchmark::State& state) {
  const cti::Scenario& s =
      team_scenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const cti::PlanningState st = cti::PlanningState::initial(s);
  cti::TeamPlan plan;
  for (auto _ : state) plan = cti::DecoupledFormulation().plan(s, st);
  set_plan_counters(state, plan);
}

void BM_CentralizedScaling_EnumPlan(benchmark::State& state) {
  const cti::Scenario& s =
      team_scenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const cti::PlanningState st = cti::PlanningState::initial(s);
  cti::TeamPlan plan;
  try {
    for (auto _ : state) plan = cti::CentralizedEnumFormulation().plan(s, st);
  } catch (const cti::PlanningError& e) {
    state.SkipWithError(e.what());
    return;
  }
  set_plan_counters(state, plan);
  const cti::TeamPlan dec = cti::DecoupledFormulation().plan(s, st);
  state.counters["rel_gap_vs_decoupled"] = (plan.team_cost - dec.team_cost) / dec.team_cost;
}

// The coordination step alone, on the same candidates: the decoupled TOT solve against the
// enumeration (branch and bound, and exhaustive: one Ipopt solve per combination whose TOT
// intervals meet, capped at 1000 combinations).
struct CoordinationCase {
  std::vector<cti::CoordinationFunction> functions;
  std::vector<cti::VehicleSpec> specs;
};

const CoordinationCase& coordination_case(int vehicles, int k) {
  static std::map<std::pair<int, int>, std::unique_ptr<CoordinationCase>> cache;
  std::unique_ptr<CoordinationCase>& slot = cache[{vehicles, k}];
  if (!slot) {
    const cti::Scenario& s = team_scenario(vehicles, k);
    const cti::PlanningState st = cti::PlanningState::initial(s);
    cti::CandidateStage stage = cti::build_candidate_stage(s, st);
    slot = std::make_unique<CoordinationCase>(
        CoordinationCase{cti::build_team_coordination(s, st, stage).functions, s.vehicles});
  }
  return *slot;
}

void BM_CentralizedCoordination_DecoupledTot(benchmark::State& state) {
  const CoordinationCase& c =
      coordination_case(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cti::TotSolution tot;
  for (auto _ : state)
    tot = cti::solve_team_tot(c.functions, cti::TotMethod::Exact, cti::DecoupledOptions().nlopt);
  state.counters["team_cost"] = tot.team_cost;
  state.counters["subintervals"] = tot.subintervals;
}

void run_search(benchmark::State& state, bool branch_and_bound) {
  const CoordinationCase& c =
      coordination_case(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  cti::CentralizedEnumOptions o;
  o.branch_and_bound = branch_and_bound;
  if (!branch_and_bound) o.max_combinations = 1000;
  cti::CombinationSearch r;
  try {
    for (auto _ : state) r = cti::search_combinations(c.functions, c.specs, o);
  } catch (const cti::PlanningError& e) {
    state.SkipWithError(e.what());
    return;
  }
  state.counters["team_cost"] = r.team_cost;
  state.counters["combinations"] = static_cast<double>(r.combinations);
  state.counters["interval_skipped"] = static_cast<double>(r.interval_infeasible);
  state.counters["bound_pruned"] = static_cast<double>(r.bound_pruned);
  state.counters["ipopt_solves"] = static_cast<double>(r.solved);
}

void BM_CentralizedCoordination_EnumSearch(benchmark::State& state) { run_search(state, true); }
void BM_CentralizedCoordination_EnumExhaustive(benchmark::State& state) {
  run_search(state, false);
}

void team_sizes(benchmark::internal::Benchmark* b) {
  for (int k : {5, 10})
    for (int n = 2; n <= 6; ++n) b->Args({n, k});
  b->ArgNames({"N", "k"})->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_CentralizedScaling_DecoupledPlan)->Apply(team_sizes);
BENCHMARK(BM_CentralizedScaling_EnumPlan)->Apply(team_sizes);
BENCHMARK(BM_CentralizedCoordination_DecoupledTot)->Apply(team_sizes);
BENCHMARK(BM_CentralizedCoordination_EnumSearch)->Apply(team_sizes);
BENCHMARK(BM_CentralizedCoordination_EnumExhaustive)->Apply(team_sizes)->Iterations(1);

// --- MAGICC lab: what the Voronoi discretisation leaves on the table ----------------------------

const cti::Scenario& magicc() {
  static const cti::Scenario s =
      cti::load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  return s;
}

void BM_CentralizedMagicc_Decoupled(benchmark::State& state) {
  const cti::PlanningState st = cti::PlanningState::initial(magicc());
  cti::TeamPlan plan;
  for (auto _ : state) plan = cti::DecoupledFormulation().plan(magicc(), st);
  set_plan_counters(state, plan);
}

void BM_CentralizedMagicc_Enum(benchmark::State& state) {
  const cti::PlanningState st = cti::PlanningState::initial(magicc());
  cti::TeamPlan plan;
  for (auto _ : state) plan = cti::CentralizedEnumFormulation().plan(magicc(), st);
  set_plan_counters(state, plan);
}

void BM_CentralizedMagicc_Trajectory(benchmark::State& state) {
  const cti::PlanningState st = cti::PlanningState::initial(magicc());
  cti::CentralizedTrajectoryOptions o;
  o.subdivisions = static_cast<int>(state.range(0));
  cti::TeamPlan plan;
  for (auto _ : state) plan = cti::CentralizedTrajectoryFormulation(o).plan(magicc(), st);
  set_plan_counters(state, plan);
  const cti::TeamPlan dec = cti::DecoupledFormulation().plan(magicc(), st);
  state.counters["rel_saving_vs_decoupled"] = (dec.team_cost - plan.team_cost) / dec.team_cost;
  state.counters["fell_back"] = plan.notes.find("returned the decoupled plan") != std::string::npos;
  state.counters["tot_spread_s"] = cti::tot_spread(plan.vehicles);
}

BENCHMARK(BM_CentralizedMagicc_Decoupled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CentralizedMagicc_Enum)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CentralizedMagicc_Trajectory)
    ->ArgName("subdivisions")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
