#include "experiments/records/simulation_json.hpp"

#include "core/model/scenario_io.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/plan_json.hpp"

namespace cti {

void to_json(nlohmann::json& j, const SimulationResult& r) {
  const Scenario& s = r.scenario;
  nlohmann::json vehicles = nlohmann::json::array();
  for (size_t i = 0; i < r.vehicles.size(); ++i) {
    const VehicleMetrics& m = r.vehicles[i];
    nlohmann::json v = {{"id", m.id},
                        {"arrival_time", m.arrival_time ? nlohmann::json(*m.arrival_time) : nlohmann::json(nullptr)},
                        {"miss_distance", m.arrival_time ? nlohmann::json(m.miss_distance) : nlohmann::json(nullptr)},
                        {"exposure", m.exposure},
                        {"min_threat_distance", number_to_json(m.min_threat_distance)},
                        {"closest_threat", m.closest_threat},
                        {"hits", m.hits},
                        {"hit_threats", m.hit_threats},
                        {"planned_tot", m.planned_tot},
                        {"tot_error", number_to_json(m.tot_error)},
                        {"flown_length", m.flown_length}};
    // The vehicle as simulated (speed-scaled), for maps drawn from this file alone.
    if (i < s.vehicles.size()) {
      const VehicleSpec& spec = s.vehicles[i];
      v["start"] = point_to_json(spec.start);
      v["start_heading"] = spec.start_heading;
      v["target"] = point_to_json(spec.target);
      v["capture_radius"] = s.capture_radius_of(spec);
      v["sensor_range"] = spec.sensor_range;
      v["v_min"] = spec.v_min;
      v["v_max"] = spec.v_max;
      v["psi_dot_max"] = spec.psi_dot_max;
    }
    vehicles.push_back(std::move(v));
  }
  nlohmann::json threats = nlohmann::json::array();
  for (const Threat& t : s.threats) {
    nlohmann::json th = {{"id", t.id},
                         {"position", point_to_json(t.position)},
                         {"strength", t.strength},
                         {"lethal_radius", t.lethal_radius},
                         {"detection", to_string(t.detection)}};
    if (t.detection == Detection::Scheduled) th["detect_time"] = t.detect_time;
    threats.push_back(std::move(th));
  }
  nlohmann::json detections = nlohmann::json::array();
  for (const DetectionEvent& d : r.detections)
    detections.push_back({{"time", d.time},
                          {"threat", s.threats[d.threat].id},
                          {"by", d.vehicle < 0 ? std::string("schedule") : s.vehicles[d.vehicle].id},
                          {"range", d.range}});
  nlohmann::json replans = nlohmann::json::array();
  for (const ReplanEvent& e : r.replans) {
    nlohmann::json threats = nlohmann::json::array();
    for (int j : e.threats) threats.push_back(s.threats[j].id);
    replans.push_back({{"requested_time", e.requested_time},
                       {"threats", threats},
                       {"known_threats", e.known_threats},
                       {"planner_ms", e.planner_ms},
                       {"latency_s", e.latency_s},
                       {"agreement_s", e.agreement_s},
                       {"kept_previous", e.kept_previous},
                       {"applied_time", number_to_json(e.applied_time)},
                       {"status", to_string(e.status)},
                       {"message", e.message},
                       {"planned_tot", number_to_json(e.planned_tot)},
                       {"plan", e.plan >= 0 ? nlohmann::json(e.plan) : nlohmann::json(nullptr)}});
  }
  nlohmann::json plans = nlohmann::json::array();
  for (const PlanInForce& p : r.plans) {
    nlohmann::json vs = nlohmann::json::array();
    for (const VehiclePlan& v : p.plan.vehicles)
      vs.push_back({{"id", v.id},
                    {"speed", v.speed},
                    {"tot", v.tot},
                    {"length", v.length},
                    {"extended", v.extended},
                    {"waypoints", points_to_json(v.waypoints)},
                    {"trajectory", v.trajectory}});
    plans.push_back({{"requested_time", p.requested_time},
                     {"applied_time", p.applied_time},
                     {"tot", p.plan.tot},
                     {"team_cost", p.plan.team_cost},
                     {"communication_bytes", p.plan.communication_bytes},
                     {"vehicles", vs}});
  }
  j = {{"scenario", s.name},
       {"field", {{"x_min", s.field.x_min}, {"y_min", s.field.y_min}, {"x_max", s.field.x_max}, {"y_max", s.field.y_max}}},
       {"threats", threats},
       {"formulation", r.formulation},
       {"latency", {{"model", to_string(r.options.latency)},
                    {"latency_s", r.options.latency_s},
                    {"factor", r.options.latency_factor}}},
       {"speed_scale", r.options.speed_scale},
       {"seed", r.options.seed},
       {"position_noise_std", r.options.position_noise_std},
       {"control_rate_hz", r.options.control_rate_hz},
       {"time_limit", r.time_limit},
       {"termination", to_string(r.termination)},
       {"end_time", r.end_time},
       {"planned_tot", r.planned_tot},
       {"final_planned_tot", r.final_planned_tot},
       {"tot_spread_s", number_to_json(r.tot_spread)},
       {"all_arrived", r.all_arrived()},
       {"replans", r.replans.size()},
       {"replan_failures", r.replan_failures},
       {"planner_ms_initial", r.initial_planner_ms},
       {"planner_ms_mean", r.planner_ms_mean},
       {"planner_ms_max", r.planner_ms_max},
       {"communication_bytes", r.communication_bytes},
       {"kept_previous_plans", r.kept_previous_plans},
       {"hits", r.total_hits},
       {"vehicles", vehicles},
       {"detections", detections},
       {"replan_events", replans},
       {"plans", plans}};
}

}  // namespace cti
