#pragma once
// What the two centralized formulations share: the coordination pieces built exactly as the
// decoupled method builds them (so that every formulation flies the same lengths), and the
// byte count of a one-planner exchange.
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

// Every vehicle's coordination function from its candidates, built with the same options as
// DecoupledFormulation: without extension first; when the team-feasible set is then empty and
// the scenario allows extension, again with extension pieces sized at the earliest common
// TOT. Throws PlanningError (naming the vehicles) when no common TOT exists and extension is
// off or a vehicle has no candidate. `notes` receives what had to give (may be null).
std::vector<CoordinationFunction> team_coordination_functions(const Scenario& s,
                                                              const PlanningState& state,
                                                              const CandidateStage& stage,
                                                              std::string* notes);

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
