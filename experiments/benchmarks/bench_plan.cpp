// The whole decoupled plan for the paper's scenario, stage by stage. The paper's Matlab
// planner took 5 to 10 s per replan.
#include <benchmark/benchmark.h>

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

}  // namespace
}  // namespace cti
