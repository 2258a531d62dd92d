// The coordination stage against the search that feeds it, per vehicle, on the scaling
// experiment's random missions (experiments/configs/scaling.yaml: 10 km x 10 km, 3 UAVs at
// 20-26 m/s, 20 deg/s, straight crossings, k = 10) at 100, 500 and 2,000 threats:
//   BM_CoordinationKBest      the k best candidate paths of vehicle 0,
//   BM_CoordinationFunction   vehicle 0's coordination function from exactly those
//                             candidates (loops = 1: with its loiter-loop pieces, counted to
//                             the team's earliest common time as the team stage does),
//   BM_CoordinationTeamTot    the team TOT from the three vehicles' prepared coordination
//                             functions (loops = 1: those of build_team_coordination).
// All read one case built once per threat count, so the ratios come from one run:
//   cti_bench --benchmark_filter=^BM_Coordination
// (plain `Coordination` also selects bench_centralized's BM_CentralizedCoordination_*).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "core/coordination/team_tot.hpp"
#include "core/graph/road_graph_boost.hpp"
#include "core/model/random_scenario.hpp"
#include "experiments/benchmarks/bench_missions.hpp"
#include "core/model/scenario_io.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/planning/team_coordination.hpp"
#include "core/planning/vehicle_plan.hpp"

namespace cti {
namespace {

constexpr int kVehicle = 0;

struct CoordinationCase {
  Scenario scenario;
  PlanningState state;
  CandidateStage stage;            // road graph and every vehicle's k = 10 candidates
  double earliest_common = 0.0;    // max over vehicles of the earliest plain-path TOT
  std::vector<CoordinationFunction> plain, looped;  // the team's, without / with loops
};

CoordinationOptions options(const CoordinationCase& c, bool loops) {
  CoordinationOptions o;
  o.allow_lethal_crossing = c.scenario.planner.allow_lethal_crossing;
  o.with_extension = loops;
  // What build_team_coordination counts the loops to (after its max-consensus round).
  o.extension_reference_tot = c.earliest_common;
  return o;
}

// A fresh flight environment each call: its segment-exposure cache would otherwise remember
// every segment from the previous iteration and time only lookups.
CoordinationFunction function_of(const CoordinationCase& c, int i, bool loops) {
  const Scenario& s = c.scenario;
  const FlightEnvironment env = flight_environment(s, c.stage.graph.known_threats());
  return build_coordination_function(i, s.vehicles[i], c.state.vehicles[i], c.state.time, c.stage.candidates[i],
                                     cost_parameters(s, s.vehicles[i]), env, options(c, loops));
}

// Built once per threat count; the seed is fixed so every run times the same mission.
const CoordinationCase& coordination_case(int threats) {
  static std::map<int, std::unique_ptr<CoordinationCase>> cache;
  std::unique_ptr<CoordinationCase>& slot = cache[threats];
  if (slot) return *slot;
  const RandomScenarioParams p = scaling_mission(threats);
  auto c = std::make_unique<CoordinationCase>();
  c->scenario = random_scenario(p, 2027u, "bench-coordination");
  validate_scenario(c->scenario);
  c->state = PlanningState::initial(c->scenario);
  c->stage = build_candidate_stage(c->scenario, c->state);
  const int n = static_cast<int>(c->scenario.vehicles.size());
  for (int i = 0; i < n; ++i) c->plain.push_back(function_of(*c, i, false));
  c->earliest_common = -INFINITY;
  for (const CoordinationFunction& f : c->plain)
    if (!f.pieces().empty()) c->earliest_common = std::max(c->earliest_common, f.feasible_set().front().lo);
  // The functions the planner's team stage hands to the TOT solve when extension is allowed.
  c->looped = build_team_coordination(c->scenario, c->state, c->stage).functions;
  slot = std::move(c);
  return *slot;
}

size_t loop_pieces(const CoordinationFunction& f) {
  return static_cast<size_t>(std::count_if(f.pieces().begin(), f.pieces().end(),
                                           [](const CoordinationPiece& p) { return p.extension; }));
}

void BM_CoordinationKBest(benchmark::State& state) {
  const CoordinationCase& c = coordination_case(static_cast<int>(state.range(0)));
  KBestStats stats;
  size_t found = 0;
  for (auto _ : state) {
    const std::vector<CandidatePath> paths = candidate_paths(c.stage.graph, kVehicle, c.scenario.planner.k, &stats);
    found = paths.size();
    benchmark::DoNotOptimize(paths.data());
  }
  state.counters["threats"] = static_cast<double>(c.scenario.threats.size());
  state.counters["vertices"] = static_cast<double>(boost::num_vertices(boost_graph(c.stage.graph)));
  state.counters["candidates"] = static_cast<double>(found);
  state.counters["spurs"] = static_cast<double>(stats.spur_searches);
}
BENCHMARK(BM_CoordinationKBest)->ArgName("threats")->Arg(100)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_CoordinationFunction(benchmark::State& state) {
  const CoordinationCase& c = coordination_case(static_cast<int>(state.range(0)));
  const bool loops = state.range(1) != 0;
  size_t pieces = 0, extension = 0;
  for (auto _ : state) {
    const CoordinationFunction f = function_of(c, kVehicle, loops);
    pieces = f.pieces().size();
    extension = loop_pieces(f);
    benchmark::DoNotOptimize(f.pieces().data());
  }
  state.counters["threats"] = static_cast<double>(c.scenario.threats.size());
  state.counters["candidates"] = static_cast<double>(c.stage.candidates[kVehicle].size());
  state.counters["pieces"] = static_cast<double>(pieces);
  state.counters["loop_pieces"] = static_cast<double>(extension);
}
BENCHMARK(BM_CoordinationFunction)
    ->ArgNames({"threats", "loops"})
    ->ArgsProduct({{100, 500, 2000}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_CoordinationTeamTot(benchmark::State& state) {
  const CoordinationCase& c = coordination_case(static_cast<int>(state.range(0)));
  const std::vector<CoordinationFunction>& fs = state.range(1) ? c.looped : c.plain;
  if (team_feasible_set(fs).empty()) {
    state.SkipWithError("no common TOT for this case");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(solve_team_tot(fs, TotMethod::Exact).theta);
  size_t pieces = 0;
  for (const CoordinationFunction& f : fs) pieces += f.pieces().size();
  state.counters["threats"] = static_cast<double>(c.scenario.threats.size());
  state.counters["vehicles"] = static_cast<double>(fs.size());
  state.counters["pieces"] = static_cast<double>(pieces);
  state.counters["cells"] = static_cast<double>(solve_team_tot(fs, TotMethod::Exact).subintervals);
}
BENCHMARK(BM_CoordinationTeamTot)
    ->ArgNames({"threats", "loops"})
    ->ArgsProduct({{100, 500, 2000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cti
