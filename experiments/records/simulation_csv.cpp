#include "experiments/records/simulation_csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "experiments/records/csv.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/simulation_events.hpp"
#include "experiments/records/simulation_json.hpp"

namespace cti {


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
  auto number = [](double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : std::string(); };
  std::string out = "time,type,vehicle,threat,planner_ms,latency_s,detail\n";
  for (const SimulationEvent& e : simulation_events(r))
    out += fmt::format("{:.4f},{},{},{},{},{},{}\n", e.time, e.type, csv_field(e.vehicle), csv_field(e.threats),
                       number(e.planner_ms), number(e.latency_s), csv_field(e.detail));
  return out;
}

std::vector<std::string> simulation_data_file_names() { return {"summary.json", "trajectory.csv", "events.csv"}; }

std::vector<std::pair<std::string, std::string>> simulation_data_files(const SimulationResult& r,
                                                                       const nlohmann::json& extra) {
  nlohmann::json summary = r;
  for (const auto& [key, value] : extra.items()) summary[key] = value;
  const std::vector<std::string> names = simulation_data_file_names();
  return {{names[0], json_document_text(summary)},
          {names[1], simulation_trajectory_csv(r)},
          {names[2], simulation_events_csv(r)}};
}

}  // namespace cti
