#include "experiments/records/json_output.hpp"

#include <cmath>
#include <variant>

namespace cti {

nlohmann::json to_json(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }

nlohmann::json points_to_json(const std::vector<Vec2>& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec2& p : pts) a.push_back(to_json(p));
  return a;
}

nlohmann::json graph_to_json(const RoadGraph& rg, const Scenario& s) {
  nlohmann::json vertices = nlohmann::json::array();
  for (RoadVertexId v = 0; v < rg.vertex_count(); ++v) vertices.push_back(to_json(rg.vertex(v).position));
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

nlohmann::json trajectory_to_json(const Trajectory& t) {
  nlohmann::json segs = nlohmann::json::array();
  for (const PathSegment& seg : t.segments()) {
    if (const auto* l = std::get_if<LineSegment>(&seg)) {
      segs.push_back({{"type", "line"}, {"from", to_json(l->p0)}, {"to", to_json(l->p1)},
                      {"length", segment_length(seg)}});
    } else if (const auto* a = std::get_if<ArcSegment>(&seg)) {
      segs.push_back({{"type", "arc"}, {"centre", to_json(a->centre)}, {"radius", a->radius},
                      {"start_angle", a->start_angle}, {"sweep", a->sweep},
                      {"length", segment_length(seg)}});
    }
  }
  return {{"length", t.length()}, {"speed", t.speed()}, {"start_time", t.start_time()}, {"segments", segs}};
}

nlohmann::json solver_report_to_json(const SolverReport& r) {
  return {{"solver", r.solver},         {"status", to_string(r.status)},
          {"message", r.message},       {"iterations", r.iterations},
          {"objective", r.objective},   {"constraint_violation", r.constraint_violation},
          {"time_ms", r.time_ms}};
}

nlohmann::json plan_to_json(const TeamPlan& plan) {
  nlohmann::json feasible = nlohmann::json::array();
  for (const Interval& i : plan.feasible_tot)
    feasible.push_back({i.lo, std::isfinite(i.hi) ? nlohmann::json(i.hi) : nlohmann::json(nullptr)});
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehiclePlan& v : plan.vehicles) {
    const TrajectoryBuildReport& tr = v.trajectory_report;
    vehicles.push_back({{"id", v.id},
                        {"chosen_candidate", v.candidate},
                        {"extended", v.extended},
                        {"speed", v.speed},
                        {"tot", v.tot},
                        {"cost", v.cost},
                        {"length", v.length},
                        {"exposure", v.exposure},
                        {"waypoints", points_to_json(v.waypoints)},
                        {"trajectory", trajectory_to_json(v.trajectory)},
                        {"trajectory_report",
                         {{"length_matched", tr.length_matched},
                          {"polyline_length", tr.polyline_length},
                          {"start_turn_extra", tr.start_turn_extra},
                          {"crowded_corners", tr.crowded_corners},
                          {"used_joint_fit", tr.used_joint_fit},
                          {"message", tr.message}}}});
  }
  nlohmann::json reports = nlohmann::json::array();
  for (const SolverReport& r : plan.solver_reports) reports.push_back(solver_report_to_json(r));
  return {{"formulation", plan.formulation},
          {"tot", plan.tot},
          {"team_cost", plan.team_cost},
          {"feasible_tot", feasible},
          {"vehicles", vehicles},
          {"timing_ms",
           {{"graph", plan.timing.graph_ms},
            {"paths", plan.timing.paths_ms},
            {"coordination", plan.timing.coordination_ms},
            {"trajectory", plan.timing.trajectory_ms},
            {"total", plan.timing.total_ms}}},
          {"communication_bytes", plan.communication_bytes},
          {"solver_calls", plan.solver_calls},
          {"solver_reports", reports},
          {"notes", plan.notes}};
}

}  // namespace cti
