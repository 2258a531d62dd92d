#pragma once
// The events of a closed-loop mission as one time-ordered table: the initial plan, each
// detection, each replan (and when its plan was applied or the old one kept), each arrival
// and the end. What `cti simulate` writes to events.csv and the Python module's
// SimulationResult.events holds.
#include <string>
#include <vector>

#include "core/simulation/simulator.hpp"

namespace cti {

struct SimulationEvent {
  double time = 0.0;        // s
  std::string type;         // plan, detection, replan, plan_applied, plan_kept, arrival, end
  std::string vehicle;      // the detecting or arriving vehicle's id ("schedule" for a scheduled detection), or ""
  std::string threats;      // the threat ids involved, ';'-separated, or ""
  double planner_ms = 0.0;  // plan and replan rows; NaN elsewhere
  double latency_s = 0.0;   // replan, plan_applied and plan_kept rows; NaN elsewhere
  std::string detail;       // a line of text: status, applied time, TOT, miss distance, ...
  std::string summary;      // the event as a sentence for people (the replay's event list)
};

// Every event of `r`, sorted by time (stable: a detection before the replan it starts).
std::vector<SimulationEvent> simulation_events(const SimulationResult& r);

}  // namespace cti
