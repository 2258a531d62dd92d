#include "experiments/runner/case_run.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/model/interrupt.hpp"
#include "core/planning/combination_limit_error.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/plan_failure.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/figures/figures.hpp"
#include "experiments/figures/simulation_figures.hpp"
#include "experiments/records/simulation_csv.hpp"
#include "experiments/records/timestamp.hpp"
#include "experiments/replay/replay_html.hpp"
#include "experiments/runner/case_paths.hpp"
#include "experiments/runner/metrics.hpp"
#include "experiments/runner/peak_memory.hpp"
#include "formulations/builtin.hpp"

namespace cti {

namespace {

// The planner's notes, and the replans that did not give a plan.
std::string simulation_notes(const SimulationResult& res) {
  std::string notes;
  for (const ReplanEvent& ev : res.replans)
    if (ev.status != ReplanStatus::Ok) notes += (notes.empty() ? "" : "; ") + fmt::format("replan at {:.1f} s: {}", ev.requested_time, ev.message);
  return notes;
}

}  // namespace

CaseOutput run_case_output(const Experiment& e, const ExperimentCase& c, const std::vector<std::string>& figure_kinds,
                           bool measure_memory) {
  using clock = std::chrono::steady_clock;
  CaseOutput output;
  CaseRecord& r = output.record;
  r.id = c.id;
  r.index = c.index;
  r.formulation = c.formulation;
  for (const auto& [k, v] : c.params) r.params.emplace_back(k, v.text);
  r.mc_seed = c.mc_seed;
  r.seed = c.seed;
  std::vector<std::pair<std::string, std::string>>& files = output.files;
  const bool draw = !figure_kinds.empty();
  // One case at a time: the process's peak resident memory during the case is the case's.
  std::optional<double> rss_start;
  if (measure_memory && reset_peak_resident()) rss_start = resident_mb();
  const auto t_run = clock::now();
  try {
    const Scenario& s = *c.scenario;
    const FormulationEntry& entry = e.formulations.at(c.formulation_index);
    std::vector<FormulationSetting> settings = s.formulation_options;
    settings.insert(settings.end(), entry.settings.begin(), entry.settings.end());  // the entry's own win
    const std::unique_ptr<Formulation> f = builtin_formulations().create(entry.name, settings);
    if (e.mode == ExperimentMode::Plan) {
      const TeamPlan plan = f->plan(s, PlanningState::initial(s));
      const double wall_ms = std::chrono::duration<double, std::milli>(clock::now() - t_run).count();
      double peak_mb = std::numeric_limits<double>::quiet_NaN();
      if (rss_start)
        if (const std::optional<double> peak = peak_resident_mb()) peak_mb = std::max(0.0, *peak - *rss_start);
      record_plan_metrics(s, plan, wall_ms, peak_mb, r);
      r.notes = plan.notes;
      for (const std::string& kind : figure_kinds) {
        if (!draw) break;
        if (kind == "map") files.emplace_back(case_figure_path(e, c, kind), plan_map_figure(s, plan));
        if (kind == "coordination" && !plan.coordination.empty())
          files.emplace_back(case_figure_path(e, c, kind), coordination_figure(s, plan));
      }
    } else {
      const SimulationResult res = simulate(s, *f, s.simulation);
      record_simulation_metrics(res, r);
      r.notes = simulation_notes(res);
      for (const std::string& kind : figure_kinds) {
        if (!draw) break;
        if (kind == "map") files.emplace_back(case_figure_path(e, c, kind), simulation_map_figure(res));
        if (kind == "range") files.emplace_back(case_figure_path(e, c, kind), simulation_range_figure(res));
      }
      // The case's flight itself, as `cti simulate --out` writes it, for figures drawn later.
      if (draw && !figure_kinds.empty()) {
        const nlohmann::json extra = {{"scenario_file", e.has_generator ? std::string("<generated scenario>") : e.scenario_file},
                                      {"experiment", e.name},
                                      {"case", c.id},
                                      {"case_label", c.label()}};
        for (auto& [name, content] : simulation_data_files(res, extra))
          files.emplace_back(case_data_dir(e, c) + "/" + name, std::move(content));
        files.emplace_back(case_replay_path(e, c), replay_html(res, extra));
      }
    }
    r.ok = true;
  } catch (const CombinationLimitError& ex) {
    // Declined, not failed: what is recorded is how large the search would have been.
    r.not_run = true;
    r.error = std::string("not run: ") + ex.what();
    r.metrics = {{"combinations", ex.combinations()}};
    r.vehicles.clear();
  } catch (const Interrupted&) {
    throw;  // Ctrl-C: the case is not recorded, and a resumed run runs it
  } catch (...) {
    r.error = plan_failure_message(std::current_exception());
  }
  if (!r.ok && !r.not_run) r.metrics.clear(), r.vehicles.clear();
  r.wall_s = std::chrono::duration<double>(clock::now() - t_run).count();
  r.finished = utc_now();
  return output;
}

CaseRecord run_case(const Experiment& e, const ExperimentCase& c, const std::string& figures_out_dir,
                    const std::vector<std::string>& figure_kinds, bool measure_memory) {
  CaseOutput output =
      run_case_output(e, c, figures_out_dir.empty() ? std::vector<std::string>{} : figure_kinds, measure_memory);
  if (!figures_out_dir.empty()) write_case_files(figures_out_dir, output);
  return std::move(output.record);
}

}  // namespace cti
