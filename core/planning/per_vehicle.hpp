#pragma once
// Runs per-vehicle work in parallel (oneTBB), deterministically: each call writes only its
// own vehicle's slot, and if any throw, the lowest-numbered vehicle's exception is rethrown
// after all have finished, whatever the thread count or the order they ran in.
#include <cstddef>
#include <functional>

namespace cti {

void for_each_vehicle(std::size_t count, const std::function<void(std::size_t)>& work);

}  // namespace cti
