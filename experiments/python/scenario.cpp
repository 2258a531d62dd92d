// Scenarios in Python: read from a file or from the YAML text the package writes for a dict
// (cti.scenario_from_dict), inspected read-only, and written back as a dict of the YAML schema.
#include <pybind11/stl.h>

#include "core/model/input_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/threats/cost_balance.hpp"
#include "experiments/python/bindings.hpp"
#include "formulations/builtin.hpp"

namespace cti::python {

namespace {

py::list pair_list(const Vec2& p) { return py::cast(std::vector<double>{p.x(), p.y()}); }

py::dict weights_dict(const CostWeights& w) {
  py::dict d;
  d["w_L"] = w.w_L;
  d["w_T"] = w.w_T;
  d["w_F"] = w.w_F;
  if (w.v_ref) d["v_ref"] = *w.v_ref;
  return d;
}

py::dict planner_dict(const PlannerOptions& p) {
  py::dict d;
  d["k"] = p.k;
  d["m"] = p.m;
  d["exposure"] = to_string(p.exposure.rule);
  d["distance_floor"] = p.exposure.distance_floor;
  d["gl_rel_tol"] = p.exposure.gl_rel_tol;
  d["tail_tolerance"] = p.exposure.tail_tol;
  d["allow_extension"] = p.allow_extension;
  d["allow_lethal_crossing"] = p.allow_lethal_crossing;
  d["clearance_margin"] = p.clearance_margin;
  d["boundary_edges"] = p.boundary_edges;
  d["allow_leaving_field"] = p.allow_leaving_field;
  d["fallback_search"] = p.fallback_search;
  d["repair_edges"] = p.repair_edges;
  d["candidate_overlap"] = p.candidate_overlap;
  d["transitions"] = to_string(p.transitions);
  d["joint_fit"] = p.joint_fit;
  d["time_budget_s"] = p.time_budget_s;
  return d;
}

py::dict threat_dict(const Threat& t) {
  py::dict d;
  d["id"] = t.id;
  d["position"] = pair_list(t.position);
  d["strength"] = t.strength;
  d["lethal_radius"] = t.lethal_radius;
  if (t.detection == Detection::Sensor) d["popup"] = py::dict(py::arg("detect") = "sensor");
  if (t.detection == Detection::Scheduled)
    d["popup"] = py::dict(py::arg("detect") = "scheduled", py::arg("time") = t.detect_time);
  return d;
}

py::dict vehicle_dict(const VehicleSpec& v) {
  py::dict d;
  d["id"] = v.id;
  d["start"] = pair_list(v.start);
  d["heading"] = v.start_heading;
  d["v_min"] = v.v_min;
  d["v_max"] = v.v_max;
  d["psi_dot_max"] = v.psi_dot_max;
  d["sensor_range"] = v.sensor_range;
  d["target"] = pair_list(v.target);
  d["capture_radius"] = v.capture_radius;
  return d;
}

// The network section, with the keys of the YAML file: range only for a range topology and
// edges only for an edges one (the reader takes them with no other).
py::dict network_dict(const NetworkOptions& o) {
  py::dict d;
  d["topology"] = to_string(o.topology);
  if (o.topology == NetworkTopology::Range) d["range"] = o.range;
  if (o.topology == NetworkTopology::Edges) {
    py::list edges;
    for (const auto& [a, b] : o.edges) edges.append(py::cast(std::vector<std::string>{a, b}));
    d["edges"] = edges;
  }
  d["loss"] = o.loss;
  d["delay_s"] = o.delay_s;
  d["delay_max_s"] = o.delay_max_s;
  d["bandwidth_bytes_per_s"] = o.bandwidth;
  d["seed"] = o.seed;
  return d;
}

// An option's value typed as its declaration says, when the registry knows the option; its
// text otherwise (the registry reports unknown names and bad values when the scenario is planned).
py::object option_value(const FormulationSetting& s) {
  const FormulationRegistry& r = builtin_formulations();
  if (!r.contains(s.formulation)) return py::str(s.value);
  for (const OptionDeclaration& o : r.entry(s.formulation).options) {
    if (o.name != s.option) continue;
    try {
      return option_value_object(o.parse(s.value));
    } catch (const std::invalid_argument&) {
      break;
    }
  }
  return py::str(s.value);
}

py::dict formulation_options_dict(const std::vector<FormulationSetting>& settings) {
  py::dict d;
  for (const FormulationSetting& s : settings) {
    const py::str name(s.formulation);
    if (!d.contains(name)) d[name] = py::dict();
    d[name][py::str(s.option)] = option_value(s);
  }
  return d;
}

// The scenario as the YAML schema writes it (SI units, angles in radians), so that
// scenario_from_dict(s.to_dict()) is the same scenario.
py::dict scenario_dict(const Scenario& s) {
  py::dict d;
  d["name"] = s.name;
  d["description"] = s.description;
  d["field"] = py::dict(py::arg("x_min") = s.field.x_min, py::arg("y_min") = s.field.y_min,
                        py::arg("x_max") = s.field.x_max, py::arg("y_max") = s.field.y_max);
  d["weights"] = weights_dict(s.weights);
  d["planner"] = planner_dict(s.planner);
  d["simulation"] = simulation_dict(s.simulation);
  d["network"] = network_dict(s.network);
  if (!s.formulation_options.empty()) d["formulation_options"] = formulation_options_dict(s.formulation_options);
  py::list threats, vehicles;
  for (const Threat& t : s.threats) threats.append(threat_dict(t));
  for (const VehicleSpec& v : s.vehicles) vehicles.append(vehicle_dict(v));
  d["threats"] = threats;
  d["vehicles"] = vehicles;
  return d;
}

// A section of a read-only Scenario as Python sees it: a mapping that refuses assignment
// (types.MappingProxyType, nested sections too), so that `s.planner["k"] = 3` raises instead
// of editing a copy; to_dict() gives dicts to edit. Lists stay lists (a section compares equal
// to the dict it was read from).
py::object read_only(const py::dict& d) {
  const py::object proxy = py::module_::import("types").attr("MappingProxyType");
  py::dict out;
  for (const auto& [k, v] : d) {
    if (py::isinstance<py::dict>(v)) out[k] = read_only(py::reinterpret_borrow<py::dict>(v));
    else out[k] = v;
  }
  return proxy(out);
}

// Each reader warning as a Python UserWarning (so `warnings.simplefilter("error")` makes them
// errors, like --strict). `with_lines`: false for text the package wrote from a dict, whose
// lines mean nothing to the user.
void warn_in_python(const Scenario& s, bool with_lines) {
  for (InputWarning w : s.warnings) {
    if (!with_lines) w.line = 0;
    if (PyErr_WarnEx(PyExc_UserWarning, w.text().c_str(), 1) < 0) throw py::error_already_set();
  }
}

}  // namespace

py::dict simulation_dict(const SimulationOptions& o) {
  py::dict d;
  d["control_rate_hz"] = o.control_rate_hz;
  d["time_limit"] = o.time_limit;
  d["position_noise_std"] = o.position_noise_std;
  d["seed"] = o.seed;
  d["latency"] = to_string(o.latency);
  d["latency_s"] = o.latency_s;
  d["latency_factor"] = o.latency_factor;
  d["speed_scale"] = o.speed_scale;
  return d;
}

py::array_t<double> points_array(const std::vector<Vec2>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) w(i, 0) = points[i].x(), w(i, 1) = points[i].y();
  return a;
}

py::array_t<double> point_array(const Vec2& p) {
  py::array_t<double> a(2);
  a.mutable_at(0) = p.x();
  a.mutable_at(1) = p.y();
  return a;
}

void bind_scenario(py::module_& m) {
  py::class_<Threat>(m, "Threat", "A threat of a scenario (read-only). SI units.")
      .def_readonly("id", &Threat::id)
      .def_property_readonly("position", [](const Threat& t) { return point_array(t.position); }, "(2,) array, m")
      .def_readonly("strength", &Threat::strength)
      .def_readonly("lethal_radius", &Threat::lethal_radius, "m")
      .def_property_readonly("detection", [](const Threat& t) { return to_string(t.detection); },
                             "'known', 'scheduled' or 'sensor' (the last two are pop-ups)")
      .def_property_readonly("popup", [](const Threat& t) { return t.detection != Detection::Known; })
      .def_readonly("detect_time", &Threat::detect_time, "s, for a scheduled pop-up")
      .def("__repr__", [](const Threat& t) {
        return "<cti.Threat " + t.id + " at (" + std::to_string(t.position.x()) + ", " +
               std::to_string(t.position.y()) + "), " + to_string(t.detection) + ">";
      });

  py::class_<VehicleSpec>(m, "Vehicle", "A vehicle of a scenario (read-only). SI units, angles in radians.")
      .def_readonly("id", &VehicleSpec::id)
      .def_property_readonly("start", [](const VehicleSpec& v) { return point_array(v.start); }, "(2,) array, m")
      .def_readonly("heading", &VehicleSpec::start_heading, "rad, from +x counter-clockwise")
      .def_readonly("v_min", &VehicleSpec::v_min, "m/s")
      .def_readonly("v_max", &VehicleSpec::v_max, "m/s")
      .def_readonly("psi_dot_max", &VehicleSpec::psi_dot_max, "rad/s")
      .def_readonly("sensor_range", &VehicleSpec::sensor_range, "m")
      .def_property_readonly("target", [](const VehicleSpec& v) { return point_array(v.target); }, "(2,) array, m")
      .def_readonly("capture_radius", &VehicleSpec::capture_radius, "m; 0: 1% of the field diagonal")
      .def("__repr__", [](const VehicleSpec& v) { return "<cti.Vehicle " + v.id + ">"; });

  py::class_<Scenario, std::shared_ptr<Scenario>>(
      m, "Scenario", "A validated mission (read-only): cti.load_scenario or cti.scenario_from_dict.")
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("source_file", &Scenario::source_file)
      .def_property_readonly(
          "field", [](const Scenario& s) { return py::make_tuple(s.field.x_min, s.field.y_min, s.field.x_max, s.field.y_max); },
          "(x_min, y_min, x_max, y_max), m")
      .def_readonly("threats", &Scenario::threats)
      .def_readonly("vehicles", &Scenario::vehicles)
      .def_property_readonly("weights", [](const Scenario& s) { return read_only(weights_dict(s.weights)); })
      .def_property_readonly("planner", [](const Scenario& s) { return read_only(planner_dict(s.planner)); })
      .def_property_readonly("simulation", [](const Scenario& s) { return read_only(simulation_dict(s.simulation)); })
      .def_property_readonly("network", [](const Scenario& s) { return read_only(network_dict(s.network)); },
                             "the links the vehicles agree over (decoupled's protocols), YAML keys")
      .def_property_readonly("formulation_options",
                             [](const Scenario& s) { return read_only(formulation_options_dict(s.formulation_options)); })
      .def_property_readonly(
          "warnings",
          [](const Scenario& s) {
            std::vector<std::string> out;
            for (const InputWarning& w : s.warnings) out.push_back(w.text());
            return out;
          },
          "values that are valid but probably mistakes (degrees in a radian key, a pop-up no vehicle can "
          "detect), as `cti validate` prints them; each is also a Python UserWarning when read")
      .def("to_dict", &scenario_dict,
           "The scenario as a dict of the YAML schema (SI units, angles in radians); "
           "cti.scenario_from_dict(s.to_dict()) gives the same scenario.")
      .def("__repr__", [](const Scenario& s) {
        return "<cti.Scenario '" + s.name + "': " + std::to_string(s.vehicles.size()) + " vehicles, " +
               std::to_string(s.threats.size()) + " threats>";
      });

  m.def(
      "load_scenario",
      [](const std::string& path) {
        auto s = std::make_shared<Scenario>(load_scenario(path));
        add_cost_balance_warnings(*s);
        warn_in_python(*s, true);
        return s;
      },
      py::arg("path"), "Reads and validates a scenario file (YAML); its warnings are UserWarnings.");
  m.def(
      "_scenario_from_text",
      [](const std::string& text, const std::string& name) {
        try {
          auto s = std::make_shared<Scenario>(load_scenario_from_string(text, name));
          add_cost_balance_warnings(*s);
          warn_in_python(*s, false);
          return s;
        } catch (const InputError& e) {
          // The lines are those of text the package wrote, not the user's: only the key path
          // and the problem mean anything to them.
          throw InputError(e.file(), 0, e.key(), e.problem());
        }
      },
      py::arg("text"), py::arg("name"));
}

}  // namespace cti::python
