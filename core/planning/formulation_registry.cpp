#include "core/planning/formulation_registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "core/model/input_error.hpp"

namespace cti {

void FormulationRegistry::add(std::string name, std::string summary,
                              std::vector<OptionDeclaration> options, Factory make,
                              std::vector<PlanPropertyDeclaration> properties) {
  if (contains(name)) throw std::invalid_argument("formulation '" + name + "' is registered twice");
  for (size_t i = 0; i < properties.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (properties[j].name == properties[i].name)
        throw std::invalid_argument(fmt::format("formulation '{}': property '{}' is declared twice", name, properties[i].name));
  try {
    OptionValues check(options);  // rejects invalid declarations and duplicate names
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("formulation '{}': {}", name, e.what()));
  }
  entries_.push_back({std::move(name), std::move(summary), std::move(options), std::move(make), std::move(properties)});
}

std::vector<PlanPropertyDeclaration> FormulationRegistry::plan_properties() const {
  std::vector<PlanPropertyDeclaration> out;
  for (const Entry& e : entries_)
    for (const PlanPropertyDeclaration& p : e.properties) {
      const auto same = std::find_if(out.begin(), out.end(), [&](const PlanPropertyDeclaration& q) { return q.name == p.name; });
      if (same == out.end()) {
        out.push_back(p);
      } else if (same->type != p.type || same->unit != p.unit) {
        throw std::logic_error(fmt::format("property '{}' is declared as {} [{}] and as {} [{}] ('{}')", p.name,
                                           to_string(same->type), same->unit, to_string(p.type), p.unit, e.name));
      }
    }
  return out;
}

bool FormulationRegistry::contains(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return true;
  return false;
}

const FormulationRegistry::Entry& FormulationRegistry::entry(const std::string& name,
                                                             const std::string& where) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e;
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  throw InputError(where, 0, "", fmt::format("unknown formulation '{}' (known: {})", name, known));
}

namespace {
void apply(OptionValues& values, const FormulationSetting& s) {
  try {
    values.set(s.option, s.value);
  } catch (const std::invalid_argument& e) {
    throw InputError(s.file, s.line, s.key(), e.what());
  }
}
}  // namespace

OptionValues FormulationRegistry::resolve(const std::string& name,
                                          const std::vector<FormulationSetting>& settings,
                                          const std::string& where) const {
  OptionValues values(entry(name, where).options);
  for (const FormulationSetting& s : settings)
    if (s.formulation == name) apply(values, s);
  return values;
}

std::unique_ptr<Formulation> FormulationRegistry::create(
    const std::string& name, const std::vector<FormulationSetting>& settings,
    const std::string& where) const {
  return entry(name, where).make(resolve(name, settings, where));
}

void FormulationRegistry::validate(const std::vector<FormulationSetting>& settings) const {
  for (const FormulationSetting& s : settings) {
    if (!contains(s.formulation)) {
      try {
        entry(s.formulation);
      } catch (const InputError& e) {
        throw InputError(s.file, s.line, "formulation_options." + s.formulation, e.problem());
      }
    }
    OptionValues values(entry(s.formulation).options);
    apply(values, s);
  }
}

}  // namespace cti
