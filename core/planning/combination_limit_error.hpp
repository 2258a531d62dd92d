#pragma once
// A planner declined to search: the combinations of the vehicles' pieces it would have to
// search exceed the limit it was given (centralized-enum's max_combinations). Not a failure
// of the method on the instance but a case it was told not to attempt; it carries the size of
// the search, so that a record can say what was not run and how large it would have been.
#include <string>

#include "core/model/planning_error.hpp"

namespace cti {

class CombinationLimitError : public PlanningError {
 public:
  CombinationLimitError(const std::string& message, double combinations, double limit)
      : PlanningError(message), combinations_(combinations), limit_(limit) {}
  double combinations() const { return combinations_; }  // the product of the piece counts
  double limit() const { return limit_; }

 private:
  double combinations_ = 0.0, limit_ = 0.0;
};

}  // namespace cti
