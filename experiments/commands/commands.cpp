#include "experiments/commands/commands.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>

#include "core/graph/candidate_paths.hpp"
#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/threats/cost_balance.hpp"
#include "experiments/figures/figures.hpp"
#include "experiments/records/graph_json.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/plan_json.hpp"
#include "core/planning/formulation.hpp"
#include "formulations/builtin.hpp"
#include "experiments/records/output_files.hpp"

namespace cti {

int run_guarded(CommandIo io, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    fmt::print(io.err, "error: {}\n", e.what());
    return kExitBadInput;
  } catch (const PlanningError& e) {
    fmt::print(io.err, "planning failed: {}\n", e.what());
    return kExitNoPlan;
  } catch (const std::exception& e) {
    fmt::print(io.err, "error: {}\n", e.what());
    return kExitFailure;
  }
}

int cmd_validate(const std::string& scenario_file, CommandIo io, bool strict) {
  const Scenario s = load_scenario_for_command(scenario_file, std::nullopt, io, strict);
  builtin_formulations().validate(s.formulation_options);
  size_t popups = 0;
  for (const Threat& t : s.threats) popups += t.detection != Detection::Known;
  fmt::print(io.out, "{}: ok ({} vehicles, {} threats of which {} pop-up, field {:g} x {:g} m{})\n",
             scenario_file, s.vehicles.size(), s.threats.size(), popups, s.field.width(),
             s.field.height(),
             s.warnings.empty() ? std::string()
                                : fmt::format("; {} warning{}", s.warnings.size(), s.warnings.size() == 1 ? "" : "s"));
  return kExitOk;
}

CommandIo text_io_for(CommandIo io, const std::string& json_out) {
  return {json_out == kStandardOutput ? io.err : io.out, io.err};
}

namespace {

// "  (2 loops)", "  (detour +3.2 m)" or nothing.
std::string extension_note(const VehiclePlan& v) {
  if (!v.extended) return std::string();
  if (v.loops > 0) return fmt::format("  ({} loop{})", v.loops, v.loops == 1 ? "" : "s");
  return fmt::format("  (detour +{:.4g} m)", v.detour);
}

std::vector<Vec2> start_positions(const Scenario& s) {
  std::vector<Vec2> starts;
  for (const VehicleSpec& v : s.vehicles) starts.push_back(v.start);
  return starts;
}

}  // namespace

int cmd_graph(const GraphArgs& a, CommandIo std_io) {
  const CommandIo io = text_io_for(std_io, a.json_out);
  const Scenario s = load_scenario(a.scenario);
  const RoadGraph g = build_road_graph(s, s.known_threats(), start_positions(s));
  const RoadGraphStats& st = g.stats();
  fmt::print(io.out, "road graph: {} vertices ({} Voronoi), {} edges, from {} known threats, built in {:.2f} ms\n",
             g.vertex_count(), st.voronoi_vertices, g.edge_count(),
             st.threats, st.build_ms);
  if (!a.json_out.empty()) {
    write_file_atomic(a.json_out, json_document_text(graph_to_json(g, s)), &std_io.out);
    if (a.json_out != kStandardOutput) fmt::print(io.out, "wrote {}\n", a.json_out);
  }
  return kExitOk;
}

int cmd_paths(const PathsArgs& a, CommandIo std_io) {
  const CommandIo io = text_io_for(std_io, a.json_out);
  const Scenario s = load_scenario(a.scenario);
  const int k = a.k.value_or(s.planner.k);
  if (k < 1) throw InputError("--k", 0, "", fmt::format("k must be >= 1, got {}", k));
  std::vector<int> which;
  for (size_t i = 0; i < s.vehicles.size(); ++i)
    if (a.vehicle.empty() || s.vehicles[i].id == a.vehicle) which.push_back(static_cast<int>(i));
  if (which.empty()) {
    std::string ids;
    for (const VehicleSpec& v : s.vehicles) ids += (ids.empty() ? "" : ", ") + v.id;
    throw InputError(a.scenario, 0, "--vehicle",
                     fmt::format("no vehicle '{}' in the scenario (vehicles: {})", a.vehicle, ids));
  }
  if (!a.json_out.empty() && which.size() != 1)
    throw InputError("--json", 0, "", "--json needs --vehicle ID (one vehicle per file)");

  const RoadGraph g = build_road_graph(s, s.known_threats(), start_positions(s));
  nlohmann::json doc;
  for (int i : which) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<CandidatePath> paths = diverse_candidate_paths(g, i, k, s.planner.candidate_overlap);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const VehicleSpec& v = s.vehicles[i];
    fmt::print(io.out, "vehicle {}: {} candidate paths ({:.2f} ms)\n", v.id, paths.size(), ms);
    fmt::print(io.out, "  {:>4} {:>10} {:>12} {:>12} {:>9} {:>9}\n", "rank", "length", "exposure",
               "cost", "TOT min", "TOT max");
    for (size_t r = 0; r < paths.size(); ++r) {
      const CandidatePath& p = paths[r];
      fmt::print(io.out, "  {:>4} {:>10.4g} {:>12.5g} {:>12.5g} {:>9.4g} {:>9.4g}\n", r, p.length,
                 p.exposure, p.cost, p.length / v.v_max, p.length / v.v_min);
    }
    nlohmann::json arr = nlohmann::json::array();
    for (const CandidatePath& p : paths) arr.push_back(path_to_json(p));
    doc = {{"vehicle", v.id}, {"paths", arr}};
  }
  if (!a.json_out.empty()) {
    write_file_atomic(a.json_out, json_document_text(doc), &std_io.out);
    if (a.json_out != kStandardOutput) fmt::print(io.out, "wrote {}\n", a.json_out);
  }
  return kExitOk;
}

}  // namespace cti

namespace cti {

int cmd_formulations(CommandIo io) {
  for (const auto& e : builtin_formulations().entries()) {
    fmt::print(io.out, "{:<24} {}\n", e.name, e.summary);
    for (const OptionDeclaration& o : e.options)
      fmt::print(io.out, "    {:<26} {:<6} default {:<8} {:<24} {}\n", o.name, to_string(o.type),
                 option_value_text(o.default_value), o.range_text(), o.doc);
    if (!e.properties.empty()) fmt::print(io.out, "  its plans report:\n");
    for (const PlanPropertyDeclaration& p : e.properties)
      fmt::print(io.out, "    {:<26} {:<6} {:<8} {}{}\n", p.name, to_string(p.type), p.unit,
                 p.per_vehicle ? "per vehicle: " : "", p.description);
  }
  fmt::print(io.out,
             "\nSet an option in a scenario file (formulation_options: {{NAME: {{OPTION: value}}}})\n"
             "or on the command line (--set NAME.OPTION=value). What a plan reports is in its JSON\n"
             "under \"properties\" (and each vehicle's), and in the experiment records as metrics.\n");
  return kExitOk;
}

std::vector<FormulationSetting> formulation_settings(const Scenario& s,
                                                     const std::vector<std::string>& overrides,
                                                     const std::string& origin) {
  std::vector<FormulationSetting> settings = s.formulation_options;
  for (const std::string& o : overrides) settings.push_back(parse_formulation_setting(o, origin));
  builtin_formulations().validate(settings);
  return settings;
}

Scenario load_scenario_for_command(const std::string& file, const std::optional<double>& time_budget,
                                   CommandIo io, bool strict) {
  Scenario s = load_scenario(file);
  add_cost_balance_warnings(s);
  if (strict && !s.warnings.empty()) {
    const InputWarning& w = s.warnings.front();
    throw InputError(w.file, w.line, w.key, w.problem + " (a warning; --strict refuses it)");
  }
  for (const InputWarning& w : s.warnings) fmt::print(io.err, "warning: {}\n", w.text());
  if (time_budget) {
    s.planner.time_budget_s = *time_budget;
    try {
      validate_scenario(s);
    } catch (const InputError& e) {
      throw InputError("--time-budget", 0, "", fmt::format("{:g}: {}", *time_budget, e.problem()));
    }
  }
  return s;
}

int cmd_plan(const PlanArgs& a, CommandIo std_io) {
  const CommandIo io = text_io_for(std_io, a.json_out);
  const Scenario s = load_scenario_for_command(a.scenario, a.time_budget, io, a.strict);
  const std::unique_ptr<Formulation> f =
      builtin_formulations().create(a.formulation, formulation_settings(s, a.settings), "--formulation");
  const TeamPlan plan = f->plan(s, PlanningState::initial(s));

  fmt::print(io.out, "{} plan for {} ({} vehicles)\n", plan.formulation, s.name.empty() ? a.scenario : s.name,
             s.vehicles.size());
  if (!plan.feasible_tot.empty()) {
    std::string set;
    for (const Interval& i : plan.feasible_tot)
      set += fmt::format("{}[{:.2f}, {}]", set.empty() ? "" : " u ", i.lo,
                         std::isfinite(i.hi) ? fmt::format("{:.2f}", i.hi) : std::string("inf"));
    fmt::print(io.out, "team-feasible TOT: {} s\n", set);
  }
  fmt::print(io.out, "{:<8} {:>9} {:>9} {:>10} {:>10} {:>12} {:>12}\n", "vehicle", "candidate", "length",
             "speed", "TOT", "exposure", "cost");
  for (const VehiclePlan& v : plan.vehicles)
    fmt::print(io.out, "{:<8} {:>9} {:>9.4g} {:>10.5g} {:>10.2f} {:>12.5g} {:>12.5g}{}\n", v.id, v.candidate,
               v.length, v.speed, v.tot, v.exposure, v.cost, extension_note(v) +
                   (v.lethal_crossing ? "  LETHAL CROSSING" : ""));
  const bool one_tot = std::all_of(plan.vehicles.begin(), plan.vehicles.end(),
                                   [&](const VehiclePlan& v) { return std::abs(v.tot - plan.tot) <= 1e-9 * std::abs(plan.tot); });
  fmt::print(io.out, "{} = {:.3f} s, team cost {:.6g}, {} bytes communicated\n",
             one_tot ? "theta*" : "latest TOT (the vehicles fly to different TOTs)", plan.tot, plan.team_cost,
             plan.communication_bytes);
  if (!plan.properties.empty()) {
    std::string line;
    for (const auto& [name, value] : plan.properties.items())
      line += fmt::format("{}{} {}", line.empty() ? "" : ", ", name, property_value_text(value));
    fmt::print(io.out, "{}: {}\n", plan.formulation, line);
  }
  fmt::print(io.out, "timing: graph {:.2f} ms, paths {:.2f} ms, coordination {:.2f} ms, trajectories {:.2f} ms, check {:.2f} ms, total {:.2f} ms\n",
             plan.timing.graph_ms, plan.timing.paths_ms, plan.timing.coordination_ms,
             plan.timing.trajectory_ms, plan.timing.check_ms, plan.timing.total_ms);
  for (const VehiclePlan& v : plan.vehicles)
    if (!v.trajectory_report.message.empty())
      fmt::print(io.out, "note: vehicle {} trajectory: {}\n", v.id, v.trajectory_report.message);
  if (!plan.notes.empty()) fmt::print(io.out, "note: {}\n", plan.notes);
  if (s.planner.exposure.tail_tol > 0.0)
    fmt::print(io.out, "exposures: far threats left out of each sum once certified below {:g} of it (planner.tail_tolerance)\n",
               s.planner.exposure.tail_tol);

  // The figures folder first: a command that cannot write all its outputs writes none.
  if (!a.figures_dir.empty()) ensure_directory(a.figures_dir);
  if (!a.json_out.empty()) {
    write_file_atomic(a.json_out, json_document_text(plan_document(plan, s)), &std_io.out);
    if (a.json_out != kStandardOutput) fmt::print(io.out, "wrote {}\n", a.json_out);
  }
  if (!a.figures_dir.empty()) {
    const std::string map = a.figures_dir + "/map.svg";
    write_file_atomic(map, plan_map_figure(s, plan));
    fmt::print(io.out, "wrote {}\n", map);
    if (!plan.coordination.empty()) {
      const std::string cf = a.figures_dir + "/coordination.svg";
      write_file_atomic(cf, coordination_figure(s, plan));
      fmt::print(io.out, "wrote {}\n", cf);
    }
  }
  return kExitOk;
}

}  // namespace cti
