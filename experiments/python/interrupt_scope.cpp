// Ctrl-C during a long call. The calls release the GIL, so Python's own SIGINT handler cannot
// run until they return; InterruptScope puts a C handler in its place that asks cti to stop
// (core/model/interrupt.hpp: the planner and the simulator poll it), and puts Python's back
// when the call ends.
#include <signal.h>

#include "core/model/interrupt.hpp"
#include "experiments/python/bindings.hpp"

namespace cti::python {

namespace {
extern "C" void request_stop(int) { request_interrupt(); }
}  // namespace

// Only on the main thread, where Python handles signals, and only while SIGINT is Python's
// default handler (KeyboardInterrupt): a program that ignores or handles SIGINT keeps it.
InterruptScope::InterruptScope() {
  const py::module_ threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return;
  const py::module_ signal = py::module_::import("signal");
  if (!signal.attr("getsignal")(signal.attr("SIGINT")).is(signal.attr("default_int_handler"))) return;
  clear_interrupt();
  struct sigaction sa {};
  sa.sa_handler = request_stop;
  sigemptyset(&sa.sa_mask);
  active_ = ::sigaction(SIGINT, &sa, &previous_) == 0;
}

bool InterruptScope::take() {
  const bool requested = active_ && interrupt_requested();
  if (active_) clear_interrupt();
  return requested;
}

InterruptScope::~InterruptScope() {
  if (!active_) return;
  ::sigaction(SIGINT, &previous_, nullptr);
  // A Ctrl-C that came after the last polling point is not lost: Python raises
  // KeyboardInterrupt at its next chance, as if the signal came now.
  if (interrupt_requested() && std::uncaught_exceptions() == 0) PyErr_SetInterrupt();
  clear_interrupt();
}

}  // namespace cti::python
