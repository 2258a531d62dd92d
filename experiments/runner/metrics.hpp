#pragma once
// The metric registry: every metric an experiment can record, with its unit, description,
// scope and how its value is computed from a case's plan or simulation result. Experiment
// files are validated against it, the runner computes values through it, and the report
// describes columns from it.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/model/scenario.hpp"
#include "core/planning/formulation.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/records/run_record.hpp"
#include "experiments/runner/experiment.hpp"

namespace cti {

enum class MetricScope { Team, Vehicle };

// What a metric is computed from. Plan mode: scenario, plan and the plan's wall time;
// simulate mode: the result. `vehicle` is the vehicle's index for vehicle-scope metrics.
struct MetricInput {
  const Scenario* scenario = nullptr;
  const TeamPlan* plan = nullptr;
  double plan_wall_ms = 0.0;
  double peak_mb = std::numeric_limits<double>::quiet_NaN();  // NaN: not measured
  const SimulationResult* simulation = nullptr;
  size_t vehicle = 0;
};

struct MetricInfo {
  std::string name;         // column name, e.g. "tot_spread_s"
  std::string unit;         // "s", "ms", "m", "bytes" or "" (a count, a flag, a cost)
  std::string label;        // what an axis calls it, without the unit: "Plan time"
  std::string description;
  MetricScope scope = MetricScope::Team;
  bool wall_time = false;   // measured on the machine (time, memory): not reproducible
  std::function<double(const MetricInput&)> compute;  // NaN: not available for this case

  // "description (unit)", as the report's glossary shows it.
  std::string gloss() const;
};

// The metrics a mode records at a scope, in table order.
const std::vector<MetricInfo>& metrics(ExperimentMode mode, MetricScope scope);
const std::vector<MetricInfo>& case_metrics(ExperimentMode mode);     // team scope
const std::vector<MetricInfo>& vehicle_metrics(ExperimentMode mode);  // vehicle scope
// A team metric by name, or null.
const MetricInfo* find_metric(ExperimentMode mode, const std::string& name);

// Every metric of the mode into r.metrics (team) and r.vehicles (one entry per vehicle).
// peak_mb: the case's peak resident memory above the process's at its start (NaN: not measured).
void record_plan_metrics(const Scenario& s, const TeamPlan& plan, double wall_ms, double peak_mb,
                         CaseRecord& r);
void record_simulation_metrics(const SimulationResult& res, CaseRecord& r);

}  // namespace cti
