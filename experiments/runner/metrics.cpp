#include "experiments/runner/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cti {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using Compute = std::function<double(const MetricInput&)>;

MetricInfo team(std::string name, std::string unit, std::string description, Compute f, bool wall_time = false) {
  return {std::move(name), std::move(unit), std::move(description), MetricScope::Team, wall_time, std::move(f)};
}
MetricInfo vehicle(std::string name, std::string unit, std::string description, Compute f) {
  return {std::move(name), std::move(unit), std::move(description), MetricScope::Vehicle, false, std::move(f)};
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

// A count of the plan's combination search; NaN for a formulation that does none.
template <class T>
double search_count(const MetricInput& in, T CombinationSearchCounts::*field) {
  const auto& c = plan(in).combination_search;
  return c ? static_cast<double>((*c).*field) : kNaN;
}

// A figure of the plan's agreement over the network; empty for plans made without one.
template <class F>
double agreement_value(const MetricInput& in, F f) {
  const auto& a = plan(in).agreement;
  return a ? static_cast<double>(f(*a)) : kNaN;
}

const std::vector<MetricInfo>& plan_team() {
  static const std::vector<MetricInfo> m = {
      team("team_cost", "", "sum of the vehicles' costs of the plan", [](const MetricInput& in) { return plan(in).team_cost; }),
      team("tot_s", "s", "common time over target theta*", [](const MetricInput& in) { return plan(in).tot; }),
      team("tot_spread_s", "s", "spread of the vehicles' planned arrival times",
           [](const MetricInput& in) { return tot_spread(plan(in)); }),
      team("plan_ms", "ms", "plan time, total",
           [](const MetricInput& in) { return plan(in).timing.total_ms > 0.0 ? plan(in).timing.total_ms : in.plan_wall_ms; },
           true),
      team("graph_ms", "ms", "road graph", [](const MetricInput& in) { return plan(in).timing.graph_ms; }, true),
      team("paths_ms", "ms", "k-best candidate paths", [](const MetricInput& in) { return plan(in).timing.paths_ms; }, true),
      team("coordination_ms", "ms", "coordination functions and team TOT, or the joint solve",
           [](const MetricInput& in) { return plan(in).timing.coordination_ms; }, true),
      team("trajectory_ms", "ms", "the chosen pieces flown at their speeds",
           [](const MetricInput& in) { return plan(in).timing.trajectory_ms; }, true),
      team("check_ms", "ms", "the plan checked on its trajectories",
           [](const MetricInput& in) { return plan(in).timing.check_ms; }, true),
      team("peak_mb", "MB",
           "peak resident memory the case added to the process (graph, candidates, trajectories and "
           "plan); measured only when cases run one at a time (--jobs 1 or max_jobs: 1)",
           [](const MetricInput& in) { return in.peak_mb; }, true),
      team("communication_bytes", "bytes", "what the vehicles exchange",
           [](const MetricInput& in) { return static_cast<double>(plan(in).communication_bytes); }),
      team("solver_calls", "", "numerical solver calls",
           [](const MetricInput& in) { return static_cast<double>(plan(in).solver_calls); }),
      team("search_ms", "ms",
           "the team-level step alone: the team TOT from the coordination functions, the search over "
           "combinations of pieces, or the joint NLP",
           [](const MetricInput& in) { return plan(in).timing.search_ms; }, true),
      team("combinations", "",
           "combinations of one piece per vehicle a joint search spans (the product of the piece counts, k^N for k "
           "each); for a case not run, the number it would have needed",
           [](const MetricInput& in) { return search_count(in, &CombinationSearchCounts::combinations); }),
      team("combinations_evaluated", "", "combinations whose joint problem the search solved (one Ipopt solve each)",
           [](const MetricInput& in) { return search_count(in, &CombinationSearchCounts::evaluated); }),
      team("search_nodes", "", "search-tree nodes the joint search entered (one vehicle's piece chosen), leaves included",
           [](const MetricInput& in) { return search_count(in, &CombinationSearchCounts::nodes); }),
      team("agreement_rounds", "", "network rounds until the last vehicle adopted its TOT (agreement protocols)",
           [](const MetricInput& in) { return agreement_value(in, [](const AgreementReport& a) { return a.rounds; }); }),
      team("agreement_s", "s", "network time until the last vehicle adopted its TOT, under the delay and bandwidth",
           [](const MetricInput& in) { return agreement_value(in, [](const AgreementReport& a) { return a.agreement_s; }); }),
      team("disagreement_s", "s", "max - min of the TOTs the vehicles adopted",
           [](const MetricInput& in) { return agreement_value(in, [](const AgreementReport& a) { return a.disagreement_s; }); }),
      team("network_messages", "", "transmissions of the agreement protocol",
           [](const MetricInput& in) { return agreement_value(in, [](const AgreementReport& a) { return a.messages; }); }),
      team("network_loss_share", "", "share of the protocol's receptions that were lost",
           [](const MetricInput& in) {
             return agreement_value(in, [](const AgreementReport& a) {
               const double all = static_cast<double>(a.losses + a.receptions);
               return all > 0.0 ? static_cast<double>(a.losses) / all : 0.0;
             });
           }),
      team("unagreed_vehicles", "", "vehicles that reached the round limit without agreeing and planned with what they knew",
           [](const MetricInput& in) { return agreement_value(in, [](const AgreementReport& a) { return a.unagreed; }); }),
      team("network_components", "", "connected groups of the communication graph (1: every vehicle can reach every other)",
           [](const MetricInput& in) { return agreement_value(in, [](const AgreementReport& a) { return a.components; }); }),
      team("extended_vehicles", "", "vehicles whose path is lengthened by loiter loops",
           [](const MetricInput& in) {
             return static_cast<double>(std::count_if(plan(in).vehicles.begin(), plan(in).vehicles.end(),
                                                      [](const VehiclePlan& v) { return v.extended; }));
           }),
      team("team_exposure", "", "spatial exposure of the planned paths, summed over the vehicles",
           [](const MetricInput& in) {
             double e = 0.0;
             for (const VehiclePlan& v : plan(in).vehicles) e += v.exposure;
             return e;
           }),
      team("length_matched_vehicles", "",
           "vehicles whose flown path (loops aside) is exactly as long as its waypoint path plus the start turn",
           [](const MetricInput& in) {
             return static_cast<double>(std::count_if(plan(in).vehicles.begin(), plan(in).vehicles.end(),
                                                      [](const VehiclePlan& v) { return v.trajectory_report.length_matched; }));
           }),
      team("vehicles", "", "vehicles in the scenario",
           [](const MetricInput& in) { return static_cast<double>(in.scenario->vehicles.size()); }),
      team("threats", "", "known threats in the scenario",
           [](const MetricInput& in) { return static_cast<double>(in.scenario->known_threats().size()); }),
  };
  return m;
}

const std::vector<MetricInfo>& plan_vehicle() {
  static const std::vector<MetricInfo> m = {
      vehicle("tot_s", "s", "planned arrival time", [](const MetricInput& in) { return vplan(in).tot; }),
      vehicle("speed", "m/s", "planned speed", [](const MetricInput& in) { return vplan(in).speed; }),
      vehicle("length", "m", "flown length of the plan", [](const MetricInput& in) { return vplan(in).length; }),
      vehicle("exposure", "", "spatial exposure of the path", [](const MetricInput& in) { return vplan(in).exposure; }),
      vehicle("cost", "", "cost of the plan", [](const MetricInput& in) { return vplan(in).cost; }),
      vehicle("candidate", "", "index of the chosen candidate path",
              [](const MetricInput& in) { return static_cast<double>(vplan(in).candidate); }),
      vehicle("extended", "", "1 if loiter loops lengthen the path",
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
      team("tot_spread_s", "s", "max - min arrival time; empty unless every vehicle arrived",
           [](const MetricInput& in) { return all_arrived(sim(in)) ? sim(in).tot_spread : kNaN; }),
      team("tot_error_max_s", "s", "largest |arrival - planned TOT|",
           [](const MetricInput& in) { return max_over_arrivals(sim(in), [](const VehicleMetrics& v) { return v.tot_error; }); }),
      team("arrival_max_s", "s", "last arrival",
           [](const MetricInput& in) {
             return max_over_arrivals(sim(in), [](const VehicleMetrics& v) { return *v.arrival_time; });
           }),
      team("planned_tot_s", "s", "TOT of the initial plan", [](const MetricInput& in) { return sim(in).planned_tot; }),
      team("final_planned_tot_s", "s", "TOT of the last plan applied",
           [](const MetricInput& in) { return sim(in).final_planned_tot; }),
      team("all_arrived", "", "1 if every vehicle reached its target",
           [](const MetricInput& in) { return sim(in).all_arrived() ? 1.0 : 0.0; }),
      team("hits", "", "entries into a lethal radius, whole team",
           [](const MetricInput& in) { return static_cast<double>(sim(in).total_hits); }),
      team("vehicles_hit", "", "vehicles with at least one hit",
           [](const MetricInput& in) {
             return sum_over_vehicles(sim(in), [](const VehicleMetrics& v) { return v.hits > 0 ? 1.0 : 0.0; });
           }),
      team("exposure", "", "time exposure of the flown paths, whole team",
           [](const MetricInput& in) { return sum_over_vehicles(sim(in), [](const VehicleMetrics& v) { return v.exposure; }); }),
      team("min_threat_distance", "m", "closest approach to any threat centre",
           [](const MetricInput& in) {
             double d = kInf;
             for (const VehicleMetrics& v : sim(in).vehicles) d = std::min(d, v.min_threat_distance);
             return std::isfinite(d) ? d : kNaN;
           }),
      team("flown_length", "m", "flown length, whole team",
           [](const MetricInput& in) {
             return sum_over_vehicles(sim(in), [](const VehicleMetrics& v) { return v.flown_length; });
           }),
      team("replans", "", "replans triggered by pop-up detections",
           [](const MetricInput& in) { return static_cast<double>(sim(in).replans.size()); }),
      team("replan_failures", "", "replans that produced no plan",
           [](const MetricInput& in) { return static_cast<double>(sim(in).replan_failures); }),
      team("planner_ms_initial", "ms", "initial plan wall time", [](const MetricInput& in) { return sim(in).initial_planner_ms; },
           true),
      team("planner_ms_mean", "ms", "replan wall time, mean", [](const MetricInput& in) { return sim(in).planner_ms_mean; }, true),
      team("planner_ms_max", "ms", "replan wall time, max", [](const MetricInput& in) { return sim(in).planner_ms_max; }, true),
      team("latency_s_mean", "s", "latency of the replans, mean",
           [](const MetricInput& in) {
             const auto& ev = sim(in).replans;
             double sum = 0.0;
             for (const ReplanEvent& e : ev) sum += e.latency_s;
             return ev.empty() ? 0.0 : sum / ev.size();
           }),
      team("latency_s_max", "s", "latency of the replans, max",
           [](const MetricInput& in) {
             double m = 0.0;
             for (const ReplanEvent& e : sim(in).replans) m = std::max(m, e.latency_s);
             return m;
           }),
      team("communication_bytes", "bytes", "exchanged over every plan computed",
           [](const MetricInput& in) { return static_cast<double>(sim(in).communication_bytes); }),
      team("kept_previous_plans", "",
           "vehicles that had not agreed on a replan by the protocol's round limit and flew on their previous plan, "
           "summed over the replans",
           [](const MetricInput& in) { return static_cast<double>(sim(in).kept_previous_plans); }),
      team("agreement_s_max", "s", "network time the vehicles took to agree on a replan, max over the replans",
           [](const MetricInput& in) {
             double m = 0.0;
             for (const ReplanEvent& e : sim(in).replans) m = std::max(m, e.agreement_s);
             return m;
           }),
      team("team_cost", "", "cost of the initial plan",
           [](const MetricInput& in) { return sim(in).plans.empty() ? kNaN : sim(in).plans.front().plan.team_cost; }),
  };
  return m;
}

const std::vector<MetricInfo>& simulate_vehicle() {
  static const std::vector<MetricInfo> m = {
      vehicle("arrival_time_s", "s", "time over target; empty if it never arrived",
              [](const MetricInput& in) { return vsim(in).arrival_time ? *vsim(in).arrival_time : kNaN; }),
      vehicle("planned_tot_s", "s", "TOT of the last plan it received", [](const MetricInput& in) { return vsim(in).planned_tot; }),
      vehicle("tot_error_s", "s", "|arrival - planned TOT|",
              [](const MetricInput& in) { return vsim(in).arrival_time ? vsim(in).tot_error : kNaN; }),
      vehicle("miss_distance", "m", "closest approach to the target", [](const MetricInput& in) { return vsim(in).miss_distance; }),
      vehicle("exposure", "", "time exposure of the flown path", [](const MetricInput& in) { return vsim(in).exposure; }),
      vehicle("min_threat_distance", "m", "closest approach to any threat centre",
              [](const MetricInput& in) { return vsim(in).min_threat_distance; }),
      vehicle("hits", "", "entries into a lethal radius", [](const MetricInput& in) { return static_cast<double>(vsim(in).hits); }),
      vehicle("flown_length", "m", "flown length", [](const MetricInput& in) { return vsim(in).flown_length; }),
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
