#include "core/model/interrupt.hpp"

#include <fmt/format.h>

#include <atomic>

namespace cti {

namespace {
// Lock-free, so that a signal handler may set it.
std::atomic<bool> g_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);
}  // namespace

void request_interrupt() noexcept { g_requested.store(true, std::memory_order_relaxed); }
bool interrupt_requested() noexcept { return g_requested.load(std::memory_order_relaxed); }
void clear_interrupt() noexcept { g_requested.store(false, std::memory_order_relaxed); }

void check_interrupt(const char* stage, double elapsed_s) {
  if (!interrupt_requested()) return;
  throw Interrupted(elapsed_s > 0.0 ? fmt::format("interrupted after {:.3g} s in stage '{}'", elapsed_s, stage)
                                    : fmt::format("interrupted in stage '{}'", stage),
                    stage, elapsed_s);
}

}  // namespace cti
