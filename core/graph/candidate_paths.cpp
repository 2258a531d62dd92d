#include "core/graph/candidate_paths.hpp"

#include <cmath>
#include <stdexcept>

#include "core/graph/k_best_paths.hpp"

namespace cti {

RoadGraph build_road_graph(const Scenario& s, const std::vector<Threat>& known,
                           const std::vector<Vec2>& starts) {
  if (starts.size() != s.vehicles.size())
    throw std::invalid_argument("build_road_graph: one start per vehicle is required");
  RoadGraph g = RoadGraph::build(s.field, known, EdgeCostModel::from(s), RoadGraphOptions{s.planner.boundary_edges});
  for (size_t i = 0; i < s.vehicles.size(); ++i)
    g.attach(static_cast<int>(i), starts[i], s.vehicles[i].target, s.planner.m);
  return g;
}

std::vector<CandidatePath> candidate_paths(const RoadGraph& g, int vehicle, int k,
                                           KBestStats* stats) {
  if (vehicle < 0 || static_cast<size_t>(vehicle) >= g.attachments().size())
    throw std::invalid_argument("candidate_paths: vehicle is not attached to the road graph");
  const VehicleAttachment& a = g.attachments()[vehicle];
  const auto usable = [&g, vehicle](RoadVertexId v) { return g.usable_by(v, vehicle); };
  const std::vector<GraphPath> paths = k_best_paths(boost_graph(g), a.start, a.target, k, usable, stats);
  // A path that crosses a lethal radius (only the direct fallback edge or a forced attachment
  // can) is a hit, however small the sampled exposure says it is: keep such paths only when
  // nothing else exists.
  const RoadGraphBase& gb = boost_graph(g);
  auto crosses_lethal = [&gb](const GraphPath& p) {
    for (size_t i = 1; i < p.vertices.size(); ++i) {
      double best_w = INFINITY, clearance = INFINITY;
      for (auto e : boost::make_iterator_range(boost::out_edges(p.vertices[i - 1], gb)))
        if (boost::target(e, gb) == p.vertices[i] && gb[e].weight < best_w)
          best_w = gb[e].weight, clearance = gb[e].clearance;
      if (clearance < 0.0) return true;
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
  const ExposureOptions& opts = g.cost_model().exposure;
  for (const GraphPath* pp : kept) {
    const GraphPath& p = *pp;
    CandidatePath c;
    c.vertices = p.vertices;
    for (RoadVertexId v : p.vertices) c.waypoints.push_back(g.vertex(v).position);
    c.length = polyline_length(c.waypoints);
    c.exposure = polyline_exposure(g.threat_field(), c.waypoints, opts);
    c.cost = p.cost;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace cti
