#pragma once
// Baseline without coordination: each vehicle flies its cheapest candidate at its reference
// speed. Its TOT spread is what coordination buys.
#include "core/planning/formulation.hpp"

namespace cti {

class IndependentFormulation : public Formulation {
 public:
  std::string name() const override { return "independent"; }
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;
};

}  // namespace cti
