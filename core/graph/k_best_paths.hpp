#pragma once
// k best loopless paths (Yen's algorithm) on the road graph, ranked by edge weight. Every
// spur search is an A* search guided by the exact distance-to-target from one reverse
// shortest-path tree: removing edges and vertices only lengthens distances, so the
// heuristic stays admissible and consistent for every spur.
#include <functional>
#include <vector>

#include "core/graph/road_graph.hpp"

namespace cti {

struct GraphPath {
  std::vector<RoadVertexId> vertices;  // source first, target last
  double cost = 0.0;                   // sum of edge weights
};

struct KBestStats {
  size_t spur_searches = 0;
  size_t vertices_expanded = 0;
};

// Returns up to k loopless paths from source to target in non-decreasing cost, ties broken
// by the lexicographic order of their vertex sequences (deterministic). Fewer are returned
// when fewer exist. `usable(v)` excludes vertices from the search (null: all usable).
std::vector<GraphPath> k_best_paths(const RoadGraphBase& g, RoadVertexId source,
                                    RoadVertexId target, int k,
                                    const std::function<bool(RoadVertexId)>& usable = {},
                                    KBestStats* stats = nullptr);

// One Dijkstra search from source to target (for comparison and benchmarks); empty if
// unreachable.
GraphPath shortest_path(const RoadGraphBase& g, RoadVertexId source, RoadVertexId target,
                        const std::function<bool(RoadVertexId)>& usable = {});

}  // namespace cti
