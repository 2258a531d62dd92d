#include "core/planning/formulation_registry.hpp"

#include <stdexcept>

namespace cti {

void FormulationRegistry::add(std::string name, std::string summary, Factory make) {
  if (contains(name)) throw std::invalid_argument("formulation '" + name + "' is registered twice");
  entries_.push_back({std::move(name), std::move(summary), std::move(make)});
}

bool FormulationRegistry::contains(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return true;
  return false;
}

std::unique_ptr<Formulation> FormulationRegistry::create(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e.make();
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument("unknown formulation '" + name + "' (known: " + known + ")");
}

}  // namespace cti
