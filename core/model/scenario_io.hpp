#pragma once
// Reading and validating scenario files (YAML). Every problem is an InputError naming the
// file, line, key and what is wrong.
#include <string>

#include "core/model/input_error.hpp"
#include "core/model/scenario.hpp"

namespace cti {

class YamlNode;  // core/model/yaml_document.hpp

Scenario load_scenario(const std::string& file);
Scenario load_scenario_from_string(const std::string& text, const std::string& name = "<string>");
// Reads a scenario from an already parsed node (used by experiment files).
Scenario scenario_from_yaml(const YamlNode& root, const std::string& file);

// Semantic checks of an assembled scenario (also run by the loaders): speeds, heading rates,
// starts and targets inside the field and outside every lethal radius, unique ids. Scenarios
// built in code (random generators, tests) go through the same checks.
void validate_scenario(const Scenario& s);

// The file a scenario was read from, or "<scenario>" for one built in code: what its errors name.
std::string scenario_file_label(const Scenario& s);

const char* to_string(ExposureRule r);
const char* to_string(Detection d);
const char* to_string(LatencyModel m);
const char* to_string(NetworkTopology t);

}  // namespace cti
