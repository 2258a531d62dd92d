#pragma once
// Candidate paths for one vehicle: the k best road-graph paths from its start to its target,
// with the geometry and cost terms the coordination step needs.
#include <functional>
#include <vector>

#include "core/graph/graph_path.hpp"
#include "core/graph/road_graph.hpp"
#include "core/model/deadline.hpp"
#include "core/model/scenario.hpp"

namespace cti {

struct CandidatePath {
  std::vector<RoadVertexId> vertices;
  std::vector<Vec2> waypoints;  // start first, target last
  double length = 0.0;          // polyline length
  double exposure = 0.0;        // spatial exposure E(P)
  double cost = 0.0;            // sum of edge weights (cost flown at v_ref)
  // Found by the curvature-bounded search of the plane (no road-graph vertices): flown as
  // found, not rebuilt from its waypoints.
  bool from_search = false;
};

// The road graph of a scenario for the given threats, with every vehicle attached from
// `starts[i]` (its current position) to its target. Past `deadline` it throws
// TimeBudgetExceeded (stage "road graph").
RoadGraph build_road_graph(const Scenario& s, const std::vector<Threat>& known,
                           const std::vector<Vec2>& starts, const Deadline& deadline = {});

// The k best candidate paths of vehicle `vehicle` (index into the attachments), best first.
// `interrupt` is polled during the search (see k_best_paths).
std::vector<CandidatePath> candidate_paths(const RoadGraph& g, int vehicle, int k,
                                           KBestStats* stats = nullptr,
                                           const std::function<void()>& interrupt = {});

// The same with a diversity rule: among the 4k best paths, in order, each is taken when it
// shares at most `max_overlap` of its length (edges in common, either direction) with every
// path taken before it, until k are taken; max_overlap = 1 gives the k best. Lists are nested
// in k: the list for a smaller k is a prefix of this one. Fewer than k when fewer such paths
// are among the 4k best.
std::vector<CandidatePath> diverse_candidate_paths(const RoadGraph& g, int vehicle, int k, double max_overlap,
                                                   KBestStats* stats = nullptr,
                                                   const std::function<void()>& interrupt = {});

// Up to k paths that are alternatives to `have`: the same rule, each path also sharing at most
// `max_overlap` of its length with every path of `have` (max_overlap < 1).
std::vector<CandidatePath> alternative_candidate_paths(const RoadGraph& g, int vehicle, int k, double max_overlap,
                                                       const std::vector<CandidatePath>& have,
                                                       const std::function<void()>& interrupt = {});

// The share of a's polyline length on edges (vertex pairs, either direction) that b also uses.
double shared_length_share(const CandidatePath& a, const CandidatePath& b);

}  // namespace cti
