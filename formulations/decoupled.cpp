#include "formulations/decoupled.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/model/planning_error.hpp"
#include "core/planning/coordination_stage.hpp"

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
  CandidateStage stage = build_candidate_stage(s, state);
  const ThreatField& threats = stage.graph.threat_field();

  const auto tc = std::chrono::steady_clock::now();
  TeamPlan plan;
  plan.formulation = name();
  bool extended = false;
  std::vector<CoordinationFunction> local =
      team_coordination_functions(s, state, stage, &plan.notes, &extended);
  // The earliest common TOT for the extension pieces: a max-consensus round of one number per
  // vehicle.
  if (extended) plan.communication_bytes += sizeof(double) * local.size();

  // What crosses the network: each vehicle's pieces, once each on a broadcast medium. The
  // team optimum is computed from the decoded messages, exactly as a receiver would.
  std::vector<CoordinationFunction> received;
  for (const CoordinationFunction& f : local) {
    const std::vector<std::uint8_t> msg = encode_coordination_function(f);
    plan.communication_bytes += msg.size();
    received.push_back(decode_coordination_function(msg));
  }
  const TotSolution tot = solve_team_tot(received, options_.method, options_.nlopt);
  plan.solver_reports.push_back(tot.report);
  plan.solver_calls = tot.subintervals;
  if (!tot.report.ok())
    throw PlanningError("team TOT solve failed: " + tot.report.BriefReport());
  plan.timing.coordination_ms = ms_since(tc);

  const auto tt = std::chrono::steady_clock::now();
  plan.tot = tot.theta;
  plan.feasible_tot = tot.feasible_set;
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const int pi = tot.active_pieces[i];
    if (pi < 0) throw PlanningError(fmt::format("vehicle {} has no feasible piece at theta* = {:.6g} s", s.vehicles[i].id, tot.theta));
    const CoordinationPiece& piece = local[i].pieces()[pi];
    plan.vehicles.push_back(realise_vehicle_plan(
        s, static_cast<int>(i), state.vehicles[i], state.time, stage.candidates[i][piece.candidate],
        piece.candidate, tot.theta, piece.extension ? piece.jog_segment : -1, piece.jog_side,
        threats));
  }
  plan.timing.trajectory_ms = ms_since(tt);
  finish_plan(plan, std::move(stage), std::move(local), start);
  return plan;
}

}  // namespace cti
