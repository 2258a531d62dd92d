#pragma once
// One formulation option given by a user: a scenario file's `formulation_options` scalar, an
// experiment's `set:`/`sweep:` value or a `--set formulation.option=value` override. The
// model layer keeps it as text with where it came from; the planning layer
// (FormulationRegistry) knows the formulations and checks the name and the value.
#include <string>

namespace cti {

struct FormulationSetting {
  std::string formulation;  // a registry name, e.g. "centralized-enum"
  std::string option;       // one of its declared options, e.g. "max_combinations"
  std::string value;        // the scalar's text
  std::string file;         // where it was given ("--set" for the command line)
  int line = 0;             // 1-based; 0 when unknown

  std::string key() const;  // the key path named in errors
};

// Parses a command-line override `formulation.option=value`; throws InputError(`where`, 0,
// text, problem) when it has not that shape.
FormulationSetting parse_formulation_setting(const std::string& text, const std::string& where);

}  // namespace cti
