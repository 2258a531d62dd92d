#pragma once
// The pieces of the Python module _cti, one file each (the package experiments/python/cti
// wraps them into the documented API). Private to the module: nothing here is installed.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <signal.h>

#include <memory>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/option_declaration.hpp"

namespace cti::python {

namespace py = pybind11;

void bind_errors(py::module_& m);        // InputError, PlanningError
void bind_scenario(py::module_& m);      // Scenario, Threat, Vehicle, the loaders
void bind_formulations(py::module_& m);  // formulations(), set_threads()
void bind_plan(py::module_& m);          // plan(), Plan, VehiclePlan, CoordinationFunction
void bind_simulation(py::module_& m);    // simulate(), SimulationResult
void bind_experiment(py::module_& m);    // run_experiment()

// For a call that runs with the GIL released: while it lives (made with the GIL held, on the
// main thread), Ctrl-C asks cti to stop (core/model/interrupt.hpp) instead of waiting for the
// call to return; the call then throws Interrupted, which Python sees as KeyboardInterrupt.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  // Whether a Ctrl-C came, forgetting it: for a call that stops and returns instead of
  // throwing (run_experiment), which raises KeyboardInterrupt itself.
  bool take();

 private:
  bool active_ = false;
  struct sigaction previous_ {};
};

// A team plan with the scenario it was planned for. Every view of a plan (its vehicles, its
// coordination functions) holds one, so a view outlives the Plan object it came from.
struct PlanHandle {
  std::shared_ptr<const TeamPlan> plan;
  std::shared_ptr<const Scenario> scenario;
};

// What Python gets for a plan (simulation.cpp hands out the plans a mission flew).
py::object plan_object(PlanHandle handle);

// An option value as Python's bool, int, float or str.
py::object option_value_object(const OptionValue& v);

// Points as a float64 array of shape (n, 2): x, y in metres.
py::array_t<double> points_array(const std::vector<Vec2>& points);
py::array_t<double> point_array(const Vec2& p);  // shape (2,)

// A scenario's simulation section as a dict, with the keys of the YAML file.
py::dict simulation_dict(const SimulationOptions& o);

}  // namespace cti::python
