// The `cti` binary run as a user runs it: a child process per command, stdout, stderr and the
// exit code captured separately. Checks the contract every subcommand shares (docs/cli.md
// "Commands"): 0 success, 1 other failure (an output that cannot be written), 2 bad input (the
// message names file, line, key and problem), 3 no plan (the message names the vehicles);
// results on stdout or in the named file, diagnostics on stderr; a failing command leaves no
// output file, and an earlier one is left as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/model/version.hpp"
#include "tests/file_text.hpp"
#include "tests/subprocess.hpp"

namespace cti {
namespace {

namespace fs = std::filesystem;

const std::string kCti = CTI_BINARY_DIR "/experiments/cti";
const std::string kScenarios = CTI_SOURCE_DIR "/experiments/scenarios";

// ---------------------------------------------------------------------------------------
// Running the binary

using test::Outcome;

// Runs kCti with `args` to its end; a child still running after `timeout_s` is killed, so a
// hang fails the test.
Outcome cti(const std::vector<std::string>& args, double timeout_s = 30.0) {
  return test::run_program(kCti, args, timeout_s);
}

using test::contains;
using test::read_text;
using test::write_text;

// The names in a folder, so that a leftover temporary file shows up.
std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// ---------------------------------------------------------------------------------------
// Scenarios written for these tests

// Two vehicles past one threat (2 m clear of both straight lines): valid, and quick to plan,
// simulate and compare.
const char* const kTiny = R"(name: tiny
field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}
threats:
  - {id: T1, position: [2, 5], lethal_radius: 0.5}
vehicles:
  - {id: A, start: [1, 1], heading_deg: 45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 9]}
  - {id: B, start: [1, 9], heading_deg: -45, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 2]}
)";

// Valid, but no common time over target: A's trip takes 2-3 s, B's 14-21 s, and jogs are off.
// No threats: each vehicle's only road is its direct segment, 3 m and 18 m long.
const char* const kNoCommonTot = R"(name: no_common_tot
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 20}
planner: {allow_extension: false}
vehicles:
  - {id: Near, start: [1, 1], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [4, 1]}
  - {id: Far, start: [1, 18], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19, 18]}
)";

// A fresh folder per test under the build tree, named after the test.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = fs::path(CTI_BINARY_DIR) / "test_cli_tmp" / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string file(const std::string& name, const std::string& text) const {
    write_text(dir_ / name, text);
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // A regular file: a folder cannot be created under it (exit 1 even as root).
  std::string blocker() const { return file("blocker", "a file, not a folder\n"); }

  fs::path dir_;
};

// ---------------------------------------------------------------------------------------
// Help, version, usage errors

const std::vector<std::string> kSubcommands = {"validate", "graph",    "paths",   "formulations",
                                               "plan",     "simulate", "compare", "run"};

TEST_F(Cli, HelpListsEverySubcommandOnStdout) {
  const Outcome r = cti({"--help"});
  EXPECT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(r.err.empty()) << r;
  for (const std::string& sub : kSubcommands) EXPECT_TRUE(contains(r.out, "\n  " + sub)) << sub << "\n" << r;
  for (const std::string& sub : kSubcommands) {
    const Outcome h = cti({sub, "--help"});
    EXPECT_EQ(h.rc, 0) << h;
    EXPECT_TRUE(h.err.empty()) << h;
    EXPECT_TRUE(contains(h.out, sub)) << h;
    EXPECT_TRUE(contains(h.out, "--help")) << h;
  }
}

TEST_F(Cli, VersionIsTheLibrarysOnStdout) {
  const Outcome r = cti({"--version"});
  EXPECT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(r.err.empty()) << r;
  EXPECT_EQ(r.out.rfind(std::string("cti ") + cti_version() + " (", 0), 0u) << r;
}

TEST_F(Cli, UsageErrorsAreBadInputOnStderr) {
  const std::string tiny = file("tiny.yaml", kTiny);
  struct Usage {
    std::vector<std::string> args;
    std::string named;  // what stderr must mention
  };
  for (const Usage& u : std::vector<Usage>{
           {{}, "subcommand"},
           {{"frobnicate"}, "frobnicate"},
           {{"plan", tiny, "--frobnicate"}, "--frobnicate"},
           {{"plan"}, "SCENARIO"},
           {{"paths", tiny, "--k", "three"}, "--k"},
           {{"simulate", tiny}, "--out"},
           {{"run", tiny, "--out", path("o"), "--resume", "--force"}, "--force"},
           {{"run", tiny, "--out", path("o"), "--max-cases", "0"}, "--max-cases"}}) {
    const Outcome r = cti(u.args);
    std::string cmd;
    for (const std::string& a : u.args) cmd += " " + a;
    EXPECT_EQ(r.rc, 2) << "cti" << cmd << "\n" << r;
    EXPECT_TRUE(r.out.empty()) << "cti" << cmd << "\n" << r;
    EXPECT_TRUE(contains(r.err, u.named)) << "cti" << cmd << ": expected '" << u.named << "'\n" << r;
  }
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml"}));
}

// ---------------------------------------------------------------------------------------
// validate

TEST_F(Cli, ValidateAcceptsTheShippedScenarios) {
  std::vector<std::string> files = {kScenarios + "/magicc_lab.yaml"};
  for (const auto& e : fs::directory_iterator(kScenarios + "/degenerate"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  ASSERT_GE(files.size(), 6u);
  for (const std::string& f : files) {
    const Outcome r = cti({"validate", f});
    EXPECT_EQ(r.rc, 0) << f << "\n" << r;
    EXPECT_EQ(r.out.rfind(f + ": ok (", 0), 0u) << r;
    EXPECT_TRUE(r.err.empty()) << r;
  }
  const Outcome magicc = cti({"validate", files[0]});
  EXPECT_TRUE(contains(magicc.out, "(3 vehicles, 30 threats of which 3 pop-up")) << magicc;
}

// A bad scenario, made from kTiny by one text replacement.
struct BadScenario {
  std::string name;
  std::string from, to;
  int line;             // 1-based line the message must name
  std::string key;      // key path the message must name ("" for a YAML syntax error)
  std::string problem;  // part of the problem the message must state
};

void PrintTo(const BadScenario& b, std::ostream* os) { *os << b.name; }

class CliBadScenario : public Cli, public ::testing::WithParamInterface<BadScenario> {};

// Every command that reads a scenario rejects it the same way: exit 2, file:line: key: problem
// on stderr, nothing on stdout, no output written, and an earlier output file left as it was.
TEST_P(CliBadScenario, EveryCommandRejectsItAndWritesNothing) {
  const BadScenario& b = GetParam();
  std::string text = kTiny;
  const size_t at = text.find(b.from);
  ASSERT_NE(at, std::string::npos) << b.from;
  text.replace(at, b.from.size(), b.to);
  const std::string scen = file("bad.yaml", text);
  const std::string earlier = file("earlier.json", "{\"earlier\": true}\n");
  const std::string where = scen + ":" + std::to_string(b.line) + ": " + (b.key.empty() ? "" : b.key + ": ");
  const std::vector<std::vector<std::string>> commands = {
      {"validate", scen},
      {"graph", scen, "--json", earlier},
      {"paths", scen, "--vehicle", "A", "--json", earlier},
      {"plan", scen, "--json", earlier, "--figures", path("figures")},
      {"compare", scen, "--formulations", "decoupled,independent", "--json", earlier},
      {"simulate", scen, "--out", path("sim")}};
  for (const auto& args : commands) {
    const Outcome r = cti(args);
    SCOPED_TRACE("cti " + args[0]);
    EXPECT_EQ(r.rc, 2) << r;
    EXPECT_TRUE(r.out.empty()) << r;
    EXPECT_TRUE(contains(r.err, where)) << "expected '" << where << "'\n" << r;
    EXPECT_TRUE(contains(r.err, b.problem)) << "expected '" << b.problem << "'\n" << r;
  }
  EXPECT_EQ(read_text(earlier), "{\"earlier\": true}\n");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"bad.yaml", "earlier.json"}));
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, CliBadScenario,
    ::testing::Values(
        BadScenario{"malformed_yaml", "position: [2, 5],", "position: [2, 5,", 4, "", "malformed YAML"},
        BadScenario{"unknown_key", "lethal_radius: 0.5}", "lethal_radius: 0.5, strenght: 2}", 4,
                    "threats[0].strenght", "did you mean 'strength'"},
        BadScenario{"nan", "v_max: 1.5, psi_dot_max_deg: 30, target: [9, 9]",
                    "v_max: .nan, psi_dot_max_deg: 30, target: [9, 9]", 6, "vehicles[0].v_max", "finite"},
        BadScenario{"vmin_above_vmax", "v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 2]",
                    "v_min: 2.0, v_max: 1.5, psi_dot_max_deg: 30, target: [9, 2]", 7, "vehicles[1].v_min",
                    "must not exceed v_max"},
        BadScenario{"start_inside_threat", "start: [1, 1]", "start: [2.2, 5.1]", 6, "vehicles[0].start",
                    "inside the lethal radius of threat 'T1'"}),
    [](const ::testing::TestParamInfo<BadScenario>& info) { return info.param.name; });

TEST_F(Cli, AMissingScenarioFileIsBadInput) {
  const std::string missing = path("missing.yaml");
  for (const std::string sub : {"validate", "graph", "paths", "plan", "compare"}) {
    const Outcome r = cti({sub, missing});
    EXPECT_EQ(r.rc, 2) << sub << "\n" << r;
    EXPECT_TRUE(r.out.empty()) << r;
    EXPECT_TRUE(contains(r.err, missing)) << r;
  }
}

// ---------------------------------------------------------------------------------------
// graph, paths, formulations

TEST_F(Cli, GraphWritesParsableJsonAndReportsOnStdout) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const std::string out = path("graph.json");
  const Outcome r = cti({"graph", tiny, "--json", out});
  ASSERT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(r.err.empty()) << r;
  EXPECT_EQ(r.out.rfind("road graph: ", 0), 0u) << r;
  EXPECT_TRUE(contains(r.out, "wrote " + out)) << r;
  const nlohmann::json j = nlohmann::json::parse(read_text(out));
  for (const char* key : {"vertices", "edges", "vehicles"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["vehicles"].size(), 2u);
  EXPECT_GT(j["edges"].size(), 0u);
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "graph.json"}));
}

TEST_F(Cli, AnOutputThatCannotBeWrittenIsExitOneAndLeavesNothing) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const std::string block = blocker();
  // A folder in the way of the file (the rename fails) and a file in the way of a folder.
  fs::create_directories(dir_ / "taken.json");
  for (const std::string& target : {path("taken.json"), block + "/graph.json"}) {
    const Outcome r = cti({"graph", tiny, "--json", target});
    EXPECT_EQ(r.rc, 1) << target << "\n" << r;
    EXPECT_TRUE(contains(r.err, "error: ")) << r;
    EXPECT_TRUE(contains(r.err, target.substr(0, target.rfind('/')))) << r;
  }
  const Outcome p = cti({"paths", tiny, "--vehicle", "A", "--json", block + "/p.json"});
  EXPECT_EQ(p.rc, 1) << p;
  EXPECT_TRUE(contains(p.err, "cannot create folder " + block)) << p;
  const Outcome c = cti({"compare", tiny, "--formulations", "independent", "--json", block + "/c.json"});
  EXPECT_EQ(c.rc, 1) << c;
  EXPECT_TRUE(contains(c.err, "cannot create folder " + block)) << c;
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "blocker", "taken.json"}));
  EXPECT_TRUE(entries(dir_ / "taken.json").empty());
}

TEST_F(Cli, PathsListsCandidatesAndRejectsBadOptions) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const Outcome all = cti({"paths", tiny, "--k", "3"});
  ASSERT_EQ(all.rc, 0) << all;
  EXPECT_TRUE(all.err.empty()) << all;
  EXPECT_TRUE(contains(all.out, "vehicle A: ")) << all;
  EXPECT_TRUE(contains(all.out, "vehicle B: ")) << all;

  const std::string out = path("paths.json");
  const Outcome one = cti({"paths", tiny, "--vehicle", "B", "--k", "3", "--json", out});
  ASSERT_EQ(one.rc, 0) << one;
  EXPECT_FALSE(contains(one.out, "vehicle A: ")) << one;
  const nlohmann::json j = nlohmann::json::parse(read_text(out));
  EXPECT_EQ(j["vehicle"], "B");
  ASSERT_TRUE(j["paths"].is_array());
  EXPECT_GE(j["paths"].size(), 1u);
  EXPECT_LE(j["paths"].size(), 3u);
  for (const auto& p : j["paths"])
    for (const char* key : {"waypoints", "length", "exposure", "cost"}) EXPECT_TRUE(p.contains(key)) << key;

  const std::string other = path("other.json");
  struct Bad {
    std::vector<std::string> args;
    std::string named;
  };
  for (const Bad& b : std::vector<Bad>{{{"--vehicle", "Z"}, "--vehicle: no vehicle 'Z' in the scenario (vehicles: A, B)"},
                                       {{"--k", "0"}, "--k: k must be >= 1"},
                                       {{"--json", other}, "--json needs --vehicle"}}) {
    std::vector<std::string> args = {"paths", tiny};
    args.insert(args.end(), b.args.begin(), b.args.end());
    const Outcome r = cti(args);
    EXPECT_EQ(r.rc, 2) << r;
    EXPECT_TRUE(r.out.empty()) << r;
    EXPECT_TRUE(contains(r.err, b.named)) << "expected '" << b.named << "'\n" << r;
  }
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "paths.json"}));
}

TEST_F(Cli, FormulationsListsTheRegisteredPlanners) {
  const Outcome r = cti({"formulations"});
  ASSERT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(r.err.empty()) << r;
  for (const char* name : {"decoupled", "independent", "centralized-enum", "centralized-trajectory"})
    EXPECT_TRUE(contains("\n" + r.out, std::string("\n") + name + " ")) << name << "\n" << r;
}

// ---------------------------------------------------------------------------------------
// plan

TEST_F(Cli, PlanWritesTheJsonAndFigures) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const std::string out = path("plan.json");
  const Outcome r = cti({"plan", tiny, "--json", out, "--figures", path("figures")});
  ASSERT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(r.err.empty()) << r;
  EXPECT_TRUE(contains(r.out, "decoupled plan for tiny (2 vehicles)")) << r;
  EXPECT_TRUE(contains(r.out, "theta* = ")) << r;
  const nlohmann::json j = nlohmann::json::parse(read_text(out));
  for (const char* key : {"formulation", "tot", "team_cost", "feasible_tot", "vehicles", "communication_bytes"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["formulation"], "decoupled");
  ASSERT_EQ(j["vehicles"].size(), 2u);
  EXPECT_EQ(j["vehicles"][0]["id"], "A");
  EXPECT_EQ(j["vehicles"][1]["id"], "B");
  EXPECT_EQ(entries(dir_ / "figures"), (std::set<std::string>{"map.svg", "coordination.svg"}));
  for (const char* svg : {"map.svg", "coordination.svg"}) {
    const std::string text = read_text(dir_ / "figures" / svg);
    EXPECT_EQ(text.rfind("<svg", 0), 0u) << svg;
    EXPECT_TRUE(contains(text, "</svg>")) << svg;
  }
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "plan.json", "figures"}));
}

TEST_F(Cli, PlanWithNoCommonTotIsExitThreeNamingTheVehicles) {
  const std::string scen = file("no_tot.yaml", kNoCommonTot);
  const std::string earlier = file("plan.json", "earlier\n");
  for (const std::string f : {"decoupled", "centralized-enum"}) {
    const Outcome r = cti({"plan", scen, "--formulation", f, "--json", earlier, "--figures", path("figures")});
    EXPECT_EQ(r.rc, 3) << f << "\n" << r;
    EXPECT_TRUE(r.out.empty()) << r;
    EXPECT_EQ(r.err.rfind("planning failed: ", 0), 0u) << r;
    EXPECT_TRUE(contains(r.err, "Near")) << r;
    EXPECT_TRUE(contains(r.err, "Far")) << r;
  }
  EXPECT_EQ(read_text(earlier), "earlier\n");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"no_tot.yaml", "plan.json"}));
}

TEST_F(Cli, PlanFailingToWriteItsFiguresWritesNoJsonEither) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const std::string block = blocker();
  const Outcome r = cti({"plan", tiny, "--json", path("plan.json"), "--figures", block + "/figures"});
  EXPECT_EQ(r.rc, 1) << r;
  EXPECT_TRUE(contains(r.err, "cannot create folder " + block)) << r;
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "blocker"}));
  const Outcome u = cti({"plan", tiny, "--formulation", "decoupld", "--json", path("plan.json")});
  EXPECT_EQ(u.rc, 2) << u;
  EXPECT_TRUE(u.out.empty()) << u;
  EXPECT_TRUE(contains(u.err, "--formulation: ")) << u;
  EXPECT_TRUE(contains(u.err, "decoupld")) << u;
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "blocker"}));
}

// ---------------------------------------------------------------------------------------
// compare

TEST_F(Cli, CompareTabulatesTheFormulationsAndWritesJson) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const std::string out = path("compare.json");
  const Outcome r = cti({"compare", tiny, "--formulations", "decoupled, independent", "--json", out});
  ASSERT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(r.err.empty()) << r;
  EXPECT_TRUE(contains(r.out, "comparison on tiny (2 vehicles")) << r;
  const nlohmann::json j = nlohmann::json::parse(read_text(out));
  for (const char* key : {"scenario", "scenario_file", "rows"}) EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][0]["formulation"], "decoupled");
  EXPECT_EQ(j["rows"][1]["formulation"], "independent");
  double best_gap = 1e300;
  for (const auto& row : j["rows"]) {
    EXPECT_EQ(row["ok"], true) << row.dump();
    EXPECT_GE(row["gap"].get<double>(), 0.0) << row.dump();
    best_gap = std::min(best_gap, row["gap"].get<double>());
  }
  EXPECT_EQ(best_gap, 0.0);  // the gap is measured from the cheapest row
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "compare.json"}));
}

TEST_F(Cli, CompareRejectsUnknownOrRepeatedNamesAndFailsWhenNoFormulationPlans) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const std::string out = path("compare.json");
  for (const auto& [list, named] : std::vector<std::pair<std::string, std::string>>{
           {"decoupled,decoupld", "unknown formulation 'decoupld'"},
           {"independent,independent", "formulation 'independent' is listed twice"}}) {
    const Outcome r = cti({"compare", tiny, "--formulations", list, "--json", out});
    EXPECT_EQ(r.rc, 2) << r;
    EXPECT_TRUE(r.out.empty()) << r;
    EXPECT_TRUE(contains(r.err, "--formulations: " + named)) << r;
  }
  // Every formulation failing is a failed command: the reasons on stderr, no file.
  const std::string scen = file("no_tot.yaml", kNoCommonTot);
  const std::string earlier = file("earlier.json", "earlier\n");
  const Outcome r = cti({"compare", scen, "--formulations", "decoupled,centralized-enum", "--json", earlier});
  EXPECT_EQ(r.rc, 3) << r;
  EXPECT_TRUE(r.out.empty()) << r;
  EXPECT_TRUE(contains(r.err, "decoupled: planning failed: ")) << r;
  EXPECT_TRUE(contains(r.err, "centralized-enum: planning failed: ")) << r;
  EXPECT_TRUE(contains(r.err, "Near")) << r;
  EXPECT_TRUE(contains(r.err, "Far")) << r;
  EXPECT_EQ(read_text(earlier), "earlier\n");
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "no_tot.yaml", "earlier.json"}));
}

// ---------------------------------------------------------------------------------------
// simulate

TEST_F(Cli, SimulateWritesItsFilesAndSummaryJson) {
  // The MAGICC Lab mission: three pop-ups, detected by robots 2, 1 and 3 in turn.
  const std::string scen = kScenarios + "/magicc_lab.yaml";
  const fs::path out = dir_ / "sim";
  const Outcome r = cti({"simulate", scen, "--latency", "0.5", "--seed", "3", "--noise", "0.002", "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(r.err.empty()) << r;
  EXPECT_TRUE(contains(r.out, "magicc_lab: decoupled closed loop, latency fixed 0.5 s, speed x1, noise 0.002 m, seed 3"))
      << r;
  EXPECT_TRUE(contains(r.out, "detected P1 (by vehicle 2)")) << r;
  EXPECT_TRUE(contains(r.out, "TOT spread")) << r;
  const std::set<std::string> files = {"summary.json", "trajectory.csv", "events.csv", "map.svg", "range.svg", "replay.html"};
  EXPECT_EQ(entries(out), files);
  for (const std::string& f : files) EXPECT_TRUE(contains(r.out, "wrote " + (out / f).string())) << f;
  const nlohmann::json j = nlohmann::json::parse(read_text(out / "summary.json"));
  for (const char* key : {"scenario", "formulation", "latency", "seed", "planned_tot", "tot_spread_s", "all_arrived",
                          "replans", "hits", "vehicles", "detections", "replan_events", "plans", "field", "threats"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["threats"].size(), 30u);  // the map: 27 known threats and 3 pop-ups
  for (const nlohmann::json& p : j["plans"])
    for (const nlohmann::json& v : p["vehicles"]) EXPECT_FALSE(v["trajectory"]["segments"].empty());
  EXPECT_EQ(j["scenario"], "magicc_lab");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["latency"]["model"], "fixed");
  EXPECT_EQ(j["detections"].size(), 3u);
  EXPECT_EQ(j["replans"], 3);
  EXPECT_EQ(j["vehicles"].size(), 3u);
}

TEST_F(Cli, SimulateFailuresWriteNothing) {
  const std::string tiny = file("tiny.yaml", kTiny);
  const std::string block = blocker();
  const Outcome w = cti({"simulate", tiny, "--out", block + "/sim"});
  EXPECT_EQ(w.rc, 1) << w;
  EXPECT_TRUE(w.out.empty()) << w;
  EXPECT_TRUE(contains(w.err, "cannot create folder " + block)) << w;
  for (const std::string lat : {"soon", "-3", "nan"}) {
    const Outcome r = cti({"simulate", tiny, "--latency", lat, "--out", path("sim")});
    EXPECT_EQ(r.rc, 2) << r;
    EXPECT_TRUE(r.out.empty()) << r;
    EXPECT_TRUE(contains(r.err, "--latency: '" + lat + "'")) << r;
  }
  const Outcome s = cti({"simulate", tiny, "--speed-scale", "0", "--out", path("sim")});
  EXPECT_EQ(s.rc, 2) << s;
  EXPECT_TRUE(contains(s.err, "--speed-scale: must be positive")) << s;
  const Outcome n = cti({"simulate", file("no_tot.yaml", kNoCommonTot), "--out", path("sim")});
  EXPECT_EQ(n.rc, 3) << n;
  EXPECT_TRUE(n.out.empty()) << n;
  EXPECT_TRUE(contains(n.err, "planning failed: ")) << n;
  EXPECT_TRUE(contains(n.err, "Near")) << n;
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "blocker", "no_tot.yaml"}));
}

// ---------------------------------------------------------------------------------------
// run

std::string tiny_experiment(const std::string& scenario) {
  return "name: tiny_run\nscenario: " + scenario + "\nmode: plan\nformulations: [decoupled]\nseeds: 1\n";
}

TEST_F(Cli, RunRecordsAOneCaseExperiment) {
  file("tiny.yaml", kTiny);
  const std::string exp = file("exp.yaml", tiny_experiment("tiny.yaml"));  // relative to the experiment file
  const fs::path out = dir_ / "out";
  const Outcome r = cti({"run", exp, "--out", out.string(), "--jobs", "1", "--no-figures"});
  ASSERT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(contains(r.out, "tiny_run: 1 cases")) << r;
  EXPECT_TRUE(contains(r.out, "1 of 1 cases recorded")) << r;
  EXPECT_TRUE(contains(r.err, "[1/1] ok")) << r;  // progress is a diagnostic
  for (const char* f : {"runs.jsonl", "results.csv", "summary.md", "manifest.json", "experiment.yaml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string runs = read_text(out / "runs.jsonl");
  ASSERT_EQ(std::count(runs.begin(), runs.end(), '\n'), 1) << runs;
  const nlohmann::json rec = nlohmann::json::parse(runs);
  EXPECT_EQ(rec["status"], "ok") << rec.dump();
  EXPECT_EQ(rec["formulation"], "decoupled");
  // One case at a time: its peak memory is recorded (PeakMemory in test_runner.cpp checks the
  // measurement itself; a tiny plan needs well under 100 MB).
  ASSERT_TRUE(rec["metrics"]["peak_mb"].is_number()) << rec.dump();
  EXPECT_GE(rec["metrics"]["peak_mb"].get<double>(), 0.0);
  EXPECT_LT(rec["metrics"]["peak_mb"].get<double>(), 100.0);
  const nlohmann::json manifest = nlohmann::json::parse(read_text(out / "manifest.json"));
  for (const char* key : {"experiment", "cases", "recorded", "failed", "complete", "sessions"})
    EXPECT_TRUE(manifest.contains(key)) << key;
  EXPECT_EQ(manifest["cases"], 1);
  EXPECT_EQ(manifest["complete"], true);
  // --no-figures: no publication figures, and no word about them (tests/python covers them).
  EXPECT_FALSE(fs::exists(out / "figures")) << "a plan experiment without charts draws nothing";
  EXPECT_FALSE(contains(r.out + r.err, "figures")) << r;

  // A second run into the same folder without --resume or --force is refused and changes nothing.
  const Outcome again = cti({"run", exp, "--out", out.string()});
  EXPECT_EQ(again.rc, 2) << again;
  EXPECT_TRUE(again.out.empty()) << again;
  EXPECT_TRUE(contains(again.err, "--resume")) << again;
  EXPECT_EQ(read_text(out / "runs.jsonl"), runs);
  const Outcome resumed = cti({"run", exp, "--out", out.string(), "--resume", "--no-figures"});
  EXPECT_EQ(resumed.rc, 0) << resumed;
  EXPECT_EQ(read_text(out / "runs.jsonl"), runs);  // nothing left to run
}

TEST_F(Cli, RunRejectsABadExperimentBeforeWritingAnything) {
  file("tiny.yaml", kTiny);
  const std::string exp = file("exp.yaml", tiny_experiment("tiny.yaml") + "metricz: [team_cost]\n");
  const Outcome r = cti({"run", exp, "--out", path("out")});
  EXPECT_EQ(r.rc, 2) << r;
  EXPECT_TRUE(r.out.empty()) << r;
  EXPECT_TRUE(contains(r.err, exp + ":6: metricz: unknown key")) << r;
  const std::string bad_scen = file("exp2.yaml", tiny_experiment("missing.yaml"));
  const Outcome m = cti({"run", bad_scen, "--out", path("out")});
  EXPECT_EQ(m.rc, 2) << m;
  EXPECT_TRUE(contains(m.err, bad_scen + ":2: scenario: ")) << m;
  const Outcome w = cti({"run", file("exp3.yaml", tiny_experiment("tiny.yaml")), "--out", blocker() + "/out"});
  EXPECT_EQ(w.rc, 1) << w;
  EXPECT_TRUE(contains(w.err, "blocker")) << w;
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"tiny.yaml", "exp.yaml", "exp2.yaml", "exp3.yaml", "blocker"}));
}

}  // namespace
}  // namespace cti
