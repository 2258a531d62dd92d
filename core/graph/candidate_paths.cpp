#include "core/graph/candidate_paths.hpp"

#include <cmath>
#include <stdexcept>

#include "core/graph/k_best_paths.hpp"

namespace cti {

RoadGraph build_road_graph(const Scenario& s, const std::vector<Threat>& known,
                           const std::vector<Vec2>& starts, const Deadline& deadline) {
  if (starts.size() != s.vehicles.size())
    throw std::invalid_argument("build_road_graph: one start per vehicle is required");
  RoadGraphOptions options;
  options.join_boundary = s.planner.boundary_edges;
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

}  // namespace cti
