#include "experiments/runner/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/model/input_limits.hpp"
#include "core/model/nearest_name.hpp"
#include "core/model/number_text.hpp"
#include "core/model/scenario_io.hpp"
#include "core/model/yaml_fields.hpp"
#include "core/threats/cost_balance.hpp"
#include "experiments/runner/metrics.hpp"
#include "experiments/runner/scenario_generator.hpp"
#include "experiments/runner/yaml_cpp_bridge.hpp"
#include "core/planning/formulation.hpp"
#include "formulations/builtin.hpp"

namespace cti {

const char* to_string(ExperimentMode m) { return m == ExperimentMode::Plan ? "plan" : "simulate"; }
const char* to_string(Statistic s) { return s == Statistic::MeanStd ? "mean_std" : "median_iqr"; }

std::string yaml_flow_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

std::string yaml_flow_text(const YamlNode& node) {
  return node.IsScalar() ? node.Scalar() : yaml_flow_text(to_yaml_cpp(node));
}

ParamValue param_value(const YamlNode& node) { return {to_yaml_cpp(node), yaml_flow_text(node)}; }

std::vector<std::string> Experiment::sweep_keys() const {
  std::vector<std::string> keys;
  for (const SweepAxis& a : sweep) keys.insert(keys.end(), a.keys.begin(), a.keys.end());
  return keys;
}

std::vector<std::string> Experiment::formulation_labels() const {
  std::vector<std::string> labels;
  for (const FormulationEntry& f : formulations) labels.push_back(f.label);
  return labels;
}

std::vector<std::string> Experiment::key_values(const std::string& key) const {
  if (key == "formulation") return formulation_labels();
  std::vector<std::string> values;
  for (const SweepAxis& a : sweep)
    for (size_t j = 0; j < a.keys.size(); ++j)
      if (a.keys[j] == key)
        for (const auto& point : a.points)
          if (std::find(values.begin(), values.end(), point[j].text) == values.end())
            values.push_back(point[j].text);
  return values;
}

namespace {

int node_line(const YamlNode& n) { return n.line(); }

// "unknown X 'name' (did you mean 'y'?; known: a, b, c)".
std::string unknown_name(const std::string& what, const std::string& name, const std::vector<std::string>& known) {
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  const std::string best = nearest_name(name, known, std::max<size_t>(3, name.size() / 3));
  return fmt::format("unknown {} '{}' ({}known: {})", what, name, best.empty() ? "" : "did you mean '" + best + "'? ",
                     list);
}

// Reads a list of names under `key`; element errors name "key[i]" at the element's line.
std::vector<std::string> name_list(const YamlMap& m, const std::string& key, bool required) {
  const YamlNode n = m.raw(key);
  if (!n || n.IsNull()) {
    if (required) m.fail(key, "missing required key");
    return {};
  }
  if (!n.IsSequence()) m.fail(key, fmt::format("expected a list, e.g. [a, b], got {}", n.IsScalar() ? "'" + n.Scalar() + "'" : "a mapping"));
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const YamlNode e = n[i];
    const std::string k = fmt::format("{}[{}]", m.key_path(key), i);
    if (!e.IsScalar() || e.Scalar().empty())
      throw InputError(m.file(), node_line(e) ? node_line(e) : m.line_of(key), k, "expected a name");
    if (std::find(out.begin(), out.end(), e.Scalar()) != out.end())
      throw InputError(m.file(), node_line(e), k, fmt::format("'{}' is listed twice", e.Scalar()));
    out.push_back(e.Scalar());
  }
  return out;
}

constexpr const char* kLabelChars = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.";

// Where each key path may point: the scenario document's sections, or the generator.
const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> s = {"field", "weights", "planner", "simulation", "network", "threats", "vehicles",
                                              "generator", "formulation_options"};
  return s;
}

class ExperimentReader {
 public:
  ExperimentReader(const YamlNode& root, Experiment& e) : root_(root, e.file, ""), e_(e) {}

  void read(const std::string& base_dir) {
    e_.name = root_.string("name");
    if (e_.name.empty()) root_.fail("name", "must not be empty");
    e_.description = root_.string_or("description", "");
    read_scenario_source(base_dir);
    read_mode();
    read_formulations();
    read_fixed();
    read_sweep();
    check_entry_settings();
    read_seeds();
    check_case_count();
    read_max_jobs();
    read_metrics();
    read_grouping();
    read_exclude();
    read_tables();
    read_versus();
    read_growth();
    read_figures();
    read_case_figures();
    root_.reject_unknown_keys();
  }

 private:
  [[noreturn]] void fail_at(const YamlNode& n, const std::string& key, const std::string& problem) const {
    throw InputError(e_.file, node_line(n), key, problem);
  }

  void read_scenario_source(const std::string& base_dir) {
    const bool has_file = root_.has("scenario"), has_gen = root_.has("generator");
    if (has_file && has_gen) root_.fail("generator", "give either 'scenario' (a file) or 'generator', not both");
    if (!has_file && !has_gen) {
      root_.raw("scenario");
      root_.raw("generator");
      root_.fail("scenario", "missing required key: give 'scenario' (a scenario file) or 'generator'");
    }
    if (has_file) {
      const std::string rel = root_.string("scenario");
      namespace fs = std::filesystem;
      const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(base_dir) / rel;
      e_.scenario_file = p.lexically_normal().string();
      std::ifstream in(e_.scenario_file);
      if (!in) root_.fail("scenario", fmt::format("cannot open scenario file '{}'", e_.scenario_file));
      std::stringstream ss;
      ss << in.rdbuf();
      e_.scenario_text = ss.str();
      // The scenario as written must be valid on its own (its errors name its own lines).
      Scenario as_written = load_scenario_from_string(e_.scenario_text, e_.scenario_file);
      add_cost_balance_warnings(as_written);
      e_.scenario_warnings = std::move(as_written.warnings);
    } else {
      root_.raw("scenario");
      e_.has_generator = true;
      e_.generator_line = root_.line_of("generator");
      read_generator_params(root_.map("generator"));
    }
  }

  void read_mode() {
    const std::string mode = root_.string("mode");
    if (mode == "plan") e_.mode = ExperimentMode::Plan;
    else if (mode == "simulate") e_.mode = ExperimentMode::Simulate;
    else root_.fail("mode", fmt::format("must be 'plan' or 'simulate', got '{}'", mode));
  }

  void read_formulations() {
    const YamlNode n = root_.raw("formulations");
    if (!n || n.IsNull()) root_.fail("formulations", "missing required key");
    if (!n.IsSequence())
      root_.fail("formulations", "expected a list, e.g. [decoupled, {name: centralized-enum, label: enum-bnb, "
                                 "set: {branch_and_bound: true}}]");
    e_.formulations_line = root_.line_of("formulations");
    if (n.size() == 0) root_.fail("formulations", "at least one formulation is required");
    for (size_t i = 0; i < n.size(); ++i) e_.formulations.push_back(read_formulation_entry(n[i], i));
  }

  // A name, or {name, label, set}; the label must be unique, the options the formulation's own.
  FormulationEntry read_formulation_entry(const YamlNode& n, size_t i) const {
    const std::string at = fmt::format("formulations[{}]", i);
    const int line = node_line(n) ? node_line(n) : e_.formulations_line;
    const FormulationRegistry& reg = builtin_formulations();
    std::vector<std::string> known;
    for (const auto& entry : reg.entries()) known.push_back(entry.name);
    FormulationEntry f;
    f.line = line;
    std::string label_key = at;  // where the label was given, for a clash
    if (n.IsScalar() && !n.Scalar().empty()) {
      f.name = f.label = n.Scalar();
      if (!reg.contains(f.name)) throw InputError(e_.file, line, at, unknown_name("formulation", f.name, known));
    } else if (n.IsMap()) {
      const YamlMap m(n, e_.file, at);
      f.name = m.string("name");
      if (!reg.contains(f.name)) m.fail("name", unknown_name("formulation", f.name, known));
      f.label = f.name;
      if (const YamlNode label = m.raw("label"); label && !label.IsNull()) {
        f.label = m.string("label");
        label_key = m.key_path("label");
        if (f.label.empty() || f.label.find_first_not_of(kLabelChars) != std::string::npos)
          m.fail("label", fmt::format("'{}' must be a name made of letters, digits, '_', '-' and '.'", f.label));
      }
      if (const YamlNode set = m.raw("set"); set && !set.IsNull()) {
        if (!set.IsMap() || set.size() == 0)
          m.fail("set", fmt::format("expected a mapping of {}'s options to values, e.g. {{max_combinations: 100000}} "
                                    "(`cti formulations` lists them)",
                                    f.name));
        for (const auto& kv : set) {
          const std::string option = kv.first.Scalar();
          const std::string key = m.key_path("set") + "." + option;
          const int option_line = node_line(kv.first) ? node_line(kv.first) : line;
          if (!kv.second.IsScalar())
            throw InputError(e_.file, option_line, key, "expected a value (a number, a name or true/false)");
          FormulationSetting s{f.name, option, kv.second.Scalar(), e_.file, option_line};
          try {
            reg.validate({s});
          } catch (const InputError& err) {
            throw InputError(e_.file, option_line, key, err.problem());
          }
          f.settings.push_back(std::move(s));
        }
      }
      m.reject_unknown_keys();
    } else {
      throw InputError(e_.file, line, at,
                       "expected a formulation name or {name: NAME, label: LABEL, set: {OPTION: VALUE}}");
    }
    for (size_t j = 0; j < e_.formulations.size(); ++j)
      if (e_.formulations[j].label == f.label)
        throw InputError(e_.file, line, label_key,
                         fmt::format("'{}' is listed twice (also formulations[{}]){}", f.label, j,
                                     f.label == f.name ? "; give each entry of the same formulation its own label" : ""));
    return f;
  }

  // An entry's own option may not also come from `set:` or `sweep:` (one would silently win).
  void check_entry_settings() const {
    struct Given {
      std::string key, where;
      int line;
    };
    std::vector<Given> given;
    for (const FixedValue& v : e_.fixed) given.push_back({v.key, "set." + v.key, v.line});
    for (const SweepAxis& a : e_.sweep)
      for (const std::string& k : a.keys) given.push_back({k, "sweep." + k, a.line});
    for (size_t i = 0; i < e_.formulations.size(); ++i)
      for (const FormulationSetting& s : e_.formulations[i].settings)
        for (const Given& g : given)
          if (g.key == s.key())
            throw InputError(e_.file, s.line, fmt::format("formulations[{}].set.{}", i, s.option),
                             fmt::format("{} is also given by {} (line {}); give it in one place", s.option, g.where,
                                         g.line));
  }

  // Syntax and section of a key path; its leaf is checked when the scenario is read.
  void check_key_path(const std::string& key, const YamlNode& at, const std::string& label) const {
    std::vector<KeySegment> segs;
    try {
      segs = parse_key_path(key);
    } catch (const std::invalid_argument& ex) {
      fail_at(at, label, ex.what());
    }
    const std::string& head = segs.front().name;
    if (std::find(known_sections().begin(), known_sections().end(), head) == known_sections().end())
      fail_at(at, label,
              unknown_name("section", head, known_sections()) +
                  fmt::format("; a key path is SECTION.KEY, e.g. simulation.speed_scale"));
    if (head == "generator") {
      if (!e_.has_generator) fail_at(at, label, "generator keys need a 'generator:' (this experiment reads a scenario file)");
      if (segs.size() != 2 || segs[1].index != KeySegment::kNone)
        fail_at(at, label, "a generator key path is generator.KEY, e.g. generator.threats");
    } else if (segs.size() < 2) {
      fail_at(at, label, fmt::format("'{}' is a section; name a key in it, e.g. {}.KEY", head, head));
    }
  }

  void check_value_node(const YamlNode& v, const std::string& label) const {
    if (!v.IsScalar() && !v.IsSequence())
      fail_at(v, label, "expected a value (a number, a name or a list such as [100, 100])");
  }

  void read_fixed() {
    const YamlNode n = root_.raw("set");
    if (!n || n.IsNull()) return;
    if (!n.IsMap()) root_.fail("set", "expected a mapping of key paths to values, e.g. {simulation.position_noise_std: 0.005}");
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const std::string label = "set." + key;
      check_key_path(key, kv.first, label);
      check_value_node(kv.second, label);
      e_.fixed.push_back({key, param_value(kv.second), node_line(kv.first)});
    }
  }

  static std::vector<std::string> split_keys(const std::string& s) {
    std::vector<std::string> keys;
    std::string cur;
    for (char c : s + ",") {
      if (c == ',') {
        keys.push_back(cur);
        cur.clear();
      } else if (c != ' ' && c != '\t') {
        cur += c;
      }
    }
    return keys;
  }

  void read_sweep() {
    const YamlNode n = root_.raw("sweep");
    if (!n || n.IsNull()) return;
    if (!n.IsMap()) root_.fail("sweep", "expected a mapping of key paths to lists of values, e.g. {planner.k: [5, 10]}");
    std::set<std::string> seen;
    for (const FixedValue& f : e_.fixed) seen.insert(f.key);
    for (const auto& kv : n) {
      SweepAxis axis;
      axis.line = node_line(kv.first);
      const std::string label = "sweep." + kv.first.Scalar();
      axis.keys = split_keys(kv.first.Scalar());
      for (const std::string& key : axis.keys) {
        if (key.empty()) fail_at(kv.first, label, "empty key path in a zipped list 'a, b'");
        check_key_path(key, kv.first, label);
        if (!seen.insert(key).second)
          fail_at(kv.first, label, fmt::format("key path '{}' is given twice (in 'set' or 'sweep')", key));
      }
      const YamlNode values = kv.second;
      if (!values.IsSequence() || values.size() == 0)
        fail_at(kv.first, label, axis.keys.size() == 1 ? "expected a non-empty list of values, e.g. [1, 3, 10]"
                                                       : "expected a non-empty list of value tuples, e.g. [[5, 2], [10, 3]]");
      std::set<std::string> texts;
      for (size_t i = 0; i < values.size(); ++i) {
        const YamlNode v = values[i];
        const std::string vlabel = fmt::format("{}[{}]", label, i);
        std::vector<ParamValue> point;
        if (axis.keys.size() == 1) {
          check_value_node(v, vlabel);
          point.push_back(param_value(v));
        } else {
          if (!v.IsSequence() || v.size() != axis.keys.size())
            fail_at(v.line() > 0 ? v : kv.first, vlabel,
                    fmt::format("expected a list of {} values, one for each of {}", axis.keys.size(), kv.first.Scalar()));
          for (size_t j = 0; j < v.size(); ++j) {
            check_value_node(v[j], vlabel);
            point.push_back(param_value(v[j]));
          }
        }
        std::string whole;
        for (const ParamValue& p : point) whole += p.text + "\x1f";
        if (!texts.insert(whole).second)
          fail_at(v.line() > 0 ? v : kv.first, vlabel, fmt::format("value {} is listed twice", yaml_flow_text(v)));
        axis.points.push_back(std::move(point));
      }
      e_.sweep.push_back(std::move(axis));
    }
  }

  void read_seeds() {
    const YamlNode n = root_.raw("seeds");
    if (!n || n.IsNull()) return;
    e_.seeds.clear();
    if (n.IsScalar()) {
      const int count = root_.integer("seeds");
      if (count < 1 || count > 100000) root_.fail("seeds", fmt::format("a number of seeds must be in 1..100000, got {}", count));
      for (int s = 1; s <= count; ++s) e_.seeds.push_back(s);
      return;
    }
    if (!n.IsSequence() || n.size() == 0) root_.fail("seeds", "expected a number of seeds N (seeds 1..N) or a non-empty list of seeds");
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string label = fmt::format("seeds[{}]", i);
      const std::optional<double> v = n[i].IsScalar() ? parse_number(n[i].Scalar()) : std::nullopt;
      if (!v || *v != std::floor(*v) || *v < 0 || *v > 2e9)
        fail_at(n[i], label, fmt::format("expected a non-negative integer, got '{}'", yaml_flow_text(n[i])));
      const int s = static_cast<int>(*v);
      if (std::find(e_.seeds.begin(), e_.seeds.end(), s) != e_.seeds.end())
        fail_at(n[i], label, fmt::format("seed {} is listed twice", s));
      e_.seeds.push_back(s);
    }
  }

  // Every case is expanded (its scenario built and validated) before the first one runs, so
  // the count is capped before that work starts.
  void check_case_count() const {
    double combos = 1.0;
    std::string axes;
    for (const SweepAxis& a : e_.sweep) {
      combos *= static_cast<double>(a.points.size());
      axes += fmt::format("{} x ", a.points.size());
    }
    const double cases = combos * static_cast<double>(e_.seeds.size()) * static_cast<double>(e_.formulations.size());
    if (cases > static_cast<double>(limits::kMaxExperimentCases))
      root_.fail(e_.sweep.empty() ? "seeds" : "sweep",
                 fmt::format("{}{} seeds x {} formulations = {:.0f} cases, more than the {} an experiment file may "
                             "have: split it into several files",
                             axes, e_.seeds.size(), e_.formulations.size(), cases, limits::kMaxExperimentCases));
  }

  void read_max_jobs() {
    if (!root_.has("max_jobs")) {
      root_.raw("max_jobs");  // known, so that a misspelling is told about it
      return;
    }
    const int n = root_.integer("max_jobs");
    if (n < 1) root_.fail("max_jobs", fmt::format("must be >= 1, got {}", n));
    e_.max_jobs = n;
  }

  std::vector<std::string> metric_names(const std::vector<MetricInfo>& infos) const {
    std::vector<std::string> names;
    for (const MetricInfo& m : infos) names.push_back(m.name);
    return names;
  }

  // Checks every name of the list under `key` against `known`.
  void check_names(const YamlMap& m, const std::string& key, const std::vector<std::string>& names,
                   const std::vector<std::string>& known, const std::string& what) const {
    const YamlNode n = m.raw(key);
    for (size_t i = 0; i < names.size(); ++i)
      if (std::find(known.begin(), known.end(), names[i]) == known.end())
        throw InputError(e_.file, node_line(n[i]), fmt::format("{}[{}]", m.key_path(key), i),
                         unknown_name(what, names[i], known) + (what == "metric" ? fmt::format(" for mode {}", to_string(e_.mode)) : ""));
  }

  void read_metrics() {
    const std::vector<std::string> known = metric_names(case_metrics(e_.mode));
    e_.metrics = name_list(root_, "metrics", false);
    check_names(root_, "metrics", e_.metrics, known, "metric");
    if (!root_.has("metrics")) {
      e_.metrics = e_.mode == ExperimentMode::Plan
                       ? std::vector<std::string>{"team_cost", "tot_s", "plan_ms", "communication_bytes"}
                       : std::vector<std::string>{"tot_spread_s", "tot_error_max_s", "hits", "exposure",
                                                  "min_threat_distance", "replans", "planner_ms_mean"};
    } else if (e_.metrics.empty()) {
      root_.fail("metrics", "list at least one metric");
    }
    e_.vehicle_metrics = name_list(root_, "vehicle_metrics", false);
    check_names(root_, "vehicle_metrics", e_.vehicle_metrics, metric_names(vehicle_metrics(e_.mode)), "vehicle metric");
    if (e_.vehicle_metrics.empty()) e_.vehicle_metrics = metric_names(vehicle_metrics(e_.mode));
  }

  std::vector<std::string> group_keys_known() const {
    std::vector<std::string> k{"formulation"};
    for (const std::string& s : e_.sweep_keys()) k.push_back(s);
    return k;
  }

  void read_grouping() {
    const std::vector<std::string> known = group_keys_known();
    e_.group_by = name_list(root_, "group_by", false);
    check_names(root_, "group_by", e_.group_by, known, "group_by key (use 'formulation' or a swept key path)");
    if (!root_.has("group_by")) {
      // The formulation is a column when there is a choice of them (or nothing else to group by).
      e_.group_by = e_.sweep_keys();
      if (e_.formulations.size() > 1 || e_.group_by.empty()) e_.group_by.insert(e_.group_by.begin(), "formulation");
    }
    const std::string stat = root_.string_or("statistic", "mean_std");
    if (stat == "mean_std") e_.statistic = Statistic::MeanStd;
    else if (stat == "median_iqr") e_.statistic = Statistic::MedianIqr;
    else root_.fail("statistic", fmt::format("must be 'mean_std' or 'median_iqr', got '{}'", stat));
  }

  // {key: value or [values]} -> CaseCondition; keys are 'formulation' or swept keys, and
  // values must be among the key's listed values (a typo would silently match nothing).
  CaseCondition read_condition(const YamlNode& n, const std::string& label) const {
    if (!n.IsMap() || n.size() == 0)
      fail_at(n, label, "expected a mapping of keys to values, e.g. {formulation: centralized-enum, planner.k: 10}");
    CaseCondition c;
    c.line = node_line(n);
    const std::vector<std::string> known = group_keys_known();
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const std::string klabel = label + "." + key;
      if (std::find(known.begin(), known.end(), key) == known.end())
        fail_at(kv.first, klabel, unknown_name("key", key, known) + "; conditions name 'formulation' or swept keys");
      const std::vector<std::string> listed = e_.key_values(key);
      std::vector<std::string> values;
      auto add = [&](const YamlNode& v) {
        const std::string t = yaml_flow_text(v);
        if (std::find(listed.begin(), listed.end(), t) == listed.end()) {
          std::string all;
          for (const std::string& l : listed) all += (all.empty() ? "" : ", ") + l;
          fail_at(v.line() > 0 ? v : kv.first, klabel, fmt::format("'{}' is not one of its values ({})", t, all));
        }
        values.push_back(t);
      };
      // A list is a set of values unless the key's own values are lists.
      const bool values_are_lists = !listed.empty() && listed.front().rfind('[', 0) == 0;
      if (kv.second.IsSequence() && !values_are_lists) {
        for (size_t i = 0; i < kv.second.size(); ++i) add(kv.second[i]);
      } else {
        add(kv.second);
      }
      c.any_of.emplace_back(key, values);
    }
    return c;
  }

  std::vector<CaseCondition> read_conditions(const YamlNode& n, const std::string& label) const {
    std::vector<CaseCondition> out;
    if (!n || n.IsNull()) return out;
    if (n.IsMap()) {
      out.push_back(read_condition(n, label));
    } else if (n.IsSequence()) {
      for (size_t i = 0; i < n.size(); ++i) out.push_back(read_condition(n[i], fmt::format("{}[{}]", label, i)));
    } else {
      fail_at(n, label, "expected a mapping or a list of mappings of keys to values");
    }
    return out;
  }

  void read_exclude() { e_.exclude = read_conditions(root_.raw("exclude"), "exclude"); }

  void read_tables() {
    const std::vector<std::string> tables = name_list(root_, "tables", false);
    check_names(root_, "tables", tables, {"groups", "vehicles"}, "table");
    if (root_.has("tables")) {
      e_.table_groups = std::find(tables.begin(), tables.end(), "groups") != tables.end();
      e_.table_vehicles = std::find(tables.begin(), tables.end(), "vehicles") != tables.end();
    }
  }

  bool numeric_positive_key(const std::string& key) const {
    const std::vector<std::string> values = e_.key_values(key);
    for (const std::string& v : values) {
      const std::optional<double> x = parse_number(v);
      if (!x || !(*x > 0.0)) return false;
    }
    return !values.empty();
  }

  void read_versus() {
    const auto m = root_.optional_map("versus");
    if (!m) return;
    VersusSpec v;
    v.baseline = m->string("baseline");
    const std::vector<std::string> labels = e_.formulation_labels();
    if (std::find(labels.begin(), labels.end(), v.baseline) == labels.end())
      m->fail("baseline", unknown_name("baseline formulation", v.baseline, labels) + " (must be one of 'formulations')");
    if (e_.formulations.size() < 2) m->fail("baseline", "a comparison needs at least two formulations");
    if (std::find(e_.group_by.begin(), e_.group_by.end(), "formulation") == e_.group_by.end())
      m->fail("baseline", "a comparison needs 'formulation' in group_by");
    const std::vector<std::string> known = metric_names(case_metrics(e_.mode));
    v.ratio = name_list(*m, "ratio", false);
    check_names(*m, "ratio", v.ratio, known, "metric");
    v.relative_difference = name_list(*m, "relative_difference", false);
    check_names(*m, "relative_difference", v.relative_difference, known, "metric");
    if (v.ratio.empty() && v.relative_difference.empty()) m->fail("ratio", "list metrics under 'ratio' or 'relative_difference'");
    m->reject_unknown_keys();
    e_.versus = v;
  }

  void read_growth() {
    const auto list = root_.sequence_of_maps("growth", true);
    const std::vector<std::string> known = metric_names(case_metrics(e_.mode));
    for (const YamlMap& g : list) {
      GrowthSpec spec;
      spec.x = g.string("x");
      if (std::find(e_.group_by.begin(), e_.group_by.end(), spec.x) == e_.group_by.end())
        g.fail("x", unknown_name("group_by key", spec.x, e_.group_by));
      if (!numeric_positive_key(spec.x)) g.fail("x", fmt::format("'{}' must take positive numbers to fit a log-log slope", spec.x));
      spec.metrics = name_list(g, "metrics", true);
      check_names(g, "metrics", spec.metrics, known, "metric");
      g.reject_unknown_keys();
      e_.growth.push_back(spec);
    }
  }

  void read_figures() {
    const auto list = root_.sequence_of_maps("figures", true);
    const std::vector<std::string> known = metric_names(case_metrics(e_.mode));
    std::set<std::string> names;
    for (const YamlMap& f : list) {
      ChartSpec c;
      c.name = f.string("name");
      if (c.name.empty() || c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
        f.fail("name", fmt::format("'{}' must be a file name made of letters, digits, '_' and '-'", c.name));
      if (!names.insert(c.name).second) f.fail("name", fmt::format("figure name '{}' is used twice", c.name));
      c.title = f.string_or("title", "");
      c.x = f.string("x");
      if (std::find(e_.group_by.begin(), e_.group_by.end(), c.x) == e_.group_by.end())
        f.fail("x", unknown_name("group_by key", c.x, e_.group_by));
      c.y = f.string("y");
      if (std::find(known.begin(), known.end(), c.y) == known.end()) f.fail("y", unknown_name("metric", c.y, known));
      c.series = name_list(f, "series", false);
      std::vector<std::string> others;
      for (const std::string& k : e_.group_by)
        if (k != c.x) others.push_back(k);
      check_names(f, "series", c.series, others, "series key (a group_by key other than x)");
      if (!f.has("series")) c.series = others;
      c.log_x = f.boolean_or("log_x", false);
      c.log_y = f.boolean_or("log_y", false);
      if (c.log_x && !numeric_positive_key(c.x)) f.fail("log_x", fmt::format("'{}' must take positive numbers for a log axis", c.x));
      f.reject_unknown_keys();
      e_.figures.push_back(c);
    }
  }

  void read_case_figures() {
    const auto m = root_.optional_map("case_figures");
    if (!m) return;
    const std::vector<std::string> kinds = e_.mode == ExperimentMode::Simulate
                                               ? std::vector<std::string>{"map", "range"}
                                               : std::vector<std::string>{"map", "coordination"};
    e_.case_figures.kinds = name_list(*m, "kinds", true);
    check_names(*m, "kinds", e_.case_figures.kinds, kinds, "case figure");
    e_.case_figures.where = read_conditions(m->raw("where"), "case_figures.where");
    m->reject_unknown_keys();
  }

  YamlMap root_;
  Experiment& e_;
};

}  // namespace

std::vector<KeySegment> parse_key_path(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("empty key path");
  std::vector<KeySegment> segs;
  size_t pos = 0;
  while (true) {
    const size_t dot = path.find('.', pos);
    const std::string part = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    KeySegment seg;
    const size_t lb = part.find('[');
    seg.name = part.substr(0, lb);
    if (seg.name.empty() || seg.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
      throw std::invalid_argument(fmt::format("'{}' is not a key path (SECTION.KEY, LIST[INDEX].KEY or LIST[*].KEY)", path));
    if (lb != std::string::npos) {
      if (part.back() != ']') throw std::invalid_argument(fmt::format("'{}': an index is written [N] or [*]", path));
      const std::string idx = part.substr(lb + 1, part.size() - lb - 2);
      if (idx == "*") {
        seg.index = KeySegment::kAll;
      } else {
        if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || idx.size() > 7)
          throw std::invalid_argument(fmt::format("'{}': an index is written [N] or [*]", path));
        seg.index = std::stoi(idx);
      }
    }
    segs.push_back(seg);
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  return segs;
}

Experiment load_experiment_from_string(const std::string& text, const std::string& name, const std::string& base_dir) {
  Experiment e;
  e.file = name;
  e.text = text;
  const YamlNode root = parse_yaml_text(text, name);
  ExperimentReader(root, e).read(base_dir);
  return e;
}

Experiment load_experiment(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open experiment file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::filesystem::path p(file);
  return load_experiment_from_string(ss.str(), file, p.has_parent_path() ? p.parent_path().string() : ".");
}

}  // namespace cti
