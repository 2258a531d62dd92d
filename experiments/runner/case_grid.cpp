#include "experiments/runner/case_grid.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "core/model/input_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/model/yaml_fields.hpp"
#include "experiments/runner/scenario_generator.hpp"
#include "experiments/runner/scenario_override.hpp"
#include "experiments/runner/yaml_cpp_bridge.hpp"
#include "formulations/builtin.hpp"

namespace cti {

namespace {

// FNV-1a, 64 bits: stable across runs, compilers and machines (unlike std::hash).
class StableHash {
 public:
  StableHash& add(const std::string& s) {
    for (unsigned char c : s) h_ = (h_ ^ c) * 1099511628211ull;
    h_ = (h_ ^ 0x1f) * 1099511628211ull;  // field separator
    return *this;
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 1469598103934665603ull;
};

using Params = std::vector<std::pair<std::string, ParamValue>>;

[[noreturn]] void rethrow_for_case(const Experiment& e, const ExperimentCase& c,
                                   const std::vector<ScenarioOverride>& overrides, const InputError& err) {
  for (const bool sibling : {false, true})
    for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
      for (const std::string& a : it->affects)
        if (key_matches(a, err.key(), sibling))
          throw InputError(e.file, it->line, it->origin,
                           err.problem().rfind("unknown key", 0) == 0 ? err.problem()
                                                                       : fmt::format("value {}: {}", it->text, err.problem()));
  if (err.file() == e.file) throw err;
  // Not caused by one value: name the case so the user can find it.
  if (e.has_generator)
    throw InputError(e.file, e.generator_line, "generator",
                     fmt::format("{}{} (case {})", err.key().empty() || err.key() == "generator" ? "" : err.key() + ": ",
                                 err.problem(), c.label()));
  throw InputError(err.file(), err.line(), err.key(), fmt::format("{} (case {})", err.problem(), c.label()));
}

// What every case of the experiment shares: name, mode, scenario or generator, fixed values.
std::string fingerprint(const Experiment& e) {
  StableHash h;
  h.add("cti-experiment-v1").add(e.name).add(to_string(e.mode));
  if (e.has_generator) {
    h.add(yaml_flow_text(parse_yaml_text(e.text, e.file)["generator"]));
  } else {
    h.add(YAML::Dump(parse_editable_yaml(e.scenario_text, e.scenario_file)));
  }
  for (const FixedValue& f : e.fixed) h.add(f.key).add(f.value.text);
  return fmt::format("{:016x}", h.value());
}

// Every combination of axis points, as a point index per axis (the first axis varies slowest).
std::vector<std::vector<size_t>> sweep_combinations(const Experiment& e) {
  std::vector<std::vector<size_t>> combos{{}};
  for (const SweepAxis& a : e.sweep) {
    std::vector<std::vector<size_t>> next;
    for (const auto& c : combos)
      for (size_t i = 0; i < a.points.size(); ++i) {
        auto d = c;
        d.push_back(i);
        next.push_back(d);
      }
    combos = std::move(next);
  }
  return combos;
}

// The swept values of a combination, in sweep order.
Params combination_params(const Experiment& e, const std::vector<size_t>& combo) {
  Params params;
  for (size_t a = 0; a < e.sweep.size(); ++a)
    for (size_t j = 0; j < e.sweep[a].keys.size(); ++j)
      params.emplace_back(e.sweep[a].keys[j], e.sweep[a].points[combo[a]][j]);
  return params;
}

// The values a combination writes into its scenario: the fixed ones, then the swept ones.
std::vector<ScenarioOverride> combination_overrides(const Experiment& e, const std::vector<size_t>& combo) {
  std::vector<ScenarioOverride> overrides;
  for (const FixedValue& f : e.fixed)
    overrides.push_back({f.key, f.value.node, f.value.text, "set." + f.key, f.line, {f.key}});
  for (size_t a = 0; a < e.sweep.size(); ++a) {
    const SweepAxis& axis = e.sweep[a];
    std::string origin = "sweep.";
    for (size_t j = 0; j < axis.keys.size(); ++j) origin += (j ? ", " : "") + axis.keys[j];
    for (size_t j = 0; j < axis.keys.size(); ++j) {
      const ParamValue& v = axis.points[combo[a]][j];
      overrides.push_back({axis.keys[j], v.node, v.text, origin, axis.line, {axis.keys[j]}});
    }
  }
  for (ScenarioOverride& o : overrides)
    if (o.key == "simulation.latency") o.affects = {"simulation.latency", "simulation.latency_s", "simulation.latency_factor"};
  return overrides;
}

// The seed: experiment name, Monte Carlo seed and generator values only (common random numbers
// across formulations, planner and simulation settings).
unsigned case_seed(const Experiment& e, int mc_seed, const Params& params) {
  StableHash sh;
  sh.add("cti-seed-v1").add(e.name).add(std::to_string(mc_seed));
  for (const auto& [k, v] : params)
    if (k.rfind("generator.", 0) == 0) sh.add(k).add(v.text);
  return static_cast<unsigned>(sh.value() % 1000000000ull);
}

bool excluded(const Experiment& e, const ExperimentCase& c) {
  bool out = false;
  for (const CaseCondition& x : e.exclude) out |= matches(x, c);
  return out;
}

// Does some formulation of this seed's cases escape the exclusions? (A seed whose cases are all
// excluded needs no scenario.) Leaves proto.formulation at the last entry's label: the case an
// error in its scenario names.
bool any_formulation_runs(const Experiment& e, ExperimentCase& proto) {
  bool any = false;
  for (const FormulationEntry& f : e.formulations) {
    proto.formulation = f.label;
    any |= !excluded(e, proto);
  }
  return any;
}

// The scenario of a case, built from the scenario file or the generator with the overrides
// written in, and validated; an error is traced back to the value that caused it.
std::shared_ptr<const Scenario> case_scenario(const Experiment& e, const YamlNode& exp_root, bool user_seed,
                                              const ExperimentCase& proto,
                                              const std::vector<ScenarioOverride>& overrides) {
  try {
    YAML::Node doc;
    if (e.has_generator) {
      // The generator mapping with its swept values, read as strictly as the file itself.
      const YamlNode original = exp_root["generator"];
      // The last override of a key wins; a key the file does not give is added at the end.
      std::vector<std::pair<std::string, const YAML::Node*>> values;
      for (const auto& kv : original) values.emplace_back(kv.first.Scalar(), nullptr);
      for (const ScenarioOverride& o : overrides) {
        if (o.key.rfind("generator.", 0) != 0) continue;
        const std::string key = o.key.substr(10);
        auto it = std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == key; });
        if (it == values.end()) values.emplace_back(key, &o.value);
        else it->second = &o.value;
      }
      YamlDocumentBuilder b(e.file);
      b.begin_map(original.line());
      for (size_t i = 0; i < values.size(); ++i) {
        const YamlNode::Entry kv = original.entry(i);  // the file's entries come first
        if (kv.first) b.append(kv.first);
        else b.scalar(values[i].first, false, 0);
        if (values[i].second) copy_into(b, *values[i].second);
        else b.append(kv.second);
      }
      b.end();
      const GeneratorParams gp = read_generator_params(YamlMap(b.finish(), e.file, "generator"));
      doc = generate_scenario_document(gp, proto.seed, fmt::format("{}-{}", e.name, proto.seed));
    } else {
      doc = parse_editable_yaml(e.scenario_text, e.scenario_file);
    }
    if (!user_seed) set_key_path(doc, parse_key_path("simulation.seed"), YAML::Node(std::to_string(proto.seed)));
    for (const ScenarioOverride& o : overrides) {
      if (o.key.rfind("generator.", 0) == 0) continue;
      try {
        apply_override(doc, o);
      } catch (const std::invalid_argument& ex) {
        throw InputError(e.file, o.line, o.origin, fmt::format("value {}: {}", o.text, ex.what()));
      }
    }
    auto scenario = std::make_shared<const Scenario>(
        scenario_from_yaml(from_yaml_cpp(doc, e.has_generator ? "<generated scenario>" : e.scenario_file),
                           e.has_generator ? "<generated scenario>" : e.scenario_file));
    builtin_formulations().validate(scenario->formulation_options);
    return scenario;
  } catch (const InputError& err) {
    rethrow_for_case(e, proto, overrides, err);
  }
}

std::string case_id(const std::string& base_fingerprint, const FormulationEntry& f, const ExperimentCase& c) {
  StableHash h;
  h.add("cti-case-v1").add(base_fingerprint).add(f.label);
  // A bare name hashes as it always did, so that earlier records still match.
  if (!f.plain()) {
    h.add(f.name);
    for (const FormulationSetting& s : f.settings) h.add(s.option).add(s.value);
  }
  for (const auto& [k, v] : c.params) h.add(k).add(v.text);
  h.add(std::to_string(c.mc_seed));
  return fmt::format("{:016x}", h.value());
}

}  // namespace

std::string ExperimentCase::value(const std::string& key) const {
  if (key == "formulation") return formulation;
  for (const auto& [k, v] : params)
    if (k == key) return v.text;
  return "";
}

std::string ExperimentCase::label() const {
  std::string s = formulation;
  for (const auto& [k, v] : params) s += fmt::format(", {}={}", k, v.text);
  return s + fmt::format(", seed {}", mc_seed);
}

bool matches(const CaseCondition& cond, const ExperimentCase& c) {
  for (const auto& [key, values] : cond.any_of)
    if (std::find(values.begin(), values.end(), c.value(key)) == values.end()) return false;
  return true;
}

std::vector<std::string> group_values(const Experiment& e, const ExperimentCase& c) {
  std::vector<std::string> v;
  for (const std::string& k : e.group_by) v.push_back(c.value(k));
  return v;
}

std::vector<ExperimentCase> expand_cases(const Experiment& e) {
  const std::string base_fingerprint = fingerprint(e);
  const YamlNode exp_root = parse_yaml_text(e.text, e.file);
  bool user_seed = false;
  for (const FixedValue& f : e.fixed) user_seed |= f.key == "simulation.seed";
  for (const std::string& k : e.sweep_keys()) user_seed |= k == "simulation.seed";

  std::vector<ExperimentCase> cases;
  std::set<std::string> ids;
  // Scenarios depend on the combination and the seed, not on the formulation: built once.
  for (const auto& combo : sweep_combinations(e)) {
    const Params params = combination_params(e, combo);
    const std::vector<ScenarioOverride> overrides = combination_overrides(e, combo);

    // One prototype per seed (its scenario), then the cases: formulation, then seed.
    std::vector<ExperimentCase> protos;
    for (size_t si = 0; si < e.seeds.size(); ++si) {
      ExperimentCase proto;
      proto.params = params;
      proto.mc_seed = e.seeds[si];
      proto.mc_index = si;
      proto.seed = case_seed(e, proto.mc_seed, params);
      if (any_formulation_runs(e, proto)) proto.scenario = case_scenario(e, exp_root, user_seed, proto, overrides);
      protos.push_back(std::move(proto));
    }

    for (size_t fi = 0; fi < e.formulations.size(); ++fi)
      for (const ExperimentCase& proto : protos) {
        if (!proto.scenario) continue;
        const FormulationEntry& f = e.formulations[fi];
        ExperimentCase c = proto;
        c.formulation = f.label;
        c.formulation_index = fi;
        if (excluded(e, c)) continue;
        c.id = case_id(base_fingerprint, f, c);
        if (!ids.insert(c.id).second)
          throw InputError(e.file, 0, "sweep", fmt::format("two cases have the same definition ({})", c.label()));
        cases.push_back(std::move(c));
      }
  }
  for (size_t i = 0; i < cases.size(); ++i) cases[i].index = i;
  if (cases.empty())
    throw InputError(e.file, e.formulations_line, "exclude", "every case of the grid is excluded: nothing to run");
  return cases;
}

std::vector<size_t> representative_cases(const Experiment& e, const std::vector<ExperimentCase>& cases) {
  std::vector<size_t> out;
  if (e.case_figures.kinds.empty()) return out;
  std::map<std::vector<std::string>, size_t> best;
  std::vector<std::vector<std::string>> order;
  for (const ExperimentCase& c : cases) {
    bool selected = e.case_figures.where.empty();
    for (const CaseCondition& w : e.case_figures.where) selected |= matches(w, c);
    if (!selected) continue;
    const auto g = group_values(e, c);
    const auto it = best.find(g);
    if (it == best.end()) {
      best[g] = c.index;
      order.push_back(g);
    } else if (c.mc_index < cases[it->second].mc_index) {
      it->second = c.index;
    }
  }
  for (const auto& g : order) out.push_back(best[g]);
  return out;
}

}  // namespace cti
