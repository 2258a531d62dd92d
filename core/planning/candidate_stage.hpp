#pragma once
// The stages every formulation shares: the road graph and the k best candidate paths of every
// vehicle (the front), and the team cost of the finished plan (the tail).
#include <chrono>
#include <vector>

#include "core/graph/candidate_paths.hpp"
#include "core/graph/road_graph.hpp"
#include "core/model/deadline.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

// The shared front of every formulation: road graph and k best candidate paths per vehicle.
struct CandidateStage {
  RoadGraph graph;
  std::vector<std::vector<CandidatePath>> candidates;
  double graph_ms = 0.0;
  double paths_ms = 0.0;
};
// Past `deadline`: TimeBudgetExceeded, stage "road graph" or "candidate paths" (with the
// vehicle).
CandidateStage build_candidate_stage(const Scenario& s, const PlanningState& state,
                                     const Deadline& deadline = {});

// Sums the vehicles' costs into the plan.
void total_team_cost(TeamPlan& plan);

double ms_since(std::chrono::steady_clock::time_point t);

// The shared tail of every formulation once its vehicles' plans are made: the team cost, the
// stage's graph and candidates and the coordination functions kept in the plan, the stage
// timings, and the total time since `start`.
void finish_plan(TeamPlan& plan, CandidateStage&& stage,
                 std::vector<CoordinationFunction> coordination,
                 std::chrono::steady_clock::time_point start);

}  // namespace cti
