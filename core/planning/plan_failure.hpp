#pragma once
// Why a planner gave no plan, as one line for a record (runs.jsonl, `cti compare`): the same
// words wherever a failure is recorded rather than reported through an exit code.
#include <exception>
#include <string>

namespace cti {

// "planning failed: ..." for a PlanningError, "bad input: ..." for an InputError, "error: ..."
// for any other std::exception, "error: unknown exception" otherwise.
std::string plan_failure_message(std::exception_ptr failure);

}  // namespace cti
