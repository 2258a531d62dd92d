// Road graph construction (triangulation, clipping, clearance and exposure of every edge)
// against the number of threats, at constant threat density.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/graph/road_graph.hpp"
#include "core/model/random_scenario.hpp"

namespace {

// n threats of the random mission generator in a square of side 10 sqrt(n): one threat per
// 100 m^2 of the field (spread over its middle band, see random_scenario.hpp).
std::vector<cti::Threat> uniform_threats(int n, cti::Rect* field) {
  cti::RandomScenarioParams p;
  p.width = p.height = 10.0 * std::sqrt(static_cast<double>(n));
  p.threats = n;
  p.vehicles = 1;
  p.lethal_radius = 1.0;
  const cti::Scenario s = cti::random_scenario(p, 12345u, "road-graph");
  *field = s.field;
  return s.threats;
}

void BM_RoadGraphBuild(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  cti::Rect field;
  const std::vector<cti::Threat> threats = uniform_threats(n, &field);
  cti::EdgeCostModel cost;
  cost.distance_floor = 1e-3 * field.diagonal();
  size_t vertices = 0, edges = 0;
  for (auto _ : state) {
    const cti::RoadGraph rg = cti::RoadGraph::build(field, threats, cost);
    vertices = rg.vertex_count();
    edges = rg.edge_count();
    benchmark::DoNotOptimize(vertices);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["edges"] = static_cast<double>(edges);
  state.SetComplexityN(n);
}
BENCHMARK(BM_RoadGraphBuild)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

// Attaching one vehicle to a built graph (the graph copy is excluded from the timing).
void BM_RoadGraphAttach(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  cti::Rect field;
  const std::vector<cti::Threat> threats = uniform_threats(n, &field);
  cti::EdgeCostModel cost;
  cost.distance_floor = 1e-3 * field.diagonal();
  const cti::RoadGraph base = cti::RoadGraph::build(field, threats, cost);
  const cti::Vec2 start(0.02 * field.width(), 0.03 * field.height());
  const cti::Vec2 target(0.97 * field.width(), 0.95 * field.height());
  for (auto _ : state) {
    state.PauseTiming();
    cti::RoadGraph rg = base;
    state.ResumeTiming();
    benchmark::DoNotOptimize(rg.attach(0, start, target, 3));
  }
  state.SetComplexityN(n);
}
BENCHMARK(BM_RoadGraphAttach)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity();

}  // namespace
