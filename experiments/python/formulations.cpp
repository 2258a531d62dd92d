// The registered formulations and their declared options, as `cti formulations` lists them.
#include <pybind11/stl.h>

#include <variant>

#include "experiments/python/bindings.hpp"
#include "formulations/builtin.hpp"

namespace cti::python {

py::object option_value_object(const OptionValue& v) {
  return std::visit([](const auto& x) { return py::object(py::cast(x)); }, v);
}

namespace {

bool has_range(const OptionDeclaration& o) { return o.type == OptionType::Int || o.type == OptionType::Double; }

// A range end as the option's type: int options have whole-number bounds.
py::object bound(const OptionDeclaration& o, double x) {
  if (!has_range(o)) return py::none();
  if (o.type == OptionType::Int) return py::int_(static_cast<long long>(x));
  return py::float_(x);
}

}  // namespace

void bind_formulations(py::module_& m) {
  using Entry = FormulationRegistry::Entry;
  py::class_<OptionDeclaration>(m, "Option", "A formulation's declared option.")
      .def_readonly("name", &OptionDeclaration::name)
      .def_property_readonly("type", [](const OptionDeclaration& o) { return to_string(o.type); },
                             "'bool', 'int', 'double' or 'choice'")
      .def_property_readonly("default", [](const OptionDeclaration& o) { return option_value_object(o.default_value); })
      .def_property_readonly("min", [](const OptionDeclaration& o) { return bound(o, o.min); },
                             "smallest allowed value (int and double options; None otherwise)")
      .def_property_readonly("max", [](const OptionDeclaration& o) { return bound(o, o.max); },
                             "largest allowed value (int and double options; None otherwise)")
      .def_readonly("choices", &OptionDeclaration::choices, "allowed values of a choice option")
      .def_property_readonly("range", &OptionDeclaration::range_text, "the allowed values as text")
      .def_readonly("description", &OptionDeclaration::doc)
      .def("__repr__", [](const OptionDeclaration& o) {
        return "<cti.Option " + o.name + ": " + to_string(o.type) + ", default " +
               option_value_text(o.default_value) + ">";
      });

  py::class_<PlanPropertyDeclaration>(m, "PlanProperty", "A property a formulation's plans may report.")
      .def_readonly("name", &PlanPropertyDeclaration::name)
      .def_property_readonly("type", [](const PlanPropertyDeclaration& p) { return to_string(p.type); },
                             "'count', 'real', 'flag' or 'text'")
      .def_readonly("unit", &PlanPropertyDeclaration::unit)
      .def_readonly("label", &PlanPropertyDeclaration::label, "what an axis calls it")
      .def_readonly("description", &PlanPropertyDeclaration::description)
      .def_readonly("per_vehicle", &PlanPropertyDeclaration::per_vehicle,
                    "True: in each VehiclePlan.properties, not Plan.properties")
      .def("__repr__", [](const PlanPropertyDeclaration& p) {
        return "<cti.PlanProperty " + p.name + ": " + to_string(p.type) + ">";
      });

  py::class_<Entry>(m, "Formulation", "A registered team planner.")
      .def_readonly("name", &Entry::name)
      .def_readonly("summary", &Entry::summary)
      .def_readonly("options", &Entry::options)
      .def_readonly("properties", &Entry::properties, "what its plans may report (Plan.properties)")
      .def("__repr__", [](const Entry& e) { return "<cti.Formulation " + e.name + ">"; });

  m.def(
      "formulations", [] { return builtin_formulations().entries(); },
      "Every registered formulation with its declared options (what `cti formulations` lists).");
}

}  // namespace cti::python
