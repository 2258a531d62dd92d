#pragma once
// `cti simulate`: the closed-loop mission with pop-up threats and replanning.
#include <optional>
#include <string>
#include <vector>

#include "experiments/commands/commands.hpp"

namespace cti {

struct SimulateArgs {
  std::string scenario;
  std::string formulation = "decoupled";
  std::string latency;                 // "" keeps the scenario's; "none", "measured[:FACTOR]", or seconds
  std::optional<double> speed_scale;   // overrides simulation.speed_scale
  std::optional<unsigned> seed;        // overrides simulation.seed
  std::optional<double> noise;         // overrides simulation.position_noise_std
  std::string out_dir;                 // required
  std::vector<std::string> settings;   // --set formulation.option=value, in order
  std::optional<double> time_budget;   // --time-budget: overrides planner.time_budget_s (each replan)
  bool strict = false;                 // --strict: the reader's warnings refuse the file
};
int cmd_simulate(const SimulateArgs& a, CommandIo io);

}  // namespace cti
