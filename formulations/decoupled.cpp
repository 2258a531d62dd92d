#include "formulations/decoupled.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/model/planning_error.hpp"
#include "core/planning/plan_check.hpp"
#include "core/planning/team_coordination.hpp"

namespace cti {

std::vector<OptionDeclaration> DecoupledOptions::declarations() {
  const DecoupledOptions d;
  return {OptionDeclaration::choice(
      "tot_method", to_string(d.method), {"auto", "exact", "nlopt"},
      "team TOT: exact (left ends, needs w_F = 0), nlopt (solves between breakpoints), auto")};
}

DecoupledOptions DecoupledOptions::from(const OptionValues& values) {
  DecoupledOptions o;
  const std::string& m = values.choice("tot_method");
  o.method = m == "exact" ? TotMethod::Exact : m == "nlopt" ? TotMethod::NLopt : TotMethod::Auto;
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
  std::vector<std::string> names;
  for (const VehicleSpec& v : s.vehicles) names.push_back(v.id);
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
  finish_plan(plan, std::move(stage), std::move(local), start);
  enforce_plan_invariants(s, state, plan);
  return plan;
}

}  // namespace cti
