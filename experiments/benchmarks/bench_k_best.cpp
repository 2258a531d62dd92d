// k = 10 best loopless paths (Yen + A* spurs) against one Dijkstra search, on Voronoi road
// graphs of a growing number of threats at constant density, one vehicle flying corner to
// opposite corner.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "core/graph/k_best_paths.hpp"
#include "core/graph/road_graph.hpp"
#include "core/model/random_scenario.hpp"

namespace {

struct KBestCase {
  cti::RoadGraph road;
  cti::VehicleAttachment vehicle;
};

// n threats of the random mission generator in a square of side sqrt(n) / 2 (4 per m^2: the
// paper's 5 m field at n = 100), lethal radius 5 cm; exposure dominates the cost. Built once
// per n.
const KBestCase& voronoi_case(int n) {
  static std::map<int, std::unique_ptr<KBestCase>> cache;
  std::unique_ptr<KBestCase>& slot = cache[n];
  if (!slot) {
    cti::RandomScenarioParams p;
    p.width = p.height = 0.5 * std::sqrt(static_cast<double>(n));
    p.threats = n;
    p.vehicles = 1;
    p.lethal_radius = 0.05;
    const cti::Scenario s = cti::random_scenario(p, 2024u, "k-best");
    const double side = p.width;
    const cti::Rect field = s.field;
    const std::vector<cti::Threat>& threats = s.threats;
    cti::EdgeCostModel cost;
    cost.w_T = 1.0;
    cost.w_L = 0.1;
    cost.distance_floor = 1e-3 * field.diagonal();
    cti::RoadGraph road = cti::RoadGraph::build(field, threats, cost);
    const cti::Vec2 start(0.03 * side, 0.02 * side);
    const cti::Vec2 target(0.96 * side, 0.98 * side);
    const cti::VehicleAttachment vehicle = road.attach(0, start, target, 3);
    slot = std::make_unique<KBestCase>(KBestCase{std::move(road), vehicle});
  }
  return *slot;
}

void set_graph_counters(benchmark::State& state, const cti::RoadGraphBase& g) {
  state.counters["vertices"] = static_cast<double>(boost::num_vertices(g));
  state.counters["edges"] = static_cast<double>(boost::num_edges(g));
}

void BM_KBest10(benchmark::State& state) {
  const KBestCase& c = voronoi_case(static_cast<int>(state.range(0)));
  const cti::RoadGraph& road = c.road;
  const auto usable = [&road](cti::RoadVertexId v) { return road.usable_by(v, 0); };
  cti::KBestStats stats;
  size_t found = 0;
  for (auto _ : state) {
    const auto paths =
        cti::k_best_paths(boost_graph(road), c.vehicle.start, c.vehicle.target, 10, usable, &stats);
    found = paths.size();
    benchmark::DoNotOptimize(paths.data());
  }
  set_graph_counters(state, boost_graph(road));
  state.counters["paths"] = static_cast<double>(found);
  state.counters["spurs"] = static_cast<double>(stats.spur_searches);
  state.counters["expanded"] = static_cast<double>(stats.vertices_expanded);
}
BENCHMARK(BM_KBest10)->Arg(100)->Arg(2000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_Dijkstra(benchmark::State& state) {
  const KBestCase& c = voronoi_case(static_cast<int>(state.range(0)));
  const cti::RoadGraph& road = c.road;
  const auto usable = [&road](cti::RoadVertexId v) { return road.usable_by(v, 0); };
  size_t hops = 0;
  for (auto _ : state) {
    const cti::GraphPath path =
        cti::shortest_path(boost_graph(road), c.vehicle.start, c.vehicle.target, usable);
    hops = path.vertices.size();
    benchmark::DoNotOptimize(path.cost);
  }
  set_graph_counters(state, boost_graph(road));
  state.counters["path_vertices"] = static_cast<double>(hops);
}
BENCHMARK(BM_Dijkstra)->Arg(100)->Arg(2000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace
