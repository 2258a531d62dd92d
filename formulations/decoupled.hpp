#pragma once
// The paper's method: each vehicle reduces its candidate paths to a coordination function
// phi_i(theta); only those cross the network; the team-optimal TOT minimises their sum, and
// each vehicle inverts it into its own path and speed.
#include "core/coordination/team_tot.hpp"
#include "core/network/agreement.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/option_table.hpp"
#include "core/planning/team_coordination.hpp"
#include "core/model/deadline.hpp"

namespace cti {

struct DecoupledOptions {
  TotMethod method = TotMethod::Exact;
  // How the vehicles' coordination functions meet: unset (`ideal`), every vehicle hears every
  // function at once and the scenario's network is not used; otherwise an agreement protocol
  // over the scenario's network (core/network/agreement.hpp).
  std::optional<AgreementProtocol> protocol;
  int max_rounds = AgreementOptions{}.max_rounds;
  double consensus_tol = AgreementOptions{}.consensus_tol;
  int consensus_settle_rounds = AgreementOptions{}.consensus_settle_rounds;
  // COBYLA rather than the library default BOBYQA: at a kink of the sum of minima BOBYQA
  // stops with NLOPT_ROUNDOFF_LIMITED even on the right point.
  ScalarMinimizerOptions nlopt = [] {
    ScalarMinimizerOptions o;
    o.algorithm = "LN_COBYLA";
    return o;
  }();

  // What a user may set, by name: tot_method, protocol, max_rounds, consensus_tol,
  // consensus_settle_rounds (defaults from this struct).
  static const OptionTable<DecoupledOptions>& table();
  bool IsValid(std::string* why) const;
};

class DecoupledFormulation : public Formulation {
 public:
  explicit DecoupledFormulation(DecoupledOptions options = {}) : options_(std::move(options)) {}
  using Options = DecoupledOptions;
  static constexpr const char* kName = "decoupled";
  std::string name() const override { return kName; }
  // With an agreement protocol: protocol, agreement_rounds, agreement_s, disagreement_s,
  // common_tot, network_* and unagreed_vehicles; per vehicle adopted_tot_s, adopted_s and
  // adopted_round.
  static std::vector<PlanPropertyDeclaration> plan_properties();
  TeamPlan plan(const Scenario& s, const PlanningState& state) const override;

 private:
  // The TOTs agreed over the scenario's network and each vehicle's plan for its own.
  void plan_over_network(const Scenario& s, const PlanningState& state, const TeamCoordination& coordination,
                         const Deadline& deadline, const std::vector<std::string>& names, TeamPlan& plan) const;
  static void record_agreement(const AgreementReport& rep, TeamPlan& plan);
  DecoupledOptions options_;
};

}  // namespace cti
