#include "core/model/deadline.hpp"

#include <fmt/format.h>

#include "core/model/interrupt.hpp"
#include "core/model/planning_error.hpp"

namespace cti {

Deadline::Deadline(double budget_s) : budget_s_(budget_s > 0.0 ? budget_s : 0.0), start_(Clock::now()) {
  if (budget_s_ > 0.0)
    end_ = start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget_s_));
}

bool Deadline::expired() const { return budget_s_ > 0.0 && Clock::now() >= end_; }

double Deadline::elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Deadline::check(const char* stage, const std::string& vehicle) const {
  if (interrupt_requested()) check_interrupt(stage, elapsed_s());
  if (!expired()) return;
  const double elapsed = elapsed_s();
  throw TimeBudgetExceeded(
      fmt::format("planning stopped after {:.3g} s, past planner.time_budget_s = {:g} s, in stage '{}'{}", elapsed,
                  budget_s_, stage, vehicle.empty() ? std::string() : fmt::format(" at vehicle {}", vehicle)),
      stage, vehicle, budget_s_, elapsed);
}

}  // namespace cti
