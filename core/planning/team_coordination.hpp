#pragma once
// The coordination stage every coordinated formulation shares: each vehicle's coordination
// function from its candidates' flown paths and, when the scenario allows extension, the
// same paths with loiter loops, every count that can still lower the team cost.
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/planning/fallback_candidate.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

struct TeamCoordination {
  std::vector<CoordinationFunction> functions;
  std::vector<std::vector<RejectedCandidate>> rejected;  // per vehicle
  bool extended = false;        // loiter-loop pieces were offered
  size_t consensus_bytes = 0;   // the max-consensus round that sizes the loops, and the loop bound's
  std::vector<FallbackSearch> fallback;  // per vehicle: the curvature-bounded search, when it ran
  bool loop_counts_capped = false;  // the piece limit cut loop counts that could still pay
  std::string notes;            // what had to give
};

// A vehicle none of whose candidates can be flown safely gets one from the curvature-bounded
// search (fallback_candidate.hpp), appended to stage.candidates. With extension on, every
// loop count that could still lower the team cost is offered (loop_bound.hpp).
// Throws PlanningError naming the vehicles: when a vehicle has no safe path (with the
// reasons; planner.allow_lethal_crossing keeps candidates through lethal radii), or when no
// common TOT exists and extension is off or cannot help.
// Past `deadline`: TimeBudgetExceeded, stage "coordination functions" with the vehicle.
TeamCoordination build_team_coordination(const Scenario& s, const PlanningState& state, CandidateStage& stage,
                                         const Deadline& deadline = {});

// Every vehicle's plan for the pieces chosen at theta (one index per vehicle). Past
// `deadline`: TimeBudgetExceeded, stage "trajectories".
std::vector<VehiclePlan> realise_team(const Scenario& s, const PlanningState& state,
                                      const std::vector<CoordinationFunction>& functions,
                                      const std::vector<int>& pieces, double theta,
                                      const Deadline& deadline = {});

}  // namespace cti
