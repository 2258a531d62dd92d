#pragma once
// The coordination stage the decoupled and the centralized formulations share: every
// vehicle's coordination function from its candidates, built the same way for all of them so
// that every formulation flies the same lengths.
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "core/planning/candidate_stage.hpp"

namespace cti {

// Without extension first; when the team-feasible set is then empty and the scenario allows
// extension, again with extension pieces sized at the earliest common TOT (the latest of the
// vehicles' earliest times: one max-consensus number per vehicle). Throws PlanningError
// (naming the vehicles) when no common TOT exists and extension is off or a vehicle has no
// candidate. `notes` receives what had to give and `extended` whether extension was needed
// (either may be null).
std::vector<CoordinationFunction> team_coordination_functions(const Scenario& s,
                                                              const PlanningState& state,
                                                              const CandidateStage& stage,
                                                              std::string* notes,
                                                              bool* extended = nullptr);

}  // namespace cti
