#pragma once
// The stages every formulation shares: the road graph and the k best candidate paths of every
// vehicle (the front), and the team cost of the finished plan (the tail).
#include <vector>

#include "core/graph/candidate_paths.hpp"
#include "core/graph/road_graph.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

// The shared front of every formulation: road graph and k best candidate paths per vehicle.
struct CandidateStage {
  RoadGraph graph;
  std::vector<std::vector<CandidatePath>> candidates;
  double graph_ms = 0.0;
  double paths_ms = 0.0;
};
CandidateStage build_candidate_stage(const Scenario& s, const PlanningState& state);

// Sums the vehicles' costs into the plan and checks every plan is finite.
void total_team_cost(TeamPlan& plan);

}  // namespace cti
