#pragma once
// What the scenario reader warns about: values that pass every check but would give plausible,
// wrong results (internal to the reader; the YAML tree stays out of the public headers).
#include <vector>

#include "core/model/input_warning.hpp"
#include "core/model/scenario.hpp"

namespace cti {

class YamlNode;  // core/model/yaml_document.hpp

// `root` is the document `s` was read from: the radian keys' values as written (a heading is
// wrapped when read) and the lines the warnings name.
std::vector<InputWarning> probable_mistakes(const Scenario& s, const YamlNode& root);

}  // namespace cti
