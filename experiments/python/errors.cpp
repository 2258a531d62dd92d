// The library's errors as Python exceptions, with the message the command line prints after
// "error: " (exit 2) or "planning failed: " (exit 3), word for word.
#include <Python.h>

#include "core/model/input_error.hpp"
#include "core/model/interrupt.hpp"
#include "core/model/planning_error.hpp"
#include "core/planning/combination_limit_error.hpp"
#include "experiments/python/bindings.hpp"

namespace cti::python {

namespace {

// The exception types live as long as the process (a static py::object would be released
// after the interpreter is gone).
PyObject* g_input_error = nullptr;
PyObject* g_planning_error = nullptr;
PyObject* g_combination_limit_error = nullptr;

PyObject* new_exception_type(py::module_& m, const char* name, const char* doc, PyObject* base) {
  const std::string qualified = std::string("cti.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps one reference, this file the other
  return type;
}

// Raises an instance of `type` with message `what` and the given attributes.
void raise(PyObject* type, const char* what, std::initializer_list<std::pair<const char*, py::object>> attributes) {
  py::object e = py::reinterpret_borrow<py::object>(type)(what);
  for (const auto& [name, value] : attributes) e.attr(name) = value;
  PyErr_SetObject(type, e.ptr());
}

}  // namespace

void bind_errors(py::module_& m) {
  g_input_error = new_exception_type(
      m, "InputError",
      "Bad input (the command line's exit 2): the message names the file or option, the line when "
      "known, the key path and the problem. Attributes: file, line (None when unknown: a dict or an argument), key, problem.",
      PyExc_ValueError);
  g_planning_error = new_exception_type(
      m, "PlanningError",
      "No plan (the command line's exit 3): the message names the vehicles, TOT ranges or solver status.",
      PyExc_RuntimeError);
  g_combination_limit_error = new_exception_type(
      m, "CombinationLimitError",
      "A planner declined a search beyond its limit (centralized-enum's max_combinations). "
      "Attributes: combinations (the size of the search), limit.",
      g_planning_error);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise(g_input_error, e.what(),
            {{"file", py::str(e.file())}, {"line", e.line() > 0 ? py::object(py::int_(e.line())) : py::object(py::none())}, {"key", py::str(e.key())},
             {"problem", py::str(e.problem())}});
    } catch (const CombinationLimitError& e) {
      raise(g_combination_limit_error, e.what(),
            {{"combinations", py::float_(e.combinations())}, {"limit", py::float_(e.limit())}});
    } catch (const PlanningError& e) {
      raise(g_planning_error, e.what(), {});
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());  // Ctrl-C (InterruptScope)
    }
  });
}

}  // namespace cti::python
