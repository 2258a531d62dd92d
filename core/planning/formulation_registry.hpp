#pragma once
// Formulations by name: what `cti formulations` lists and what an experiment or scenario
// names. Each entry declares its options (name, type, default, range, doc); the registry
// resolves the values a user gave (FormulationSetting: scenario file, experiment, `--set`)
// against them and hands them to the entry's factory, so each plan gets a fresh planner with
// checked options.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/model/formulation_setting.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/option_values.hpp"

namespace cti {

class FormulationRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Formulation>(const OptionValues&)>;
  struct Entry {
    std::string name;
    std::string summary;
    std::vector<OptionDeclaration> options;
    Factory make;
    std::vector<PlanPropertyDeclaration> properties;  // what its plans may report
  };

  // Throws std::invalid_argument for a name registered twice, an invalid option declaration
  // or a property declared twice.
  void add(std::string name, std::string summary, std::vector<OptionDeclaration> options,
           Factory make, std::vector<PlanPropertyDeclaration> properties = {});
  // Every property some formulation declares, each name once (the first declaration), in
  // registry order; throws std::logic_error when two formulations declare one name with
  // different types or units.
  std::vector<PlanPropertyDeclaration> plan_properties() const;
  bool contains(const std::string& name) const;
  const std::vector<Entry>& entries() const { return entries_; }

  // The entry called `name`; throws InputError(where, 0, "", ...) listing the known names when
  // there is none (`where` says where the name came from, e.g. "--formulation").
  const Entry& entry(const std::string& name, const std::string& where = "formulation") const;
  // `name`'s defaults with every setting for it applied in order (a later one wins). Throws
  // InputError at a setting's file, line and key for an unknown option or a bad value.
  OptionValues resolve(const std::string& name, const std::vector<FormulationSetting>& settings,
                       const std::string& where = "formulation") const;
  // A planner `name` with the settings that name it (the others are ignored: a scenario may
  // configure several formulations).
  std::unique_ptr<Formulation> create(const std::string& name,
                                      const std::vector<FormulationSetting>& settings = {},
                                      const std::string& where = "formulation") const;
  // Every setting names a registered formulation and one of its options, with a value it
  // allows; throws InputError at the first one that does not.
  void validate(const std::vector<FormulationSetting>& settings) const;

 private:
  std::vector<Entry> entries_;
};

}  // namespace cti
