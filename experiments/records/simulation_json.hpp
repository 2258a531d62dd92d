#pragma once
// Closed-loop simulation results as JSON: the summary.json that `cti simulate` writes
// (numbers follow json_document.hpp: a NaN, e.g. the arrival of a vehicle that never
// arrived, is null). The sampled trajectories and events go to CSV files instead.
#include <nlohmann/json.hpp>

#include "core/simulation/simulator.hpp"

namespace cti {

// {"scenario", "formulation", "latency": {"model", "latency_s", "factor"}, "speed_scale", "seed",
//  "position_noise_std", "control_rate_hz", "time_limit", "termination", "end_time",
//  "planned_tot", "final_planned_tot", "tot_spread_s", "all_arrived", "replans",
//  "replan_failures", "planner_ms_initial", "planner_ms_mean", "planner_ms_max",
//  "communication_bytes", "hits", "vehicles": [...], "detections": [...],
//  "replan_events": [...], "plans": [...]}
void to_json(nlohmann::json& j, const SimulationResult& r);

}  // namespace cti
