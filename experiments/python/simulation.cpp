// The closed loop from Python: cti.simulate, with the command line's overrides, and its result
// as NumPy arrays (samples, events) and, when pandas is there, DataFrames.
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>

#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/commands/commands.hpp"
#include "experiments/commands/simulation_overrides.hpp"
#include "experiments/python/bindings.hpp"
#include "experiments/replay/replay_html.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/records/simulation_events.hpp"
#include "experiments/records/simulation_json.hpp"
#include "formulations/builtin.hpp"

namespace cti::python {

namespace {

struct SimulationHandle {
  std::shared_ptr<const SimulationResult> result;
  std::shared_ptr<const Scenario> scenario() const { return {result, &result->scenario}; }
};

// One row of the samples array: a vehicle at a control tick.
// Its vehicle is an index (vehicle_index), so that the array stays numeric; everywhere a
// column is called `vehicle` (events, the DataFrames, the CSV files) it holds the vehicle's id.
struct SampleRow {
  double time;
  std::int32_t vehicle_index;
  double x, y, heading, speed, desired_x, desired_y, range_to_target;
  bool in_latency;
};

py::array samples_array(const SimulationResult& r) {
  py::array_t<SampleRow> a(static_cast<py::ssize_t>(r.samples.size()));
  auto w = a.mutable_unchecked<1>();
  for (size_t i = 0; i < r.samples.size(); ++i) {
    const SimulationSample& s = r.samples[i];
    w(i) = SampleRow{s.time,      s.vehicle,     s.position.x(), s.position.y(), s.heading,
                     s.speed,     s.desired.x(), s.desired.y(),  s.range_to_target, s.in_latency};
  }
  return std::move(a);
}

// The events table (simulation_events.hpp) as a structured array; text columns are as wide as
// their longest entry.
py::array events_array(const SimulationResult& r) {
  const std::vector<SimulationEvent> events = simulation_events(r);
  size_t type_w = 1, vehicle_w = 1, threats_w = 1, detail_w = 1;
  py::list rows;
  for (const SimulationEvent& e : events) {
    type_w = std::max(type_w, e.type.size());
    vehicle_w = std::max(vehicle_w, e.vehicle.size());
    threats_w = std::max(threats_w, e.threats.size());
    detail_w = std::max(detail_w, e.detail.size());
    rows.append(py::make_tuple(e.time, e.type, e.vehicle, e.threats, e.planner_ms, e.latency_s, e.detail));
  }
  auto text = [](size_t w) { return "U" + std::to_string(w); };
  py::list dtype;
  dtype.append(py::make_tuple("time", "f8"));
  dtype.append(py::make_tuple("type", text(type_w)));
  dtype.append(py::make_tuple("vehicle", text(vehicle_w)));
  dtype.append(py::make_tuple("threat", text(threats_w)));
  dtype.append(py::make_tuple("planner_ms", "f8"));
  dtype.append(py::make_tuple("latency_s", "f8"));
  dtype.append(py::make_tuple("detail", text(detail_w)));
  return py::module_::import("numpy").attr("array")(rows, py::arg("dtype") = dtype);
}

py::dict vehicle_metrics(const VehicleMetrics& m) {
  py::dict d;
  d["id"] = m.id;
  d["arrival_time"] = m.arrival_time.value_or(std::numeric_limits<double>::quiet_NaN());
  d["planned_tot"] = m.planned_tot;
  d["tot_error"] = m.tot_error;
  d["miss_distance"] = m.miss_distance;
  d["exposure"] = m.exposure;
  d["min_threat_distance"] = m.min_threat_distance;
  d["closest_threat"] = m.closest_threat;
  d["hits"] = m.hits;
  d["hit_threats"] = m.hit_threats;
  d["flown_length"] = m.flown_length;
  return d;
}

// A table of the result as a pandas DataFrame, columns as `cti simulate` writes them
// (trajectory.csv, events.csv) or one row per vehicle.
py::object data_frame(const SimulationHandle& h, const std::string& table) {
  const SimulationResult& r = *h.result;
  const py::object pandas = py::module_::import("pandas");
  if (table == "samples") {
    const py::array samples = samples_array(r);
    py::list ids;
    for (const SimulationSample& s : r.samples) ids.append(r.scenario.vehicles[s.vehicle].id);
    py::dict columns;
    for (const char* c : {"time", "vehicle", "x", "y", "heading", "speed", "desired_x", "desired_y",
                          "range_to_target", "in_latency"})
      columns[c] = std::string(c) == "vehicle" ? py::object(ids) : py::object(samples[c]);
    return pandas.attr("DataFrame")(columns);
  }
  if (table == "events") return pandas.attr("DataFrame")(events_array(r));
  if (table == "vehicles") {
    py::list rows;
    for (const VehicleMetrics& m : r.vehicles) rows.append(vehicle_metrics(m));
    return pandas.attr("DataFrame")(rows);
  }
  throw py::value_error("table must be 'samples', 'events' or 'vehicles', not '" + table + "'");
}

SimulationHandle run_simulation(const std::shared_ptr<Scenario>& scenario, const std::string& formulation,
                                const std::vector<std::string>& settings, const SimulationOverrides& overrides) {
  const InterruptScope ctrl_c;  // outlives nogil: it needs the GIL
  py::gil_scoped_release nogil;
  // As `cti simulate` does it; errors name the keyword arguments.
  const std::unique_ptr<Formulation> f = builtin_formulations().create(
      formulation, formulation_settings(*scenario, settings, "settings"), "formulation");
  const SimulationOptions o =
      apply_simulation_overrides(scenario->simulation, overrides, {"latency", "speed_scale", "noise"});
  return {std::make_shared<const SimulationResult>(simulate(*scenario, *f, o))};
}

}  // namespace

void bind_simulation(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(SampleRow, time, vehicle_index, x, y, heading, speed, desired_x, desired_y, range_to_target,
                       in_latency);

  using H = SimulationHandle;
  py::class_<H>(m, "SimulationResult", "A closed-loop mission (what `cti simulate` computes). SI units.")
      .def_property_readonly("scenario", [](const H& h) { return std::const_pointer_cast<Scenario>(h.scenario()); },
                             "the scenario as flown: speed ranges multiplied by the speed scale")
      .def_property_readonly("formulation", [](const H& h) { return h.result->formulation; })
      .def_property_readonly("options", [](const H& h) { return simulation_dict(h.result->options); },
                             "the simulation options in force (the scenario's, with the overrides)")
      .def_property_readonly(
          "samples", [](const H& h) { return samples_array(*h.result); },
          "structured array, one row per vehicle per control tick (time-ordered, vehicle order within a "
          "tick): time [s], vehicle_index (into scenario.vehicles: scenario.vehicles[i].id is the id that "
          "events and to_dataframe('samples') call vehicle), x, y [m], heading [rad], speed [m/s], "
          "desired_x, desired_y [m], range_to_target [m], in_latency (bool)")
      .def_property_readonly(
          "events", [](const H& h) { return events_array(*h.result); },
          "structured array of the events, time-ordered, as events.csv: time [s], type (plan, detection, "
          "replan, plan_applied, plan_kept, arrival, end), vehicle (id or ''), threat (ids, ';'-separated), "
          "planner_ms, latency_s (NaN where not applicable), detail")
      .def_property_readonly("vehicles",
                             [](const H& h) {
                               py::list out;
                               for (const VehicleMetrics& v : h.result->vehicles) out.append(vehicle_metrics(v));
                               return out;
                             },
                             "per-vehicle metrics (dicts); arrival_time and tot_error are NaN if it never arrived")
      .def_property_readonly("plans",
                             [](const H& h) {
                               py::list out;
                               for (const PlanInForce& p : h.result->plans) {
                                 PlanHandle ph{std::shared_ptr<const TeamPlan>(h.result, &p.plan), h.scenario()};
                                 out.append(py::dict(py::arg("requested_time") = p.requested_time,
                                                     py::arg("applied_time") = p.applied_time,
                                                     py::arg("plan") = plan_object(std::move(ph))));
                               }
                               return out;
                             },
                             "every plan applied: dicts of requested_time, applied_time [s] and plan (cti.Plan)")
      .def_property_readonly("control_period", [](const H& h) { return h.result->control_period; }, "s")
      .def_property_readonly("time_limit", [](const H& h) { return h.result->time_limit; }, "s")
      .def_property_readonly("end_time", [](const H& h) { return h.result->end_time; }, "s")
      .def_property_readonly("termination", [](const H& h) { return to_string(h.result->termination); })
      .def_property_readonly("all_arrived", [](const H& h) { return h.result->all_arrived(); })
      .def_property_readonly("planned_tot", [](const H& h) { return h.result->planned_tot; }, "initial plan's TOT, s")
      .def_property_readonly("final_planned_tot", [](const H& h) { return h.result->final_planned_tot; }, "s")
      .def_property_readonly("tot_spread", [](const H& h) { return h.result->tot_spread; },
                             "s, max - min arrival; NaN unless every vehicle arrived")
      .def_property_readonly("total_hits", [](const H& h) { return h.result->total_hits; })
      .def_property_readonly("replan_failures", [](const H& h) { return h.result->replan_failures; })
      .def_property_readonly("initial_planner_ms", [](const H& h) { return h.result->initial_planner_ms; })
      .def_property_readonly("planner_ms_mean", [](const H& h) { return h.result->planner_ms_mean; })
      .def_property_readonly("planner_ms_max", [](const H& h) { return h.result->planner_ms_max; })
      .def_property_readonly("communication_bytes", [](const H& h) { return h.result->communication_bytes; })
      .def_property_readonly("kept_previous_plans", [](const H& h) { return h.result->kept_previous_plans; },
                             "vehicles that flew on their previous plan, not having agreed on a replan over the "
                             "network (summed over the replans)")
      .def(
          "to_json",
          [](const H& h) {
            nlohmann::json doc = *h.result;
            if (!h.result->scenario.source_file.empty()) doc["scenario_file"] = h.result->scenario.source_file;
            return json_document_text(doc);
          },
          "The summary.json that `cti simulate` writes (text).")
      .def(
          "write_replay",
          [](const H& h, const std::string& path) {
            nlohmann::json source = nlohmann::json::object();
            if (!h.result->scenario.source_file.empty()) source["scenario_file"] = h.result->scenario.source_file;
            const std::string page = replay_html(*h.result, source);
            py::gil_scoped_release unlocked;
            write_file_atomic(path, page);
          },
          py::arg("path"),
          "Writes the mission's replay page (the replay.html of `cti simulate --out`), atomically.")
      .def("to_dataframe", &data_frame, py::arg("table") = "samples",
           "A pandas DataFrame of 'samples' (the columns of trajectory.csv, vehicle by id), 'events' "
           "(those of events.csv) or 'vehicles' (the per-vehicle metrics). Needs pandas.")
      .def("__repr__", [](const H& h) {
        return "<cti.SimulationResult " + std::string(to_string(h.result->termination)) + " at " +
               std::to_string(h.result->end_time) + " s, " + std::to_string(h.result->samples.size()) + " samples>";
      });

  py::class_<SimulationOverrides>(m, "_SimulationOverrides")
      .def(py::init<>())
      .def_readwrite("latency", &SimulationOverrides::latency)
      .def_readwrite("speed_scale", &SimulationOverrides::speed_scale)
      .def_readwrite("seed", &SimulationOverrides::seed)
      .def_readwrite("noise", &SimulationOverrides::noise);
  m.def("_simulate", &run_simulation, py::arg("scenario"), py::arg("formulation"), py::arg("settings"),
        py::arg("overrides"));
}

}  // namespace cti::python
