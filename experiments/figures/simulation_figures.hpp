#pragma once
// Figures of a closed-loop run, after the paper's Figures 7 to 11: the map of planned and
// flown paths, and each vehicle's range to its target against time.
#include <string>

#include "core/simulation/simulator.hpp"

namespace cti {

// Threats (pop-ups in cyan, undetected ones dashed), every plan in force as thin waypoint
// paths (earlier plans fainter, later ones on top), the flown paths bold with the stretches
// flown during planning latency as white-dashed gaps, detection points, starts and targets.
std::string simulation_map_figure(const SimulationResult& r);

// Range to target against time per vehicle, with the replans (request and apply times, the
// latency window shaded), the detections and the planned TOTs marked.
std::string simulation_range_figure(const SimulationResult& r);

}  // namespace cti
