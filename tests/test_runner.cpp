// The experiment runner end to end: experiment files, case expansion, parallel runs, records,
// resume after an interruption, rejection of bad files, and the report's statistics.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "core/model/input_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/cluster/cluster.hpp"
#include "experiments/runner/experiment.hpp"
#include "experiments/report/report.hpp"
#include "experiments/commands/run_command.hpp"
#include "experiments/runner/metrics.hpp"
#include "experiments/runner/peak_memory.hpp"
#include "experiments/runner/scenario_generator.hpp"
#include "experiments/runner/yaml_cpp_bridge.hpp"
#include "experiments/runner/runner.hpp"
#include "core/planning/formulation.hpp"
#include "formulations/builtin.hpp"

namespace cti {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test under the build tree.
fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(CTI_BINARY_DIR) / "test_runner_tmp" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

struct RunResult {
  int rc = -1;
  std::string out, err;
};

RunResult run(const fs::path& experiment, const fs::path& out_dir, int jobs, bool resume = false, bool force = false,
        std::optional<size_t> max_cases = std::nullopt) {
  std::ostringstream o, e;
  RunArgs a;
  a.experiment = experiment.string();
  a.out_dir = out_dir.string();
  a.jobs = jobs;
  a.resume = resume;
  a.force = force;
  a.max_cases = max_cases;
  RunResult r;
  r.rc = run_guarded({o, e}, [&] { return cmd_run(a, {o, e}); });
  r.out = o.str(), r.err = e.str();
  return r;
}

// A small plan-mode experiment: 2 formulations x 2 values of k x 3 seeds = 12 cases.
const char* kPlanExperiment = R"(name: tiny_plan
description: two formulations on small random missions
generator: {field: [100, 100], threats: 12, vehicles: 3, speed: [1.0, 1.3], k: 4}
mode: plan
formulations: [decoupled, independent]
sweep:
  planner.k: [3, 5]
seeds: 3
metrics: [team_cost, tot_s, tot_spread_s, plan_ms, communication_bytes]
versus: {baseline: decoupled, ratio: [plan_ms], relative_difference: [team_cost]}
figures:
  - {name: cost, x: planner.k, y: team_cost}
case_figures: {kinds: [map]}
)";

// A tiny closed-loop experiment with a pop-up threat.
const char* kSimulateExperiment = R"(name: tiny_sim
generator: {field: [60, 60], threats: 8, popups: 2, vehicles: 2, speed: [2.0, 2.5], psi_dot_max: 1.0, k: 3, lethal_radius: 1.0, sensor_range: 25}
mode: simulate
formulations: [decoupled]
set: {simulation.position_noise_std: 0.01}
sweep:
  simulation.latency: [none, 1.5]
seeds: 2
tables: [groups, vehicles]
case_figures: {kinds: [map, range], where: {simulation.latency: none}}
)";

std::map<std::string, nlohmann::json> records_by_id(const fs::path& runs) {
  std::map<std::string, nlohmann::json> m;
  for (const std::string& l : lines(read(runs))) {
    const nlohmann::json j = nlohmann::json::parse(l);
    EXPECT_EQ(m.count(j["case"]), 0u) << "duplicate case " << j["case"];
    m[j["case"]] = j;
  }
  return m;
}

// The record without what depends on wall time.
nlohmann::json reproducible_part(nlohmann::json j, ExperimentMode mode) {
  j.erase("wall_s");
  j.erase("finished");
  j.erase("index");
  for (const MetricInfo& m : case_metrics(mode))
    if (m.wall_time) j["metrics"].erase(m.name);
  return j;
}

TEST(RandomScenario, IsDeterministicClearOfThreatsAndItsDocumentReadsBackTheSame) {
  RandomScenarioParams p;
  p.threats = 40;
  p.popups = 3;
  p.vehicles = 4;
  p.speed_spread = 0.2;
  for (unsigned seed : {1u, 2u, 99u}) {
    const Scenario s = random_scenario(p, seed, "r");
    const Scenario again = random_scenario(p, seed, "r");
    ASSERT_EQ(s.threats.size(), 43u);
    ASSERT_EQ(s.vehicles.size(), 4u);
    int popups = 0;
    for (size_t j = 0; j < s.threats.size(); ++j) {
      EXPECT_EQ(s.threats[j].position, again.threats[j].position);
      EXPECT_TRUE(s.field.contains(s.threats[j].position));
      popups += s.threats[j].detection == Detection::Sensor;
    }
    EXPECT_EQ(popups, 3);
    const double clear = 2.0 * p.lethal_radius + 0.01 * 100.0;
    for (const VehicleSpec& v : s.vehicles) {
      for (const Threat& t : s.threats) {
        EXPECT_GE((v.start - t.position).norm(), clear);
        EXPECT_GE((v.target - t.position).norm(), clear);
      }
      EXPECT_LT(v.start.x(), 0.1 * p.width);
      EXPECT_GT(v.target.x(), 0.9 * p.width);
      EXPECT_GE(v.v_min, p.v_min * (1.0 - p.speed_spread));
      EXPECT_LE(v.v_max, p.v_max * (1.0 + p.speed_spread));
    }
    EXPECT_NO_THROW(validate_scenario(s));
    // The experiments' document of the same scenario reads back as the same scenario.
    const Scenario doc = scenario_from_yaml(from_yaml_cpp(generate_scenario_document(p, seed, "r"), "<doc>"), "<doc>");
    ASSERT_EQ(doc.threats.size(), s.threats.size());
    for (size_t j = 0; j < s.threats.size(); ++j) {
      EXPECT_EQ(doc.threats[j].position, s.threats[j].position);
      EXPECT_EQ(doc.threats[j].detection, s.threats[j].detection);
    }
    ASSERT_EQ(doc.vehicles.size(), s.vehicles.size());
    for (size_t i = 0; i < s.vehicles.size(); ++i) {
      EXPECT_EQ(doc.vehicles[i].start, s.vehicles[i].start);
      EXPECT_EQ(doc.vehicles[i].target, s.vehicles[i].target);
      EXPECT_EQ(doc.vehicles[i].start_heading, s.vehicles[i].start_heading);
      EXPECT_EQ(doc.vehicles[i].v_min, s.vehicles[i].v_min);
      EXPECT_EQ(doc.vehicles[i].sensor_range, s.vehicles[i].sensor_range);
    }
    EXPECT_EQ(doc.weights.w_T, s.weights.w_T);
  }
  p.straight = true;
  for (const VehicleSpec& v : random_scenario(p, 5, "r").vehicles) EXPECT_EQ(v.start.y(), v.target.y());
  p.lethal_radius = 60.0;  // no room left in the strips
  EXPECT_THROW(random_scenario(p, 1, "r"), InputError);
}

TEST(MetricRegistry, EveryMetricIsDescribedComputableAndUnitConsistent) {
  for (const ExperimentMode mode : {ExperimentMode::Plan, ExperimentMode::Simulate})
    for (const MetricScope scope : {MetricScope::Team, MetricScope::Vehicle}) {
      std::set<std::string> names;
      for (const MetricInfo& m : metrics(mode, scope)) {
        EXPECT_TRUE(names.insert(m.name).second) << "duplicate metric " << m.name;
        EXPECT_EQ(m.scope, scope) << m.name;
        EXPECT_FALSE(m.description.empty()) << m.name;
        EXPECT_TRUE(static_cast<bool>(m.compute)) << m.name;
        // Names carry their unit (results/README.md).
        auto ends = [&](const std::string& suffix) {
          return m.name.size() > suffix.size() && m.name.compare(m.name.size() - suffix.size(), suffix.size(), suffix) == 0;
        };
        if (ends("_ms")) {
          EXPECT_EQ(m.unit, "ms") << m.name;
        }
        if (ends("_s") || m.name.find("_s_") != std::string::npos) {
          EXPECT_EQ(m.unit, "s") << m.name;
        }
        if (ends("_bytes")) {
          EXPECT_EQ(m.unit, "bytes") << m.name;
        }
        if (m.wall_time) {
          EXPECT_TRUE(m.unit == "ms" || m.unit == "MB") << m.name;
        }
      }
      EXPECT_FALSE(names.empty());
    }
}

TEST(MetricRegistry, PlanValuesAreThePlansOwnNumbers) {
  const Scenario s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  const TeamPlan plan = builtin_formulations().create("decoupled")->plan(s, PlanningState::initial(s));
  CaseRecord r;
  record_plan_metrics(s, plan, 12.0, std::numeric_limits<double>::quiet_NaN(), r);
  ASSERT_EQ(r.metrics.size(), case_metrics(ExperimentMode::Plan).size());
  EXPECT_EQ(r.metrics.at("team_cost"), plan.team_cost);
  EXPECT_EQ(r.metrics.at("tot_s"), plan.tot);
  EXPECT_EQ(r.metrics.at("vehicles"), static_cast<double>(s.vehicles.size()));
  EXPECT_EQ(r.metrics.at("communication_bytes"), static_cast<double>(plan.communication_bytes));
  double lo = plan.vehicles.front().tot, hi = lo, cost = 0.0;
  for (const VehiclePlan& v : plan.vehicles) lo = std::min(lo, v.tot), hi = std::max(hi, v.tot), cost += v.cost;
  EXPECT_EQ(r.metrics.at("tot_spread_s"), hi - lo);
  EXPECT_NEAR(cost, r.metrics.at("team_cost"), 1e-9 * std::abs(cost));
  ASSERT_EQ(r.vehicles.size(), plan.vehicles.size());
  for (size_t i = 0; i < plan.vehicles.size(); ++i) {
    EXPECT_EQ(r.vehicles[i].first, plan.vehicles[i].id);
    EXPECT_EQ(r.vehicles[i].second.size(), vehicle_metrics(ExperimentMode::Plan).size());
    EXPECT_EQ(r.vehicles[i].second.at("speed"), plan.vehicles[i].speed);
    EXPECT_EQ(r.vehicles[i].second.at("tot_s"), plan.vehicles[i].tot);
  }
  EXPECT_EQ(find_metric(ExperimentMode::Plan, "tot_spread_s")->gloss(),
            "spread of the vehicles' planned arrival times (s)");
  EXPECT_EQ(find_metric(ExperimentMode::Plan, "no_such_metric"), nullptr);
  // The decoupled method's team-level step is its TOT solve; it searches no combinations.
  EXPECT_EQ(r.metrics.at("search_ms"), plan.timing.search_ms);
  EXPECT_TRUE(std::isnan(r.metrics.at("combinations")));
  EXPECT_TRUE(std::isnan(r.metrics.at("combinations_evaluated")));
  EXPECT_TRUE(std::isnan(r.metrics.at("search_nodes")));

  // The joint search's own counts, as its plan reports them.
  const TeamPlan joint = builtin_formulations().create("centralized-enum")->plan(s, PlanningState::initial(s));
  ASSERT_TRUE(joint.properties.count("search_nodes"));
  CaseRecord j;
  record_plan_metrics(s, joint, 12.0, std::numeric_limits<double>::quiet_NaN(), j);
  EXPECT_EQ(j.metrics.at("search_ms"), joint.timing.search_ms);
  EXPECT_EQ(j.metrics.at("combinations"), *joint.properties.real("combinations"));
  EXPECT_EQ(j.metrics.at("combinations_evaluated"), static_cast<double>(*joint.properties.count("combinations_evaluated")));
  EXPECT_EQ(j.metrics.at("search_nodes"), static_cast<double>(*joint.properties.count("search_nodes")));
  EXPECT_GE(j.metrics.at("combinations"), j.metrics.at("combinations_evaluated"));
}

// The per-case peak-memory metric measures what the work allocates: 64 MB touched after a
// reset raise the peak by at least that (VmHWM counts pages touched), and a reset brings it
// back to the current resident size.
TEST(PeakMemory, TouchedAllocationRaisesThePeakAndAResetLowersIt) {
  ASSERT_TRUE(reset_peak_resident()) << "this machine cannot reset VmHWM (/proc/self/clear_refs)";
  const std::optional<double> before = resident_mb();
  ASSERT_TRUE(before.has_value());
  constexpr std::size_t kBytes = 64u << 20;  // 67.1 MB
  {
    std::vector<char> block(kBytes);
    for (std::size_t i = 0; i < block.size(); i += 4096) block[i] = static_cast<char>(i);
    const std::optional<double> peak = peak_resident_mb();
    ASSERT_TRUE(peak.has_value());
    EXPECT_GE(*peak - *before, 0.95 * kBytes / 1e6) << "peak " << *peak << " MB, before " << *before << " MB";
    EXPECT_EQ(block[4096], static_cast<char>(4096));
  }
#ifndef __SANITIZE_ADDRESS__  // AddressSanitizer keeps freed blocks resident in its quarantine
  ASSERT_TRUE(reset_peak_resident());
  const std::optional<double> after = peak_resident_mb();
  ASSERT_TRUE(after.has_value());
  EXPECT_LT(*after - *before, 0.5 * kBytes / 1e6) << "the freed block still counts after a reset";
#endif
}

TEST(Runner, PlanExperimentRunsEndToEndWithTwoJobs) {
  const fs::path dir = scratch("plan_e2e");
  write(dir / "exp.yaml", kPlanExperiment);
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2);
  ASSERT_EQ(r.rc, kExitOk) << r.out << r.err;

  const auto recs = records_by_id(dir / "out/runs.jsonl");
  ASSERT_EQ(recs.size(), 12u);
  EXPECT_EQ(lines(read(dir / "out/results.csv")).size(), 13u);  // header + 12
  EXPECT_EQ(read(dir / "out/experiment.yaml"), kPlanExperiment);
  EXPECT_TRUE(fs::exists(dir / "out/manifest.json"));
  // The experiment's chart is the figures package's alone: summary.md names it, cti draws no copy.
  EXPECT_FALSE(fs::exists(dir / "out/figures/cost.svg"));
  EXPECT_NE(read(dir / "out/summary.md").find("Charts `cost`"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out/figures/case_decoupled_k-3_map.svg"));

  // The recorded numbers are the planner's: re-plan each case directly and compare.
  const Experiment e = load_experiment((dir / "exp.yaml").string());
  const std::vector<ExperimentCase> cases = expand_cases(e);
  ASSERT_EQ(cases.size(), 12u);
  for (const ExperimentCase& c : cases) {
    SCOPED_TRACE(c.label());
    ASSERT_EQ(recs.count(c.id), 1u);
    const nlohmann::json& j = recs.at(c.id);
    ASSERT_EQ(j["status"], "ok") << j.dump();
    const TeamPlan plan = builtin_formulations().create(c.formulation)->plan(*c.scenario, PlanningState::initial(*c.scenario));
    EXPECT_NEAR(j["metrics"]["team_cost"].get<double>(), plan.team_cost, 1e-9 * std::abs(plan.team_cost));
    EXPECT_EQ(j["metrics"]["communication_bytes"].get<double>(), static_cast<double>(plan.communication_bytes));
    EXPECT_EQ(c.scenario->planner.k, std::stoi(c.value("planner.k")));
    if (c.formulation == "decoupled") {
      EXPECT_LT(j["metrics"]["tot_spread_s"].get<double>(), 1e-6);  // a common TOT
      EXPECT_GT(j["metrics"]["communication_bytes"].get<double>(), 0.0);
    } else {
      EXPECT_EQ(j["metrics"]["communication_bytes"].get<double>(), 0.0);
    }
  }

  const std::string summary = read(dir / "out/summary.md");
  EXPECT_NE(summary.find("| formulation | k | cases | failed | team_cost |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("## Versus decoupled"), std::string::npos);
  EXPECT_NE(summary.find("| independent | 5 | 3 | 0 |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("jobs | 2"), std::string::npos);
}

TEST(Runner, SimulateExperimentRecordsTheSimulatorsMetrics) {
  const fs::path dir = scratch("sim_e2e");
  write(dir / "exp.yaml", kSimulateExperiment);
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2);
  ASSERT_EQ(r.rc, kExitOk) << r.out << r.err;
  const auto recs = records_by_id(dir / "out/runs.jsonl");
  ASSERT_EQ(recs.size(), 4u);

  const Experiment e = load_experiment((dir / "exp.yaml").string());
  const std::vector<ExperimentCase> cases = expand_cases(e);
  std::set<unsigned> noise_seeds;
  for (const ExperimentCase& c : cases) {
    SCOPED_TRACE(c.label());
    const nlohmann::json& j = recs.at(c.id);
    ASSERT_EQ(j["status"], "ok") << j.dump();
    EXPECT_EQ(c.scenario->simulation.seed, c.seed);
    EXPECT_DOUBLE_EQ(c.scenario->simulation.position_noise_std, 0.01);
    noise_seeds.insert(c.seed);
    const bool fixed = c.value("simulation.latency") == "1.5";
    EXPECT_EQ(c.scenario->simulation.latency, fixed ? LatencyModel::Fixed : LatencyModel::None);
    EXPECT_DOUBLE_EQ(c.scenario->simulation.latency_s, fixed ? 1.5 : 0.0);
    // Deterministic (no measured latency): the simulator itself gives the recorded numbers.
    const SimulationResult res = simulate(*c.scenario, *builtin_formulations().create("decoupled"), c.scenario->simulation);
    EXPECT_EQ(j["metrics"]["hits"].get<double>(), res.total_hits);
    EXPECT_EQ(j["metrics"]["replans"].get<double>(), static_cast<double>(res.replans.size()));
    if (std::isfinite(res.tot_spread)) {
      EXPECT_DOUBLE_EQ(j["metrics"]["tot_spread_s"].get<double>(), res.tot_spread);
    }
    ASSERT_EQ(j["vehicles"].size(), 2u);
  }
  EXPECT_EQ(noise_seeds.size(), 2u);  // one per Monte Carlo seed, shared by the latency settings
  double replans = 0.0;
  for (const auto& [id, j] : recs) replans += j["metrics"]["replans"].get<double>();
  EXPECT_GT(replans, 0.0);  // the pop-ups were detected and replanned
  EXPECT_TRUE(fs::exists(dir / "out/figures/case_latency-none_map.svg"));
  EXPECT_TRUE(fs::exists(dir / "out/figures/case_latency-none_range.svg"));
  EXPECT_FALSE(fs::exists(dir / "out/figures/case_latency-1.5_map.svg"));
  EXPECT_NE(read(dir / "out/summary.md").find("## Per vehicle"), std::string::npos);
  // The representative case's flight, as `cti simulate --out` writes it, for later figures.
  for (const char* f : {"summary.json", "trajectory.csv", "events.csv", "replay.html"})
    EXPECT_TRUE(fs::exists(dir / "out/cases/latency-none" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "out/cases/latency-1.5"));
  // summary.md links the replay next to the case's figures.
  EXPECT_NE(read(dir / "out/summary.md").find("[replay](cases/latency-none/replay.html)"), std::string::npos);
  const nlohmann::json flight = nlohmann::json::parse(read(dir / "out/cases/latency-none/summary.json"));
  EXPECT_EQ(flight["experiment"], "tiny_sim");
  EXPECT_EQ(flight["scenario_file"], "<generated scenario>");
  ASSERT_TRUE(flight.contains("case"));
  const nlohmann::json& rec = recs.at(flight["case"].get<std::string>());
  EXPECT_EQ(rec["mc_seed"], 1) << "the group's first seed";
  EXPECT_EQ(flight["replans"].get<double>(), rec["metrics"]["replans"].get<double>());
  EXPECT_EQ(flight["threats"].size(), 10u);  // 8 known and 2 pop-ups
  EXPECT_EQ(flight["plans"].size(), flight["replans"].get<size_t>() + 1 - flight["replan_failures"].get<size_t>());
  // --force replaces them with the rest of the results.
  write(dir / "out/figures/chart.png", "old");
  const RunResult again = run(dir / "exp.yaml", dir / "out", 2, false, true);
  ASSERT_EQ(again.rc, kExitOk) << again.out << again.err;
  EXPECT_FALSE(fs::exists(dir / "out/figures/chart.png"));
  EXPECT_TRUE(fs::exists(dir / "out/cases/latency-none/summary.json"));
}

TEST(Runner, SameFileGivesTheSameNumbers) {
  const fs::path dir = scratch("determinism");
  write(dir / "exp.yaml", kPlanExperiment);
  ASSERT_EQ(run(dir / "exp.yaml", dir / "a", 2).rc, kExitOk);
  ASSERT_EQ(run(dir / "exp.yaml", dir / "b", 1).rc, kExitOk);
  const auto a = records_by_id(dir / "a/runs.jsonl"), b = records_by_id(dir / "b/runs.jsonl");
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [id, j] : a) {
    ASSERT_EQ(b.count(id), 1u) << id;
    EXPECT_EQ(reproducible_part(j, ExperimentMode::Plan), reproducible_part(b.at(id), ExperimentMode::Plan));
  }
}

TEST(Runner, ResumeAfterAnInterruptionGivesTheUninterruptedRows) {
  const fs::path dir = scratch("resume");
  write(dir / "exp.yaml", kPlanExperiment);
  ASSERT_EQ(run(dir / "exp.yaml", dir / "full", 2).rc, kExitOk);

  // Interrupted: 5 cases, then the last record cut in the middle of its line.
  const RunResult part = run(dir / "exp.yaml", dir / "cut", 2, false, false, 5);
  ASSERT_EQ(part.rc, kExitOk) << part.err;
  EXPECT_NE(part.out.find("incomplete"), std::string::npos) << part.out;
  std::string runs = read(dir / "cut/runs.jsonl");
  ASSERT_EQ(lines(runs).size(), 5u);
  runs.resize(runs.size() - 40);  // the 5th line loses its end and newline
  write(dir / "cut/runs.jsonl", runs);
  std::string csv = read(dir / "cut/results.csv");
  write(dir / "cut/results.csv", csv.substr(0, csv.size() - 10));
  EXPECT_NE(read(dir / "cut/summary.md").find("Incomplete"), std::string::npos);

  // Resuming without --resume is refused and changes nothing.
  const RunResult refused = run(dir / "exp.yaml", dir / "cut", 2);
  EXPECT_EQ(refused.rc, kExitBadInput);
  EXPECT_NE(refused.err.find("--resume"), std::string::npos) << refused.err;
  EXPECT_EQ(read(dir / "cut/runs.jsonl"), runs);

  const RunResult resumed = run(dir / "exp.yaml", dir / "cut", 2, true);
  ASSERT_EQ(resumed.rc, kExitOk) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("dropped a partly written last line"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("(8 run now"), std::string::npos) << resumed.out;  // 4 kept, 8 run

  const auto full = records_by_id(dir / "full/runs.jsonl");
  const auto cut = records_by_id(dir / "cut/runs.jsonl");  // also checks for duplicates
  ASSERT_EQ(cut.size(), full.size());
  EXPECT_EQ(lines(read(dir / "cut/runs.jsonl")).size(), full.size());
  for (const auto& [id, j] : full) {
    ASSERT_EQ(cut.count(id), 1u) << id;
    EXPECT_EQ(reproducible_part(j, ExperimentMode::Plan), reproducible_part(cut.at(id), ExperimentMode::Plan));
  }
  EXPECT_EQ(lines(read(dir / "cut/results.csv")).size(), full.size() + 1);
  EXPECT_EQ(read(dir / "cut/summary.md").find("Incomplete"), std::string::npos);

  // Resuming a complete run runs nothing; --force starts over.
  const RunResult again = run(dir / "exp.yaml", dir / "cut", 1, true);
  ASSERT_EQ(again.rc, kExitOk);
  EXPECT_NE(again.out.find("(0 run now"), std::string::npos) << again.out;
  const RunResult forced = run(dir / "exp.yaml", dir / "cut", 2, false, true);
  ASSERT_EQ(forced.rc, kExitOk);
  EXPECT_EQ(records_by_id(dir / "cut/runs.jsonl").size(), full.size());
}

// Stands in for the other ranks of an MPI launch: takes cases, runs some of them, loses the
// others (gives them back), and sends one record twice, the second time late, as a rank taken
// as lost would. Its records come back with their swept values out of order (JSON orders them
// by name) and one too many: the grid's own case says what they are.
class FakeRemoteRunners final : public RemoteCaseRunners {
 public:
  FakeRemoteRunners(const Experiment& e, const std::vector<ExperimentCase>& cases) : e_(e), cases_(cases) {}
  std::vector<RunnerStats> stats() const override { return {{1, static_cast<size_t>(recorded), false}}; }
  void serve(CaseHandout& h, const std::function<void(const std::string&)>& note) override {
    std::optional<CaseOutput> late;
    for (int n = 0;; ++n) {
      const std::optional<size_t> k = h.take();
      if (!k) break;
      if (n % 3 == 2) {  // lost: handed out again, to this process's own jobs or to us
        h.give_back(*k);
        ++given_back;
        note(fmt::format("case {} lost", *k));
        continue;
      }
      CaseOutput out = run_case_output(e_, cases_.at(*k), h.figure_kinds(*k), false);
      out.record.params.emplace_back("a.key.sorted.first", "1");
      std::reverse(out.record.params.begin(), out.record.params.end());
      if (!late) late = out;
      if (h.record(std::move(out))) ++recorded;
    }
    if (late) duplicate_recorded = h.record(std::move(*late));  // recorded already: dropped
  }
  int given_back = 0, recorded = 0;
  bool duplicate_recorded = true;

 private:
  const Experiment& e_;
  const std::vector<ExperimentCase>& cases_;
};

TEST(Runner, RemoteRunnersRecordEachCaseOnceAsIfRunHere) {
  const fs::path dir = scratch("remote");
  write(dir / "exp.yaml", kPlanExperiment);
  ASSERT_EQ(run(dir / "exp.yaml", dir / "here", 1).rc, kExitOk);

  const Experiment e = load_experiment((dir / "exp.yaml").string());
  const std::vector<ExperimentCase> cases = expand_cases(e);
  FakeRemoteRunners remote(e, cases);
  std::vector<std::string> notes;
  RunOptions o;
  o.out_dir = (dir / "remote").string();
  o.jobs = 1;
  o.remote = &remote;
  o.on_note = [&](const std::string& n) { notes.push_back(n); };
  fs::create_directories(o.out_dir);
  const RunOutcome out = run_experiment(e, cases, o);
  EXPECT_TRUE(out.complete());
  EXPECT_EQ(out.ran, cases.size());
  EXPECT_GT(remote.recorded, 0);
  EXPECT_GT(remote.given_back, 0);
  EXPECT_EQ(notes.size(), static_cast<size_t>(remote.given_back));
  EXPECT_FALSE(remote.duplicate_recorded);
  // Who ran what: this process first, then the remote runner; together every case once.
  ASSERT_EQ(out.processes.size(), 2u);
  EXPECT_EQ(out.processes[1].cases, static_cast<size_t>(remote.recorded));
  EXPECT_EQ(out.processes[0].cases + out.processes[1].cases, cases.size());

  const auto here = records_by_id(dir / "here/runs.jsonl");
  const auto there = records_by_id(dir / "remote/runs.jsonl");  // also checks for duplicates
  ASSERT_EQ(there.size(), here.size());
  EXPECT_EQ(lines(read(dir / "remote/results.csv")).size(), here.size() + 1);
  for (const auto& [id, j] : here) {
    ASSERT_EQ(there.count(id), 1u) << id;
    EXPECT_EQ(reproducible_part(j, ExperimentMode::Plan), reproducible_part(there.at(id), ExperimentMode::Plan));
  }
  // In memory too, the swept values are back in sweep order.
  for (const CaseRecord& r : out.records) {
    ASSERT_EQ(r.params.size(), cases[r.index].params.size());
    for (size_t i = 0; i < r.params.size(); ++i) EXPECT_EQ(r.params[i].first, cases[r.index].params[i].first);
  }
  // The representative cases' figures, whoever ran them.
  EXPECT_EQ(read(dir / "remote/figures/case_decoupled_k-3_map.svg"), read(dir / "here/figures/case_decoupled_k-3_map.svg"));
}

// A record from another process for a case not of this grid stops the run with an error.
class WrongRecordRunners final : public RemoteCaseRunners {
 public:
  std::vector<RunnerStats> stats() const override { return {}; }
  void serve(CaseHandout& h, const std::function<void(const std::string&)>&) override {
    const std::optional<size_t> k = h.take();
    ASSERT_TRUE(k);
    CaseOutput out;
    out.record.index = *k;
    out.record.id = "0123456789abcdef";
    h.record(std::move(out));
  }
};

TEST(Runner, ARecordOfAnotherGridIsAnError) {
  const fs::path dir = scratch("remote_wrong");
  write(dir / "exp.yaml", kPlanExperiment);
  const Experiment e = load_experiment((dir / "exp.yaml").string());
  const std::vector<ExperimentCase> cases = expand_cases(e);
  WrongRecordRunners remote;
  RunOptions o;
  o.out_dir = (dir / "out").string();
  o.jobs = 1;
  o.remote = &remote;
  fs::create_directories(o.out_dir);
  try {
    run_experiment(e, cases, o);
    FAIL() << "a record of another grid was accepted";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("not a case of this grid"), std::string::npos) << ex.what();
  }
}

// Without MPI, a launch of several processes would run the experiment once per process, all
// on one folder: refused with the reason, before anything is written.
TEST(Runner, AnMpiLaunchOfACtiWithoutMpiIsRefused) {
  if (built_with_mpi()) GTEST_SKIP() << "this cti is built with MPI: tests/cluster/test_mpi_run.py runs it under mpirun";
  const fs::path dir = scratch("no_mpi");
  write(dir / "exp.yaml", kPlanExperiment);
  ::setenv("OMPI_COMM_WORLD_SIZE", "3", 1);
  const RunResult r = run(dir / "exp.yaml", dir / "out", 1);
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  EXPECT_EQ(r.rc, kExitBadInput);
  EXPECT_NE(r.err.find("one of 3 processes by an MPI launcher, but this cti was built without MPI"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/runs.jsonl"));
  // One process is an ordinary run.
  ::setenv("OMPI_COMM_WORLD_SIZE", "1", 1);
  const RunResult one = run(dir / "exp.yaml", dir / "out", 1);
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  EXPECT_EQ(one.rc, kExitOk) << one.err;
}

TEST(Runner, ChangedExperimentRunsOnlyTheChangedCases) {
  const fs::path dir = scratch("changed");
  write(dir / "exp.yaml", kPlanExperiment);
  ASSERT_EQ(run(dir / "exp.yaml", dir / "out", 2).rc, kExitOk);
  // One more value of k: only its 6 cases are new.
  std::string text = kPlanExperiment;
  text.replace(text.find("[3, 5]"), 6, "[3, 5, 6]");
  write(dir / "exp.yaml", text);
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2, true);
  ASSERT_EQ(r.rc, kExitOk) << r.err;
  EXPECT_NE(r.out.find("(6 run now"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("differs from the copy"), std::string::npos) << r.out;
  EXPECT_EQ(read(dir / "out/experiment.yaml"), text);
}

TEST(Runner, FailedCasesAreRecordedAndDoNotStopTheRun) {
  const fs::path dir = scratch("failures");
  // Speed ranges of 0.01 %: paths of different lengths have no common TOT without the jog.
  write(dir / "exp.yaml", R"(name: failing
generator: {field: [100, 100], threats: 10, vehicles: 3, speed: [1.0, 1.0001], k: 3}
mode: plan
formulations: [decoupled]
sweep:
  planner.allow_extension: [true, false]
seeds: 2
)");
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2);
  ASSERT_EQ(r.rc, kExitOk) << r.err;
  const auto recs = records_by_id(dir / "out/runs.jsonl");
  ASSERT_EQ(recs.size(), 4u);
  size_t failed = 0;
  for (const auto& [id, j] : recs) {
    const bool extension = j["params"]["planner.allow_extension"] == "true";
    EXPECT_EQ(j["status"], extension ? "ok" : "failed") << j.dump();
    if (!extension) {
      ++failed;
      EXPECT_NE(j["error"].get<std::string>().find("planning failed"), std::string::npos) << j.dump();
      EXPECT_TRUE(j["metrics"].empty());
    }
  }
  EXPECT_EQ(failed, 2u);
  const std::string summary = read(dir / "out/summary.md");
  EXPECT_NE(summary.find("## Failures (2 of 4 recorded cases)"), std::string::npos) << summary;
  EXPECT_NE(r.out.find("2 failed"), std::string::npos) << r.out;
}

// A case that runs out of planner.time_budget_s is a failed case whose error says where
// planning stopped; the run itself goes on and finishes.
TEST(Runner, CasesPastTheirTimeBudgetAreRecordedAsFailed) {
  const fs::path dir = scratch("budget");
  write(dir / "exp.yaml", R"(name: budget
generator: {field: [100, 100], threats: 10, vehicles: 3, k: 3}
mode: plan
formulations: [decoupled, independent]
sweep:
  planner.time_budget_s: [1e-9, 0]
seeds: 2
)");
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2);
  ASSERT_EQ(r.rc, kExitOk) << r.err;
  const auto recs = records_by_id(dir / "out/runs.jsonl");
  ASSERT_EQ(recs.size(), 8u);
  for (const auto& [id, j] : recs) {
    const bool budget = j["params"]["planner.time_budget_s"] == "1e-9";
    EXPECT_EQ(j["status"], budget ? "failed" : "ok") << j.dump();
    if (budget) {
      const std::string error = j["error"].get<std::string>();
      EXPECT_NE(error.find("planner.time_budget_s = 1e-09 s"), std::string::npos) << error;
      EXPECT_NE(error.find("in stage 'road graph'"), std::string::npos) << error;
    }
  }
}

// A case whose search exceeds the planner's limit is recorded as not run, with the size of the
// search it would have needed, and is neither a failure nor left out of the table.
TEST(Runner, CasesBeyondTheSearchLimitAreRecordedAsNotRun) {
  const fs::path dir = scratch("not_run");
  write(dir / "exp.yaml", R"(name: limit
generator: {field: [100, 100], threats: 10, vehicles: 2, k: 3}
mode: plan
formulations: [decoupled, centralized-enum]
set: {formulation_options.centralized-enum.max_combinations: 4}
sweep:
  planner.k: [1, 3]
seeds: 2
metrics: [plan_ms, combinations]
)");
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2);
  ASSERT_EQ(r.rc, kExitOk) << r.err;
  const auto recs = records_by_id(dir / "out/runs.jsonl");
  ASSERT_EQ(recs.size(), 8u);
  size_t not_run = 0, searched = 0;
  for (const auto& [id, j] : recs) {
    SCOPED_TRACE(j.dump());
    if (j["formulation"] != "centralized-enum") {
      EXPECT_EQ(j["status"], "ok");
      continue;
    }
    // The limit splits the cases: one candidate each (plus loiter-loop pieces where needed)
    // gives few combinations, three give more.
    const double combinations = j["metrics"]["combinations"].get<double>();
    if (j["status"] == "not_run") {
      ++not_run;
      EXPECT_GT(combinations, 4.0);
      EXPECT_EQ(j["metrics"].size(), 1u);  // the search's size, and nothing measured
      EXPECT_EQ(j["error"].get<std::string>().rfind("not run: centralized-enum: ", 0), 0u);
      EXPECT_NE(j["error"].get<std::string>().find("more than max_combinations = 4"), std::string::npos);
      EXPECT_NE(j["error"].get<std::string>().find(fmt::format("give {:.0f} combinations", combinations)),
                std::string::npos);
    } else {
      ++searched;
      EXPECT_EQ(j["status"], "ok");
      EXPECT_LE(combinations, 4.0);
    }
  }
  EXPECT_GT(not_run, 0u);
  EXPECT_GT(searched, 0u);
  const std::string summary = read(dir / "out/summary.md");
  EXPECT_NE(summary.find(fmt::format("0 failed, {} not run)", not_run)), std::string::npos) << summary;
  EXPECT_NE(summary.find("| cases | failed | not run |"), std::string::npos) << summary;
  EXPECT_NE(summary.find(" (needs "), std::string::npos) << summary;
  EXPECT_NE(summary.find("## Not run"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("## Failures"), std::string::npos) << summary;
  EXPECT_NE(read(dir / "out/results.csv").find(",not_run,centralized-enum,"), std::string::npos);
  EXPECT_NE(r.out.find(fmt::format("0 failed, {} not run", not_run)), std::string::npos) << r.out;
  const nlohmann::json manifest = nlohmann::json::parse(read(dir / "out/manifest.json"));
  EXPECT_EQ(manifest["not_run"], not_run);
  EXPECT_EQ(manifest["failed"], 0);
}

// An experiment whose wall times are the measurement can cap the cases run at once.
TEST(Runner, MaxJobsCapsTheJobsAsked) {
  const fs::path dir = scratch("max_jobs");
  write(dir / "exp.yaml", "name: capped\ngenerator: {field: [100, 100], threats: 10, vehicles: 2, k: 3}\nmode: plan\n"
                          "formulations: [decoupled]\nmax_jobs: 1\nseeds: 3\n");
  const Experiment e = load_experiment((dir / "exp.yaml").string());
  ASSERT_TRUE(e.max_jobs.has_value());
  EXPECT_EQ(*e.max_jobs, 1);
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2);
  ASSERT_EQ(r.rc, kExitOk) << r.err;
  EXPECT_NE(r.out.find("with 1 jobs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note: ran 1 case at a time, the experiment's max_jobs"), std::string::npos) << r.out;
  const nlohmann::json manifest = nlohmann::json::parse(read(dir / "out/manifest.json"));
  EXPECT_EQ(manifest["sessions"].back()["jobs"], 1);
  // Asking for fewer is not capped, and says nothing.
  const RunResult one = run(dir / "exp.yaml", dir / "out", 1, false, true);
  ASSERT_EQ(one.rc, kExitOk) << one.err;
  EXPECT_EQ(one.out.find("note: ran"), std::string::npos) << one.out;
}

// A malformed experiment: the message names file:line, the key and the problem, and nothing runs.
struct BadFile {
  std::string name;
  std::string yaml;
  int line;
  std::string key, problem;
};

// ctest and gtest show the case's name, not the struct's bytes.
void PrintTo(const BadFile& b, std::ostream* os) { *os << b.name; }

class RejectsMalformedExperiment : public ::testing::TestWithParam<BadFile> {};

TEST_P(RejectsMalformedExperiment, BeforeAnythingRuns) {
  const BadFile& bad = GetParam();
  const fs::path dir = scratch("bad_" + bad.name);
  write(dir / "exp.yaml", bad.yaml);
  const RunResult r = run(dir / "exp.yaml", dir / "out", 2);
  EXPECT_EQ(r.rc, kExitBadInput) << r.out << r.err;
  const std::string where = fmt::format("{}:{}: {}: ", (dir / "exp.yaml").string(), bad.line, bad.key);
  EXPECT_NE(r.err.find(where), std::string::npos) << "expected '" << where << "' in: " << r.err;
  EXPECT_NE(r.err.find(bad.problem), std::string::npos) << "expected '" << bad.problem << "' in: " << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/runs.jsonl"));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

const char* kGood = R"(name: bad
generator: {field: [100, 100], threats: 10, vehicles: 2, k: 3}
mode: plan
formulations: [decoupled]
)";

std::string with(const std::string& extra) { return std::string(kGood) + extra; }

// `formulations:` as a block list: centralized-enum (line 5), then `more` (from line 6).
std::string entries(const std::string& more) {
  return "name: bad\ngenerator: {field: [100, 100], threats: 10, vehicles: 2, k: 3}\nmode: plan\nformulations:\n"
         "  - centralized-enum\n" +
         more;
}

INSTANTIATE_TEST_SUITE_P(
    Runner, RejectsMalformedExperiment,
    ::testing::Values(
        BadFile{"unknown_key", with("metricz: [team_cost]\n"), 5, "metricz", "unknown key (did you mean 'metrics'?)"},
        BadFile{"bad_leaf", with("sweep:\n  simulation.speed_scal: [1, 3]\n"), 6, "sweep.simulation.speed_scal",
                "unknown key (did you mean 'speed_scale'?)"},
        BadFile{"bad_section", with("sweep:\n  simulaton.speed_scale: [1, 3]\n"), 6, "sweep.simulaton.speed_scale",
                "unknown section 'simulaton' (did you mean 'simulation'?"},
        BadFile{"bad_generator_key", with("sweep:\n  generator.threat: [10, 20]\n"), 6, "sweep.generator.threat",
                "unknown key (did you mean 'threats'?)"},
        BadFile{"bad_metric", with("metrics: [team_cost,\n  tot_spread]\n"), 6, "metrics[1]",
                "unknown metric 'tot_spread' (did you mean 'tot_spread_s'?"},
        BadFile{"metric_of_other_mode", with("metrics: [hits]\n"), 5, "metrics[0]", "for mode plan"},
        BadFile{"bad_value_type", with("sweep:\n  planner.k: [5, ten]\n"), 6, "sweep.planner.k",
                "value ten: expected a number, got 'ten'"},
        BadFile{"bad_value", with("set:\n  simulation.speed_scale: -2\n"), 6, "set.simulation.speed_scale",
                "value -2: must be > 0"},
        BadFile{"bad_generator_value", with("sweep:\n  generator.vehicles: [2, 0]\n"), 6, "sweep.generator.vehicles",
                "value 0: must be >= 1"},
        BadFile{"bad_seeds", with("seeds: many\n"), 5, "seeds", "expected a number, got 'many'"},
        BadFile{"sweep_not_a_list", with("sweep:\n  planner.k: 5\n"), 6, "sweep.planner.k", "expected a non-empty list"},
        BadFile{"bad_formulation", "name: bad\ngenerator: {threats: 5}\nmode: plan\nformulations: [decoupld]\n", 4,
                "formulations[0]", "unknown formulation 'decoupld' (did you mean 'decoupled'?"},
        BadFile{"bad_mode", "name: bad\ngenerator: {threats: 5}\nmode: simulated\nformulations: [decoupled]\n", 3, "mode",
                "must be 'plan' or 'simulate'"},
        BadFile{"exclude_unknown_value", with("sweep:\n  planner.k: [3, 5]\nexclude:\n  - {planner.k: 4}\n"), 8,
                "exclude[0].planner.k", "'4' is not one of its values (3, 5)"},
        BadFile{"index_out_of_range", with("set:\n  vehicles[7].v_max: 2\n"), 6, "set.vehicles[7].v_max",
                "index 7 is out of range"},
        BadFile{"figure_unknown_x", with("figures:\n  - {name: f, x: planner.m, y: team_cost}\n"), 6, "figures[0].x",
                "unknown group_by key 'planner.m'"},
        BadFile{"max_jobs_zero", with("max_jobs: 0\n"), 5, "max_jobs", "must be >= 1, got 0"},
        BadFile{"max_jobs_not_a_number", with("max_jobs: all\n"), 5, "max_jobs", "expected a number, got 'all'"},
        BadFile{"entry_unknown_formulation", entries("  - {name: decoupld, label: d}\n"), 6, "formulations[1].name",
                "unknown formulation 'decoupld' (did you mean 'decoupled'?"},
        BadFile{"entry_unknown_key", entries("  - {name: centralized-enum, lable: e}\n"), 6, "formulations[1].lable",
                "unknown key (did you mean 'label'?)"},
        BadFile{"entry_unknown_option", entries("  - name: centralized-enum\n    set:\n      branch_and_bond: true\n"), 8,
                "formulations[1].set.branch_and_bond", "unknown option 'branch_and_bond' (known: max_combinations"},
        BadFile{"entry_bad_option_value", entries("  - {name: centralized-enum, set: {max_combinations: 0}}\n"), 6,
                "formulations[1].set.max_combinations", "option 'max_combinations': 0 is outside the allowed range [1, "},
        BadFile{"entry_option_not_a_value", entries("  - {name: centralized-enum, set: {max_combinations: [1, 2]}}\n"), 6,
                "formulations[1].set.max_combinations", "expected a value"},
        BadFile{"entry_set_not_a_mapping", entries("  - {name: centralized-enum, set: [branch_and_bound]}\n"), 6,
                "formulations[1].set", "expected a mapping of centralized-enum's options to values"},
        BadFile{"entry_same_label_twice", entries("  - {name: centralized-enum, set: {branch_and_bound: false}}\n"), 6,
                "formulations[1]", "'centralized-enum' is listed twice (also formulations[0]); give each entry"},
        BadFile{"entry_label_taken", entries("  - {name: decoupled, label: centralized-enum}\n"), 6, "formulations[1].label",
                "'centralized-enum' is listed twice (also formulations[0])"},
        BadFile{"entry_bad_label", entries("  - {name: decoupled, label: \"d d\"}\n"), 6, "formulations[1].label",
                "'d d' must be a name made of letters, digits"},
        BadFile{"entry_not_a_name", entries("  - [decoupled]\n"), 6, "formulations[1]",
                "expected a formulation name or {name: NAME, label: LABEL, set: {OPTION: VALUE}}"},
        BadFile{"entry_option_also_set",
                entries("  - {name: centralized-enum, label: e, set: {max_combinations: 9}}\n"
                        "set: {formulation_options.centralized-enum.max_combinations: 5}\n"),
                6, "formulations[1].set.max_combinations",
                "max_combinations is also given by set.formulation_options.centralized-enum.max_combinations (line 7)"},
        BadFile{"versus_unknown_label",
                entries("  - {name: decoupled, label: dec}\nversus: {baseline: decoupled, ratio: [plan_ms]}\n"), 7,
                "versus.baseline", "unknown baseline formulation 'decoupled'"}),
    [](const ::testing::TestParamInfo<BadFile>& info) { return info.param.name; });

TEST(Runner, ScenarioFileExperimentReportsTheScenariosOwnErrors) {
  const fs::path dir = scratch("bad_scenario_file");
  write(dir / "scen.yaml", "field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}\nvehicles:\n  - {start: [1, 1], v_min: 1, v_max: 0.5, psi_dot_max: 1, target: [9, 9]}\n");
  write(dir / "exp.yaml", "name: s\nscenario: scen.yaml\nmode: plan\nformulations: [decoupled]\n");
  const RunResult r = run(dir / "exp.yaml", dir / "out", 1);
  EXPECT_EQ(r.rc, kExitBadInput);
  EXPECT_NE(r.err.find("scen.yaml:3: vehicles[0].v_min: must not exceed v_max"), std::string::npos) << r.err;
  write(dir / "exp.yaml", "name: s\nscenario: missing.yaml\nmode: plan\nformulations: [decoupled]\n");
  const RunResult m = run(dir / "exp.yaml", dir / "out", 1);
  EXPECT_EQ(m.rc, kExitBadInput);
  EXPECT_NE(m.err.find("exp.yaml:2: scenario: cannot open scenario file"), std::string::npos) << m.err;
}

TEST(Runner, KeyPathsReachListsAndTheLatencyAlias) {
  const fs::path dir = scratch("key_paths");
  write(dir / "exp.yaml", R"(name: keys
generator: {field: [100, 100], threats: 10, vehicles: 3, k: 3}
mode: simulate
formulations: [decoupled]
set: {"vehicles[*].v_max": 1.7, "threats[0].strength": 2.5}
sweep:
  simulation.latency: [none, measured, "measured:2", 4]
  "planner.k, generator.threats": [[3, 10], [4, 20]]
)");
  const Experiment e = load_experiment((dir / "exp.yaml").string());
  const std::vector<ExperimentCase> cases = expand_cases(e);
  ASSERT_EQ(cases.size(), 8u);
  for (const ExperimentCase& c : cases) {
    SCOPED_TRACE(c.label());
    const Scenario& s = *c.scenario;
    for (const VehicleSpec& v : s.vehicles) EXPECT_DOUBLE_EQ(v.v_max, 1.7);
    EXPECT_DOUBLE_EQ(s.threats[0].strength, 2.5);
    EXPECT_DOUBLE_EQ(s.threats[1].strength, 1.0);
    const std::string lat = c.value("simulation.latency");
    const SimulationOptions& o = s.simulation;
    const LatencyModel model = lat == "none" ? LatencyModel::None : lat == "4" ? LatencyModel::Fixed : LatencyModel::Measured;
    EXPECT_EQ(o.latency, model);
    EXPECT_DOUBLE_EQ(o.latency_factor, lat == "measured:2" ? 2.0 : 1.0);
    EXPECT_DOUBLE_EQ(o.latency_s, lat == "4" ? 4.0 : 0.0);
    // Zipped values go together.
    EXPECT_EQ(s.planner.k, c.value("planner.k") == "3" ? 3 : 4);
    EXPECT_EQ(s.threats.size(), c.value("planner.k") == "3" ? 10u : 20u);
  }
  // Common random numbers: the scenario depends on the seed and generator values only.
  EXPECT_EQ(cases[0].seed, cases[2].seed);  // two latency settings, same generator values
  EXPECT_EQ(cases[0].scenario->threats[3].position, cases[2].scenario->threats[3].position);
  EXPECT_NE(cases[0].seed, cases[1].seed);  // different generator.threats
  std::set<std::string> ids;
  for (const ExperimentCase& c : cases) ids.insert(c.id);
  EXPECT_EQ(ids.size(), cases.size());
}

TEST(Runner, ExcludedCasesAreLeftOut) {
  const fs::path dir = scratch("exclude");
  write(dir / "exp.yaml", R"(name: ex
generator: {threats: 10, vehicles: 2, k: 3}
mode: plan
formulations: [decoupled, independent]
sweep:
  planner.k: [3, 4, 5]
exclude:
  - {formulation: independent, planner.k: [4, 5]}
seeds: 2
)");
  const std::vector<ExperimentCase> cases = expand_cases(load_experiment((dir / "exp.yaml").string()));
  EXPECT_EQ(cases.size(), 8u);  // 2 x 3 x 2 minus 2 x 2
  for (const ExperimentCase& c : cases)
    EXPECT_FALSE(c.formulation == "independent" && c.value("planner.k") != "3") << c.label();
}

// One formulation listed twice under labels of its own, with options of its own: the labels
// are what cases, groups, exclude and versus see; the options reach only that entry's planner.
TEST(Runner, FormulationEntriesCompareOneFormulationWithItself) {
  const std::string text = R"(name: entries
generator: {field: [100, 100], threats: 10, vehicles: 2, k: 3}
mode: plan
formulations:
  - decoupled
  - {name: centralized-enum, label: enum-exhaustive, set: {branch_and_bound: false}}
  - name: centralized-enum
    label: enum-tiny
    set: {max_combinations: 1, ipopt_tol: 1e-9}
seeds: 2
exclude: {formulation: enum-tiny, planner.k: 3}
sweep:
  planner.k: [2, 3]
versus: {baseline: enum-exhaustive, ratio: [plan_ms]}
)";
  const Experiment e = load_experiment_from_string(text, "entries.yaml", ".");
  ASSERT_EQ(e.formulations.size(), 3u);
  const FormulationEntry &plain = e.formulations[0], &exhaustive = e.formulations[1], &tiny = e.formulations[2];
  EXPECT_TRUE(plain.plain());
  EXPECT_EQ(plain.label, "decoupled");
  EXPECT_EQ(plain.line, 5);
  EXPECT_EQ(exhaustive.name, "centralized-enum");
  EXPECT_EQ(exhaustive.label, "enum-exhaustive");
  EXPECT_FALSE(exhaustive.plain());
  ASSERT_EQ(exhaustive.settings.size(), 1u);
  EXPECT_EQ(exhaustive.settings[0].formulation, "centralized-enum");
  EXPECT_EQ(exhaustive.settings[0].option, "branch_and_bound");
  EXPECT_EQ(exhaustive.settings[0].value, "false");
  EXPECT_EQ(exhaustive.settings[0].file, "entries.yaml");
  EXPECT_EQ(exhaustive.settings[0].line, 6);
  ASSERT_EQ(tiny.settings.size(), 2u);
  EXPECT_EQ(tiny.settings[1].option, "ipopt_tol");
  EXPECT_EQ(tiny.settings[1].line, 9);
  EXPECT_EQ(e.formulation_labels(), (std::vector<std::string>{"decoupled", "enum-exhaustive", "enum-tiny"}));
  EXPECT_EQ(e.key_values("formulation"), e.formulation_labels());
  ASSERT_TRUE(e.versus.has_value());
  EXPECT_EQ(e.versus->baseline, "enum-exhaustive");

  const std::vector<ExperimentCase> cases = expand_cases(e);
  ASSERT_EQ(cases.size(), 2u * 2 + 2u * 2 + 1u * 2);  // enum-tiny only at k = 2
  std::set<std::string> ids;
  for (const ExperimentCase& c : cases) {
    ids.insert(c.id);
    EXPECT_EQ(c.formulation, e.formulations.at(c.formulation_index).label);
    EXPECT_FALSE(c.formulation == "enum-tiny" && c.value("planner.k") == "3") << c.label();
  }
  EXPECT_EQ(ids.size(), cases.size());
  // A bare name keeps the case id it had before entries had labels.
  const std::vector<ExperimentCase> bare = expand_cases(load_experiment_from_string(
      "name: entries\ngenerator: {field: [100, 100], threats: 10, vehicles: 2, k: 3}\nmode: plan\n"
      "formulations: [decoupled]\nseeds: 2\nsweep:\n  planner.k: [2, 3]\n",
      "entries.yaml", "."));
  EXPECT_EQ(bare.front().id, cases.front().id);

  // Each entry's options reach its own planner only.
  for (const ExperimentCase& c : cases) {
    if (c.value("planner.k") != "2" || c.mc_seed != 1) continue;
    SCOPED_TRACE(c.label());
    const CaseRecord r = run_case(e, c);
    EXPECT_EQ(r.formulation, c.formulation);
    if (c.formulation == "enum-tiny") {
      EXPECT_TRUE(r.not_run) << r.error;
      EXPECT_NE(r.error.find("more than max_combinations = 1;"), std::string::npos) << r.error;
      continue;
    }
    ASSERT_TRUE(r.ok) << r.error;
    if (c.formulation == "enum-exhaustive") {
      EXPECT_NE(r.notes.find(" 0 pruned by bound"), std::string::npos) << r.notes;
      EXPECT_GE(r.metrics.at("combinations_evaluated"), 1.0);
    }
  }
}

TEST(Runner, RunsFileDropsOnlyAPartialLastLine) {
  const fs::path dir = scratch("runs_file");
  CaseRecord r;
  r.id = "0123456789abcdef";
  r.ok = true;
  r.metrics["team_cost"] = 1.5;
  r.metrics["tot_spread_s"] = std::nan("");
  const std::string line = record_to_json_line(r);
  write(dir / "runs.jsonl", line + line.substr(0, 20));
  RunsFile f = read_runs_file((dir / "runs.jsonl").string());
  ASSERT_EQ(f.records.size(), 1u);
  EXPECT_TRUE(f.partial_tail);
  EXPECT_EQ(f.valid_bytes, line.size());
  EXPECT_DOUBLE_EQ(f.records[0].metrics["team_cost"], 1.5);
  EXPECT_TRUE(std::isnan(f.records[0].metrics["tot_spread_s"]));

  write(dir / "runs.jsonl", line + "{\"case\": \"broken\n" + line);
  EXPECT_THROW(read_runs_file((dir / "runs.jsonl").string()), InputError);
}

TEST(Report, GroupStatisticsAndGrowthSlope) {
  const GroupStat m = group_stat({2, 4, 4, 4, 5, 5, 7, 9, std::nan("")}, Statistic::MeanStd);
  EXPECT_EQ(m.n, 8u);
  EXPECT_DOUBLE_EQ(m.center, 5.0);
  EXPECT_NEAR(m.spread, std::sqrt(32.0 / 7.0), 1e-12);  // sample standard deviation
  const GroupStat q = group_stat({1, 2, 3, 4, 5}, Statistic::MedianIqr);
  EXPECT_DOUBLE_EQ(q.center, 3.0);
  EXPECT_DOUBLE_EQ(q.lo, 2.0);
  EXPECT_DOUBLE_EQ(q.hi, 4.0);
  EXPECT_EQ(group_stat({}, Statistic::MeanStd).n, 0u);

  std::vector<double> x{100, 300, 1000, 3000, 10000}, y;
  for (double v : x) y.push_back(3.0 * std::pow(v, 1.5));
  EXPECT_NEAR(loglog_slope(x, y), 1.5, 1e-12);
  EXPECT_TRUE(std::isnan(loglog_slope({5, 5}, {1, 2})));
}

}  // namespace
}  // namespace cti
