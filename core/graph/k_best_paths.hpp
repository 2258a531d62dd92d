#pragma once
// k best loopless paths (Yen's algorithm) on the road graph, ranked by edge weight. Every
// spur search is an A* search guided by the exact distance-to-target from one reverse
// shortest-path tree: removing edges and vertices only lengthens distances, so the
// heuristic stays admissible and consistent for every spur. Works on the Boost.Graph
// storage, so it is not installed; candidate_paths.hpp is the public entry.
#include <functional>
#include <vector>

#include "core/graph/graph_path.hpp"
#include "core/graph/road_graph_boost.hpp"

namespace cti {

// Returns up to k loopless paths from source to target in non-decreasing cost, ties broken
// by the lexicographic order of their vertex sequences (deterministic). Fewer are returned
// when fewer exist. `usable(v)` excludes vertices from the search (null: all usable).
// `interrupt` is called before every spur search; an exception it throws ends the search.
std::vector<GraphPath> k_best_paths(const RoadGraphBase& g, RoadVertexId source,
                                    RoadVertexId target, int k,
                                    const std::function<bool(RoadVertexId)>& usable = {},
                                    KBestStats* stats = nullptr,
                                    const std::function<void()>& interrupt = {});

// One Dijkstra search from source to target (for comparison and benchmarks); empty if
// unreachable.
GraphPath shortest_path(const RoadGraphBase& g, RoadVertexId source, RoadVertexId target,
                        const std::function<bool(RoadVertexId)>& usable = {});

}  // namespace cti
