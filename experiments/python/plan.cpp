// Planning from Python: cti.plan, and the plan it returns with its vehicles, their sampled
// trajectories and the coordination functions as callables on NumPy arrays.
#include <pybind11/stl.h>

#include <cstdint>
#include <variant>

#include "core/coordination/team_tot.hpp"
#include "experiments/commands/commands.hpp"
#include "experiments/python/bindings.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/plan_json.hpp"
#include "formulations/builtin.hpp"

namespace cti::python {

namespace {

struct VehiclePlanView {
  PlanHandle owner;
  size_t index = 0;  // into TeamPlan::vehicles
  const VehiclePlan& get() const { return owner.plan->vehicles[index]; }
};

struct CoordinationView {
  PlanHandle owner;
  size_t index = 0;  // into TeamPlan::coordination
  const CoordinationFunction& get() const { return owner.plan->coordination[index]; }
};

// One row of a coordination function's pieces array.
struct PieceRow {
  double tot_min, tot_max, a, b, c;
  std::int32_t candidate, loops;
  double length, exposure;
};

// The columns of a sampled trajectory (TRAJECTORY_COLUMNS in the package).
constexpr int kTrajectoryColumns = 6;  // t [s], x [m], y [m], heading [rad], turn_rate [rad/s], s [m]

py::array_t<double> trajectory_array(const std::vector<TrajectoryState>& states) {
  py::array_t<double> a({static_cast<py::ssize_t>(states.size()), py::ssize_t{kTrajectoryColumns}});
  auto w = a.mutable_unchecked<2>();
  for (size_t i = 0; i < states.size(); ++i) {
    const TrajectoryState& st = states[i];
    w(i, 0) = st.t, w(i, 1) = st.position.x(), w(i, 2) = st.position.y();
    w(i, 3) = st.heading, w(i, 4) = st.turn_rate, w(i, 5) = st.s;
  }
  return a;
}

// f applied to every element of `x` (a number or an array-like of numbers): a float for a
// number, a float64 array of x's shape otherwise.
template <class Result, class F>
py::object elementwise(const py::object& x, F f) {
  const auto in = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!in) throw py::type_error("expected a number or an array of numbers");
  if (in.ndim() == 0) return py::cast(f(*in.data()));
  py::array_t<Result> out(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
  const double* src = in.data();
  Result* dst = out.mutable_data();
  for (py::ssize_t i = 0; i < in.size(); ++i) dst[i] = f(src[i]);
  return std::move(out);
}

py::array_t<double> intervals_array(const std::vector<Interval>& intervals) {
  py::array_t<double> a({static_cast<py::ssize_t>(intervals.size()), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (size_t i = 0; i < intervals.size(); ++i) w(i, 0) = intervals[i].lo, w(i, 1) = intervals[i].hi;
  return a;
}

py::array pieces_array(const CoordinationFunction& f) {
  py::array_t<PieceRow> a(static_cast<py::ssize_t>(f.pieces().size()));
  auto w = a.mutable_unchecked<1>();
  for (size_t i = 0; i < f.pieces().size(); ++i) {
    const CoordinationPiece& p = f.pieces()[i];
    w(i) = PieceRow{p.tot_min, p.tot_max, p.a, p.b, p.c, p.candidate, p.loops, p.length, p.exposure};
  }
  return std::move(a);
}

py::list segments_list(const Trajectory& t) {
  py::list out;
  for (const PathSegment& seg : t.segments()) {
    py::dict d;
    if (const auto* l = std::get_if<LineSegment>(&seg)) {
      d["type"] = "line";
      d["from"] = point_array(l->p0);
      d["to"] = point_array(l->p1);
    } else if (const auto* arc = std::get_if<ArcSegment>(&seg)) {
      d["type"] = "arc";
      d["centre"] = point_array(arc->centre);
      d["radius"] = arc->radius;
      d["start_angle"] = arc->start_angle;
      d["sweep"] = arc->sweep;
    }
    d["length"] = segment_length(seg);
    out.append(d);
  }
  return out;
}

py::array_t<double> graph_edges_array(const TeamPlan& p) {
  const std::vector<RoadGraphEdge> edges = p.graph ? p.graph->edges() : std::vector<RoadGraphEdge>{};
  py::array_t<double> a({static_cast<py::ssize_t>(edges.size()), py::ssize_t{2}, py::ssize_t{2}});
  auto w = a.mutable_unchecked<3>();
  for (size_t i = 0; i < edges.size(); ++i) {
    const Vec2& u = p.graph->vertex(edges[i].u).position;
    const Vec2& v = p.graph->vertex(edges[i].v).position;
    w(i, 0, 0) = u.x(), w(i, 0, 1) = u.y(), w(i, 1, 0) = v.x(), w(i, 1, 1) = v.y();
  }
  return a;
}

py::list candidates_list(const std::vector<CandidatePath>& paths) {
  py::list out;
  for (const CandidatePath& c : paths) out.append(points_array(c.waypoints));
  return out;
}

// A plan's coordination functions and candidates are per planned vehicle: f.vehicle() and
// the candidates' index are positions in TeamPlan::vehicles (a replan plans the vehicles still
// flying, and VehiclePlan::vehicle says which of the scenario's they are).
const CoordinationFunction* coordination_of(const VehiclePlanView& v) {
  for (const CoordinationFunction& f : v.owner.plan->coordination)
    if (f.vehicle() == static_cast<int>(v.index)) return &f;
  return nullptr;
}

const VehiclePlan* planned_vehicle(const CoordinationView& c) {
  const int k = c.get().vehicle();
  const std::vector<VehiclePlan>& vs = c.owner.plan->vehicles;
  return k >= 0 && static_cast<size_t>(k) < vs.size() ? &vs[k] : nullptr;
}

py::dict timing_dict(const PlanTiming& t) {
  py::dict d;
  d["graph"] = t.graph_ms;
  d["paths"] = t.paths_ms;
  d["coordination"] = t.coordination_ms;
  d["trajectory"] = t.trajectory_ms;
  d["check"] = t.check_ms;
  d["search"] = t.search_ms;
  d["total"] = t.total_ms;
  return d;
}

// A plan's (or a vehicle plan's) properties as a dict, name -> int, float, bool or str.
py::dict properties_dict(const PlanProperties& p) {
  py::dict d;
  for (const auto& [name, v] : p.items()) std::visit([&, n = name.c_str()](const auto& x) { d[n] = x; }, v);
  return d;
}

PlanHandle run_plan(const std::shared_ptr<Scenario>& scenario, const std::string& formulation,
                    const std::vector<std::string>& settings) {
  PlanHandle h;
  h.scenario = scenario;
  const InterruptScope ctrl_c;  // outlives nogil: it needs the GIL
  py::gil_scoped_release nogil;
  // As `cti plan --formulation NAME --set ...` does it; errors name the keyword arguments.
  const std::unique_ptr<Formulation> f = builtin_formulations().create(
      formulation, formulation_settings(*scenario, settings, "settings"), "formulation");
  h.plan = std::make_shared<const TeamPlan>(f->plan(*scenario, PlanningState::initial(*scenario)));
  return h;
}

}  // namespace

py::object plan_object(PlanHandle handle) { return py::cast(std::move(handle)); }

void bind_plan(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(PieceRow, tot_min, tot_max, a, b, c, candidate, loops, length, exposure);
  m.attr("TRAJECTORY_COLUMNS") = py::make_tuple("t", "x", "y", "heading", "turn_rate", "s");

  py::class_<CoordinationView>(m, "CoordinationFunction",
                               "A vehicle's coordination function phi_i: its cost against the team's TOT.")
      .def(
          "__call__",
          [](const CoordinationView& c, const py::object& theta) {
            const CoordinationFunction& f = c.get();
            return elementwise<double>(theta, [&](double t) { return f(t); });
          },
          py::arg("theta"),
          "phi_i(theta) for a TOT theta [s] or an array of them: the cheapest feasible piece's cost, "
          "inf where no piece can make that time.")
      .def(
          "active_piece",
          [](const CoordinationView& c, const py::object& theta) {
            const CoordinationFunction& f = c.get();
            return elementwise<std::int64_t>(theta, [&](double t) { return std::int64_t{f.active_piece(t)}; });
          },
          py::arg("theta"), "Index into pieces of the cheapest feasible piece at theta, -1 where none is.")
      .def_property_readonly(
          "vehicle",
          [](const CoordinationView& c) {
            const VehiclePlan* v = planned_vehicle(c);
            return v ? v->vehicle : -1;
          },
          "index into scenario.vehicles")
      .def_property_readonly("vehicle_id",
                             [](const CoordinationView& c) {
                               const VehiclePlan* v = planned_vehicle(c);
                               return v ? v->id : std::string();
                             })
      .def_property_readonly("t0", [](const CoordinationView& c) { return c.get().t0(); }, "planning time, s")
      .def_property_readonly(
          "pieces", [](const CoordinationView& c) { return pieces_array(c.get()); },
          "structured array, one row per piece: tot_min, tot_max [s] (absolute), a, b, c (cost "
          "a + b tau + c / tau^2, tau = theta - t0), candidate, loops, length [m], exposure")
      .def(
          "feasible_set", [](const CoordinationView& c) { return intervals_array(c.get().feasible_set()); },
          "(k, 2) array of the merged TOT intervals [s] where phi_i is finite (hi may be inf)")
      .def("__repr__", [](const CoordinationView& c) {
        const VehiclePlan* v = planned_vehicle(c);
        return "<cti.CoordinationFunction of vehicle " + (v ? v->id : std::string("?")) + ", " +
               std::to_string(c.get().pieces().size()) + " pieces>";
      });

  py::class_<VehiclePlanView>(m, "VehiclePlan", "One vehicle's part of a plan. SI units.")
      .def_property_readonly("id", [](const VehiclePlanView& v) { return v.get().id; })
      .def_property_readonly("index", [](const VehiclePlanView& v) { return v.get().vehicle; },
                             "index into scenario.vehicles")
      .def_property_readonly("candidate", [](const VehiclePlanView& v) { return v.get().candidate; },
                             "index of the chosen candidate path (-1: not from the candidate list)")
      .def_property_readonly("extended", [](const VehiclePlanView& v) { return v.get().extended; })
      .def_property_readonly("loops", [](const VehiclePlanView& v) { return v.get().loops; }, "loiter loops flown")
      .def_property_readonly("detour_m", [](const VehiclePlanView& v) { return v.get().detour; }, "metres a detour adds to the path (0: none)")
      .def_property_readonly("speed", [](const VehiclePlanView& v) { return v.get().speed; }, "m/s, constant")
      .def_property_readonly("start_time", [](const VehiclePlanView& v) { return v.get().trajectory.start_time(); }, "s")
      .def_property_readonly("arrival_time", [](const VehiclePlanView& v) { return v.get().tot; },
                             "s, absolute (the plan's tot for a coordinated plan)")
      .def_property_readonly("cost", [](const VehiclePlanView& v) { return v.get().cost; }, "J(P, v) as flown")
      .def_property_readonly("length", [](const VehiclePlanView& v) { return v.get().length; }, "flown length, m")
      .def_property_readonly("exposure", [](const VehiclePlanView& v) { return v.get().exposure; },
                             "spatial exposure of the flown path")
      .def_property_readonly("clearance", [](const VehiclePlanView& v) { return v.get().clearance; },
                             "m: least distance to a known threat minus its lethal radius")
      .def_property_readonly("nearest_threat", [](const VehiclePlanView& v) { return v.get().nearest_threat; })
      .def_property_readonly("lethal_crossing", [](const VehiclePlanView& v) { return v.get().lethal_crossing; })
      .def_property_readonly("adopted", [](const VehiclePlanView& v) { return v.get().adopted; },
                             "False: the vehicle did not agree on the team's TOT in time and, on a replan, keeps its previous plan")
      .def_property_readonly("properties", [](const VehiclePlanView& v) { return properties_dict(v.get().properties); },
                             "what the formulation reports about this vehicle's plan, e.g. adopted_tot_s, adopted_s, adopted_round")
      .def_property_readonly("waypoints", [](const VehiclePlanView& v) { return points_array(v.get().waypoints); },
                             "(n, 2) array of the flown path's waypoints, m")
      .def_property_readonly("segments", [](const VehiclePlanView& v) { return segments_list(v.get().trajectory); },
                             "the trajectory's lines and arcs, as in `cti plan --json`")
      .def(
          "sample",
          [](const VehiclePlanView& v, std::optional<double> rate_hz) {
            const double rate = rate_hz.value_or(v.owner.scenario->simulation.control_rate_hz);
            return trajectory_array(v.get().trajectory.sample(rate));
          },
          py::arg("rate_hz") = py::none(),
          "The trajectory sampled from start_time to arrival_time at rate_hz (default: the scenario's "
          "simulation.control_rate_hz), the arrival included: float64 array of shape (n, 6), columns "
          "TRAJECTORY_COLUMNS = t [s], x [m], y [m], heading [rad], turn_rate [rad/s], s [m flown].")
      .def(
          "at",
          [](const VehiclePlanView& v, const py::array_t<double, py::array::c_style | py::array::forcecast>& times) {
            std::vector<TrajectoryState> states;
            states.reserve(static_cast<size_t>(times.size()));
            for (py::ssize_t i = 0; i < times.size(); ++i) states.push_back(v.get().trajectory.at(times.data()[i]));
            return trajectory_array(states);
          },
          py::arg("times"), "The desired state at each time [s]: shape (n, 6), columns as sample().")
      .def_property_readonly(
          "coordination",
          [](const VehiclePlanView& v) -> py::object {
            const CoordinationFunction* f = coordination_of(v);
            if (!f) return py::none();
            return py::cast(CoordinationView{v.owner, static_cast<size_t>(f - v.owner.plan->coordination.data())});
          },
          "its coordination function (None for a formulation without, e.g. independent)")
      .def_property_readonly(
          "pieces",
          [](const VehiclePlanView& v) -> py::object {
            const CoordinationFunction* f = coordination_of(v);
            if (!f) return py::none();
            return pieces_array(*f);
          },
          "its coordination function's pieces (see CoordinationFunction.pieces), None without one")
      .def_property_readonly(
          "piece",
          [](const VehiclePlanView& v) -> int {
            const CoordinationFunction* f = coordination_of(v);
            return f ? f->active_piece(v.owner.plan->tot) : -1;
          },
          "index into pieces of the piece flown: the cheapest at the plan's TOT (-1 without)")
      .def_property_readonly(
          "candidates",
          [](const VehiclePlanView& v) -> py::list {
            const auto& candidates = v.owner.plan->candidates;
            return v.index < candidates.size() ? candidates_list(candidates[v.index]) : py::list();
          },
          "its k best road-graph paths, best first: a list of (n, 2) waypoint arrays, m")
      .def("__repr__", [](const VehiclePlanView& v) {
        return "<cti.VehiclePlan " + v.get().id + ": " + std::to_string(v.get().speed) + " m/s, arrives at " +
               std::to_string(v.get().tot) + " s>";
      });

  py::class_<PlanHandle>(m, "Plan", "A team plan (what `cti plan` computes). SI units.")
      .def_property_readonly("formulation", [](const PlanHandle& p) { return p.plan->formulation; })
      .def_property_readonly("tot", [](const PlanHandle& p) { return p.plan->tot; },
                             "s: the common time-over-target (independent: the latest arrival)")
      .def_property_readonly("team_cost", [](const PlanHandle& p) { return p.plan->team_cost; },
                             "the sum of the vehicles' costs as flown")
      .def_property_readonly("feasible_tot", [](const PlanHandle& p) { return intervals_array(p.plan->feasible_tot); },
                             "(k, 2) array: the team-feasible TOT intervals [s] (hi may be inf)")
      .def_property_readonly("vehicles",
                             [](const PlanHandle& p) {
                               py::list out;
                               for (size_t i = 0; i < p.plan->vehicles.size(); ++i) out.append(VehiclePlanView{p, i});
                               return out;
                             })
      .def_property_readonly("coordination",
                             [](const PlanHandle& p) {
                               py::list out;
                               for (size_t i = 0; i < p.plan->coordination.size(); ++i)
                                 out.append(CoordinationView{p, i});
                               return out;
                             },
                             "one CoordinationFunction per vehicle, in vehicles' order (empty for a formulation "
                             "without, e.g. independent)")
      .def(
          "team_cost_at",
          [](const PlanHandle& p, const py::object& theta) {
            const std::vector<CoordinationFunction>& fs = p.plan->coordination;
            return elementwise<double>(theta, [&](double t) { return team_cost(fs, t); });
          },
          py::arg("theta"), "sum_i phi_i(theta) [inf outside the team-feasible set], on a number or an array")
      .def_property_readonly("timing", [](const PlanHandle& p) { return timing_dict(p.plan->timing); },
                             "stage wall times, ms (search: NaN when the formulation has no such step)")
      .def_property_readonly("communication_bytes", [](const PlanHandle& p) { return p.plan->communication_bytes; })
      .def_property_readonly("solver_calls", [](const PlanHandle& p) { return p.plan->solver_calls; })
      .def_property_readonly(
          "properties", [](const PlanHandle& p) { return properties_dict(p.plan->properties); },
          "what the formulation reports about how it planned, name -> value (cti.formulations() lists each "
          "formulation's; e.g. decoupled with protocol leader, flooding or consensus: agreement_rounds, "
          "agreement_s, disagreement_s, common_tot, network_*, unagreed_vehicles; centralized-enum: "
          "combinations, combinations_evaluated, search_nodes); empty for none")
      .def_property_readonly("agreement_s", [](const PlanHandle& p) { return p.plan->agreement_s; },
                             "network time until every vehicle that adopts the plan holds it, s (0: planned in one place)")
      .def_property_readonly("notes", [](const PlanHandle& p) { return p.plan->notes; })
      .def_property_readonly("lethal_crossing", [](const PlanHandle& p) { return p.plan->lethal_crossing; })
      .def_property_readonly("graph_edges", [](const PlanHandle& p) { return graph_edges_array(*p.plan); },
                             "(m, 2, 2) array: the road graph's edges as [[x0, y0], [x1, y1]], m")
      .def_property_readonly("scenario", [](const PlanHandle& p) { return std::const_pointer_cast<Scenario>(p.scenario); },
                             "the scenario planned")
      .def(
          "to_json", [](const PlanHandle& p) { return json_document_text(plan_document(*p.plan, *p.scenario)); },
          "The plan as `cti plan --json` writes it (text).")
      .def("__repr__", [](const PlanHandle& p) {
        return "<cti.Plan " + p.plan->formulation + ": tot " + std::to_string(p.plan->tot) + " s, " +
               std::to_string(p.plan->vehicles.size()) + " vehicles>";
      });

  m.def("_plan", &run_plan, py::arg("scenario"), py::arg("formulation"), py::arg("settings"));
}

}  // namespace cti::python
