#pragma once
// Plans as JSON (`cti plan --json`, and the plans inside a simulation summary): nlohmann's
// to_json / from_json for the planner's types, found by argument-dependent lookup, so that
// `nlohmann::json j = plan;` and `j.get<TeamPlan>()` work. Numbers follow json_document.hpp
// (an unbounded feasible-TOT interval ends in "inf").
//
// What is serialised: every field of TeamPlan except the data kept only for figures and
// inspection (road graph, candidate paths, coordination functions); of a vehicle's
// FlownPathReport the fields listed in its to_json.
#include <nlohmann/json.hpp>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"
#include "core/planning/formulation.hpp"

namespace cti {

nlohmann::json point_to_json(const Vec2& p);  // [x, y]
Vec2 point_from_json(const nlohmann::json& j);
nlohmann::json points_to_json(const std::vector<Vec2>& pts);
std::vector<Vec2> points_from_json(const nlohmann::json& j);

void to_json(nlohmann::json& j, const Interval& i);  // [lo, hi]
void from_json(const nlohmann::json& j, Interval& i);
void to_json(nlohmann::json& j, const SolverReport& r);
void from_json(const nlohmann::json& j, SolverReport& r);
// {"length", "speed", "start_time", "segments": [{"type": "line", "from", "to", "length"} |
//  {"type": "arc", "centre", "radius", "start_angle", "sweep", "length"}]}
void to_json(nlohmann::json& j, const Trajectory& t);
void from_json(const nlohmann::json& j, Trajectory& t);
void to_json(nlohmann::json& j, const VehiclePlan& v);
void from_json(const nlohmann::json& j, VehiclePlan& v);
void to_json(nlohmann::json& j, const TeamPlan& plan);
void from_json(const nlohmann::json& j, TeamPlan& plan);

// The plan document of `cti plan --json` and the Python module's Plan.to_json: the plan, and
// what its exposures stand for, `exposure_tail_tolerance`: each is at most this share below
// the sum over every threat, never above (the scenario's planner.tail_tolerance).
nlohmann::json plan_document(const TeamPlan& plan, const Scenario& scenario);

}  // namespace cti
