#pragma once
// The cti subcommands, free of any command-line parsing library so that they can be called
// from tests and from the experiment runner. Each returns the process exit code.
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/model/scenario.hpp"

namespace cti {

// Exit codes shared by every command.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;     // an internal error or a file that could not be written
constexpr int kExitBadInput = 2;    // the user's input is wrong (file, key, value)
constexpr int kExitNoPlan = 3;      // planning failed (no common TOT, solver failure)

struct CommandIo {
  std::ostream& out;
  std::ostream& err;
};

// Where a command writes its human-readable text: to `err` when its JSON output goes to the
// standard output (`--json -`), so that the standard output holds the JSON alone.
CommandIo text_io_for(CommandIo io, const std::string& json_out);

int cmd_validate(const std::string& scenario_file, CommandIo io, bool strict = false);

struct GraphArgs {
  std::string scenario;
  std::string json_out;
};
int cmd_graph(const GraphArgs& a, CommandIo io);

struct PathsArgs {
  std::string scenario;
  std::string vehicle;  // empty: every vehicle
  std::optional<int> k;
  std::string json_out;
};
int cmd_paths(const PathsArgs& a, CommandIo io);

struct PlanArgs {
  std::string scenario;
  std::string formulation = "decoupled";
  std::string json_out;
  std::string figures_dir;
  std::vector<std::string> settings;  // --set formulation.option=value, in order
  std::optional<double> time_budget;  // --time-budget: overrides planner.time_budget_s
  bool strict = false;                // --strict: the reader's warnings refuse the file
};
int cmd_plan(const PlanArgs& a, CommandIo io);

// The scenario file with `--time-budget` (when given) in place of its planner.time_budget_s,
// checked like the file's own value. The reader's warnings go to io.err, "warning: " first;
// with `strict` the first of them is an InputError (exit 2) instead.
Scenario load_scenario_for_command(const std::string& file, const std::optional<double>& time_budget,
                                   CommandIo io, bool strict = false);

// Every formulation with its declared options (name, type, default, allowed values, doc).
int cmd_formulations(CommandIo io);

// The scenario's formulation_options followed by the `--set formulation.option=value`
// overrides (a later one wins), every one checked against the registry (InputError naming
// the file or `origin`, the caller's name for the overrides, the line, the key and the problem).
std::vector<FormulationSetting> formulation_settings(const Scenario& s,
                                                     const std::vector<std::string>& overrides,
                                                     const std::string& origin = "--set");

// Runs `body` and turns the project's exceptions into messages and exit codes: InputError
// -> kExitBadInput, PlanningError -> kExitNoPlan, anything else -> kExitFailure.
int run_guarded(CommandIo io, const std::function<int()>& body);

}  // namespace cti
