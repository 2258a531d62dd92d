#include "core/planning/formulation.hpp"

namespace cti {

PlanningState PlanningState::initial(const Scenario& s) {
  PlanningState st;
  st.time = 0.0;
  for (const VehicleSpec& v : s.vehicles) st.vehicles.push_back({v.start, v.start_heading});
  st.known_threats = s.known_threats();
  return st;
}

}  // namespace cti
