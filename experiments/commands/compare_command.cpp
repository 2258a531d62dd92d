#include "experiments/commands/compare_command.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/output_files.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/plan_failure.hpp"
#include "formulations/builtin.hpp"

namespace cti {

namespace {

struct CompareRow {
  std::string formulation;
  bool ok = false;
  std::string error;
  double team_cost = 0.0, tot = 0.0, tot_spread = 0.0, plan_ms = 0.0;
  int solver_calls = 0;
  size_t communication_bytes = 0;
  double gap = 0.0;  // percent above the cheapest plan of the comparison
  std::string notes;
};

CompareRow run_one(const Scenario& s, const std::string& name,
                   const std::vector<FormulationSetting>& settings) {
  CompareRow row;
  row.formulation = name;
  try {
    const std::unique_ptr<Formulation> f = builtin_formulations().create(name, settings);
    const TeamPlan plan = f->plan(s, PlanningState::initial(s));
    row.ok = true;
    row.team_cost = plan.team_cost;
    row.tot = plan.tot;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const VehiclePlan& v : plan.vehicles) lo = std::min(lo, v.tot), hi = std::max(hi, v.tot);
    row.tot_spread = plan.vehicles.empty() ? 0.0 : hi - lo;
    row.plan_ms = plan.timing.total_ms;
    row.solver_calls = plan.solver_calls;
    row.communication_bytes = plan.communication_bytes;
    row.notes = plan.notes;
  } catch (...) {
    row.error = plan_failure_message(std::current_exception());
  }
  return row;
}

// Not available (null) for a formulation that failed.
nlohmann::json number_or_null(bool ok, double v) { return ok ? number_to_json(v) : nlohmann::json(nullptr); }

}  // namespace

int cmd_compare(const CompareArgs& a, CommandIo std_io) {
  const CommandIo io = text_io_for(std_io, a.json_out);
  const Scenario s = load_scenario_for_command(a.scenario, a.time_budget, io, a.strict);
  std::vector<std::string> names = a.formulations;
  if (names.empty())  // every registered formulation, in the registry's order
    for (const FormulationRegistry::Entry& e : builtin_formulations().entries()) names.push_back(e.name);
  // Every name is checked before any planning, so a typo costs nothing.
  for (size_t i = 0; i < names.size(); ++i) {
    builtin_formulations().entry(names[i], "--formulations");
    if (std::find(names.begin(), names.begin() + i, names[i]) != names.begin() + i)
      throw InputError("--formulations", 0, "",
                       fmt::format("formulation '{}' is listed twice", names[i]));
  }

  std::vector<CompareRow> rows;
  const std::vector<FormulationSetting> settings = formulation_settings(s, a.settings);
  for (const std::string& n : names) rows.push_back(run_one(s, n, settings));
  // Every formulation failing is a failed command: the reasons go to stderr, nothing is written.
  if (std::none_of(rows.begin(), rows.end(), [](const CompareRow& r) { return r.ok; })) {
    for (const CompareRow& r : rows) fmt::print(io.err, "{}: {}\n", r.formulation, r.error);
    fmt::print(io.err, "planning failed: every formulation failed\n");
    return kExitNoPlan;
  }
  double best = std::numeric_limits<double>::infinity();
  for (const CompareRow& r : rows)
    if (r.ok) best = std::min(best, r.team_cost);
  for (CompareRow& r : rows)
    if (r.ok) r.gap = r.team_cost == best ? 0.0 : 100.0 * (r.team_cost - best) / std::abs(best);

  fmt::print(io.out, "comparison on {} ({} vehicles, k = {})\n",
             s.name.empty() ? a.scenario : s.name, s.vehicles.size(), s.planner.k);
  fmt::print(io.out, "{:<24} {:>14} {:>12} {:>11} {:>11} {:>8} {:>11} {:>9}\n", "formulation",
             "team cost", "theta* (s)", "spread (s)", "plan (ms)", "solves", "comm (B)", "gap (%)");
  for (const CompareRow& r : rows) {
    if (!r.ok) {
      fmt::print(io.out, "{:<24} {}\n", r.formulation, r.error);
      continue;
    }
    fmt::print(io.out, "{:<24} {:>14.8g} {:>12.4f} {:>11.3g} {:>11.2f} {:>8} {:>11} {:>9.4f}\n",
               r.formulation, r.team_cost, r.tot, r.tot_spread, r.plan_ms, r.solver_calls,
               r.communication_bytes, r.gap);
  }
  for (const CompareRow& r : rows)
    if (r.ok && !r.notes.empty()) fmt::print(io.out, "note: {}: {}\n", r.formulation, r.notes);

  if (!a.json_out.empty()) {
    nlohmann::json arr = nlohmann::json::array();
    for (const CompareRow& r : rows)
      arr.push_back(
          {{"formulation", r.formulation},
           {"ok", r.ok},
           {"error", r.ok ? nlohmann::json(nullptr) : nlohmann::json(r.error)},
           {"team_cost", number_or_null(r.ok, r.team_cost)},
           {"tot", number_or_null(r.ok, r.tot)},
           {"tot_spread", number_or_null(r.ok, r.tot_spread)},
           {"plan_ms", number_or_null(r.ok, r.plan_ms)},
           {"solver_calls", r.ok ? nlohmann::json(r.solver_calls) : nlohmann::json(nullptr)},
           {"communication_bytes",
            r.ok ? nlohmann::json(r.communication_bytes) : nlohmann::json(nullptr)},
           {"gap", number_or_null(r.ok, r.gap)},  // percent above the cheapest plan
           {"notes", r.notes}});
    const nlohmann::json doc = {{"scenario", s.name.empty() ? a.scenario : s.name},
                                {"scenario_file", a.scenario},
                                {"rows", arr}};
    write_file_atomic(a.json_out, json_document_text(doc), &std_io.out);
    if (a.json_out != kStandardOutput) fmt::print(io.out, "wrote {}\n", a.json_out);
  }
  return kExitOk;
}

}  // namespace cti
