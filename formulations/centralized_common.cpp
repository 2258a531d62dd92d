#include "formulations/centralized_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/model/planning_error.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/coordination/team_tot.hpp"

namespace cti {

std::vector<CoordinationFunction> team_coordination_functions(const Scenario& s,
                                                              const PlanningState& state,
                                                              const CandidateStage& stage,
                                                              std::string* notes) {
  const ThreatField& threats = stage.graph.threat_field();
  auto build_all = [&](bool with_extension, double reference_tot) {
    std::vector<CoordinationFunction> fs;
    for (size_t i = 0; i < s.vehicles.size(); ++i)
      fs.push_back(build_coordination_function(
          static_cast<int>(i), s.vehicles[i], state.vehicles[i], state.time, stage.candidates[i],
          cost_parameters(s, s.vehicles[i]), threats, s.planner.exposure, s.field,
          CoordinationOptions{with_extension, true, reference_tot}));
    return fs;
  };
  std::vector<CoordinationFunction> fs = build_all(false, NAN);
  if (!team_feasible_set(fs).empty()) return fs;
  std::vector<std::string> names;
  for (const VehicleSpec& v : s.vehicles) names.push_back(v.id);
  const std::string why = describe_infeasibility(fs, names);
  if (!s.planner.allow_extension) throw PlanningError(why);
  double earliest = -INFINITY;
  for (const CoordinationFunction& f : fs) {
    if (f.pieces().empty()) throw PlanningError(why);
    earliest = std::max(earliest, f.feasible_set().front().lo);
  }
  if (notes) *notes = "extension pieces added: " + why.substr(0, why.find(" (set planner"));
  return build_all(true, earliest);
}

namespace {
constexpr size_t kInt = sizeof(std::int32_t);
constexpr size_t kDouble = sizeof(double);
}  // namespace

size_t centralized_uplink_bytes(const PlanningState& state) {
  const size_t per_vehicle = kInt + 8 * kDouble + kInt + 4 * kDouble * state.known_threats.size();
  return per_vehicle * state.vehicles.size();
}

size_t centralized_downlink_bytes(const std::vector<VehiclePlan>& plans) {
  size_t bytes = 0;
  for (const VehiclePlan& p : plans)
    bytes += 2 * kInt + 2 * kDouble * p.waypoints.size() + 2 * kDouble;
  return bytes;
}

double tot_spread(const std::vector<VehiclePlan>& plans) {
  if (plans.empty()) return 0.0;
  double lo = plans[0].tot, hi = plans[0].tot;
  for (const VehiclePlan& p : plans) lo = std::min(lo, p.tot), hi = std::max(hi, p.tot);
  return hi - lo;
}

}  // namespace cti
