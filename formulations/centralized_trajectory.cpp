// placeholder: being written (issue 6)
#include "formulations/centralized_trajectory.hpp"

#include "core/planning_error.hpp"

namespace cti {
bool CentralizedTrajectoryOptions::IsValid(std::string*) const { return true; }
TeamPlan CentralizedTrajectoryFormulation::plan(const Scenario&, const PlanningState&) const {
  throw PlanningError("centralized-trajectory is not implemented yet");
}
}  // namespace cti
