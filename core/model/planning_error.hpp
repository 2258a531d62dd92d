#pragma once
// Planning could not produce a plan: no common time-over-target, a solver that did not
// converge, a limit exceeded. The message says which vehicles, ranges or solver status.
#include <stdexcept>
#include <string>
#include <utility>

namespace cti {

class PlanningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Planning ran past planner.time_budget_s. A PlanningError (exit 3) that also says how far
// planning got: the stage it was in and, for per-vehicle stages, the vehicle's id.
class TimeBudgetExceeded : public PlanningError {
 public:
  TimeBudgetExceeded(const std::string& message, std::string stage, std::string vehicle,
                     double budget_s, double elapsed_s)
      : PlanningError(message),
        stage_(std::move(stage)),
        vehicle_(std::move(vehicle)),
        budget_s_(budget_s),
        elapsed_s_(elapsed_s) {}

  const std::string& stage() const { return stage_; }      // "road graph", "candidate paths", ...
  const std::string& vehicle() const { return vehicle_; }  // empty for team-wide stages
  double budget_s() const { return budget_s_; }
  double elapsed_s() const { return elapsed_s_; }

 private:
  std::string stage_, vehicle_;
  double budget_s_, elapsed_s_;
};

}  // namespace cti
