#pragma once
// Ctrl-C while cti works: a process-wide request to stop that the planner's and the
// simulator's polling points honour (Deadline::check polls it between units of work), so that
// a signal handler (the CLI's, or the Python module's around a call) stops a long plan,
// flight or experiment within a fraction of a second. The request is process-wide because a
// signal is: every call running when it comes stops.
#include <stdexcept>
#include <string>

namespace cti {

// What a polling point throws once a stop was requested. Not a PlanningError: nothing was
// decided about the mission, and a case interrupted is not recorded (a resumed run runs it).
class Interrupted : public std::runtime_error {
 public:
  Interrupted(const std::string& message, std::string stage, double elapsed_s)
      : std::runtime_error(message), stage_(std::move(stage)), elapsed_s_(elapsed_s) {}
  const std::string& stage() const { return stage_; }  // where it stopped: "candidate paths", ...
  double elapsed_s() const { return elapsed_s_; }      // of the call that stopped, when known

 private:
  std::string stage_;
  double elapsed_s_;
};

// Async-signal-safe: a signal handler may call it.
void request_interrupt() noexcept;
bool interrupt_requested() noexcept;
// Forgets a request: done by whoever installed the handler, before and after its call.
void clear_interrupt() noexcept;
// Throws Interrupted ("interrupted in stage 'simulation'") when a stop was requested.
void check_interrupt(const char* stage, double elapsed_s = 0.0);

}  // namespace cti
