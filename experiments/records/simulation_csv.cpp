#include "experiments/records/simulation_csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "experiments/records/csv.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/simulation_json.hpp"

namespace cti {

namespace {

std::string threat_list(const Scenario& s, const std::vector<int>& threats) {
  std::string ids;
  for (int j : threats) ids += (ids.empty() ? "" : ";") + s.threats[j].id;
  return ids;
}

}  // namespace

std::string simulation_trajectory_csv(const SimulationResult& r) {
  std::string out = "time,vehicle,x,y,heading,speed,desired_x,desired_y,range_to_target,in_latency\n";
  out.reserve(out.size() + r.samples.size() * 96);
  for (const SimulationSample& smp : r.samples)
    out += fmt::format("{:.4f},{},{:.7f},{:.7f},{:.7f},{:.8g},{:.7f},{:.7f},{:.7f},{}\n", smp.time,
                       csv_field(r.scenario.vehicles[smp.vehicle].id), smp.position.x(), smp.position.y(),
                       smp.heading, smp.speed, smp.desired.x(), smp.desired.y(), smp.range_to_target,
                       smp.in_latency ? 1 : 0);
  return out;
}

std::string simulation_events_csv(const SimulationResult& r) {
  const Scenario& s = r.scenario;
  struct Row {
    double time;
    std::string type, vehicle, threat, planner_ms, latency_s, detail;
  };
  std::vector<Row> rows;
  rows.push_back({0.0, "plan", "", "", fmt::format("{:.3f}", r.initial_planner_ms), "",
                  fmt::format("initial plan, TOT {:.3f} s", r.planned_tot)});
  for (const DetectionEvent& d : r.detections)
    rows.push_back({d.time, "detection", d.vehicle < 0 ? std::string("schedule") : s.vehicles[d.vehicle].id,
                    s.threats[d.threat].id, "", "",
                    d.vehicle < 0 ? std::string("scheduled") : fmt::format("range {:.4f} m", d.range)});
  for (const ReplanEvent& e : r.replans) {
    std::string detail = fmt::format("status {}", to_string(e.status));
    detail += std::isfinite(e.applied_time) ? fmt::format("; applied at {:.3f} s", e.applied_time)
                                            : std::string("; never applied (mission ended)");
    if (std::isfinite(e.planned_tot)) detail += fmt::format("; TOT {:.3f} s", e.planned_tot);
    if (!e.message.empty()) detail += "; " + e.message;
    rows.push_back({e.requested_time, "replan", "", threat_list(s, e.threats), fmt::format("{:.3f}", e.planner_ms),
                    fmt::format("{:.3f}", e.latency_s), detail});
    if (std::isfinite(e.applied_time) && e.applied_time > e.requested_time)
      rows.push_back({e.applied_time, e.status == ReplanStatus::Ok ? "plan_applied" : "plan_kept", "",
                      threat_list(s, e.threats), "", fmt::format("{:.3f}", e.latency_s),
                      e.status == ReplanStatus::Ok ? fmt::format("TOT {:.3f} s", e.planned_tot)
                                                   : std::string("replan failed: previous plan kept")});
  }
  for (const ArrivalEvent& a : r.arrivals) {
    const VehicleMetrics& m = r.vehicles[a.vehicle];
    rows.push_back({a.time, "arrival", s.vehicles[a.vehicle].id, "", "", "",
                    fmt::format("miss {:.4f} m; planned TOT {:.3f} s; error {:.3f} s", a.miss_distance, m.planned_tot,
                                m.tot_error)});
  }
  rows.push_back({r.end_time, "end", "", "", "", "", to_string(r.termination)});
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.time < b.time; });
  std::string out = "time,type,vehicle,threat,planner_ms,latency_s,detail\n";
  for (const Row& row : rows)
    out += fmt::format("{:.4f},{},{},{},{},{},{}\n", row.time, row.type, csv_field(row.vehicle), csv_field(row.threat),
                       row.planner_ms, row.latency_s, csv_field(row.detail));
  return out;
}

std::vector<std::pair<std::string, std::string>> simulation_data_files(const SimulationResult& r,
                                                                       const nlohmann::json& extra) {
  nlohmann::json summary = r;
  for (const auto& [key, value] : extra.items()) summary[key] = value;
  return {{"summary.json", json_document_text(summary)},
          {"trajectory.csv", simulation_trajectory_csv(r)},
          {"events.csv", simulation_events_csv(r)}};
}

}  // namespace cti
