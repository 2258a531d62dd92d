#include "core/planning/coordination_stage.hpp"

#include <algorithm>
#include <cmath>

#include "core/coordination/team_tot.hpp"
#include "core/model/planning_error.hpp"

namespace cti {

std::vector<CoordinationFunction> team_coordination_functions(const Scenario& s,
                                                              const PlanningState& state,
                                                              const CandidateStage& stage,
                                                              std::string* notes, bool* extended) {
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
  if (extended) *extended = false;
  std::vector<CoordinationFunction> fs = build_all(false, NAN);
  if (!team_feasible_set(fs).empty()) return fs;
  std::vector<std::string> names;
  for (const VehicleSpec& v : s.vehicles) names.push_back(v.id);
  const std::string why = describe_infeasibility(fs, names);
  if (!s.planner.allow_extension) throw PlanningError(why);
  // Lengthening a path opens every interval upwards, so a common TOT now exists.
  double earliest = -INFINITY;
  for (const CoordinationFunction& f : fs) {
    if (f.pieces().empty()) throw PlanningError(why);
    earliest = std::max(earliest, f.feasible_set().front().lo);
  }
  if (notes) *notes = "extension pieces added: " + why.substr(0, why.find(" (set planner"));
  if (extended) *extended = true;
  return build_all(true, earliest);
}

}  // namespace cti
