#include "experiments/records/simulation_events.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cti {

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

std::string threat_list(const Scenario& s, const std::vector<int>& threats) {
  std::string ids;
  for (int j : threats) ids += (ids.empty() ? "" : ";") + s.threats[j].id;
  return ids;
}

}  // namespace

std::vector<SimulationEvent> simulation_events(const SimulationResult& r) {
  const Scenario& s = r.scenario;
  std::vector<SimulationEvent> rows;
  rows.push_back({0.0, "plan", "", "", r.initial_planner_ms, kNone,
                  fmt::format("initial plan, TOT {:.3f} s", r.planned_tot)});
  for (const DetectionEvent& d : r.detections)
    rows.push_back({d.time, "detection", d.vehicle < 0 ? std::string("schedule") : s.vehicles[d.vehicle].id,
                    s.threats[d.threat].id, kNone, kNone,
                    d.vehicle < 0 ? std::string("scheduled") : fmt::format("range {:.4f} m", d.range)});
  for (const ReplanEvent& e : r.replans) {
    std::string detail = fmt::format("status {}", to_string(e.status));
    detail += std::isfinite(e.applied_time) ? fmt::format("; applied at {:.3f} s", e.applied_time)
                                            : std::string("; never applied (mission ended)");
    if (std::isfinite(e.planned_tot)) detail += fmt::format("; TOT {:.3f} s", e.planned_tot);
    if (!e.message.empty()) detail += "; " + e.message;
    rows.push_back({e.requested_time, "replan", "", threat_list(s, e.threats), e.planner_ms, e.latency_s, detail});
    if (std::isfinite(e.applied_time) && e.applied_time > e.requested_time)
      rows.push_back({e.applied_time, e.status == ReplanStatus::Ok ? "plan_applied" : "plan_kept", "",
                      threat_list(s, e.threats), kNone, e.latency_s,
                      e.status == ReplanStatus::Ok ? fmt::format("TOT {:.3f} s", e.planned_tot)
                                                   : std::string("replan failed: previous plan kept")});
  }
  for (const ArrivalEvent& a : r.arrivals) {
    const VehicleMetrics& m = r.vehicles[a.vehicle];
    rows.push_back({a.time, "arrival", s.vehicles[a.vehicle].id, "", kNone, kNone,
                    fmt::format("miss {:.4f} m; planned TOT {:.3f} s; error {:.3f} s", a.miss_distance, m.planned_tot,
                                m.tot_error)});
  }
  rows.push_back({r.end_time, "end", "", "", kNone, kNone, to_string(r.termination)});
  std::stable_sort(rows.begin(), rows.end(),
                   [](const SimulationEvent& a, const SimulationEvent& b) { return a.time < b.time; });
  return rows;
}

}  // namespace cti
