#pragma once
// The paper's method: each vehicle reduces its candidate paths to a coordination function
// phi_i(theta); only those cross the network; the team-optimal TOT minimises their sum, and
// each vehicle inverts it into its own path and speed.
#include "core/coordination/team_tot.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/option_values.hpp"

namespace cti {

struct DecoupledOptions {
  TotMethod method = TotMethod::Auto;
  // COBYLA rather than the library default BOBYQA: at a kink of the sum of minima BOBYQA
  // stops with NLOPT_ROUNDOFF_LIMITED even on the right point.
  ScalarMinimizerOptions nlopt = [] {
    ScalarMinimizerOptions o;
    o.algorithm = "LN_COBYLA";
    return o;
  }();

  // Declared options (defaults from this struct): tot_method.
  static std::vector<OptionDeclaration> declarations();
  static DecoupledOptions from(const OptionValues& values);
};

class DecoupledFormulation : public Formulation {
 public:
  explicit DecoupledFormulation(DecoupledOptions options = {}) : options_(std::move(options)) {}
  std::string name() const override { return "decoupled"; }
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;

 private:
  DecoupledOptions options_;
};

}  // namespace cti
