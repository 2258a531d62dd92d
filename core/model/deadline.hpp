#pragma once
// The wall-clock end of one planning call (planner.time_budget_s). Stages poll it between
// units of work; past it, check() throws TimeBudgetExceeded saying how far planning got, and
// after a Ctrl-C (interrupt.hpp) it throws Interrupted, budget or none.
#include <chrono>
#include <string>

namespace cti {

class Deadline {
 public:
  // No budget: never expires.
  Deadline() = default;
  // Expires `budget_s` seconds from now; 0 means no budget.
  explicit Deadline(double budget_s);

  // No budget (check() still polls for an interrupt).
  bool unlimited() const { return budget_s_ <= 0.0; }
  bool expired() const;
  double budget_s() const { return budget_s_; }
  double elapsed_s() const;
  // Throws TimeBudgetExceeded when expired: "planning stopped after 2.00 s (planner.time_budget_s
  // = 2 s) in stage 'candidate paths', vehicle A".
  void check(const char* stage, const std::string& vehicle = "") const;

 private:
  using Clock = std::chrono::steady_clock;
  double budget_s_ = 0.0;
  Clock::time_point start_{};
  Clock::time_point end_{};
};

}  // namespace cti
