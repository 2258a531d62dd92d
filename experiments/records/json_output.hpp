#pragma once
// JSON views of the planner's data structures, as the inspection commands write them.
#include <nlohmann/json.hpp>
#include <vector>

#include "core/graph/candidate_paths.hpp"
#include "core/graph/road_graph.hpp"
#include "core/model/scenario.hpp"
#include "core/trajectory/trajectory.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

nlohmann::json to_json(const Vec2& p);
nlohmann::json points_to_json(const std::vector<Vec2>& pts);
// {"vertices": [[x, y], ...], "edges": [{"u", "v", "length", "exposure", "weight"}...],
//  "vehicles": [{"id", "start", "target"}...]}
nlohmann::json graph_to_json(const RoadGraph& g, const Scenario& s);
// {"vertices": [...], "waypoints": [...], "length", "exposure", "cost"}
nlohmann::json path_to_json(const CandidatePath& p);
// {"length", "segments": [{"type": "line", "from", "to", "length"} |
//                          {"type": "arc", "centre", "radius", "start_angle", "sweep", "length"}]}
nlohmann::json trajectory_to_json(const Trajectory& t);
nlohmann::json solver_report_to_json(const SolverReport& r);
// The plan document written by `cti plan --json`.
nlohmann::json plan_to_json(const TeamPlan& plan);

}  // namespace cti
