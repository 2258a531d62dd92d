#include "experiments/runner/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "formulations/builtin.hpp"

namespace cti {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using Compute = std::function<double(const MetricInput&)>;

MetricInfo team(std::string name, std::string unit, std::string label, std::string description, Compute f,
               bool wall_time = false) {
  return {std::move(name), std::move(unit), std::move(label), std::move(description), MetricScope::Team, wall_time,
          std::move(f)};
}
MetricInfo vehicle(std::string name, std::string unit, std::string label, std::string description, Compute f) {
  return {std::move(name), std::move(unit), std::move(label), std::move(description), MetricScope::Vehicle, false,
          std::move(f)};
}

// ---- plan mode

const TeamPlan& plan(const MetricInput& in) { return *in.plan; }
const VehiclePlan& vplan(const MetricInput& in) { return in.plan->vehicles[in.vehicle]; }

double tot_spread(const TeamPlan& p) {
  if (p.vehicles.empty()) return kNaN;
  double lo = kInf, hi = -kInf;
  for (const VehiclePlan& v : p.vehicles) lo = std::min(lo, v.tot), hi = std::max(hi, v.tot);
  return hi - lo;
}

// One team metric per numeric team property the registered formulations declare, read from
// the plan by name (NaN for a plan whose formulation does not report it).
std::vector<MetricInfo> property_metrics() {
  std::vector<MetricInfo> out;
  for (const PlanPropertyDeclaration& p : builtin_formulations().plan_properties()) {
    if (p.per_vehicle || p.type == PlanPropertyType::Text) continue;
    out.push_back(team(p.name, p.unit, p.label, p.description, [name = p.name](const MetricInput& in) {
      return plan(in).properties.number(name).value_or(kNaN);
    }));
  }
  return out;
}

const std::vector<MetricInfo>& plan_team() {
  static const std::vector<MetricInfo> m = [] {
    std::vector<MetricInfo> all = {
      team("team_cost", "", "Team cost J", "sum of the vehicles' costs of the plan", [](const MetricInput& in) { return plan(in).team_cost; }),
      team("tot_s", "s", "Time over target θ*", "common time over target theta*", [](const MetricInput& in) { return plan(in).tot; }),
      team("tot_spread_s", "s", "TOT spread (latest − earliest arrival)", "spread of the vehicles' planned arrival times",
           [](const MetricInput& in) { return tot_spread(plan(in)); }),
      team("plan_ms", "ms", "Plan time", "plan time, total",
           [](const MetricInput& in) { return plan(in).timing.total_ms > 0.0 ? plan(in).timing.total_ms : in.plan_wall_ms; },
           true),
      team("graph_ms", "ms", "Road-graph time", "road graph", [](const MetricInput& in) { return plan(in).timing.graph_ms; }, true),
      team("paths_ms", "ms", "k-best paths time", "k-best candidate paths", [](const MetricInput& in) { return plan(in).timing.paths_ms; }, true),
      team("coordination_ms", "ms", "Coordination time", "coordination functions and team TOT, or the joint solve",
           [](const MetricInput& in) { return plan(in).timing.coordination_ms; }, true),
      team("trajectory_ms", "ms", "Trajectory time", "the chosen pieces flown at their speeds",
           [](const MetricInput& in) { return plan(in).timing.trajectory_ms; }, true),
      team("check_ms", "ms", "Plan-check time", "the plan checked on its trajectories",
           [](const MetricInput& in) { return plan(in).timing.check_ms; }, true),
      team("peak_mb", "MB", "Peak memory added by the plan", "peak resident memory the case added to the process (graph, candidates, trajectories and "
           "plan); measured only when cases run one at a time (--jobs 1 or max_jobs: 1)",
           [](const MetricInput& in) { return in.peak_mb; }, true),
      team("communication_bytes", "bytes", "Data communicated", "what the vehicles exchange",
           [](const MetricInput& in) { return static_cast<double>(plan(in).communication_bytes); }),
      team("solver_calls", "", "Solver calls", "numerical solver calls",
           [](const MetricInput& in) { return static_cast<double>(plan(in).solver_calls); }),
      team("search_ms", "ms", "Team-level step time", "the team-level step alone: the team TOT from the coordination functions, the search over "
           "combinations of pieces, or the joint NLP",
           [](const MetricInput& in) { return plan(in).timing.search_ms; }, true),
      team("extended_vehicles", "", "Vehicles with loiter loops", "vehicles whose path is lengthened by loiter loops",
           [](const MetricInput& in) {
             return static_cast<double>(std::count_if(plan(in).vehicles.begin(), plan(in).vehicles.end(),
                                                      [](const VehiclePlan& v) { return v.extended; }));
           }),
      team("team_exposure", "", "Spatial exposure of the planned paths ∫Σ s/d⁴ ds", "spatial exposure of the planned paths, summed over the vehicles",
           [](const MetricInput& in) {
             double e = 0.0;
             for (const VehiclePlan& v : plan(in).vehicles) e += v.exposure;
             return e;
           }),
      team("length_matched_vehicles", "", "Vehicles with length-matched paths", "vehicles whose flown path (loops aside) is exactly as long as its waypoint path plus the start turn",
           [](const MetricInput& in) {
             return static_cast<double>(std::count_if(plan(in).vehicles.begin(), plan(in).vehicles.end(),
                                                      [](const VehiclePlan& v) { return v.trajectory_report.length_matched; }));
           }),
      team("vehicles", "", "Vehicles", "vehicles in the scenario",
           [](const MetricInput& in) { return static_cast<double>(in.scenario->vehicles.size()); }),
      team("threats", "", "Known threats", "known threats in the scenario",
           [](const MetricInput& in) { return static_cast<double>(in.scenario->known_threats().size()); }),
    };
    for (MetricInfo& p : property_metrics()) {
      if (std::any_of(all.begin(), all.end(), [&](const MetricInfo& g) { return g.name == p.name; }))
        throw std::logic_error("plan property '" + p.name + "' has the name of a metric every plan has");
      all.push_back(std::move(p));
    }
    return all;
  }();
  return m;
}

const std::vector<MetricInfo>& plan_vehicle() {
  static const std::vector<MetricInfo> m = {
      vehicle("tot_s", "s", "Planned arrival", "planned arrival time", [](const MetricInput& in) { return vplan(in).tot; }),
      vehicle("speed", "m/s", "Planned speed", "planned speed", [](const MetricInput& in) { return vplan(in).speed; }),
      vehicle("length", "m", "Planned length", "flown length of the plan", [](const MetricInput& in) { return vplan(in).length; }),
      vehicle("exposure", "", "Spatial exposure of the planned path", "spatial exposure of the path", [](const MetricInput& in) { return vplan(in).exposure; }),
      vehicle("cost", "", "Cost", "cost of the plan", [](const MetricInput& in) { return vplan(in).cost; }),
      vehicle("candidate", "", "Chosen candidate path (index)", "index of the chosen candidate path",
              [](const MetricInput& in) { return static_cast<double>(vplan(in).candidate); }),
      vehicle("extended", "", "Path lengthened by loiter loops (1 = yes)", "1 if loiter loops lengthen the path",
              [](const MetricInput& in) { return vplan(in).extended ? 1.0 : 0.0; }),
  };
  return m;
}

// ---- simulate mode

const SimulationResult& sim(const MetricInput& in) { return *in.simulation; }
const VehicleMetrics& vsim(const MetricInput& in) { return in.simulation->vehicles[in.vehicle]; }

bool all_arrived(const SimulationResult& r) {
  return !r.vehicles.empty() &&
         std::all_of(r.vehicles.begin(), r.vehicles.end(), [](const VehicleMetrics& v) { return v.arrival_time.has_value(); });
}

// The largest of f over the vehicles that arrived, when every vehicle arrived (else NaN).
template <class F>
double max_over_arrivals(const SimulationResult& r, F f) {
  if (!all_arrived(r)) return kNaN;
  double m = 0.0;
  for (const VehicleMetrics& v : r.vehicles) m = std::max(m, f(v));
  return m;
}

template <class F>
double sum_over_vehicles(const SimulationResult& r, F f) {
  double s = 0.0;
  for (const VehicleMetrics& v : r.vehicles) s += f(v);
  return s;
}

const std::vector<MetricInfo>& simulate_team() {
  static const std::vector<MetricInfo> m = {
      team("tot_spread_s", "s", "TOT spread (latest − earliest arrival)", "max - min arrival time; empty unless every vehicle arrived",
           [](const MetricInput& in) { return all_arrived(sim(in)) ? sim(in).tot_spread : kNaN; }),
      team("tot_error_max_s", "s", "Largest |arrival − planned TOT|", "largest |arrival - planned TOT|",
           [](const MetricInput& in) { return max_over_arrivals(sim(in), [](const VehicleMetrics& v) { return v.tot_error; }); }),
      team("arrival_max_s", "s", "Last arrival", "last arrival",
           [](const MetricInput& in) {
             return max_over_arrivals(sim(in), [](const VehicleMetrics& v) { return *v.arrival_time; });
           }),
      team("planned_tot_s", "s", "Initial planned TOT", "TOT of the initial plan", [](const MetricInput& in) { return sim(in).planned_tot; }),
      team("final_planned_tot_s", "s", "Final planned TOT", "TOT of the last plan applied",
           [](const MetricInput& in) { return sim(in).final_planned_tot; }),
      team("all_arrived", "", "Missions with every vehicle arrived (fraction)", "1 if every vehicle reached its target",
           [](const MetricInput& in) { return sim(in).all_arrived() ? 1.0 : 0.0; }),
      team("hits", "", "Threat hits per mission", "entries into a lethal radius, whole team",
           [](const MetricInput& in) { return static_cast<double>(sim(in).total_hits); }),
      team("vehicles_hit", "", "Vehicles hit per mission", "vehicles with at least one hit",
           [](const MetricInput& in) {
             return sum_over_vehicles(sim(in), [](const VehicleMetrics& v) { return v.hits > 0 ? 1.0 : 0.0; });
           }),
      team("exposure", "", "Time exposure ∫Σ s/d⁴ dt", "time exposure of the flown paths, whole team",
           [](const MetricInput& in) { return sum_over_vehicles(sim(in), [](const VehicleMetrics& v) { return v.exposure; }); }),
      team("min_threat_distance", "m", "Closest approach to a threat centre", "closest approach to any threat centre",
           [](const MetricInput& in) {
             double d = kInf;
             for (const VehicleMetrics& v : sim(in).vehicles) d = std::min(d, v.min_threat_distance);
             return std::isfinite(d) ? d : kNaN;
           }),
      team("flown_length", "m", "Flown length", "flown length, whole team",
           [](const MetricInput& in) {
             return sum_over_vehicles(sim(in), [](const VehicleMetrics& v) { return v.flown_length; });
           }),
      team("replans", "", "Replans per mission", "replans triggered by pop-up detections",
           [](const MetricInput& in) { return static_cast<double>(sim(in).replans.size()); }),
      team("replan_failures", "", "Failed replans per mission", "replans that produced no plan",
           [](const MetricInput& in) { return static_cast<double>(sim(in).replan_failures); }),
      team("planner_ms_initial", "ms", "Initial plan time", "initial plan wall time", [](const MetricInput& in) { return sim(in).initial_planner_ms; },
           true),
      team("planner_ms_mean", "ms", "Replan time, mean", "replan wall time, mean", [](const MetricInput& in) { return sim(in).planner_ms_mean; }, true),
      team("planner_ms_max", "ms", "Replan time, max", "replan wall time, max", [](const MetricInput& in) { return sim(in).planner_ms_max; }, true),
      team("latency_s_mean", "s", "Planning latency, mean", "latency of the replans, mean",
           [](const MetricInput& in) {
             const auto& ev = sim(in).replans;
             double sum = 0.0;
             for (const ReplanEvent& e : ev) sum += e.latency_s;
             return ev.empty() ? 0.0 : sum / ev.size();
           }),
      team("latency_s_max", "s", "Planning latency, max", "latency of the replans, max",
           [](const MetricInput& in) {
             double m = 0.0;
             for (const ReplanEvent& e : sim(in).replans) m = std::max(m, e.latency_s);
             return m;
           }),
      team("communication_bytes", "bytes", "Data communicated", "exchanged over every plan computed",
           [](const MetricInput& in) { return static_cast<double>(sim(in).communication_bytes); }),
      team("kept_previous_plans", "", "Vehicles that flew on their previous plan (per replan)", "vehicles that had not agreed on a replan by the protocol's round limit and flew on their previous plan, "
           "summed over the replans",
           [](const MetricInput& in) { return static_cast<double>(sim(in).kept_previous_plans); }),
      team("agreement_s_max", "s", "Network time to agree on a replan, max", "network time the vehicles took to agree on a replan, max over the replans",
           [](const MetricInput& in) {
             double m = 0.0;
             for (const ReplanEvent& e : sim(in).replans) m = std::max(m, e.agreement_s);
             return m;
           }),
      team("team_cost", "", "Team cost J of the initial plan", "cost of the initial plan",
           [](const MetricInput& in) { return sim(in).plans.empty() ? kNaN : sim(in).plans.front().plan.team_cost; }),
  };
  return m;
}

const std::vector<MetricInfo>& simulate_vehicle() {
  static const std::vector<MetricInfo> m = {
      vehicle("arrival_time_s", "s", "Arrival time", "time over target; empty if it never arrived",
              [](const MetricInput& in) { return vsim(in).arrival_time ? *vsim(in).arrival_time : kNaN; }),
      vehicle("planned_tot_s", "s", "Planned TOT", "TOT of the last plan it received", [](const MetricInput& in) { return vsim(in).planned_tot; }),
      vehicle("tot_error_s", "s", "|Arrival − planned TOT|", "|arrival - planned TOT|",
              [](const MetricInput& in) { return vsim(in).arrival_time ? vsim(in).tot_error : kNaN; }),
      vehicle("miss_distance", "m", "Miss distance", "closest approach to the target", [](const MetricInput& in) { return vsim(in).miss_distance; }),
      vehicle("exposure", "", "Time exposure ∫Σ s/d⁴ dt", "time exposure of the flown path", [](const MetricInput& in) { return vsim(in).exposure; }),
      vehicle("min_threat_distance", "m", "Closest approach to a threat centre", "closest approach to any threat centre",
              [](const MetricInput& in) { return vsim(in).min_threat_distance; }),
      vehicle("hits", "", "Threat hits", "entries into a lethal radius", [](const MetricInput& in) { return static_cast<double>(vsim(in).hits); }),
      vehicle("flown_length", "m", "Flown length", "flown length", [](const MetricInput& in) { return vsim(in).flown_length; }),
  };
  return m;
}

std::map<std::string, double> values(const std::vector<MetricInfo>& ms, const MetricInput& in) {
  std::map<std::string, double> out;
  for (const MetricInfo& m : ms) out[m.name] = m.compute(in);
  return out;
}

}  // namespace

std::string MetricInfo::gloss() const { return unit.empty() ? description : description + " (" + unit + ")"; }

const std::vector<MetricInfo>& metrics(ExperimentMode mode, MetricScope scope) {
  if (mode == ExperimentMode::Plan) return scope == MetricScope::Team ? plan_team() : plan_vehicle();
  return scope == MetricScope::Team ? simulate_team() : simulate_vehicle();
}

const std::vector<MetricInfo>& case_metrics(ExperimentMode mode) { return metrics(mode, MetricScope::Team); }
const std::vector<MetricInfo>& vehicle_metrics(ExperimentMode mode) { return metrics(mode, MetricScope::Vehicle); }

const MetricInfo* find_metric(ExperimentMode mode, const std::string& name) {
  for (const MetricInfo& m : case_metrics(mode))
    if (m.name == name) return &m;
  return nullptr;
}

void record_plan_metrics(const Scenario& s, const TeamPlan& p, double wall_ms, double peak_mb,
                         CaseRecord& r) {
  MetricInput in;
  in.scenario = &s;
  in.plan = &p;
  in.plan_wall_ms = wall_ms;
  in.peak_mb = peak_mb;
  r.metrics = values(plan_team(), in);
  r.vehicles.clear();
  for (in.vehicle = 0; in.vehicle < p.vehicles.size(); ++in.vehicle)
    r.vehicles.emplace_back(p.vehicles[in.vehicle].id, values(plan_vehicle(), in));
}

void record_simulation_metrics(const SimulationResult& res, CaseRecord& r) {
  MetricInput in;
  in.simulation = &res;
  r.metrics = values(simulate_team(), in);
  r.vehicles.clear();
  for (in.vehicle = 0; in.vehicle < res.vehicles.size(); ++in.vehicle)
    r.vehicles.emplace_back(res.vehicles[in.vehicle].id, values(simulate_vehicle(), in));
}

}  // namespace cti
