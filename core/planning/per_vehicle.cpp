#include "core/planning/per_vehicle.hpp"

#include <tbb/parallel_for.h>

#include <exception>
#include <vector>

namespace cti {

void for_each_vehicle(std::size_t count, const std::function<void(std::size_t)>& work, bool parallel) {
  std::vector<std::exception_ptr> errors(count);
  auto one = [&](std::size_t i) {
    try {
      work(i);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  if (parallel && count > 1) {
    tbb::parallel_for(std::size_t{0}, count, one);
  } else {
    for (std::size_t i = 0; i < count; ++i) one(i);
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

bool worth_parallel(std::size_t vehicles, std::size_t threats) {
  // Measured: a 3-vehicle, 30-threat plan takes ~3 ms serially and ~7 ms when the first
  // parallel call starts the pool; from a few thousand vehicle-threat pairs the work wins.
  return vehicles > 1 && vehicles * threats >= 5000;
}

}  // namespace cti
