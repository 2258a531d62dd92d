#include "core/planning/plan_failure.hpp"

#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"

namespace cti {

std::string plan_failure_message(std::exception_ptr failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const PlanningError& e) {
    return std::string("planning failed: ") + e.what();
  } catch (const InputError& e) {
    return std::string("bad input: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("error: ") + e.what();
  } catch (...) {
    return "error: unknown exception";
  }
}

}  // namespace cti
