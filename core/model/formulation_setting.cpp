#include "core/model/formulation_setting.hpp"

#include "core/model/input_error.hpp"

namespace cti {

std::string FormulationSetting::key() const {
  return "formulation_options." + formulation + "." + option;
}

FormulationSetting parse_formulation_setting(const std::string& text, const std::string& where) {
  const size_t eq = text.find('=');
  const size_t dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
      dot + 1 == eq || eq + 1 == text.size())
    throw InputError(where, 0, text, "expected formulation.option=value, e.g. centralized-enum.max_combinations=100000");
  FormulationSetting s;
  s.formulation = text.substr(0, dot);
  s.option = text.substr(dot + 1, eq - dot - 1);
  s.value = text.substr(eq + 1);
  s.file = where;
  return s;
}

}  // namespace cti
