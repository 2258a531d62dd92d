#pragma once
// `cti compare`: one scenario planned by several formulations, side by side.
#include <optional>
#include <string>
#include <vector>

#include "experiments/commands/commands.hpp"

namespace cti {

struct CompareArgs {
  std::string scenario;
  std::vector<std::string> formulations;  // empty: every registered formulation
  std::string json_out;
  std::vector<std::string> settings;  // --set formulation.option=value, in order
  std::optional<double> time_budget;  // --time-budget: overrides planner.time_budget_s (each formulation)
  bool strict = false;                // --strict: the reader's warnings refuse the file
};
int cmd_compare(const CompareArgs& a, CommandIo io);

}  // namespace cti
