#include "formulations/decoupled.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/network/message_codec.hpp"
#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"
#include "core/planning/plan_check.hpp"
#include "core/network/communication_graph.hpp"
#include "core/network/lossy_channel.hpp"
#include "core/planning/team_coordination.hpp"

namespace cti {

const OptionTable<DecoupledOptions>& DecoupledOptions::table() {
  using O = DecoupledOptions;
  static const auto t =
      OptionTable<O>()
          .choice("tot_method", &O::method, {{"exact", TotMethod::Exact}, {"nlopt", TotMethod::NLopt}},
                  "team TOT: exact (the closed-form minimum of every convex cell between the breakpoints where a "
                  "vehicle's cheapest piece may change), nlopt (bounded NLopt solves between them, for comparison)")
          .choice<std::optional<AgreementProtocol>>(
              "protocol", &O::protocol,
              {{"ideal", std::nullopt},
               {"leader", AgreementProtocol::Leader},
               {"flooding", AgreementProtocol::Flooding},
               {"consensus", AgreementProtocol::Consensus}},
              "how the coordination functions meet: ideal (every vehicle hears every one at once), or an agreement "
              "protocol over the scenario's network: leader (gathered at the first vehicle, theta* sent back), "
              "flooding (relayed until each vehicle holds all), consensus (averaged estimates, no function sent)")
          .integer("max_rounds", &O::max_rounds, 1, 1'000'000,
                   "network rounds after which a vehicle that has not agreed plans with what it knows")
          .real("consensus_tol", &O::consensus_tol, 1e-15, 1e-2,
                "consensus stops once no estimate moves by more than this share of its size ...")
          .integer("consensus_settle_rounds", &O::consensus_settle_rounds, 1, 10'000,
                   "... over this many windows in a row (a window ends once every neighbour has been heard from)");
  return t;
}

bool DecoupledOptions::IsValid(std::string* why) const { return table().IsValid(*this, why) && nlopt.IsValid(why); }

TeamPlan DecoupledFormulation::plan(const Scenario& s, const PlanningState& state) const {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(std::string(kName) + " options", 0, "", why);
  const auto start = std::chrono::steady_clock::now();
  const Deadline deadline(s.planner.time_budget_s);
  CandidateStage stage = build_candidate_stage(s, state, deadline);

  const auto tc = std::chrono::steady_clock::now();
  TeamCoordination coordination = build_team_coordination(s, state, stage, deadline);
  std::vector<CoordinationFunction>& local = coordination.functions;
  TeamPlan plan;
  plan.formulation = name();
  plan.notes = coordination.notes;
  plan.communication_bytes += coordination.consensus_bytes;

  std::vector<std::string> names;
  for (const VehicleSpec& v : s.vehicles) names.push_back(v.id);
  if (options_.protocol) {
    plan_over_network(s, state, coordination, deadline, names, plan);
    plan.timing.coordination_ms = ms_since(tc) - plan.timing.trajectory_ms;
  } else {
    // What crosses the network: each vehicle's pieces, once each on a broadcast medium. The
    // team optimum is computed from the decoded messages, exactly as a receiver would.
    std::vector<CoordinationFunction> received;
    for (const CoordinationFunction& f : local) {
      const std::vector<std::uint8_t> msg = encode_coordination_function(f);
      plan.communication_bytes += msg.size();
      received.push_back(decode_coordination_function(msg));
    }
    const auto ts = std::chrono::steady_clock::now();
    deadline.check("team TOT");
    const TotSolution tot = solve_team_tot(received, options_.method, options_.nlopt, names);
    plan.timing.search_ms = ms_since(ts);
    plan.solver_reports.push_back(tot.report);
    plan.solver_calls = tot.subintervals;
    if (!tot.report.ok())
      throw PlanningError("team TOT solve failed: " + tot.report.BriefReport());
    plan.timing.coordination_ms = ms_since(tc);

    const auto tt = std::chrono::steady_clock::now();
    plan.tot = tot.theta;
    plan.feasible_tot = tot.feasible_set;
    plan.vehicles = realise_team(s, state, local, tot.active_pieces, tot.theta, deadline);
    plan.timing.trajectory_ms = ms_since(tt);
  }
  finish_plan(plan, std::move(stage), std::move(local), start);
  // Vehicles that adopted different TOTs over the network are each checked against their own.
  PlanCheckOptions check;
  check.simultaneous = plan.properties.flag("common_tot").value_or(true);
  enforce_plan_invariants(s, state, plan, check);
  return plan;
}

std::vector<PlanPropertyDeclaration> DecoupledFormulation::plan_properties() {
  using T = PlanPropertyType;
  return {
      {"protocol", T::Text, "", "Agreement protocol", "the agreement protocol the coordination functions (or estimates) crossed the network by"},
      {"agreement_rounds", T::Count, "", "Network rounds to agree", "network rounds until the last vehicle adopted its TOT (agreement protocols)"},
      {"agreement_s", T::Real, "s", "Network time to agree", "network time until the last vehicle adopted its TOT, under the delay and bandwidth"},
      {"disagreement_s", T::Real, "s", "Disagreement (max − min adopted TOT)", "max - min of the TOTs the vehicles adopted"},
      {"common_tot", T::Flag, "", "Plans with one common TOT (fraction)", "every vehicle adopted one TOT and can make it"},
      {"network_messages", T::Count, "", "Messages transmitted", "transmissions of the agreement protocol"},
      {"network_bytes", T::Count, "bytes", "Protocol data transmitted", "bytes of those transmissions (part of communication_bytes)"},
      {"network_receptions", T::Count, "", "Receptions", "receptions of the agreement protocol's transmissions"},
      {"network_losses", T::Count, "", "Receptions lost", "receptions the channel lost"},
      {"network_loss_share", T::Real, "", "Receptions lost (fraction)", "share of the protocol's receptions that were lost"},
      {"unagreed_vehicles", T::Count, "", "Vehicles that did not agree",
       "vehicles that reached the round limit without agreeing and planned with what they knew"},
      {"network_components", T::Count, "", "Groups of the communication graph",
       "connected groups of the communication graph (1: every vehicle can reach every other)"},
      {"network_groups", T::Text, "", "Groups", "the groups, \"{A, B} | {C}\", when the graph is split"},
      {"adopted_tot_s", T::Real, "s", "Adopted TOT", "the TOT the vehicle adopted (NaN: none)", true},
      {"adopted_s", T::Real, "s", "Time to adopt", "network time at which the vehicle adopted it, after planning", true},
      {"adopted_round", T::Count, "", "Round of adoption", "the round in which it adopted it", true},
  };
}

// The agreement's figures as the plan's properties, and per vehicle the TOT it adopted, when
// and in which round, and whether it adopted the plan at all.
void DecoupledFormulation::record_agreement(const AgreementReport& rep, TeamPlan& plan) {
  PlanProperties& p = plan.properties;
  p.set("protocol", std::string(to_string(rep.protocol)));
  p.set("agreement_rounds", static_cast<long long>(rep.rounds));
  p.set("agreement_s", rep.agreement_s);
  p.set("disagreement_s", rep.disagreement_s);
  p.set("common_tot", rep.common_tot);
  p.set("network_messages", rep.messages);
  p.set("network_bytes", static_cast<long long>(rep.bytes));
  p.set("network_receptions", rep.receptions);
  p.set("network_losses", rep.losses);
  const double heard = static_cast<double>(rep.losses + rep.receptions);
  p.set("network_loss_share", heard > 0.0 ? static_cast<double>(rep.losses) / heard : 0.0);
  p.set("unagreed_vehicles", static_cast<long long>(rep.unagreed));
  p.set("network_components", static_cast<long long>(rep.components));
  if (rep.components > 1) p.set("network_groups", rep.groups);
  plan.agreement_s = rep.agreement_s;
  for (VehiclePlan& v : plan.vehicles) {
    const size_t i = static_cast<size_t>(v.vehicle);
    v.adopted = rep.agreed[i];
    v.properties.set("adopted_tot_s", rep.theta[i]);
    v.properties.set("adopted_s", rep.adopted_s[i]);
    v.properties.set("adopted_round", static_cast<long long>(rep.adopted_round[i]));
  }
}

void DecoupledFormulation::plan_over_network(const Scenario& s, const PlanningState& state,
                                             const TeamCoordination& coordination, const Deadline& deadline,
                                             const std::vector<std::string>& names, TeamPlan& plan) const {
  const std::vector<CoordinationFunction>& local = coordination.functions;
  const auto tc = std::chrono::steady_clock::now();
  deadline.check("agreement");
  AgreementOptions ao;
  ao.max_rounds = options_.max_rounds;
  ao.method = options_.method;
  ao.nlopt = options_.nlopt;
  ao.consensus_tol = options_.consensus_tol;
  ao.consensus_settle_rounds = options_.consensus_settle_rounds;
  const AgreementProtocol protocol = *options_.protocol;
  std::vector<Vec2> positions;
  for (const VehicleState& v : state.vehicles) positions.push_back(v.position);
  const CommunicationGraph graph = communication_graph(s.network, s.vehicles, positions);
  AgreementReport rep = run_agreement(protocol, ao, local, graph, s.network, network_seed(s, state.time), names);
  rep.common_tot = rep.disagreement_s == 0.0;
  plan.timing.search_ms = ms_since(tc);
  plan.communication_bytes += rep.bytes;

  SolverReport sr;
  sr.solver = std::string("agreement:") + to_string(protocol);
  sr.status = rep.unagreed == 0 ? SolverStatus::Converged : SolverStatus::MaxIterations;
  sr.iterations = rep.rounds;
  sr.message = fmt::format("{} rounds, {} messages ({} of {} receptions lost), {} bytes, {:.6g} s of network time; "
                           "adopted TOTs span {:.6g} s",
                           rep.rounds, rep.messages, rep.losses, rep.losses + rep.receptions, rep.bytes, rep.agreement_s,
                           rep.disagreement_s);
  if (rep.unagreed > 0)
    sr.message += fmt::format("; {} of {} vehicles did not agree within {} rounds and planned with what they knew",
                              rep.unagreed, local.size(), ao.max_rounds);
  sr.time_ms = plan.timing.search_ms;
  plan.solver_reports.push_back(sr);
  plan.solver_calls = rep.rounds;
  std::string notes;
  if (rep.components > 1)
    notes = fmt::format("network: the team is split into {} groups out of each other's reach: {}", rep.components, rep.groups);
  if (rep.unagreed > 0 || rep.disagreement_s > 0.0)
    notes += fmt::format("{}network ({}): {}", notes.empty() ? "" : "; ", to_string(protocol), sr.message);

  // Each vehicle flies to the TOT it adopted; one that cannot make it (a biased consensus
  // estimate) flies to its own nearest time.
  const auto tt = std::chrono::steady_clock::now();
  plan.feasible_tot = team_feasible_set(local);
  plan.tot = -INFINITY;
  for (size_t i = 0; i < local.size(); ++i) {
    deadline.check("trajectories", s.vehicles[i].id);
    double theta = rep.theta[i];
    int p = local[i].active_piece(theta);
    if (p < 0) {
      double best = INFINITY, at = theta;
      for (const Interval& iv : local[i].feasible_set()) {
        const double x = std::clamp(theta, iv.lo, iv.hi);
        if (std::abs(x - theta) < best) best = std::abs(x - theta), at = x;
      }
      notes += fmt::format("{}vehicle {} cannot arrive at the TOT it adopted ({:.9g} s) and flies to its nearest, {:.9g} s",
                           notes.empty() ? "" : "; ", names[i], theta, at);
      theta = at;
      p = local[i].active_piece(theta);
      rep.common_tot = false;
    }
    plan.vehicles.push_back(realise_piece(s, static_cast<int>(i), state.time, local[i].pieces()[static_cast<size_t>(p)], theta));
    plan.tot = std::max(plan.tot, theta);
  }
  if (!notes.empty()) plan.notes += (plan.notes.empty() ? "" : "; ") + notes;
  record_agreement(rep, plan);
  plan.timing.trajectory_ms = ms_since(tt);
}

}  // namespace cti
