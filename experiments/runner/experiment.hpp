#pragma once
// Experiment files: what `cti run` computes. An experiment names a scenario (or a random
// scenario generator), the formulations to compare, a grid of parameter values, Monte Carlo
// seeds, the metrics to tabulate and the tables and figures to write. It is read as strictly as
// a scenario: every problem is an InputError naming the experiment file, line, key and problem,
// and is found before any case runs (every case's scenario is built and validated first, see
// runner.hpp).
//
// Schema (YAML; every key but name, mode and formulations is optional):
//
//   name: latency_vs_speed            # used in seeds and titles
//   description: >                    # free text, copied into summary.md
//     ...
//   scenario: scenarios/magicc_lab.yaml   # relative to the experiment file ...
//   generator:                        # ... or a random scenario (scenario_generator.hpp)
//     {field: [100, 100], threats: 30, vehicles: 3, popups: 0, speed: [1.0, 1.3], ...}
//   mode: simulate                    # simulate (closed loop) | plan (the team plan only)
//   formulations: [decoupled, independent]
//     # an entry is a name, or a formulation under a label of its own with option values of
//     # its own (so that one formulation can be compared with itself):
//     #   {name: centralized-enum, label: enum-exhaustive, set: {branch_and_bound: false}}
//   set:                              # fixed values for every case, by key path
//     simulation.position_noise_std: 0.005
//   sweep:                            # a grid: every combination of the listed values
//     simulation.speed_scale: [1, 3, 10]
//     simulation.latency: [none, measured, 5, 10]
//     "planner.k, generator.vehicles": [[5, 2], [10, 3]]   # zipped: values go in pairs
//   exclude:                          # cases left out of the grid (e.g. unaffordable ones)
//     - {formulation: centralized-enum, planner.k: 10, generator.vehicles: [5, 6]}
//   seeds: 10                         # Monte Carlo seeds 1..10, or a list [3, 7, 11]
//   max_jobs: 1                       # at most this many cases at once, whatever --jobs says:
//                                     # for cases whose wall times are the measurement and
//                                     # would contend (Ipopt solves one problem at a time in
//                                     # the process, so parallel solves wait for each other)
//   metrics: [tot_spread_s, hits]     # tabulated (every metric is recorded in runs.jsonl)
//   group_by: [simulation.speed_scale, simulation.latency]   # default: the swept keys, and
//                                     # formulation when there are several
//   statistic: mean_std               # mean_std | median_iqr (over the cases of a group)
//   tables: [groups, vehicles]        # groups: one row per group; vehicles: one per vehicle
//   vehicle_metrics: [arrival_time_s, exposure, hits]
//   versus: {baseline: decoupled, ratio: [plan_ms], relative_difference: [team_cost]}
//   growth:                           # log-log slope of a metric against a numeric key
//     - {x: generator.threats, metrics: [graph_ms, plan_ms]}
//   figures:                          # charts of a metric's group statistic against a key
//     - {name: spread, x: simulation.latency, y: tot_spread_s, log_x: false, log_y: false}
//   case_figures: {kinds: [map, range], where: {simulation.speed_scale: 3}}
//
// Key paths name a value of the scenario document ("simulation.speed_scale", "planner.k",
// "weights.w_T", "vehicles[0].v_max", "threats[*].lethal_radius") or of the generator
// ("generator.threats"). Values are written into the scenario document before it is read, so
// the scenario's own validation covers them; an unknown key path or a bad value is reported
// at the experiment file's line for that key. `simulation.latency` also takes a number of
// seconds (a fixed latency of that many seconds) or measured:FACTOR. Formulation options are
// scenario keys too: `formulation_options.centralized-enum.max_combinations` (see
// `cti formulations`); a formulation entry's own `set:` applies after them, to that entry
// only, and may not name an option that `set:` or `sweep:` also gives for that formulation.
// Everywhere else (tables, figures, `exclude`, `versus`, the records) a formulation is its
// entry's label.
//
// Seeds: every case gets a seed derived from the experiment name, its Monte Carlo seed and
// its generator.* values (a stable hash), used as the generator's seed and as
// simulation.seed (unless the file sets simulation.seed itself). Formulation, planner and
// simulation values do not enter it, so every compared setting sees the same random
// scenario and the same noise (common random numbers).
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/model/formulation_setting.hpp"
#include "core/model/input_error.hpp"
#include "core/model/input_warning.hpp"
#include "core/model/yaml_document.hpp"

namespace cti {

enum class ExperimentMode { Plan, Simulate };
enum class Statistic { MeanStd, MedianIqr };

const char* to_string(ExperimentMode m);
const char* to_string(Statistic s);

// A value given for a key path, as written in the experiment file.
struct ParamValue {
  YAML::Node node;
  std::string text;  // canonical flow text ("5", "none", "[100, 100]"): compared and shown
};

// One axis of the grid: one key path, or several zipped ones whose values go together.
struct SweepAxis {
  std::vector<std::string> keys;
  std::vector<std::vector<ParamValue>> points;  // points[i][j]: i-th point, value of keys[j]
  int line = 0;
};

struct FixedValue {
  std::string key;
  ParamValue value;
  int line = 0;
};

// A set of cases: those whose value of every listed key is one of the listed values.
struct CaseCondition {
  std::vector<std::pair<std::string, std::vector<std::string>>> any_of;  // key -> value texts
  int line = 0;
};

// One entry of `formulations`.
struct FormulationEntry {
  std::string label;  // what the tables, figures, exclude, versus and records call it
  std::string name;   // the registered formulation (the label when none is given)
  std::vector<FormulationSetting> settings;  // its `set:`, after the scenario's own options
  int line = 0;

  // A bare name: no label of its own and no options.
  bool plain() const { return label == name && settings.empty(); }
};

struct VersusSpec {
  std::string baseline;                          // a formulation
  std::vector<std::string> ratio;                // metric / baseline's metric, per paired case
  std::vector<std::string> relative_difference;  // (metric - baseline's) / |baseline's|
};

struct GrowthSpec {
  std::string x;                     // a numeric group_by key
  std::vector<std::string> metrics;  // slope of log(metric) against log(x)
};

struct ChartSpec {
  std::string name;   // file figures/<name>.svg
  std::string title;
  std::string x;      // a group_by key
  std::string y;      // a metric
  std::vector<std::string> series;  // group_by keys that tell lines apart (default: the rest)
  bool log_x = false, log_y = false;
};

struct CaseFigureSpec {
  std::vector<std::string> kinds;    // simulate: map, range; plan: map, coordination
  std::vector<CaseCondition> where;  // empty: every group's representative case
};

struct Experiment {
  std::string name, description;
  std::string file;            // as given
  std::string text;            // the file's content, copied into the output folder
  std::string scenario_file;   // resolved path, when the experiment names a scenario file
  std::string scenario_text;   // its content
  // What the scenario file's reader and the cost-balance check warn about (the file as
  // written, before the experiment's overrides); `cti run` prints them once.
  std::vector<InputWarning> scenario_warnings;
  bool has_generator = false;  // the scenario comes from `generator:`
  int generator_line = 0;
  ExperimentMode mode = ExperimentMode::Simulate;
  std::vector<FormulationEntry> formulations;
  int formulations_line = 0;
  std::vector<FixedValue> fixed;
  std::vector<SweepAxis> sweep;
  std::vector<CaseCondition> exclude;
  std::vector<int> seeds{1};
  std::optional<int> max_jobs;
  std::vector<std::string> metrics;
  std::vector<std::string> group_by;
  Statistic statistic = Statistic::MeanStd;
  bool table_groups = true, table_vehicles = false;
  std::vector<std::string> vehicle_metrics;
  std::optional<VersusSpec> versus;
  std::vector<GrowthSpec> growth;
  std::vector<ChartSpec> figures;
  CaseFigureSpec case_figures;

  // Every swept key path, in axis order.
  std::vector<std::string> sweep_keys() const;
  // The formulations' labels, in the order they are listed.
  std::vector<std::string> formulation_labels() const;
  // The values a group_by key takes, in the order they are listed ("formulation" included).
  std::vector<std::string> key_values(const std::string& key) const;
};

Experiment load_experiment(const std::string& file);
// `base_dir` resolves a relative `scenario:` path.
Experiment load_experiment_from_string(const std::string& text, const std::string& name,
                                       const std::string& base_dir);

// One segment of a key path: a key, optionally indexed into a list ("vehicles[0]", "threats[*]").
struct KeySegment {
  static constexpr int kNone = -1, kAll = -2;
  std::string name;
  int index = kNone;  // >= 0: one element; kAll: every element
};
// Throws std::invalid_argument saying what is wrong with the path's syntax.
std::vector<KeySegment> parse_key_path(const std::string& path);

// The canonical flow text of a YAML value.
std::string yaml_flow_text(const YAML::Node& node);
std::string yaml_flow_text(const YamlNode& node);
// A value as written: the node (to write into scenarios) and its flow text.
ParamValue param_value(const YamlNode& node);

}  // namespace cti
