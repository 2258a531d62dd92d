// placeholder: being written (issue 6)
#include "formulations/centralized_enum.hpp"

#include "core/planning_error.hpp"

namespace cti {
bool CentralizedEnumOptions::IsValid(std::string*) const { return true; }
TeamPlan CentralizedEnumFormulation::plan(const Scenario&, const PlanningState&) const {
  throw PlanningError("centralized-enum is not implemented yet");
}
}  // namespace cti
