#pragma once
// A path through the road graph as the k-best search returns it.
#include <cstddef>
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

}  // namespace cti
