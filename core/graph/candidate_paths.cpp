#include "core/graph/candidate_paths.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <stdexcept>

#include "core/graph/k_best_paths.hpp"

namespace cti {

RoadGraph build_road_graph(const Scenario& s, const std::vector<Threat>& known,
                           const std::vector<Vec2>& starts, const Deadline& deadline) {
  if (starts.size() != s.vehicles.size())
    throw std::invalid_argument("build_road_graph: one start per vehicle is required");
  RoadGraphOptions options;
  options.join_boundary = s.planner.boundary_edges;
  options.repair_edges = s.planner.repair_edges;
  options.deadline = &deadline;
  RoadGraph g = RoadGraph::build(s.field, known, EdgeCostModel::from(s), options);
  deadline.check("road graph");
  for (size_t i = 0; i < s.vehicles.size(); ++i)
    g.attach(static_cast<int>(i), starts[i], s.vehicles[i].target, s.planner.m);
  return g;
}

std::vector<CandidatePath> candidate_paths(const RoadGraph& g, int vehicle, int k,
                                           KBestStats* stats, const std::function<void()>& interrupt) {
  if (vehicle < 0 || static_cast<size_t>(vehicle) >= g.attachments().size())
    throw std::invalid_argument("candidate_paths: vehicle is not attached to the road graph");
  const VehicleAttachment& a = g.attachments()[vehicle];
  const auto usable = [&g, vehicle](RoadVertexId v) { return g.usable_by(v, vehicle); };
  const std::vector<GraphPath> paths = k_best_paths(boost_graph(g), a.start, a.target, k, usable, stats, interrupt);
  // A path that crosses a lethal radius (only the direct fallback edge or a forced attachment
  // can) is a hit, however small the sampled exposure says it is: keep such paths only when
  // nothing else exists.
  // The edge a path takes between two vertices: the cheapest of any parallel ones, as the
  // search did. Its exposure and clearance are already on the graph.
  const RoadGraphBase& gb = boost_graph(g);
  auto edge_between = [&gb](RoadVertexId u, RoadVertexId v) {
    const RoadEdge* best = nullptr;
    for (auto e : boost::make_iterator_range(boost::out_edges(u, gb)))
      if (boost::target(e, gb) == v && (best == nullptr || gb[e].weight < best->weight)) best = &gb[e];
    return best;
  };
  auto crosses_lethal = [&](const GraphPath& p) {
    for (size_t i = 1; i < p.vertices.size(); ++i) {
      const RoadEdge* e = edge_between(p.vertices[i - 1], p.vertices[i]);
      if (e != nullptr && e->clearance < 0.0) return true;
    }
    return false;
  };
  std::vector<const GraphPath*> kept;
  for (const GraphPath& p : paths)
    if (!crosses_lethal(p)) kept.push_back(&p);
  if (kept.empty())
    for (const GraphPath& p : paths) kept.push_back(&p);
  std::vector<CandidatePath> out;
  out.reserve(kept.size());
  for (const GraphPath* pp : kept) {
    const GraphPath& p = *pp;
    CandidatePath c;
    c.vertices = p.vertices;
    for (RoadVertexId v : p.vertices) c.waypoints.push_back(g.vertex(v).position);
    c.length = polyline_length(c.waypoints);
    for (size_t i = 1; i < p.vertices.size(); ++i) {
      const RoadEdge* e = edge_between(p.vertices[i - 1], p.vertices[i]);
      if (e == nullptr) throw std::logic_error("candidate_paths: a path uses an edge the graph does not have");
      c.exposure += e->exposure;
    }
    c.cost = p.cost;
    out.push_back(std::move(c));
  }
  return out;
}

double shared_length_share(const CandidatePath& a, const CandidatePath& b) {
  if (a.vertices.size() < 2 || !(a.length > 0.0)) return 0.0;
  std::set<std::pair<RoadVertexId, RoadVertexId>> edges;
  for (size_t i = 1; i < b.vertices.size(); ++i)
    edges.insert(std::minmax(b.vertices[i - 1], b.vertices[i]));
  double shared = 0.0;
  for (size_t i = 1; i < a.vertices.size(); ++i)
    if (edges.count(std::minmax(a.vertices[i - 1], a.vertices[i])) != 0)
      shared += (a.waypoints[i] - a.waypoints[i - 1]).norm();
  return shared / a.length;
}

namespace {

// From the 4k best paths, in order, those sharing at most max_overlap of their length with
// every path of `have` and every path taken before them, up to k.
std::vector<CandidatePath> distinct_paths(const RoadGraph& g, int vehicle, int k, double max_overlap,
                                          const std::vector<CandidatePath>& have, KBestStats* stats,
                                          const std::function<void()>& interrupt) {
  constexpr int kPoolFactor = 4;
  const std::vector<CandidatePath> pool = candidate_paths(g, vehicle, kPoolFactor * k, stats, interrupt);
  std::vector<CandidatePath> out;
  const auto distinct_from = [&](const CandidatePath& c, const std::vector<CandidatePath>& list) {
    for (const CandidatePath& taken : list)
      if (shared_length_share(c, taken) > max_overlap) return false;
    return true;
  };
  for (const CandidatePath& c : pool) {
    if (out.size() >= static_cast<size_t>(k)) break;
    if (distinct_from(c, have) && distinct_from(c, out)) out.push_back(c);
  }
  return out;
}

}  // namespace

std::vector<CandidatePath> diverse_candidate_paths(const RoadGraph& g, int vehicle, int k, double max_overlap,
                                                   KBestStats* stats, const std::function<void()>& interrupt) {
  if (!(max_overlap < 1.0) || k <= 0) return candidate_paths(g, vehicle, k, stats, interrupt);
  return distinct_paths(g, vehicle, k, max_overlap, {}, stats, interrupt);
}

std::vector<CandidatePath> alternative_candidate_paths(const RoadGraph& g, int vehicle, int k, double max_overlap,
                                                       const std::vector<CandidatePath>& have,
                                                       const std::function<void()>& interrupt) {
  if (!(max_overlap < 1.0) || k <= 0) return {};
  return distinct_paths(g, vehicle, k, max_overlap, have, nullptr, interrupt);
}

}  // namespace cti
