#include "formulations/independent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "core/model/planning_error.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/planning/fallback_candidate.hpp"
#include "core/planning/plan_check.hpp"
#include <cmath>

namespace cti {

TeamPlan IndependentFormulation::plan(const Scenario& s, const PlanningState& state) const {
  const auto start = std::chrono::steady_clock::now();
  const Deadline deadline(s.planner.time_budget_s);
  CandidateStage stage = build_candidate_stage(s, state, deadline);
  TeamPlan plan;
  plan.formulation = name();
  const auto tt = std::chrono::steady_clock::now();
  // Each vehicle alone: its cheapest safe flown candidate at its reference speed.
  const FlightEnvironment env = flight_environment(s, stage.graph.known_threats());
  CoordinationOptions o;
  o.allow_lethal_crossing = s.planner.allow_lethal_crossing;
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehicleSpec& v = s.vehicles[i];
    o.interrupt = [&] { deadline.check("paths", v.id); };
    const CostParameters w = cost_parameters(s, v);
    std::vector<RejectedCandidate> rejected;
    CoordinationFunction f = build_coordination_function(
        static_cast<int>(i), v, state.vehicles[i], state.time, stage.candidates[i], w, env, o, &rejected);
    const FallbackSearch search = add_fallback_candidate(s, static_cast<int>(i), state.vehicles[i], state.time, env,
                                                         stage.candidates[i], f, o.interrupt);
    const double speed = std::clamp(s.weights.v_ref_for(v), v.v_min, v.v_max);
    int best = -1;
    double best_cost = INFINITY;
    for (size_t k = 0; k < f.pieces().size(); ++k) {
      const double c = path_cost(w, f.pieces()[k].length, f.pieces()[k].exposure, speed);
      if (c < best_cost) best_cost = c, best = static_cast<int>(k);
    }
    if (best < 0) throw PlanningError(no_safe_path_message(s, static_cast<int>(i), rejected, search));
    plan.vehicles.push_back(realise_piece_at_speed(s, static_cast<int>(i), state.time, f.pieces()[best], speed));
  }
  plan.timing.trajectory_ms = ms_since(tt);
  plan.tot = 0.0;
  for (const VehiclePlan& p : plan.vehicles) plan.tot = std::max(plan.tot, p.tot);
  finish_plan(plan, std::move(stage), {}, start);
  PlanCheckOptions check;
  check.simultaneous = false;  // no coordination: each vehicle arrives when it arrives
  enforce_plan_invariants(s, state, plan, check);
  return plan;
}

}  // namespace cti
