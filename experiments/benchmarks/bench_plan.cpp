// The whole decoupled plan for the paper's scenario, stage by stage. The paper's Matlab
// planner took 5 to 10 s per replan.
#include <benchmark/benchmark.h>

#include <map>
#include <utility>

#include "core/model/random_scenario.hpp"
#include "experiments/benchmarks/bench_missions.hpp"
#include "core/model/scenario_io.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/coordination/team_tot.hpp"
#include "formulations/decoupled.hpp"

namespace cti {
namespace {

const Scenario& magicc() {
  static const Scenario s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  return s;
}

void BM_DecoupledPlanMagicc(benchmark::State& state) {
  const Scenario& s = magicc();
  const PlanningState st = PlanningState::initial(s);
  const DecoupledFormulation f;
  PlanTiming sum;
  for (auto _ : state) {
    const TeamPlan p = f.plan(s, st);
    benchmark::DoNotOptimize(p.tot);
    sum.graph_ms += p.timing.graph_ms;
    sum.paths_ms += p.timing.paths_ms;
    sum.coordination_ms += p.timing.coordination_ms;
    sum.trajectory_ms += p.timing.trajectory_ms;
    sum.total_ms += p.timing.total_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["graph_ms"] = sum.graph_ms / n;
  state.counters["paths_ms"] = sum.paths_ms / n;
  state.counters["coord_ms"] = sum.coordination_ms / n;
  state.counters["traj_ms"] = sum.trajectory_ms / n;
  state.counters["total_ms"] = sum.total_ms / n;
  // How many times faster than the paper's planner at its fastest (5 s per replan).
  state.counters["speedup_vs_5s"] = 5000.0 / (sum.total_ms / n);
}
BENCHMARK(BM_DecoupledPlanMagicc)->Unit(benchmark::kMillisecond);

void BM_PlanStageGraph(benchmark::State& state) {
  const Scenario& s = magicc();
  const PlanningState st = PlanningState::initial(s);
  for (auto _ : state) benchmark::DoNotOptimize(build_candidate_stage(s, st).graph.stats().voronoi_edges);
}
BENCHMARK(BM_PlanStageGraph)->Unit(benchmark::kMicrosecond);

void BM_PlanStageTeamTot(benchmark::State& state) {
  const Scenario& s = magicc();
  const TeamPlan p = DecoupledFormulation().plan(s, PlanningState::initial(s));
  for (auto _ : state) benchmark::DoNotOptimize(solve_team_tot(p.coordination, TotMethod::Exact).theta);
}
BENCHMARK(BM_PlanStageTeamTot)->Unit(benchmark::kMicrosecond);

// The whole plan with the joint fit of crowded corners on and off, side by side (one run gives
// the ratio): the paper's mission, the scaling experiment's 2,000-threat mission (10 km, 3
// UAVs at 20-26 m/s, 20 deg/s) and the shipped large_random.yaml (20 UAVs, 2,000 threats).
//   cti_bench --benchmark_filter=^BM_PlanJointFit
const Scenario& joint_fit_case(int mission, bool joint_fit) {
  static std::map<std::pair<int, bool>, Scenario> cases;
  const auto key = std::make_pair(mission, joint_fit);
  if (const auto it = cases.find(key); it != cases.end()) return it->second;
  Scenario s;
  if (mission == 0) {
    s = magicc();
  } else if (mission == 1) {
    s = random_scenario(scaling_mission(2000), 2027u, "bench-joint-fit");
  } else {
    s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/large_random.yaml");
  }
  s.planner.joint_fit = joint_fit;
  validate_scenario(s);
  return cases.emplace(key, std::move(s)).first->second;
}

void BM_PlanJointFit(benchmark::State& state) {
  const Scenario& s = joint_fit_case(static_cast<int>(state.range(0)), state.range(1) != 0);
  const PlanningState st = PlanningState::initial(s);
  const DecoupledFormulation f;
  double total_ms = 0.0, coordination_ms = 0.0, cost = 0.0;
  int fitted = 0;
  for (auto _ : state) {
    const TeamPlan p = f.plan(s, st);
    benchmark::DoNotOptimize(p.tot);
    total_ms += p.timing.total_ms;
    coordination_ms += p.timing.coordination_ms;
    cost = p.team_cost;
    fitted = 0;
    for (const VehiclePlan& v : p.vehicles) fitted += v.trajectory_report.used_joint_fit ? 1 : 0;
  }
  state.counters["total_ms"] = total_ms / static_cast<double>(state.iterations());
  state.counters["coord_ms"] = coordination_ms / static_cast<double>(state.iterations());
  state.counters["team_cost"] = cost;
  state.counters["fitted_vehicles"] = fitted;
}
BENCHMARK(BM_PlanJointFit)
    ->ArgNames({"mission", "joint_fit"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cti
