#pragma once
// Formulations by name: what `cti formulations` lists and what an experiment or scenario
// names. The registry holds factories, so each plan gets a fresh planner.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/planning/formulation.hpp"

namespace cti {

class FormulationRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Formulation>()>;
  struct Entry {
    std::string name;
    std::string summary;
    Factory make;
  };

  void add(std::string name, std::string summary, Factory make);
  // Throws std::invalid_argument naming the known formulations when `name` is not one.
  std::unique_ptr<Formulation> create(const std::string& name) const;
  bool contains(const std::string& name) const;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

}  // namespace cti
