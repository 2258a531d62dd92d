#include "experiments/records/graph_json.hpp"

#include "experiments/records/plan_json.hpp"

namespace cti {

nlohmann::json graph_to_json(const RoadGraph& rg, const Scenario& s) {
  nlohmann::json vertices = nlohmann::json::array();
  for (RoadVertexId v = 0; v < rg.vertex_count(); ++v) vertices.push_back(point_to_json(rg.vertex(v).position));
  nlohmann::json edges = nlohmann::json::array();
  for (const RoadGraphEdge& ge : rg.edges()) {
    const RoadEdge& p = ge.edge;
    edges.push_back({{"u", ge.u},
                     {"v", ge.v},
                     {"length", p.length},
                     {"exposure", p.exposure},
                     {"weight", p.weight},
                     {"direct", p.direct}});
  }
  nlohmann::json vehicles = nlohmann::json::array();
  for (size_t i = 0; i < rg.attachments().size(); ++i) {
    const VehicleAttachment& a = rg.attachments()[i];
    vehicles.push_back({{"id", i < s.vehicles.size() ? s.vehicles[i].id : std::to_string(i)},
                        {"start", a.start},
                        {"target", a.target}});
  }
  return {{"vertices", vertices}, {"edges", edges}, {"vehicles", vehicles}};
}

nlohmann::json path_to_json(const CandidatePath& p) {
  nlohmann::json verts = nlohmann::json::array();
  for (RoadVertexId v : p.vertices) verts.push_back(v);
  return {{"vertices", verts},
          {"waypoints", points_to_json(p.waypoints)},
          {"length", p.length},
          {"exposure", p.exposure},
          {"cost", p.cost}};
}

}  // namespace cti
