#include "experiments/records/plan_json.hpp"

#include <stdexcept>
#include <variant>

#include "experiments/records/json_document.hpp"

namespace cti {

nlohmann::json point_to_json(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }

Vec2 point_from_json(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 2) throw std::invalid_argument("expected a point [x, y], got " + j.dump());
  return Vec2(number_from_json(j[0]), number_from_json(j[1]));
}

nlohmann::json points_to_json(const std::vector<Vec2>& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec2& p : pts) a.push_back(point_to_json(p));
  return a;
}

std::vector<Vec2> points_from_json(const nlohmann::json& j) {
  std::vector<Vec2> out;
  for (const nlohmann::json& p : j) out.push_back(point_from_json(p));
  return out;
}

void to_json(nlohmann::json& j, const Interval& i) {
  j = nlohmann::json::array({number_to_json(i.lo), number_to_json(i.hi)});
}

void from_json(const nlohmann::json& j, Interval& i) {
  if (!j.is_array() || j.size() != 2) throw std::invalid_argument("expected an interval [lo, hi], got " + j.dump());
  i.lo = number_from_json(j[0]);
  i.hi = number_from_json(j[1]);
}

namespace {

SolverStatus solver_status_from_string(const std::string& s) {
  for (SolverStatus st : {SolverStatus::Converged, SolverStatus::MaxIterations, SolverStatus::Infeasible,
                          SolverStatus::NumericalFailure, SolverStatus::InvalidInput, SolverStatus::Failed})
    if (s == to_string(st)) return st;
  throw std::invalid_argument("unknown solver status '" + s + "'");
}

// Properties as a JSON object, each value as JSON has it: a Count an integer, a Real a number
// (null for NaN, "inf"/"-inf"), a Flag a bool, a Text a string; read back by the same rule.
nlohmann::json properties_to_json(const PlanProperties& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, v] : p.items()) {
    if (const long long* c = std::get_if<long long>(&v)) j[name] = *c;
    else if (const double* x = std::get_if<double>(&v)) j[name] = number_to_json(*x);
    else if (const bool* b = std::get_if<bool>(&v)) j[name] = *b;
    else j[name] = std::get<std::string>(v);
  }
  return j;
}

PlanProperties properties_from_json(const nlohmann::json& j) {
  PlanProperties p;
  for (const auto& [name, v] : j.items()) {
    if (v.is_boolean()) p.set(name, v.get<bool>());
    else if (v.is_number_integer()) p.set(name, v.get<long long>());
    else if (v.is_string() && v != "inf" && v != "-inf") p.set(name, v.get<std::string>());
    else p.set(name, number_from_json(v));
  }
  return p;
}

}  // namespace

void to_json(nlohmann::json& j, const SolverReport& r) {
  j = {{"solver", r.solver},
       {"status", to_string(r.status)},
       {"message", r.message},
       {"iterations", r.iterations},
       {"objective", number_to_json(r.objective)},
       {"constraint_violation", number_to_json(r.constraint_violation)},
       {"time_ms", r.time_ms}};
}

void from_json(const nlohmann::json& j, SolverReport& r) {
  r.solver = j.at("solver").get<std::string>();
  r.status = solver_status_from_string(j.at("status").get<std::string>());
  r.message = j.at("message").get<std::string>();
  r.iterations = j.at("iterations").get<int>();
  r.objective = number_from_json(j.at("objective"));
  r.constraint_violation = number_from_json(j.at("constraint_violation"));
  r.time_ms = number_from_json(j.at("time_ms"));
}

void to_json(nlohmann::json& j, const Trajectory& t) {
  nlohmann::json segs = nlohmann::json::array();
  for (const PathSegment& seg : t.segments()) {
    if (const auto* l = std::get_if<LineSegment>(&seg)) {
      segs.push_back({{"type", "line"}, {"from", point_to_json(l->p0)}, {"to", point_to_json(l->p1)},
                      {"length", segment_length(seg)}});
    } else if (const auto* a = std::get_if<ArcSegment>(&seg)) {
      segs.push_back({{"type", "arc"}, {"centre", point_to_json(a->centre)}, {"radius", a->radius},
                      {"start_angle", a->start_angle}, {"sweep", a->sweep}, {"length", segment_length(seg)}});
    }
  }
  j = {{"length", t.length()}, {"speed", t.speed()}, {"start_time", t.start_time()}, {"segments", segs}};
}

void from_json(const nlohmann::json& j, Trajectory& t) {
  std::vector<PathSegment> segs;
  for (const nlohmann::json& s : j.at("segments")) {
    const std::string type = s.at("type").get<std::string>();
    if (type == "line") {
      segs.push_back(LineSegment{point_from_json(s.at("from")), point_from_json(s.at("to"))});
    } else if (type == "arc") {
      ArcSegment a;
      a.centre = point_from_json(s.at("centre"));
      a.radius = number_from_json(s.at("radius"));
      a.start_angle = number_from_json(s.at("start_angle"));
      a.sweep = number_from_json(s.at("sweep"));
      segs.push_back(a);
    } else {
      throw std::invalid_argument("unknown trajectory segment type '" + type + "'");
    }
  }
  // An empty trajectory is the default one (it has no speed of its own).
  t = segs.empty() ? Trajectory()
                   : Trajectory(std::move(segs), number_from_json(j.at("speed")), number_from_json(j.at("start_time")));
}

void to_json(nlohmann::json& j, const VehiclePlan& v) {
  const FlownPathReport& tr = v.trajectory_report;
  j = {{"vehicle", v.vehicle},
       {"id", v.id},
       {"chosen_candidate", v.candidate},
       {"extended", v.extended},
       {"loops", v.loops},
       {"detour_m", v.detour},
       {"speed", v.speed},
       {"tot", v.tot},
       {"cost", v.cost},
       {"length", v.length},
       {"exposure", v.exposure},
       {"clearance", v.clearance},
       {"nearest_threat", v.nearest_threat},
       {"lethal_crossing", v.lethal_crossing},
       {"waypoints", points_to_json(v.waypoints)},
       {"trajectory", v.trajectory},
       {"trajectory_report",
        {{"length_matched", tr.length_matched},
         {"polyline_length", tr.polyline_length},
         {"start_turn_extra", tr.start_turn_extra},
         {"crowded_corners", tr.crowded_corners},
         {"used_joint_fit", tr.used_joint_fit},
         {"message", tr.message}}}};
  if (!v.adopted) j["adopted"] = false;
  if (!v.properties.empty()) j["properties"] = properties_to_json(v.properties);
}

void from_json(const nlohmann::json& j, VehiclePlan& v) {
  v.vehicle = j.value("vehicle", -1);  // not in files of schema 0
  v.id = j.at("id").get<std::string>();
  v.candidate = j.at("chosen_candidate").get<int>();
  v.extended = j.at("extended").get<bool>();
  v.speed = number_from_json(j.at("speed"));
  v.tot = number_from_json(j.at("tot"));
  v.cost = number_from_json(j.at("cost"));
  v.length = number_from_json(j.at("length"));
  v.exposure = number_from_json(j.at("exposure"));
  v.loops = j.value("loops", 0);  // the next four are not in files written before flown paths
  v.detour = j.contains("detour_m") ? number_from_json(j.at("detour_m")) : 0.0;
  v.clearance = j.contains("clearance") ? number_from_json(j.at("clearance")) : 0.0;
  v.nearest_threat = j.value("nearest_threat", std::string());
  v.lethal_crossing = j.value("lethal_crossing", false);
  v.waypoints = points_from_json(j.at("waypoints"));
  v.trajectory = j.at("trajectory").get<Trajectory>();
  const nlohmann::json& tr = j.at("trajectory_report");
  v.trajectory_report = FlownPathReport{};
  v.trajectory_report.length_matched = tr.at("length_matched").get<bool>();
  v.trajectory_report.polyline_length = number_from_json(tr.at("polyline_length"));
  v.trajectory_report.start_turn_extra = number_from_json(tr.at("start_turn_extra"));
  v.trajectory_report.crowded_corners = tr.at("crowded_corners").get<int>();
  v.trajectory_report.used_joint_fit = tr.at("used_joint_fit").get<bool>();
  v.trajectory_report.message = tr.at("message").get<std::string>();
  v.adopted = j.value("adopted", true);
  if (j.contains("properties")) v.properties = properties_from_json(j.at("properties"));
}

void to_json(nlohmann::json& j, const TeamPlan& plan) {
  j = {{"formulation", plan.formulation},
       {"tot", plan.tot},
       {"team_cost", plan.team_cost},
       {"feasible_tot", plan.feasible_tot},
       {"lethal_crossing", plan.lethal_crossing},
       {"vehicles", plan.vehicles},
       {"timing_ms",
        {{"graph", plan.timing.graph_ms},
         {"paths", plan.timing.paths_ms},
         {"coordination", plan.timing.coordination_ms},
         {"trajectory", plan.timing.trajectory_ms},
         {"check", plan.timing.check_ms},
         {"search", number_to_json(plan.timing.search_ms)},
         {"total", plan.timing.total_ms}}},
       {"communication_bytes", plan.communication_bytes},
       {"solver_calls", plan.solver_calls},
       {"solver_reports", plan.solver_reports},
       {"notes", plan.notes}};
  if (plan.agreement_s != 0.0) j["agreement_s"] = plan.agreement_s;
  if (!plan.properties.empty()) j["properties"] = properties_to_json(plan.properties);
}

void from_json(const nlohmann::json& j, TeamPlan& plan) {
  plan = TeamPlan{};
  plan.formulation = j.at("formulation").get<std::string>();
  plan.tot = number_from_json(j.at("tot"));
  plan.team_cost = number_from_json(j.at("team_cost"));
  plan.feasible_tot = j.at("feasible_tot").get<std::vector<Interval>>();
  plan.lethal_crossing = j.value("lethal_crossing", false);
  plan.vehicles = j.at("vehicles").get<std::vector<VehiclePlan>>();
  const nlohmann::json& t = j.at("timing_ms");
  plan.timing.graph_ms = number_from_json(t.at("graph"));
  plan.timing.paths_ms = number_from_json(t.at("paths"));
  plan.timing.coordination_ms = number_from_json(t.at("coordination"));
  plan.timing.trajectory_ms = number_from_json(t.at("trajectory"));
  plan.timing.total_ms = number_from_json(t.at("total"));
  // Plans written before these fields have neither.
  if (t.contains("search")) plan.timing.search_ms = number_from_json(t.at("search"));
  if (t.contains("check")) plan.timing.check_ms = number_from_json(t.at("check"));
  plan.communication_bytes = j.at("communication_bytes").get<size_t>();
  plan.solver_calls = j.at("solver_calls").get<int>();
  plan.solver_reports = j.at("solver_reports").get<std::vector<SolverReport>>();
  plan.notes = j.at("notes").get<std::string>();
  plan.agreement_s = j.contains("agreement_s") ? number_from_json(j.at("agreement_s")) : 0.0;
  if (j.contains("properties")) plan.properties = properties_from_json(j.at("properties"));
}

nlohmann::json plan_document(const TeamPlan& plan, const Scenario& scenario) {
  nlohmann::json doc = plan;
  doc["exposure_tail_tolerance"] = scenario.planner.exposure.tail_tol;
  return doc;
}

}  // namespace cti
