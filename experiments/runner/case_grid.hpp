#pragma once
// The grid of an experiment's cases: every combination of swept values, formulation and Monte
// Carlo seed, each with its scenario built and validated.
// A case is identified by a stable hash of its definition (experiment name, mode, scenario or
// generator, fixed values, formulation, swept values and Monte Carlo seed), so a resumed run
// skips exactly the cases already recorded, and a case whose definition changed runs again.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/model/scenario.hpp"
#include "experiments/runner/experiment.hpp"

namespace cti {

struct ExperimentCase {
  size_t index = 0;            // position in the grid
  std::string id;              // 16 hex digits
  std::string formulation;     // its entry's label
  size_t formulation_index = 0;  // its entry in Experiment::formulations
  std::vector<std::pair<std::string, ParamValue>> params;  // swept key path -> value, sweep order
  int mc_seed = 1;             // the Monte Carlo seed as listed in the file
  size_t mc_index = 0;         // its position in the list
  unsigned seed = 0;           // derived seed: generator and simulation noise
  std::shared_ptr<const Scenario> scenario;

  // The value text of "formulation" or of a swept key; "" if the key is neither.
  std::string value(const std::string& key) const;
  // "decoupled, simulation.speed_scale=3, seed 2", for messages and progress lines.
  std::string label() const;
};

// Every case of the grid with its scenario built and validated (in case order). The first
// invalid case is an InputError naming the experiment file, the line and key path of the value
// that makes it invalid, and the problem. Nothing is written.
std::vector<ExperimentCase> expand_cases(const Experiment& e);

bool matches(const CaseCondition& c, const ExperimentCase& k);
// The values of the experiment's group_by keys for a case.
std::vector<std::string> group_values(const Experiment& e, const ExperimentCase& c);
// Per group, the case whose figures are drawn: the first Monte Carlo seed of the group among
// the cases that satisfy case_figures.where. Empty without case_figures.
std::vector<size_t> representative_cases(const Experiment& e, const std::vector<ExperimentCase>& cases);

}  // namespace cti
