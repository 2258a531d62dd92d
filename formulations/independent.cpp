#include "formulations/independent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "core/model/planning_error.hpp"
#include "core/planning/candidate_stage.hpp"

namespace cti {

TeamPlan IndependentFormulation::plan(const Scenario& s, const PlanningState& state) const {
  const auto start = std::chrono::steady_clock::now();
  CandidateStage stage = build_candidate_stage(s, state);
  TeamPlan plan;
  plan.formulation = name();
  const auto tt = std::chrono::steady_clock::now();
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehicleSpec& v = s.vehicles[i];
    if (stage.candidates[i].empty())
      throw PlanningError(fmt::format("vehicle {} has no candidate path", v.id));
    const double speed = std::clamp(s.weights.v_ref_for(v), v.v_min, v.v_max);
    plan.vehicles.push_back(realise_vehicle_plan_at_speed(s, static_cast<int>(i), state.vehicles[i],
                                                          state.time, stage.candidates[i][0], 0,
                                                          speed, stage.graph.threat_field()));
  }
  plan.timing.trajectory_ms = ms_since(tt);
  plan.tot = 0.0;
  for (const VehiclePlan& p : plan.vehicles) plan.tot = std::max(plan.tot, p.tot);
  finish_plan(plan, std::move(stage), {}, start);
  return plan;
}

}  // namespace cti
