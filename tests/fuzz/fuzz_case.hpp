#pragma once
// One fuzz case, in the current process: read the scenario text, plan it as `cti plan` does,
// check the plan (core/planning/plan_check and the tests' own walk, tests/plan_walk.hpp),
// fly it in the closed loop and check what came out. The outcome is one class:
//
//   ok                 planned, every check passed, simulated with finite outputs (and, with no
//                      pop-ups and no noise, every vehicle over its target at the TOT)
//   input_error        exit 2: an InputError naming the file and key
//   no_plan            exit 3: a PlanningError naming the vehicles by id
//   budget             exit 3 from planner.time_budget_s (TimeBudgetExceeded)
//   internal_error     exit 1: any other exception (std::bad_alloc, an internal check, ...)
//   invariant_broken   a plan that exits 0 but breaks an invariant, or non-finite or late
//                      simulation outputs
//   bad_message        exit 2 whose message names no file or key, exit 3 that names no vehicle
//                      id or names vehicles by index
// and, decided by the parent process that watches the case (fuzz_driver.cpp):
//   crash              killed by a signal
//   sanitizer          an AddressSanitizer or UndefinedBehaviorSanitizer report
//   timeout            past the wall-clock limit
//   oom                past the memory limit (an allocation the input does not justify)
//
// No printing and no exit here: the driver's main does both.
#include <string>
#include <vector>

#include "fuzz/scenario_generator.hpp"

namespace cti::fuzz {

enum class Outcome {
  Ok,
  InputError,
  NoPlan,
  Budget,
  InternalError,
  InvariantBroken,
  BadMessage,
  Crash,
  Sanitizer,
  Timeout,
  Oom,
};
constexpr int kOutcomeCount = 11;

const char* to_string(Outcome o);
bool outcome_from_string(const std::string& name, Outcome* out);
// The classes that fail a fuzz run (everything but ok, input_error, no_plan and budget).
bool is_failure(Outcome o);
// The exit status a case's process ends with (the CLI's where there is one: 0, 2, 3, 1).
int exit_code(Outcome o);

struct CaseOptions {
  std::string formulation = "decoupled";
  long max_ticks = 50000;        // closed-loop ticks of a bounded simulation
  bool simulate = true;
  bool check_exposure = true;    // the walk's quadrature oracle (every threat at every point)
  int max_exposure_threats = 200;  // above this many known threats the oracle is skipped
  // A deliberate fault, to show that the harness classifies it (tests/fuzz/CMakeLists.txt):
  // "speed", "tot", "cost", "threat" (a plan that breaks an invariant), "sim_nan" (a
  // non-finite closed-loop sample), "throw", "bad_alloc", "index_message" (exit 3 naming
  // vehicles by index), "keyless_input" (exit 2 naming no key), "crash", "abort", "hang",
  // "memory", "exit", "heap_overflow", "signed_overflow". Empty: none.
  std::string inject;
};

// The faults `inject` knows.
const std::vector<std::string>& injections();

struct CaseResult {
  Outcome outcome = Outcome::Ok;
  std::string message;  // the error, or the violations
  std::string notes;    // what the case did besides: "self-check", "simulation cut short", ...
  double plan_ms = 0.0, simulate_ms = 0.0;
};

CaseResult run_case(const GeneratedScenario& scenario, const CaseOptions& options = {});

}  // namespace cti::fuzz
