#pragma once
// A value of an experiment (a fixed `set:` value or a swept one) written into a scenario
// document at its key path, and where it came from, so that an error in the scenario built can
// be traced back to the value that caused it.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "experiments/runner/experiment.hpp"

namespace cti {

struct ScenarioOverride {
  std::string key;
  YAML::Node value;
  std::string text;
  std::string origin;  // "sweep.simulation.speed_scale" or "set.planner.k"
  int line = 0;
  std::vector<std::string> affects;  // scenario keys the value lands in
};

// Writes `value` at the key path `segs` of `doc`, creating missing mappings on the way; an
// index of kAll writes every element of the list. Throws std::invalid_argument saying which
// part of the path does not fit the document.
void set_key_path(YAML::Node doc, const std::vector<KeySegment>& segs, const YAML::Node& value);

// Writes an override into a scenario document; `simulation.latency` also takes a number of
// seconds (fixed latency) and measured:FACTOR.
void apply_override(YAML::Node doc, const ScenarioOverride& o);

// Does the scenario key of an error fall under an override's key path (`sibling`: or next to
// it in the same mapping, as v_min is to v_max)?
bool key_matches(const std::string& pattern, const std::string& key, bool sibling);

}  // namespace cti
