#pragma once
// What the two centralized formulations share: the byte count of a one-planner exchange and
// the TOT spread (their coordination pieces are core/planning/team_coordination.hpp's).
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "core/planning/team_coordination.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

// Bytes a centralized planner exchanges (8 per double, 4 per int32; no headers counted):
//   uplink, one message per vehicle to the planner:
//     int32 vehicle index, 8 doubles of state and limits (position 2, heading 1, v_min and
//     v_max 2, heading-rate limit 1, target 2: the planner needs the target as well),
//     int32 threat count and 4 doubles per known threat (position 2, strength, lethal radius);
//     every vehicle sends every threat it knows, since the planner cannot tell which of them
//     the others have already reported;
//   downlink, one message per vehicle from the planner:
//     int32 vehicle index, int32 waypoint count, 2 doubles per waypoint, speed and TOT.
size_t centralized_uplink_bytes(const PlanningState& state);
size_t centralized_downlink_bytes(const std::vector<VehiclePlan>& plans);

// Largest minus smallest planned arrival time of the vehicles (0 for an empty plan).
double tot_spread(const std::vector<VehiclePlan>& plans);

}  // namespace cti
