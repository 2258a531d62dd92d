// Every scenario and experiment under tests/data gives the outcome its header states, through
// the same command functions the cti program calls. A header line
//   # expect: COMMAND EXIT ["text the message must contain"]... [!"text it must not"]... [hits=N]
//             [formulation=NAME] [strict]
// names a command (validate, plan, simulate, run), its exit code and what its messages say;
// strict is the command's --strict (warnings refuse the file);
// hits=N (simulate) is the flight's number of lethal-radius entries; plan and simulate use the
// decoupled formulation unless formulation= says otherwise. A failing command must
// leave no output behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/commands/commands.hpp"
#include "experiments/commands/run_command.hpp"
#include "experiments/commands/simulate_command.hpp"
#include "tests/file_text.hpp"

namespace cti {
namespace {

namespace fs = std::filesystem;

struct Expectation {
  std::string command;
  int exit_code = 0;
  std::vector<std::string> contains, lacks;
  int hits = -1;  // -1: not checked
  std::string formulation = "decoupled";  // formulation=NAME (plan, simulate)
  bool strict = false;                    // strict: --strict (validate, plan, simulate)
  std::string line;  // as written, for messages
};

using test::read_text;

std::vector<Expectation> expectations(const fs::path& file) {
  std::vector<Expectation> out;
  std::istringstream in(read_text(file));
  std::string line;
  const std::string tag = "# expect:";
  while (std::getline(in, line)) {
    if (line.rfind(tag, 0) != 0) continue;
    Expectation e;
    e.line = line;
    std::istringstream words(line.substr(tag.size()));
    words >> e.command >> e.exit_code;
    std::string rest;
    std::getline(words, rest);
    size_t i = 0;
    while (i < rest.size()) {
      if (rest[i] == ' ') {
        ++i;
        continue;
      }
      const bool negated = rest[i] == '!';
      if (negated) ++i;
      if (i < rest.size() && rest[i] == '"') {
        const size_t close = rest.find('"', i + 1);
        if (close == std::string::npos) throw std::runtime_error("unclosed quote in: " + line);
        (negated ? e.lacks : e.contains).push_back(rest.substr(i + 1, close - i - 1));
        i = close + 1;
      } else {
        const size_t end = rest.find(' ', i);
        const std::string word = rest.substr(i, end == std::string::npos ? std::string::npos : end - i);
        if (word.rfind("hits=", 0) == 0) e.hits = std::stoi(word.substr(5));
        else if (word.rfind("formulation=", 0) == 0) e.formulation = word.substr(12);
        else if (word == "strict") e.strict = true;
        else throw std::runtime_error("unknown word '" + word + "' in: " + line);
        i = end == std::string::npos ? rest.size() : end;
      }
    }
    out.push_back(e);
  }
  return out;
}

std::vector<std::string> data_files() {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(CTI_SOURCE_DIR) / "tests/data"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

struct Result {
  int rc = -1;
  std::string out, err;
};

Result run_command(const Expectation& e, const std::string& file, const fs::path& work) {
  std::ostringstream out, err;
  const CommandIo io{out, err};
  Result r;
  if (e.command == "validate") {
    r.rc = run_guarded(io, [&] { return cmd_validate(file, io, e.strict); });
  } else if (e.command == "plan") {
    PlanArgs a;
    a.scenario = file;
    a.formulation = e.formulation;
    a.json_out = (work / "plan.json").string();
    a.figures_dir = (work / "figures").string();
    a.strict = e.strict;
    r.rc = run_guarded(io, [&] { return cmd_plan(a, io); });
  } else if (e.command == "simulate") {
    SimulateArgs a;
    a.scenario = file;
    a.formulation = e.formulation;
    a.out_dir = (work / "flight").string();
    a.strict = e.strict;
    r.rc = run_guarded(io, [&] { return cmd_simulate(a, io); });
  } else if (e.command == "run") {
    RunArgs a;
    a.experiment = file;
    a.out_dir = (work / "run").string();
    a.jobs = 1;
    r.rc = run_guarded(io, [&] { return cmd_run(a, io); });
  } else {
    throw std::runtime_error("unknown command '" + e.command + "'");
  }
  r.out = out.str();
  r.err = err.str();
  return r;
}

class InputCase : public ::testing::TestWithParam<std::string> {};

TEST_P(InputCase, GivesTheOutcomeItsHeaderStates) {
  const fs::path file = fs::path(CTI_SOURCE_DIR) / "tests/data" / GetParam();
  const std::vector<Expectation> expected = expectations(file);
  ASSERT_FALSE(expected.empty()) << file << " has no '# expect:' line";
  for (const Expectation& e : expected) {
    SCOPED_TRACE(e.line);
    const fs::path work = fs::path(CTI_BINARY_DIR) / "test_input_cases_tmp" / file.stem() / e.command;
    fs::remove_all(work);
    fs::create_directories(work);
    const Result r = run_command(e, file.string(), work);
    const std::string all = r.out + r.err;
    EXPECT_EQ(r.rc, e.exit_code) << "stdout:\n" << r.out << "stderr:\n" << r.err;
    for (const std::string& text : e.contains) EXPECT_NE(all.find(text), std::string::npos) << "no '" << text << "' in:\n" << all;
    for (const std::string& text : e.lacks) EXPECT_EQ(all.find(text), std::string::npos) << "'" << text << "' in:\n" << all;
    if (r.rc != 0) {
      // Nothing written: the work folder holds nothing the command made.
      std::vector<std::string> left;
      for (const auto& entry : fs::recursive_directory_iterator(work)) left.push_back(entry.path().string());
      EXPECT_TRUE(left.empty()) << "a failed " << e.command << " left " << left.front();
      // One line, an error or a planning failure, and no results table before it.
      EXPECT_TRUE(r.out.empty()) << r.out;
      continue;
    }
    if (e.command == "plan") {
      const nlohmann::json plan = nlohmann::json::parse(read_text(work / "plan.json"));
      for (const auto& v : plan["vehicles"]) {
        EXPECT_TRUE(v["tot"].is_number() && std::isfinite(v["tot"].get<double>())) << v["id"];
        EXPECT_TRUE(v["speed"].is_number() && std::isfinite(v["speed"].get<double>())) << v["id"];
      }
    }
    if (e.command == "simulate" && e.hits >= 0) {
      const nlohmann::json summary = nlohmann::json::parse(read_text(work / "flight" / "summary.json"));
      int hits = 0;
      for (const auto& v : summary["vehicles"]) hits += v["hits"].get<int>();
      EXPECT_EQ(hits, e.hits);
      EXPECT_TRUE(summary["all_arrived"].get<bool>());
    }
  }
}

std::string case_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = fs::path(info.param).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(TestsData, InputCase, ::testing::ValuesIn(data_files()), case_name);

// `--json FILE --figures BAD`: the figures folder cannot be made, and the JSON is not written
// either (a command that cannot write all its outputs writes none).
TEST(CommandOutputs, AFiguresFolderThatCannotBeMadeWritesNoJson) {
  const fs::path work = fs::path(CTI_BINARY_DIR) / "test_input_cases_tmp" / "outputs_figures";
  fs::remove_all(work);
  fs::create_directories(work);
  { std::ofstream(work / "a_file") << "not a folder\n"; }
  std::ostringstream out, err;
  const CommandIo io{out, err};
  PlanArgs a;
  a.scenario = std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml";
  a.json_out = (work / "b.json").string();
  a.figures_dir = (work / "a_file" / "sub").string();
  const int rc = run_guarded(io, [&] { return cmd_plan(a, io); });
  EXPECT_NE(rc, 0);
  EXPECT_FALSE(fs::exists(work / "b.json"));
  EXPECT_NE(err.str().find("a_file/sub"), std::string::npos) << err.str();
}

// `--json EXISTING_FOLDER`: the message says why, not the "Success" of a cleared error code.
TEST(CommandOutputs, JsonOntoAFolderSaysAFolderIsInTheWay) {
  const fs::path work = fs::path(CTI_BINARY_DIR) / "test_input_cases_tmp" / "outputs_folder";
  fs::remove_all(work);
  fs::create_directories(work / "taken");
  std::ostringstream out, err;
  const CommandIo io{out, err};
  PlanArgs a;
  a.scenario = std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml";
  a.json_out = (work / "taken").string();
  const int rc = run_guarded(io, [&] { return cmd_plan(a, io); });
  EXPECT_NE(rc, 0);
  EXPECT_EQ(err.str().find("Success"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("a folder of that name exists"), std::string::npos) << err.str();
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(work / "taken")) left.push_back(entry.path().string());
  EXPECT_TRUE(left.empty()) << left.front();
}

}  // namespace
}  // namespace cti

namespace cti {
namespace {

// --time-budget overrides the file's planner.time_budget_s, for plan and for every case of run
// (where it is part of the cases' ids, so a sweep over the same key is refused).
TEST(CommandOutputs, TimeBudgetOnTheCommandLine) {
  const fs::path work = fs::path(CTI_BINARY_DIR) / "test_input_cases_tmp" / "time_budget";
  fs::remove_all(work);
  fs::create_directories(work);
  std::ostringstream out, err;
  const CommandIo io{out, err};
  PlanArgs p;
  p.scenario = std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml";
  p.time_budget = 1e-9;
  EXPECT_EQ(run_guarded(io, [&] { return cmd_plan(p, io); }), kExitNoPlan) << err.str();
  EXPECT_NE(err.str().find("planner.time_budget_s = 1e-09 s"), std::string::npos) << err.str();
  p.time_budget = 60.0;
  EXPECT_EQ(run_guarded(io, [&] { return cmd_plan(p, io); }), kExitOk) << err.str();

  { std::ofstream(work / "exp.yaml") << "name: budget\ngenerator: {field: [100, 100], threats: 8, vehicles: 2, k: 3}\n"
                                        "mode: plan\nformulations: [decoupled]\nseeds: 2\n"; }
  RunArgs r;
  r.experiment = (work / "exp.yaml").string();
  r.out_dir = (work / "out").string();
  r.jobs = 1;
  r.time_budget = 1e-9;
  EXPECT_EQ(run_guarded(io, [&] { return cmd_run(r, io); }), kExitOk) << err.str();
  std::ifstream runs(work / "out" / "runs.jsonl");
  int failed = 0, lines = 0;
  for (std::string line; std::getline(runs, line); ++lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    failed += j["status"] == "failed" && j["error"].get<std::string>().find("time_budget_s") != std::string::npos;
  }
  EXPECT_EQ(lines, 2);
  EXPECT_EQ(failed, 2);

  { std::ofstream(work / "sweep.yaml") << "name: budget_sweep\ngenerator: {field: [100, 100], threats: 8, vehicles: 2}\n"
                                          "mode: plan\nformulations: [decoupled]\nsweep:\n  planner.time_budget_s: [1, 2]\n"; }
  r.experiment = (work / "sweep.yaml").string();
  r.out_dir = (work / "out_sweep").string();
  std::ostringstream err2;
  const CommandIo io2{out, err2};
  EXPECT_EQ(run_guarded(io2, [&] { return cmd_run(r, io2); }), kExitBadInput);
  EXPECT_NE(err2.str().find("--time-budget"), std::string::npos) << err2.str();
  EXPECT_FALSE(fs::exists(work / "out_sweep"));
}

}  // namespace
}  // namespace cti
