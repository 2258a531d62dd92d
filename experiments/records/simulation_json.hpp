#pragma once
// Closed-loop simulation results as JSON: the summary.json that `cti simulate` writes
// (numbers follow json_document.hpp: a NaN, e.g. the arrival of a vehicle that never
// arrived, is null). The sampled trajectories and events go to CSV files instead.
#include <nlohmann/json.hpp>

#include "core/simulation/simulator.hpp"

namespace cti {

// {"scenario", "field": {"x_min", "y_min", "x_max", "y_max"},
//  "threats": [{"id", "position", "strength", "lethal_radius",
//               "detection": "known" | "scheduled" | "sensor", "detect_time" (scheduled only)}],
//  "formulation", "latency": {"model", "latency_s", "factor"}, "speed_scale", "seed",
//  "position_noise_std", "control_rate_hz", "time_limit", "termination", "end_time",
//  "planned_tot", "final_planned_tot", "tot_spread_s", "all_arrived", "replans",
//  "replan_failures", "planner_ms_initial", "planner_ms_mean", "planner_ms_max",
//  "communication_bytes", "kept_previous_plans", "hits",
//  "vehicles": [{"id", "arrival_time", "miss_distance", "exposure", "min_threat_distance",
//                "closest_threat", "hits", "hit_threats", "planned_tot", "tot_error",
//                "flown_length", and the vehicle as simulated: "start", "start_heading",
//                "target", "capture_radius" (the one in force), "sensor_range", "v_min",
//                "v_max" (speed-scaled), "psi_dot_max"}],
//  "detections": [{"time", "threat", "by" (a vehicle id or "schedule"), "range"}],
//  "replan_events": [{"requested_time", "threats", "known_threats", "planner_ms",
//                     "latency_s", "agreement_s", "kept_previous" (vehicle ids), "applied_time", "status", "message", "planned_tot",
//                     "plan" (index into "plans"; null when the replan failed)}],
//  "plans": [{"requested_time", "applied_time", "tot", "team_cost", "communication_bytes",
//             "vehicles": [{"id", "speed", "tot", "length", "extended", "waypoints",
//                           "trajectory" (as in plan_json.hpp: the path to be flown)}]}]}
// plans[0] is the initial plan; a replan's plan holds only the vehicles not yet arrived.
// The map fields (field, threats, the vehicles' start to psi_dot_max, the replans' plan and
// the plans' trajectories), agreement_s, kept_previous and kept_previous_plans were added to schema 1 later (fields added, none changed): files
// written before them lack them.
void to_json(nlohmann::json& j, const SimulationResult& r);

}  // namespace cti
