#pragma once
// The complete fallback for a vehicle none of whose road-graph candidates can be flown safely:
// a curvature-bounded search of the plane from its state to its target
// (core/trajectory/curvature_search.hpp). What it finds becomes one more candidate, costed
// and flown like the others; when it finds nothing the refusal says at what resolution.
#include <functional>
#include <string>
#include <vector>

#include "core/coordination/coordination_function.hpp"
#include "core/model/scenario.hpp"
#include "core/trajectory/curvature_search.hpp"

namespace cti {

struct FallbackSearch {
  bool ran = false;
  CurvatureSearchReport report;
};

// Runs the search for vehicle `vehicle` when `f` has no piece and the scenario allows it
// (planner.fallback_search). A path found is appended to `candidates` (no road-graph
// vertices) and its piece to `f`, with that candidate's index. `interrupt` is polled.
FallbackSearch add_fallback_candidate(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                                      const FlightEnvironment& env, std::vector<CandidatePath>& candidates,
                                      CoordinationFunction& f, const std::function<void()>& interrupt = {});

// Why vehicle `vehicle` has no safe path: its candidates' reasons and, when the search ran,
// what it searched; then what would help.
std::string no_safe_path_message(const Scenario& s, int vehicle, const std::vector<RejectedCandidate>& rejected,
                                 const FallbackSearch& search);

}  // namespace cti
