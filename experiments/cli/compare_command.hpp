#pragma once
// `cti compare`: one scenario planned by several formulations, side by side.
#include <optional>
#include <string>
#include <vector>

#include "experiments/cli/commands.hpp"

namespace cti {

struct CompareArgs {
  std::string scenario;
  std::vector<std::string> formulations;  // empty: decoupled, centralized-enum, centralized-trajectory, independent
  std::string json_out;
  std::vector<std::string> settings;  // --set formulation.option=value, in order
  std::optional<double> time_budget;  // --time-budget: overrides planner.time_budget_s (each formulation)
};
int cmd_compare(const CompareArgs& a, CommandIo io);

}  // namespace cti
