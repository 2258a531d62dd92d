#pragma once
// Planning could not produce a plan: no common time-over-target, a solver that did not
// converge, a limit exceeded. The message says which vehicles, ranges or solver status.
#include <stdexcept>
#include <string>

namespace cti {

class PlanningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cti
