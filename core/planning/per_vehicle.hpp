#pragma once
// Runs per-vehicle work in parallel (oneTBB), deterministically: each call writes only its
// own vehicle's slot, and if any throw, the lowest-numbered vehicle's exception is rethrown
// after all have finished, whatever the thread count or the order they ran in.
#include <cstddef>
#include <functional>

namespace cti {

// `parallel` false runs them in order on the calling thread (the same results): worth it for
// small problems, where starting the thread pool (a few ms on first use) costs more than the
// work; see worth_parallel.
void for_each_vehicle(std::size_t count, const std::function<void(std::size_t)>& work, bool parallel = true);

// Whether per-vehicle work over this many vehicles and threats is worth the thread pool.
bool worth_parallel(std::size_t vehicles, std::size_t threats);

}  // namespace cti
