#pragma once
// The tables of a closed-loop simulation, as `cti simulate --out` and `cti run` (for the case
// data of its representative cases) write them (RFC 4180 CSV, SI units):
//
//   trajectory.csv  time,vehicle,x,y,heading,speed,desired_x,desired_y,range_to_target,in_latency
//                   one row per vehicle per control tick until it arrives; in_latency is 1 while
//                   a replan is being computed (the vehicle holds its last command)
//   events.csv      time,type,vehicle,threat,planner_ms,latency_s,detail
//                   type: plan (the initial one), detection, replan, plan_applied, plan_kept
//                   (a failed replan applied nothing), arrival, end; in time order
//
// summary.json (simulation_json.hpp) holds the rest: the scenario's map, the plans and events.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/simulation/simulator.hpp"

namespace cti {

std::string simulation_trajectory_csv(const SimulationResult& r);
std::string simulation_events_csv(const SimulationResult& r);

// The data files of a simulation output folder, rendered: summary.json (with `extra` fields
// added at its top level, e.g. {"scenario_file": ...}), trajectory.csv and events.csv, as
// (file name, content) in that order.
std::vector<std::pair<std::string, std::string>> simulation_data_files(const SimulationResult& r,
                                                                       const nlohmann::json& extra);
// Their names, in that order.
std::vector<std::string> simulation_data_file_names();

}  // namespace cti
