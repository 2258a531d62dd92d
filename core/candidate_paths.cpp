#include "core/candidate_paths.hpp"

#include <stdexcept>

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
  const std::vector<GraphPath> paths = k_best_paths(g.graph(), a.start, a.target, k, usable, stats);
  std::vector<CandidatePath> out;
  out.reserve(paths.size());
  const ExposureOptions& opts = g.cost_model().exposure;
  for (const GraphPath& p : paths) {
    CandidatePath c;
    c.vertices = p.vertices;
    for (RoadVertexId v : p.vertices) c.waypoints.push_back(g.graph()[v].position);
    c.length = polyline_length(c.waypoints);
    c.exposure = polyline_exposure(g.threat_field(), c.waypoints, opts);
    c.cost = p.cost;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace cti
