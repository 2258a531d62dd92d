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
                  fmt::format("initial plan, TOT {:.3f} s", r.planned_tot),
                  fmt::format("Initial plan: every vehicle over its target at {:.2f} s.", r.planned_tot)});
  for (const DetectionEvent& d : r.detections) {
    const std::string& id = s.threats[d.threat].id;
    if (d.vehicle < 0)
      rows.push_back({d.time, "detection", "schedule", id, kNone, kNone, "scheduled",
                      fmt::format("Pop-up threat {} becomes known (scheduled).", id)});
    else
      rows.push_back({d.time, "detection", s.vehicles[d.vehicle].id, id, kNone, kNone,
                      fmt::format("range {:.4f} m", d.range),
                      fmt::format("{} detects pop-up threat {} at {:.3g} m.", s.vehicles[d.vehicle].id, id, d.range)});
  }
  for (const ReplanEvent& e : r.replans) {
    const std::string threats = threat_list(s, e.threats);
    const std::string around = threats.empty() ? std::string() : " around " + threats;
    std::string detail = fmt::format("status {}", to_string(e.status));
    detail += std::isfinite(e.applied_time) ? fmt::format("; applied at {:.3f} s", e.applied_time)
                                            : std::string("; never applied (mission ended)");
    if (std::isfinite(e.planned_tot)) detail += fmt::format("; TOT {:.3f} s", e.planned_tot);
    if (!e.message.empty()) detail += "; " + e.message;
    std::string summary =
        e.status == ReplanStatus::Ok
            ? fmt::format("Replanning{}: a new plan found in {:.0f} ms", around, e.planner_ms)
            : fmt::format("Replanning{} found no plan ({}); the team keeps its plan", around,
                          e.status == ReplanStatus::NoPlan ? "none exists in the model" : "planner error");
    summary += !std::isfinite(e.applied_time) ? ", never applied: the mission ended first."
               : e.applied_time > e.requested_time ? fmt::format(", in force after {:.2f} s.", e.applied_time - e.requested_time)
                                                   : ".";
    rows.push_back({e.requested_time, "replan", "", threats, e.planner_ms, e.latency_s, detail, summary});
    if (std::isfinite(e.applied_time) && e.applied_time > e.requested_time)
      rows.push_back({e.applied_time, e.status == ReplanStatus::Ok ? "plan_applied" : "plan_kept", "", threats, kNone,
                      e.latency_s,
                      e.status == ReplanStatus::Ok ? fmt::format("TOT {:.3f} s", e.planned_tot)
                                                   : std::string("replan failed: previous plan kept"),
                      e.status == ReplanStatus::Ok
                          ? fmt::format("New plan in force: every vehicle over its target at {:.2f} s.", e.planned_tot)
                          : std::string("The previous plan stays in force.")});
  }
  for (const ArrivalEvent& a : r.arrivals) {
    const VehicleMetrics& m = r.vehicles[a.vehicle];
    const double err = a.time - m.planned_tot;
    rows.push_back({a.time, "arrival", s.vehicles[a.vehicle].id, "", kNone, kNone,
                    fmt::format("miss {:.4f} m; planned TOT {:.3f} s; error {:.3f} s", a.miss_distance, m.planned_tot,
                                m.tot_error),
                    fmt::format("{} arrives {:.3g} m from its target, {:.2f} s {} the planned time.", s.vehicles[a.vehicle].id,
                                a.miss_distance, std::abs(err), err < 0 ? "before" : "after")});
  }
  rows.push_back({r.end_time, "end", "", "", kNone, kNone, to_string(r.termination),
                  r.termination == Termination::AllArrived ? std::string("Mission over: every vehicle has arrived.")
                                                           : std::string("Mission over: the time limit is reached.")});
  std::stable_sort(rows.begin(), rows.end(),
                   [](const SimulationEvent& a, const SimulationEvent& b) { return a.time < b.time; });
  return rows;
}

}  // namespace cti
