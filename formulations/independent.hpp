#pragma once
// Baseline without coordination: each vehicle flies its cheapest candidate at its reference
// speed. Its TOT spread is what coordination buys.
#include "core/planning/formulation.hpp"
#include "core/planning/option_table.hpp"

namespace cti {

// A formulation that declares no option.
struct NoOptions {
  static const OptionTable<NoOptions>& table() {
    static const OptionTable<NoOptions> t;
    return t;
  }
};

class IndependentFormulation : public Formulation {
 public:
  using Options = NoOptions;
  explicit IndependentFormulation(NoOptions = {}) {}
  static constexpr const char* kName = "independent";
  std::string name() const override { return kName; }
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;
};

}  // namespace cti
