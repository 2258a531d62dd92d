#pragma once
// The Boost.Graph adjacency list behind RoadGraph, for the graph stage's own algorithms
// (k best paths) and for white-box tests. Not installed: Boost.Graph stays out of the
// public headers.
#include <boost/graph/adjacency_list.hpp>

#include "core/graph/road_graph.hpp"

namespace cti {

using RoadGraphBase = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                            RoadVertex, RoadEdge>;
using RoadEdgeId = RoadGraphBase::edge_descriptor;
static_assert(std::is_same_v<RoadGraphBase::vertex_descriptor, RoadVertexId>,
              "RoadVertexId must be the adjacency list's vertex index");

struct RoadGraphStorage {
  RoadGraphBase g;
};

const RoadGraphStorage& storage_of(const RoadGraph& g);
inline const RoadGraphBase& boost_graph(const RoadGraph& g) { return storage_of(g).g; }

}  // namespace cti
