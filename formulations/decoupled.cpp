#include "formulations/decoupled.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/model/planning_error.hpp"
#include "core/planning/candidate_stage.hpp"

namespace cti {

namespace {
double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

TeamPlan DecoupledFormulation::plan(const Scenario& s, const PlanningState& state) const {
  const auto start = std::chrono::steady_clock::now();
  CandidateStage stage = build_candidate_stage(s, state);
  const ThreatField& threats = stage.graph.threat_field();

  const auto tc = std::chrono::steady_clock::now();
  auto build_all = [&](bool with_extension, double reference_tot) {
    std::vector<CoordinationFunction> fs;
    for (size_t i = 0; i < s.vehicles.size(); ++i)
      fs.push_back(build_coordination_function(
          static_cast<int>(i), s.vehicles[i], state.vehicles[i], state.time, stage.candidates[i],
          cost_parameters(s, s.vehicles[i]), threats, s.planner.exposure, s.field,
          CoordinationOptions{with_extension, true, reference_tot}));
    return fs;
  };
  std::vector<CoordinationFunction> local = build_all(false, NAN);
  TeamPlan plan;
  plan.formulation = name();
  if (team_feasible_set(local).empty()) {
    std::vector<std::string> names;
    for (const VehicleSpec& v : s.vehicles) names.push_back(v.id);
    const std::string why = describe_infeasibility(local, names);
    if (!s.planner.allow_extension) throw PlanningError(why);
    // Lengthening a path opens every interval upwards, so a common TOT now exists; the
    // earliest is the latest of the vehicles' earliest times, which a max-consensus round of
    // one number per vehicle gives everyone.
    double earliest = -INFINITY;
    for (const CoordinationFunction& f : local) {
      if (f.pieces().empty()) throw PlanningError(why);
      earliest = std::max(earliest, f.feasible_set().front().lo);
      plan.communication_bytes += sizeof(double);
    }
    local = build_all(true, earliest);
    plan.notes = "extension pieces added: " + why.substr(0, why.find(" (set planner"));
  }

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
  total_team_cost(plan);
  plan.timing.graph_ms = stage.graph_ms;
  plan.timing.paths_ms = stage.paths_ms;
  plan.candidates = std::move(stage.candidates);
  plan.graph = std::make_shared<const RoadGraph>(std::move(stage.graph));
  plan.coordination = std::move(local);
  plan.timing.total_ms = ms_since(start);
  return plan;
}

}  // namespace cti
