#include "formulations/decoupled.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/network/message_codec.hpp"
#include "core/model/planning_error.hpp"
#include "core/planning/plan_check.hpp"
#include "core/network/communication_graph.hpp"
#include "core/network/lossy_channel.hpp"
#include "core/planning/team_coordination.hpp"

namespace cti {

std::vector<OptionDeclaration> DecoupledOptions::declarations() {
  const DecoupledOptions d;
  return {OptionDeclaration::choice(
              "tot_method", to_string(d.method), {"exact", "nlopt"},
              "team TOT: exact (the closed-form minimum of every convex cell between the breakpoints where a "
              "vehicle's cheapest piece may change), nlopt (bounded NLopt solves between them, for comparison)"),
          OptionDeclaration::choice(
              "protocol", "ideal", {"ideal", "leader", "flooding", "consensus"},
              "how the coordination functions meet: ideal (every vehicle hears every one at once), or an agreement "
              "protocol over the scenario's network: leader (gathered at the first vehicle, theta* sent back), "
              "flooding (relayed until each vehicle holds all), consensus (averaged estimates, no function sent)"),
          OptionDeclaration::integer("max_rounds", d.max_rounds, 1, 1'000'000,
                                     "network rounds after which a vehicle that has not agreed plans with what it knows"),
          OptionDeclaration::real("consensus_tol", d.consensus_tol, 1e-15, 1e-2,
                                  "consensus stops once no estimate moves by more than this share of its size ..."),
          OptionDeclaration::integer("consensus_settle_rounds", d.consensus_settle_rounds, 1, 10'000,
                                     "... over this many windows in a row (a window ends once every neighbour has been heard from)")};
}

DecoupledOptions DecoupledOptions::from(const OptionValues& values) {
  DecoupledOptions o;
  const std::string& m = values.choice("tot_method");
  o.method = m == "nlopt" ? TotMethod::NLopt : TotMethod::Exact;
  o.protocol = agreement_protocol_from(values.choice("protocol"));  // "ideal": none
  o.max_rounds = static_cast<int>(values.integer("max_rounds"));
  o.consensus_tol = values.real("consensus_tol");
  o.consensus_settle_rounds = static_cast<int>(values.integer("consensus_settle_rounds"));
  return o;
}

TeamPlan DecoupledFormulation::plan(const Scenario& s, const PlanningState& state) const {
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
  check.simultaneous = !plan.agreement || plan.agreement->common_tot;
  enforce_plan_invariants(s, state, plan, check);
  return plan;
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
  plan.agreement = std::move(rep);
  plan.timing.trajectory_ms = ms_since(tt);
}

}  // namespace cti
