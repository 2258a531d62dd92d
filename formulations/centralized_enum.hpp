#pragma once
// Centralized joint optimisation over every combination of the vehicles' candidate paths:
// for each combination Ipopt solves for the common TOT and the speeds; the best wins.
#include "formulations/formulation.hpp"

namespace cti {

struct CentralizedEnumOptions {
  long long max_combinations = 2'000'000;  // a clear PlanningError beyond this
  bool branch_and_bound = true;            // exact pruning by per-vehicle lower bounds
  bool IsValid(std::string* why) const;
};

class CentralizedEnumFormulation : public Formulation {
 public:
  explicit CentralizedEnumFormulation(CentralizedEnumOptions o = {}) : options_(o) {}
  std::string name() const override { return "centralized-enum"; }
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;

 private:
  CentralizedEnumOptions options_;
};

}  // namespace cti
