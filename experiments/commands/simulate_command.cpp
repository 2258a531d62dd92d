#include "experiments/commands/simulate_command.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "core/model/input_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/commands/simulation_overrides.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/records/simulation_csv.hpp"
#include "experiments/figures/simulation_figures.hpp"
#include "experiments/replay/replay_html.hpp"
#include "core/planning/formulation.hpp"
#include "formulations/builtin.hpp"

namespace cti {

namespace {

std::string threat_list(const Scenario& s, const std::vector<int>& threats) {
  std::string ids;
  for (int j : threats) ids += (ids.empty() ? "" : ";") + s.threats[j].id;
  return ids;
}

void print_summary(const SimulationResult& r, const std::string& scenario_file, std::ostream& out) {
  const Scenario& s = r.scenario;
  std::string latency = to_string(r.options.latency);
  if (r.options.latency == LatencyModel::Fixed) latency += fmt::format(" {:g} s", r.options.latency_s);
  if (r.options.latency == LatencyModel::Measured) latency += fmt::format(" x{:g}", r.options.latency_factor);
  fmt::print(out, "{}: {} closed loop, latency {}, speed x{:g}, noise {:g} m, seed {}\n",
             s.name.empty() ? scenario_file : s.name, r.formulation, latency, r.options.speed_scale,
             r.options.position_noise_std, r.options.seed);
  // Detections and replans in time order (a detection comes before the replan it starts).
  size_t di = 0;
  for (const ReplanEvent& e : r.replans) {
    for (; di < r.detections.size() && r.detections[di].time <= e.requested_time; ++di) {
      const DetectionEvent& d = r.detections[di];
      fmt::print(out, "  t = {:8.2f} s  detected {} ({})\n", d.time, s.threats[d.threat].id,
                 d.vehicle < 0 ? std::string("scheduled") : "by vehicle " + s.vehicles[d.vehicle].id);
    }
    fmt::print(out, "  t = {:8.2f} s  replan for {}: {}, planner {:.1f} ms, applied at {}", e.requested_time,
               threat_list(s, e.threats), to_string(e.status), e.planner_ms,
               std::isfinite(e.applied_time) ? fmt::format("{:.2f} s", e.applied_time) : std::string("never"));
    if (std::isfinite(e.planned_tot)) fmt::print(out, ", TOT {:.2f} s", e.planned_tot);
    fmt::print(out, "\n");
    if (e.status != ReplanStatus::Ok) fmt::print(out, "      {}\n", e.message);
  }
  for (; di < r.detections.size(); ++di) {
    const DetectionEvent& d = r.detections[di];
    fmt::print(out, "  t = {:8.2f} s  detected {} ({})\n", d.time, s.threats[d.threat].id,
               d.vehicle < 0 ? std::string("scheduled") : "by vehicle " + s.vehicles[d.vehicle].id);
  }
  fmt::print(out, "{:<8} {:>10} {:>10} {:>9} {:>12} {:>10} {:>5}\n", "vehicle", "arrival", "planned", "|error|",
             "exposure", "min dist", "hits");
  for (const VehicleMetrics& m : r.vehicles)
    fmt::print(out, "{:<8} {:>10} {:>10.2f} {:>9} {:>12.5g} {:>10.4f} {:>5}{}\n", m.id,
               m.arrival_time ? fmt::format("{:.2f}", *m.arrival_time) : std::string("-"), m.planned_tot,
               std::isfinite(m.tot_error) ? fmt::format("{:.2f}", m.tot_error) : std::string("-"), m.exposure,
               m.min_threat_distance, m.hits, m.hits > 0 ? "  (" + m.closest_threat + ")" : "");
  fmt::print(out, "planned TOT {:.2f} s (final {:.2f} s), TOT spread {}, {} replans ({} failed), planner {:.1f} ms mean, {:.1f} ms max, {} bytes\n",
             r.planned_tot, r.final_planned_tot,
             std::isfinite(r.tot_spread) ? fmt::format("{:.3f} s", r.tot_spread) : std::string("- (not all arrived)"),
             r.replans.size(), r.replan_failures, r.planner_ms_mean, r.planner_ms_max, r.communication_bytes);
  double agreeing = 0.0;
  bool over_network = false;
  for (const ReplanEvent& e : r.replans) agreeing = std::max(agreeing, e.agreement_s);
  for (const PlanInForce& p : r.plans) over_network = over_network || p.plan.agreement_s > 0.0;
  if (over_network)
    fmt::print(out, "network: replans agreed within {:.3g} s of network time at most; {} vehicle(s) flew on their "
                    "previous plan, not having agreed on a replan\n",
               agreeing, r.kept_previous_plans);
  fmt::print(out, "ended at {:.2f} s: {}\n", r.end_time, to_string(r.termination));
}

}  // namespace

int cmd_simulate(const SimulateArgs& a, CommandIo io) {
  if (a.out_dir.empty()) throw InputError("--out", 0, "", "an output folder is required");
  const Scenario s = load_scenario_for_command(a.scenario, a.time_budget, io, a.strict);
  const std::unique_ptr<Formulation> f =
      builtin_formulations().create(a.formulation, formulation_settings(s, a.settings), "--formulation");
  const SimulationOptions o =
      apply_simulation_overrides(s.simulation, {a.latency, a.speed_scale, a.seed, a.noise});

  const SimulationResult r = simulate(s, *f, o);
  // Everything is rendered before anything is written.
  const nlohmann::json source = {{"scenario_file", a.scenario}};
  std::vector<std::pair<std::string, std::string>> files = simulation_data_files(r, source);
  files.emplace_back("map.svg", simulation_map_figure(r));
  files.emplace_back("range.svg", simulation_range_figure(r));
  files.emplace_back(kReplayFileName, replay_html(r, source));

  ensure_directory(a.out_dir);  // before the summary: a failed command prints no results
  print_summary(r, a.scenario, io.out);
  for (const auto& [name, content] : files) {
    const std::string path = a.out_dir + "/" + name;
    write_file_atomic(path, content);
    fmt::print(io.out, "wrote {}\n", path);
  }
  return kExitOk;
}

}  // namespace cti
