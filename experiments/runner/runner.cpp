#include "experiments/runner/runner.hpp"

#include "experiments/runner/peak_memory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/model/input_error.hpp"
#include "core/model/number_text.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "core/model/yaml_fields.hpp"
#include "experiments/figures/figures.hpp"
#include "experiments/replay/replay_html.hpp"
#include "experiments/records/csv.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/records/simulation_csv.hpp"
#include "experiments/records/timestamp.hpp"
#include "experiments/runner/metrics.hpp"
#include "experiments/runner/scenario_generator.hpp"
#include "experiments/figures/simulation_figures.hpp"
#include "core/planning/combination_limit_error.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/plan_failure.hpp"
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

// ---------------------------------------------------------------------------------------------
// Key paths written into YAML documents.

// One value written into a document, and where it came from (for error messages).
struct Override {
  std::string key;
  YAML::Node value;
  std::string text;
  std::string origin;  // "sweep.simulation.speed_scale" or "set.planner.k"
  int line = 0;
  std::vector<std::string> affects;  // scenario keys the value lands in
};

void set_path(YAML::Node node, const std::vector<KeySegment>& segs, size_t i, const YAML::Node& value,
              const std::string& path) {
  const KeySegment& seg = segs[i];
  const bool last = i + 1 == segs.size();
  const std::string here = [&] {
    std::string s;
    for (size_t j = 0; j <= i; ++j) s += (j ? "." : "") + segs[j].name;
    return s;
  }();
  if (!node.IsMap()) throw std::invalid_argument(fmt::format("'{}' is not inside a mapping", here));
  if (seg.index == KeySegment::kNone) {
    if (last) {
      node[seg.name] = YAML::Clone(value);
      return;
    }
    YAML::Node child = node[seg.name];
    if (!child || child.IsNull()) {
      node[seg.name] = YAML::Node(YAML::NodeType::Map);
      child = node[seg.name];
    }
    if (!child.IsMap()) throw std::invalid_argument(fmt::format("'{}' is not a mapping, so it has no key '{}'", here, segs[i + 1].name));
    set_path(child, segs, i + 1, value, path);
    return;
  }
  YAML::Node list = node[seg.name];
  if (!list || !list.IsSequence()) throw std::invalid_argument(fmt::format("'{}' is not a list in the scenario", here));
  auto apply = [&](size_t k) {
    if (last) {
      list[k] = YAML::Clone(value);
    } else {
      set_path(list[k], segs, i + 1, value, path);
    }
  };
  if (seg.index == KeySegment::kAll) {
    for (size_t k = 0; k < list.size(); ++k) apply(k);
  } else {
    if (static_cast<size_t>(seg.index) >= list.size())
      throw std::invalid_argument(fmt::format("index {} is out of range: '{}' has {} entries", seg.index, here, list.size()));
    apply(static_cast<size_t>(seg.index));
  }
}

void set_path(YAML::Node doc, const std::vector<KeySegment>& segs, const YAML::Node& value, const std::string& path) {
  set_path(doc, segs, 0, value, path);
}

// Writes an override into a scenario document; `simulation.latency` also takes a number of
// seconds (fixed latency) and measured:FACTOR.
void apply_override(YAML::Node doc, const Override& o) {
  if (o.key == "simulation.latency" && o.value.IsScalar()) {
    const std::string t = o.value.Scalar();
    if (parse_number(t)) {
      set_path(doc, parse_key_path("simulation.latency"), YAML::Node("fixed"), o.key);
      set_path(doc, parse_key_path("simulation.latency_s"), o.value, o.key);
      return;
    }
    if (t.rfind("measured:", 0) == 0) {
      set_path(doc, parse_key_path("simulation.latency"), YAML::Node("measured"), o.key);
      set_path(doc, parse_key_path("simulation.latency_factor"), YAML::Node(t.substr(9)), o.key);
      return;
    }
  }
  set_path(doc, parse_key_path(o.key), o.value, o.key);
}

// Does the scenario key of an error fall under an override's key path (`sibling`: or next to
// it in the same mapping, as v_min is to v_max)?
bool key_matches(const std::string& pattern, const std::string& key, bool sibling) {
  std::vector<KeySegment> p, k;
  try {
    p = parse_key_path(pattern);
    k = parse_key_path(key);
  } catch (const std::invalid_argument&) {
    return false;
  }
  if (sibling) {
    if (p.size() < 2 || p.size() != k.size()) return false;
    p.pop_back(), k.pop_back();
  }
  if (p.size() > k.size()) return false;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i].name != k[i].name) return false;
    if (p[i].index == KeySegment::kAll || p[i].index == k[i].index) continue;
    if (i + 1 == p.size() && p[i].index == KeySegment::kNone) continue;  // "vehicles" covers "vehicles[2]"
    return false;
  }
  return true;
}

[[noreturn]] void rethrow_for_case(const Experiment& e, const ExperimentCase& c, const std::vector<Override>& overrides,
                                   const InputError& err) {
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

std::string fingerprint(const Experiment& e) {
  StableHash h;
  h.add("cti-experiment-v1").add(e.name).add(to_string(e.mode));
  if (e.has_generator) {
    h.add(yaml_flow_text(parse_yaml_text(e.text, e.file)["generator"]));
  } else {
    h.add(YAML::Dump(parse_yaml_text(e.scenario_text, e.scenario_file)));
  }
  for (const FixedValue& f : e.fixed) h.add(f.key).add(f.value.text);
  return fmt::format("{:016x}", h.value());
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Cases.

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
  const YAML::Node exp_root = parse_yaml_text(e.text, e.file);
  bool user_seed = false;
  for (const FixedValue& f : e.fixed) user_seed |= f.key == "simulation.seed";
  for (const std::string& k : e.sweep_keys()) user_seed |= k == "simulation.seed";

  // The grid: every combination of axis points (the first axis varies slowest).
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

  std::vector<ExperimentCase> cases;
  std::set<std::string> ids;
  // Scenarios depend on the combination and the seed, not on the formulation: built once.
  for (const auto& combo : combos) {
    std::vector<std::pair<std::string, ParamValue>> params;
    std::vector<Override> overrides;
    for (const FixedValue& f : e.fixed)
      overrides.push_back({f.key, f.value.node, f.value.text, "set." + f.key, f.line, {f.key}});
    for (size_t a = 0; a < e.sweep.size(); ++a) {
      const SweepAxis& axis = e.sweep[a];
      std::string origin = "sweep.";
      for (size_t j = 0; j < axis.keys.size(); ++j) origin += (j ? ", " : "") + axis.keys[j];
      for (size_t j = 0; j < axis.keys.size(); ++j) {
        const ParamValue& v = axis.points[combo[a]][j];
        params.emplace_back(axis.keys[j], v);
        overrides.push_back({axis.keys[j], v.node, v.text, origin, axis.line, {axis.keys[j]}});
      }
    }
    for (Override& o : overrides)
      if (o.key == "simulation.latency") o.affects = {"simulation.latency", "simulation.latency_s", "simulation.latency_factor"};

    // One prototype per seed (its scenario), then the cases: formulation, then seed.
    std::vector<ExperimentCase> protos;
    for (size_t si = 0; si < e.seeds.size(); ++si) {
      ExperimentCase proto;
      proto.params = params;
      proto.mc_seed = e.seeds[si];
      proto.mc_index = si;
      // The seed: experiment name, Monte Carlo seed and generator values only (common random
      // numbers across formulations, planner and simulation settings).
      StableHash sh;
      sh.add("cti-seed-v1").add(e.name).add(std::to_string(proto.mc_seed));
      for (const auto& [k, v] : params)
        if (k.rfind("generator.", 0) == 0) sh.add(k).add(v.text);
      proto.seed = static_cast<unsigned>(sh.value() % 1000000000ull);

      // A seed whose cases are all excluded needs no scenario.
      bool any = false;
      for (const FormulationEntry& f : e.formulations) {
        proto.formulation = f.label;
        bool excluded = false;
        for (const CaseCondition& x : e.exclude) excluded |= matches(x, proto);
        any |= !excluded;
      }
      if (any) {
        try {
          YAML::Node doc;
          if (e.has_generator) {
            // The generator mapping with its swept values, read as strictly as the file itself.
            const YAML::Node original = exp_root["generator"];
            YAML::Node gen(YAML::NodeType::Map);
            for (const auto& kv : original) gen[kv.first.Scalar()] = kv.second;
            for (const Override& o : overrides)
              if (o.key.rfind("generator.", 0) == 0) gen[o.key.substr(10)] = YAML::Clone(o.value);
            const GeneratorParams gp = read_generator_params(YamlMap(gen, e.file, "generator"));
            doc = generate_scenario_document(gp, proto.seed, fmt::format("{}-{}", e.name, proto.seed));
          } else {
            doc = parse_yaml_text(e.scenario_text, e.scenario_file);
          }
          if (!user_seed) set_path(doc, parse_key_path("simulation.seed"), YAML::Node(std::to_string(proto.seed)), "");
          for (const Override& o : overrides) {
            if (o.key.rfind("generator.", 0) == 0) continue;
            try {
              apply_override(doc, o);
            } catch (const std::invalid_argument& ex) {
              throw InputError(e.file, o.line, o.origin, fmt::format("value {}: {}", o.text, ex.what()));
            }
          }
          proto.scenario = std::make_shared<const Scenario>(
              scenario_from_yaml(doc, e.has_generator ? "<generated scenario>" : e.scenario_file));
          builtin_formulations().validate(proto.scenario->formulation_options);
        } catch (const InputError& err) {
          rethrow_for_case(e, proto, overrides, err);
        }
      }
      protos.push_back(std::move(proto));
    }

    for (size_t fi = 0; fi < e.formulations.size(); ++fi)
      for (const ExperimentCase& proto : protos) {
        if (!proto.scenario) continue;
        const FormulationEntry& f = e.formulations[fi];
        ExperimentCase c = proto;
        c.formulation = f.label;
        c.formulation_index = fi;
        bool excluded = false;
        for (const CaseCondition& x : e.exclude) excluded |= matches(x, c);
        if (excluded) continue;
        StableHash h;
        h.add("cti-case-v1").add(base_fingerprint).add(f.label);
        // A bare name hashes as it always did, so that earlier records still match.
        if (!f.plain()) {
          h.add(f.name);
          for (const FormulationSetting& s : f.settings) h.add(s.option).add(s.value);
        }
        for (const auto& [k, v] : params) h.add(k).add(v.text);
        h.add(std::to_string(c.mc_seed));
        c.id = fmt::format("{:016x}", h.value());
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

std::string case_slug(const Experiment& e, const ExperimentCase& c) {
  std::string slug;
  for (size_t i = 0; i < e.group_by.size(); ++i) {
    const std::string& k = e.group_by[i];
    const std::string leaf = k.substr(k.find_last_of('.') == std::string::npos ? 0 : k.find_last_of('.') + 1);
    std::string v = c.value(k);
    for (char& ch : v)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '-';
    slug += (slug.empty() ? "" : "_") + (k == "formulation" ? v : leaf + "-" + v);
  }
  return slug.empty() ? "all" : slug;
}

std::string case_figure_path(const Experiment& e, const ExperimentCase& c, const std::string& kind) {
  return fmt::format("figures/case_{}_{}.svg", case_slug(e, c), kind);
}

std::string case_data_dir(const Experiment& e, const ExperimentCase& c) { return "cases/" + case_slug(e, c); }

std::vector<std::string> case_flight_file_names() {
  std::vector<std::string> names = simulation_data_file_names();
  names.push_back(kReplayFileName);
  return names;
}

std::string case_replay_path(const Experiment& e, const ExperimentCase& c) {
  return case_data_dir(e, c) + "/" + kReplayFileName;
}

// ---------------------------------------------------------------------------------------------
// Records.

namespace {

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

}  // namespace

std::string results_csv_header(const Experiment& e) {
  std::string h = "case,status,formulation";
  for (const std::string& k : e.sweep_keys()) h += "," + csv_field(k);
  h += ",mc_seed,seed,wall_s";
  for (const MetricInfo& m : case_metrics(e.mode)) h += "," + m.name;
  return h + ",error\n";
}

std::string record_to_csv_line(const Experiment& e, const CaseRecord& r) {
  std::string line =
      fmt::format("{},{},{}", r.id, r.ok ? "ok" : r.not_run ? "not_run" : "failed", csv_field(r.formulation));
  for (const std::string& k : e.sweep_keys()) {
    std::string v;
    for (const auto& [pk, pv] : r.params)
      if (pk == k) v = pv;
    line += "," + csv_field(v);
  }
  line += fmt::format(",{},{},{:.3f}", r.mc_seed, r.seed, r.wall_s);
  for (const MetricInfo& m : case_metrics(e.mode)) {
    const auto it = r.metrics.find(m.name);
    line += "," + (it == r.metrics.end() ? std::string() : csv_number(it->second));
  }
  return line + "," + csv_field(r.error) + "\n";
}

RunsFile read_runs_file(const std::string& path) {
  RunsFile out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const size_t nl = text.find('\n', pos);
    const bool last = nl == std::string::npos || nl + 1 == text.size();
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    if (nl == std::string::npos) {  // an interrupted write
      out.partial_tail = true;
      break;
    }
    if (!line.empty()) {
      try {
        out.records.push_back(record_from_json(line));
      } catch (const std::invalid_argument& ex) {
        if (last) {
          out.partial_tail = true;
          break;
        }
        throw InputError(path, line_no, "", fmt::format("not a case record ({}); the file is damaged", ex.what()));
      }
    }
    pos = nl + 1;
    out.valid_bytes = pos;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// One case.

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
  } catch (...) {
    r.error = plan_failure_message(std::current_exception());
  }
  if (!r.ok && !r.not_run) r.metrics.clear(), r.vehicles.clear();
  r.wall_s = std::chrono::duration<double>(clock::now() - t_run).count();
  r.finished = utc_now();
  return output;
}

void write_case_files(const std::string& out_dir, const CaseOutput& output) {
  for (const auto& [path, content] : output.files) write_file_atomic(out_dir + "/" + path, content);
}

CaseRecord run_case(const Experiment& e, const ExperimentCase& c, const std::string& figures_out_dir,
                    const std::vector<std::string>& figure_kinds, bool measure_memory) {
  CaseOutput output =
      run_case_output(e, c, figures_out_dir.empty() ? std::vector<std::string>{} : figure_kinds, measure_memory);
  if (!figures_out_dir.empty()) write_case_files(figures_out_dir, output);
  return std::move(output.record);
}

// ---------------------------------------------------------------------------------------------
// The run.

bool RunOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (out_dir.empty()) return fail("an output folder is required");
  if (jobs < 0) return fail(fmt::format("jobs must be >= 1 (or 0 for the hardware concurrency), got {}", jobs));
  if (resume && force) return fail("--resume finishes the run in the folder and --force replaces it: give one of them");
  if (max_cases && *max_cases == 0) return fail("max-cases must be >= 1");
  return true;
}

namespace {

// A file that lines are appended to, each with one write(2) and no buffering, so an
// interruption can only ever cut the last line.
class AppendFile {
 public:
  explicit AppendFile(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(fmt::format("cannot open {} for appending: {}", path, std::strerror(errno)));
  }
  ~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void append(const std::string& line) {
    size_t off = 0;
    while (off < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + off, line.size() - off);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(fmt::format("cannot write {}: {}", path_, std::strerror(errno)));
      }
      off += static_cast<size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

RunOutcome run_experiment(const Experiment& e, const std::vector<ExperimentCase>& cases, const RunOptions& o) {
  namespace fs = std::filesystem;
  using clock = std::chrono::steady_clock;
  std::string why;
  if (!o.IsValid(&why)) throw InputError("cti run", 0, "", why);
  const auto t_start = clock::now();
  RunOutcome out;
  out.total = cases.size();
  out.jobs = o.jobs > 0 ? o.jobs : std::max(1, tbb::info::default_concurrency());
  if (e.max_jobs && *e.max_jobs < out.jobs) {
    out.jobs = *e.max_jobs;
    out.jobs_capped = true;
  }

  ensure_directory(o.out_dir);
  // One writer at a time: the caller's lock (held past the run, while it writes the report), or
  // the run's own.
  std::optional<OutputFolderLock> own_lock;
  if (!o.lock) {
    own_lock.emplace(o.out_dir);
  } else if (o.lock->dir() != o.out_dir) {
    throw std::invalid_argument(fmt::format("run_experiment: the lock given is on {}, not on {}", o.lock->dir(), o.out_dir));
  }
  // Under the lock no one else writes here: a temporary file is what a killed run left.
  remove_stale_temporaries(o.out_dir);
  remove_stale_temporaries(o.out_dir + "/figures");
  {
    std::error_code ec;
    for (fs::directory_iterator it(o.out_dir + "/cases", ec), end; !ec && it != end; it.increment(ec))
      if (it->is_directory(ec)) remove_stale_temporaries(it->path().string());
  }
  const std::string runs_path = o.out_dir + "/runs.jsonl";
  const std::string csv_path = o.out_dir + "/results.csv";
  const std::string copy_path = o.out_dir + "/experiment.yaml";

  std::error_code ec;
  const bool has_runs = fs::exists(runs_path) && fs::file_size(runs_path, ec) > 0;
  std::vector<CaseRecord> earlier;
  if (has_runs && !o.resume && !o.force)
    throw InputError(o.out_dir, 0, "--out",
                     "holds the results of an earlier run (runs.jsonl): add --resume to finish it, or --force to "
                     "replace it");
  if (o.force) {
    for (const char* name : {"runs.jsonl", "results.csv", "summary.md", "manifest.json", "experiment.yaml",
                             "experiment.previous.yaml"})
      fs::remove(o.out_dir + "/" + name, ec);
    if (fs::is_directory(o.out_dir + "/figures"))
      for (const auto& entry : fs::directory_iterator(o.out_dir + "/figures"))
        if (entry.path().extension() == ".svg" || entry.path().extension() == ".png" || entry.path().extension() == ".pdf")
          fs::remove(entry.path(), ec);
    if (fs::is_directory(o.out_dir + "/cases"))
      for (const auto& entry : fs::directory_iterator(o.out_dir + "/cases"))
        if (entry.is_directory())
          for (const std::string& name : case_flight_file_names()) fs::remove(entry.path() / name, ec);
  }
  if (o.resume && fs::exists(runs_path)) {
    RunsFile rf = read_runs_file(runs_path);
    if (rf.partial_tail) {
      // Drop the cut line so that appending starts on a fresh line.
      fs::resize_file(runs_path, rf.valid_bytes, ec);
      if (ec) throw std::runtime_error(fmt::format("cannot truncate {}: {}", runs_path, ec.message()));
      out.dropped_partial_line = true;
    }
    earlier = std::move(rf.records);
    const std::string old_copy = read_text(copy_path);
    if (!old_copy.empty() && old_copy != e.text) {
      out.experiment_changed = true;
      write_file_atomic(o.out_dir + "/experiment.previous.yaml", old_copy);
    }
  }
  write_file_atomic(copy_path, e.text);

  // What is recorded already: the first record of each case id.
  std::unordered_map<std::string, size_t> case_of_id;
  for (const ExperimentCase& c : cases) case_of_id[c.id] = c.index;
  std::vector<std::optional<CaseRecord>> done(cases.size());
  std::set<std::string> seen;
  for (CaseRecord& r : earlier) {
    if (!seen.insert(r.id).second) continue;
    const auto it = case_of_id.find(r.id);
    if (it == case_of_id.end()) {
      ++out.orphans;
      continue;
    }
    done[it->second] = std::move(r);
    ++out.resumed;
  }
  // results.csv mirrors runs.jsonl: rebuilt from it, so a line cut in either file is repaired.
  {
    std::string csv = results_csv_header(e);
    for (const auto& r : done)
      if (r) csv += record_to_csv_line(e, *r);
    write_file_atomic(csv_path, csv);
  }

  std::vector<size_t> pending;
  for (const ExperimentCase& c : cases)
    if (!done[c.index]) pending.push_back(c.index);
  if (o.max_cases && pending.size() > *o.max_cases) pending.resize(*o.max_cases);

  std::vector<bool> representative(cases.size(), false);
  for (size_t i : representative_cases(e, cases)) representative[i] = true;
  if (!e.case_figures.kinds.empty()) ensure_directory(o.out_dir + "/figures");

  AppendFile runs_file(runs_path), csv_file(csv_path);
  std::mutex mu;
  size_t recorded = out.resumed, failed = 0, not_run = 0;
  for (const auto& r : done)
    if (r) failed += failed_case(*r), not_run += r->not_run;
  if (o.on_start) o.on_start(pending.size(), recorded, cases.size());

  // Recording a finished case: one at a time, files first, so a recorded case has its figures.
  auto record_locked = [&](CaseOutput&& output) {
    CaseRecord& r = output.record;
    const size_t index = r.index;
    // A record from another process: of this grid's case, with its swept values in sweep order
    // (the JSON it came as orders them by name).
    if (index >= cases.size() || r.id != cases[index].id)
      throw std::runtime_error(fmt::format("a record came back for case {} (id {}), which is not a case of this grid",
                                           index, r.id));
    r.params.clear();
    for (const auto& [k, v] : cases[index].params) r.params.emplace_back(k, v.text);
    if (done[index]) return false;  // a late copy of a case that was handed out again
    write_case_files(o.out_dir, output);
    runs_file.append(record_to_json_line(r));
    csv_file.append(record_to_csv_line(e, r));
    ++recorded;
    ++out.ran;
    failed += failed_case(r);
    not_run += r.not_run;
    done[index] = std::move(r);
    if (o.on_case_done) {
      CaseProgress p;
      p.done = recorded;
      p.total = cases.size();
      p.ran = out.ran;
      p.to_run = pending.size();
      p.failed = failed;
      p.not_run = not_run;
      p.elapsed_s = std::chrono::duration<double>(clock::now() - t_start).count();
      p.record = &*done[index];
      o.on_case_done(p);
    }
    return true;
  };
  std::atomic<bool> abort{false};
  std::exception_ptr first_error;
  auto fail = [&](std::exception_ptr ex) {
    std::lock_guard<std::mutex> g(mu);
    if (!first_error) first_error = ex;
    abort = true;
  };

  // The queue of pending cases, shared by this process's jobs and the remote runners. A job
  // finding it empty waits while the remote runners are served: a lost runner's cases come back.
  class Handout final : public CaseHandout {
   public:
    Handout(std::vector<size_t> queue, std::mutex& mu, std::function<bool()> stopping,
            std::function<bool(CaseOutput&&)> record, std::function<std::vector<std::string>(size_t)> kinds)
        : queue_(queue.rbegin(), queue.rend()), mu_(mu), stopping_(std::move(stopping)), record_(std::move(record)),
          kinds_(std::move(kinds)) {}
    std::optional<size_t> take() override {
      std::lock_guard<std::mutex> g(mu_);
      return take_locked();
    }
    // For this process's own jobs: waits while the remote runners are served, as a lost
    // runner's cases come back.
    std::optional<size_t> take_local() {
      std::unique_lock<std::mutex> lk(mu_);
      for (;;) {
        if (std::optional<size_t> k = take_locked()) return k;
        if (stopping_() || !serving_) return std::nullopt;
        cv_.wait_for(lk, std::chrono::milliseconds(50));
      }
    }
    size_t remaining() const override {
      std::lock_guard<std::mutex> g(mu_);
      return stopping_() ? 0 : queue_.size();
    }
    void give_back(size_t index) override {
      {
        std::lock_guard<std::mutex> g(mu_);
        queue_.push_back(index);
      }
      cv_.notify_all();
    }
    bool record(CaseOutput&& output) override {
      std::lock_guard<std::mutex> g(mu_);
      return record_(std::move(output));
    }
    std::vector<std::string> figure_kinds(size_t index) const override { return kinds_(index); }
    void serving(bool on) {
      {
        std::lock_guard<std::mutex> g(mu_);
        serving_ = on;
      }
      cv_.notify_all();
    }

   private:
    std::optional<size_t> take_locked() {
      if (stopping_() || queue_.empty()) return std::nullopt;
      const size_t k = queue_.back();
      queue_.pop_back();
      return k;
    }
    std::vector<size_t> queue_;  // next case at the back
    std::mutex& mu_;
    std::condition_variable cv_;
    std::function<bool()> stopping_;
    std::function<bool(CaseOutput&&)> record_;
    std::function<std::vector<std::string>(size_t)> kinds_;
    bool serving_ = false;
  };
  Handout handout(
      pending, mu, [&] { return abort.load() || (o.stop && o.stop->load()); }, record_locked,
      [&](size_t index) { return representative.at(index) ? e.case_figures.kinds : std::vector<std::string>{}; });
  if (o.remote) handout.serving(true);

  auto worker = [&] {
    while (const std::optional<size_t> k = handout.take_local()) {
      const ExperimentCase& c = cases[*k];
      try {
        // Peak memory is the case's only when nothing else runs in this process (rank 0's
        // serving thread allocates only the records and files that come back).
        handout.record(run_case_output(e, c, handout.figure_kinds(c.index), out.jobs == 1));
      } catch (...) {
        fail(std::current_exception());
        return;
      }
    }
  };
  auto run_jobs = [&] {
    // More jobs than cores is allowed (e.g. for I/O-bound planners), so lift TBB's default cap.
    tbb::global_control cap(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(out.jobs));
    tbb::task_arena arena(out.jobs);
    arena.execute([&] {
      tbb::task_group g;
      for (int w = 0; w < out.jobs; ++w) g.run(worker);
      g.wait();
    });
  };
  if (!o.remote) {
    run_jobs();
  } else {
    // This thread serves the remote runners while a thread of its own runs this process's jobs.
    std::thread local(run_jobs);
    try {
      o.remote->serve(handout, [&](const std::string& note) {
        out.notes.push_back(note);
        if (o.on_note) o.on_note(note);
      });
    } catch (...) {
      fail(std::current_exception());
    }
    handout.serving(false);
    local.join();
    size_t remote_cases = 0;
    std::vector<RunnerStats> remote = o.remote->stats();
    for (const RunnerStats& r : remote) remote_cases += r.cases;
    out.processes.push_back({out.jobs, out.ran - std::min(out.ran, remote_cases), false});
    out.processes.insert(out.processes.end(), remote.begin(), remote.end());
  }
  if (first_error) std::rethrow_exception(first_error);

  out.stopped = out.ran < pending.size();
  for (auto& r : done)
    if (r) out.records.push_back(std::move(*r));
  out.failed = out.not_run = 0;
  for (const CaseRecord& r : out.records) out.failed += failed_case(r), out.not_run += r.not_run;
  out.wall_s = std::chrono::duration<double>(clock::now() - t_start).count();
  return out;
}

}  // namespace cti
