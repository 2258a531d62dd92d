#include "formulations/centralized_trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/model/interrupt.hpp"
#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"
#include "core/planning/candidate_stage.hpp"
#include "core/planning/plan_check.hpp"
#include "formulations/centralized_common.hpp"
#include "formulations/decoupled.hpp"
#include "formulations/joint_trajectory_nlp.hpp"
#include "solvers/ipopt_solver.hpp"

namespace cti {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kExtraLengthTol = 1e-9;    // relative change of d_i that ends the passes
constexpr double kTotTol = 1e-9;            // relative to theta - t0: arrivals that count as equal

}  // namespace

const OptionTable<CentralizedTrajectoryOptions>& CentralizedTrajectoryOptions::table() {
  using O = CentralizedTrajectoryOptions;
  static const auto t =
      OptionTable<O>()
          .integer("quadrature_points", &O::quadrature_points, 1, 64,
                   "Gauss-Legendre points per panel of the exposure integral")
          .integer("max_iterations", &O::max_iterations, 1, 100'000, "Ipopt iteration limit per solve")
          .integer("subdivisions", &O::subdivisions, 0, 16, "waypoints added evenly on each segment of the starting paths")
          .boolean("lethal_radius_constraints", &O::lethal_radius_constraints,
                   "keep-out rows |p - c| >= r for samples near threats with a lethal radius")
          .real("keep_out_range", &O::keep_out_range, 1.0, 1e6,
                "first solve's keep-out rows: samples within this many lethal radii")
          .real("move_limit", &O::move_limit, 0.0, 1.0,
                "trust region per solve as a fraction of the field's larger side (0: none)")
          .integer("max_passes", &O::max_passes, 1, 1000,
                   "solves, refreshing extra lengths, keep-out rows and move limits between them")
          .real("tol", &O::tol, 1e-14, 1e-2, "Ipopt tol of each solve (exact Hessian)");
  return t;
}

bool CentralizedTrajectoryOptions::IsValid(std::string* why) const { return table().IsValid(*this, why); }

// --- The formulation --------------------------------------------------------------------------

namespace {

// One pass's optimised paths, flown: the plans, their cost by the scenario's rule, and why they
// cannot be used (empty when they can).
struct RealisedPass {
  std::vector<VehiclePlan> vehicles;
  double team_cost = kInf;
  std::string reject;
};

RealisedPass realise_pass(const Scenario& s, const PlanningState& state,
                          const std::vector<TrajectoryNlpVehicle>& vs, double theta,
                          const FlightEnvironment& env) {
  RealisedPass r;
  const double t0 = state.time;
  try {
    // Each optimised path flown as the coordination flies candidates (flown_path.hpp): the
    // speed is its flown length over theta - t0, so every vehicle arrives at theta exactly.
    for (size_t i = 0; i < s.vehicles.size(); ++i)
      r.vehicles.push_back(realise_waypoints(s, static_cast<int>(i), state.vehicles[i], t0,
                                             vs[i].waypoints, theta, env));
  } catch (const std::exception& e) {
    r.reject = std::string("the optimised paths could not be flown: ") + e.what();
    return r;
  }
  r.team_cost = 0.0;
  for (const VehiclePlan& v : r.vehicles) r.team_cost += v.cost;
  // The realised speed is the trajectory's true length over theta - t0; it is clamped (and
  // the TOT missed) only when fillets or the start turn changed the length beyond the range.
  const double spread = tot_spread(r.vehicles);
  double miss = 0.0;
  for (const VehiclePlan& v : r.vehicles) miss = std::max(miss, std::abs(v.tot - theta));
  if (spread > kTotTol * (theta - t0) || miss > kTotTol * (theta - t0)) {
    r.reject = fmt::format("speed limits leave a TOT spread of {:.3g} s", std::max(spread, miss));
    return r;
  }
  for (const VehiclePlan& v : r.vehicles)
    for (size_t k = 0; k + 1 < v.waypoints.size(); ++k)
      for (const Threat& th : state.known_threats)
        if (th.lethal_radius > 0.0 &&
            point_segment_distance(th.position, v.waypoints[k], v.waypoints[k + 1]) <
                th.lethal_radius) {
          r.reject = fmt::format("vehicle {}'s path enters threat {}'s lethal radius", v.id, th.id);
          return r;
        }
  return r;
}

// The starting paths: the decoupled plan's waypoints, each segment cut into subdivisions + 1
// (extra waypoints free the path where the road graph gave it none: a direct start-target leg
// has no interior waypoint at all), with d_i measured against the NLP's own smoothed length
// so that l_i + d_i is the flown length.
std::vector<TrajectoryNlpVehicle> starting_vehicles(const Scenario& s, const PlanningState& rel, const TeamPlan& base,
                                                    const CentralizedTrajectoryOptions& o) {
  std::vector<TrajectoryNlpVehicle> vs;
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const VehiclePlan& p = base.vehicles[i];
    const VehicleSpec& spec = s.vehicles[i];
    std::vector<Vec2> wp;
    const double parts = o.subdivisions + 1.0;
    for (size_t k = 0; k + 1 < p.waypoints.size(); ++k)
      for (int q = 0; q <= o.subdivisions; ++q)
        wp.push_back(p.waypoints[k] + (p.waypoints[k + 1] - p.waypoints[k]) * (q / parts));
    wp.push_back(p.waypoints.back());
    vs.push_back({wp, 0.0, p.speed, spec.v_min, spec.v_max, cost_parameters(s, spec)});
  }
  const JointTrajectoryNlp probe(vs, rel.known_threats, s.distance_floor(), s.field, rel.time, base.tot,
                                 o.quadrature_points);
  for (size_t i = 0; i < vs.size(); ++i) vs[i].extra_length = base.vehicles[i].length - probe.model_length(vs[i].waypoints);
  return vs;
}

// The start turn and fillets change with the waypoints and speed: each d_i flown again;
// returns the largest relative change.
double refresh_extra_lengths(const Scenario& s, const PlanningState& rel, const JointTrajectoryNlp& nlp,
                             const FlightEnvironment& env, std::vector<TrajectoryNlpVehicle>& vs) {
  double change = 0.0;
  for (size_t i = 0; i < vs.size(); ++i) {
    const double poly = nlp.model_length(vs[i].waypoints);
    const FlownPath fp = flown_path_for(s.vehicles[i], rel.vehicles[i], vs[i].waypoints,
                                        cost_parameters(s, s.vehicles[i]), env);
    if (!fp.flyable) continue;
    const double extra = fp.length - poly;
    change = std::max(change, std::abs(extra - vs[i].extra_length) / (poly + extra));
    vs[i].extra_length = extra;
  }
  return change;
}

// Solve, fly the result, refresh what the NLP holds fixed (the start-turn and fillet extra
// length, the keep-out rows, the move-limit boxes) and solve again until nothing changes.
// Every pass's flown plan is evaluated by the scenario's rule; the cheapest usable one that
// beats the decoupled plan is kept.
class JointPasses {
 public:
  JointPasses(const Scenario& s, const PlanningState& rel, const TeamPlan& base, const FlightEnvironment& env,
              const CentralizedTrajectoryOptions& o)
      : s_(s), rel_(rel), env_(env), o_(o), vs_(starting_vehicles(s, rel, base, o)), theta_(base.tot) {
    ipopt_.tol = o.tol;
    ipopt_.max_iter = o.max_iterations;
    move_limit_ = o.move_limit > 0.0 ? o.move_limit * std::max(s.field.width(), s.field.height()) : kInf;
    if (o.lethal_radius_constraints) {
      const JointTrajectoryNlp start(vs_, rel.known_threats, s.distance_floor(), s.field, rel.time, theta_,
                                     o.quadrature_points);
      Eigen::VectorXd x0(start.num_variables());
      start.initial_point(x0);
      rows_ = start.samples_within(x0, o.keep_out_range);
    }
    best.team_cost = base.team_cost;
    best_theta = theta_;
  }

  void run(const Deadline& deadline) {
    ipopt_.stop = [] { return interrupt_requested(); };  // a Ctrl-C mid-solve
    while (passes < o_.max_passes && wants_another_pass()) {
      deadline.check("joint NLP");
      if (!pass()) break;
    }
    check_interrupt("joint NLP", deadline.elapsed_s());  // a solve the interrupt stopped is no result
  }

  // Results.
  RealisedPass best;
  int passes = 0, best_pass = 0;  // best_pass 0: no pass beat the decoupled plan
  double best_theta = 0.0, nlp_ms = 0.0, realise_ms = 0.0;
  std::string best_note, last_reject;
  std::vector<SolverReport> reports;

 private:
  bool wants_another_pass() const { return extra_change_ > kExtraLengthTol || violated_ || limited_ || retry_; }

  void take(const JointTrajectoryNlp& nlp, const Eigen::VectorXd& x) {
    theta_ = nlp.theta(x);
    for (int i = 0; i < nlp.n_veh(); ++i) {
      vs_[i].waypoints = nlp.waypoints(x, i);
      vs_[i].speed = nlp.speed(x, i);
    }
  }

  // One solve and its flown plan; false when the passes must stop.
  bool pass() {
    const auto tc = std::chrono::steady_clock::now();
    const JointTrajectoryNlp nlp(vs_, rel_.known_threats, s_.distance_floor(), s_.field, rel_.time, theta_,
                                 o_.quadrature_points, rows_, move_limit_);
    const NlpSolution sol = solve_with_ipopt(nlp, ipopt_);
    ++passes;
    reports.push_back(sol.report);
    if (!sol.report.ok()) {
      last_reject = fmt::format("pass {}: Ipopt did not converge: {}", passes, sol.report.BriefReport());
      nlp_ms += ms_since(tc);
      // Its last iterate is no plan, but often close to one: a fresh solve from there (Ipopt
      // restarts its barrier) usually converges. Once only, and never from nonsense.
      // No iterate at all (Ipopt stops before its first one when, say, every speed is fixed by
      // v_min == v_max and too few variables are left) is nonsense too.
      if (restarted_ || sol.x.size() != nlp.num_variables() || !sol.x.allFinite() ||
          max_constraint_violation(nlp, sol.x) > 1e-2)
        return false;
      restarted_ = retry_ = true;
      take(nlp, sol.x);
      return true;
    }
    retry_ = false;
    limited_ = nlp.at_move_limit(sol.x);
    violated_ = false;
    if (o_.lethal_radius_constraints)
      for (const KeepOutRow& r : nlp.samples_within(sol.x, 1.0))
        if (std::find(rows_.begin(), rows_.end(), r) == rows_.end()) rows_.push_back(r), violated_ = true;
    take(nlp, sol.x);
    nlp_ms += ms_since(tc);

    const auto tt = std::chrono::steady_clock::now();
    RealisedPass r = realise_pass(s_, rel_, vs_, theta_, env_);
    if (r.reject.empty() && !(r.team_cost < best.team_cost))
      r.reject = fmt::format("the continuous optimum costs {:.10g} under the scenario's exposure rule, not less than {:.10g}",
                             r.team_cost, best.team_cost);
    if (r.reject.empty()) {
      best = std::move(r);
      best_pass = passes;
      best_theta = theta_;
      best_note = fmt::format("joint NLP cost {:.10g} (fixed {}-point Gauss-Legendre exposure)", nlp.team_cost(sol.x),
                              o_.quadrature_points);
    } else {
      last_reject = fmt::format("pass {}: {}", passes, r.reject);
    }
    extra_change_ = refresh_extra_lengths(s_, rel_, nlp, env_, vs_);
    realise_ms += ms_since(tt);
    return true;
  }

  const Scenario& s_;
  const PlanningState& rel_;
  const FlightEnvironment& env_;
  const CentralizedTrajectoryOptions& o_;
  std::vector<TrajectoryNlpVehicle> vs_;
  double theta_ = 0.0;
  IpoptOptions ipopt_;
  double move_limit_ = kInf;
  std::vector<KeepOutRow> rows_;
  double extra_change_ = kInf;  // relative change of the d_i in the last pass
  bool violated_ = false;       // the last solution crossed a keep-out row it did not have
  bool limited_ = false;        // it ended on a move-limit box
  bool retry_ = false;          // the last solve failed and is retried from its iterate
  bool restarted_ = false;      // that retry was used
};

// The best pass's paths as the plan, moved from clock 0 to the planning time.
TeamPlan optimised_plan(const JointPasses& passes, TeamPlan base, const PlanningState& state) {
  TeamPlan plan;
  plan.vehicles = passes.best.vehicles;
  for (VehiclePlan& v : plan.vehicles) {
    v.trajectory = Trajectory(v.trajectory.segments(), v.speed, state.time);
    v.tot += state.time;
  }
  plan.tot = state.time + passes.best_theta;
  total_team_cost(plan);
  plan.graph = base.graph;
  plan.candidates = std::move(base.candidates);
  std::string unmatched;
  for (const VehiclePlan& v : plan.vehicles)
    if (!v.trajectory_report.length_matched)
      unmatched += fmt::format("{}vehicle {}: {}", unmatched.empty() ? "" : "; ", v.id, v.trajectory_report.message);
  plan.notes = fmt::format("pass {} of {}: {}; team cost {:.10g} against the decoupled plan's {:.10g} ({:.3f}% less)",
                           passes.best_pass, passes.passes, passes.best_note, plan.team_cost, base.team_cost,
                           100.0 * (base.team_cost - plan.team_cost) / std::abs(base.team_cost));
  if (!unmatched.empty())
    plan.notes += "; flown paths that had to give (the length and exposure reported are the flown ones): " + unmatched;
  plan.timing = base.timing;
  plan.solver_calls = base.solver_calls;
  plan.solver_reports = base.solver_reports;
  return plan;
}

}  // namespace

TeamPlan CentralizedTrajectoryFormulation::plan(const Scenario& s, const PlanningState& state) const {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(std::string(kName) + " options", 0, "", why);
  const auto start = std::chrono::steady_clock::now();
  const Deadline deadline(s.planner.time_budget_s);
  // The starting point: the decoupled plan (its time counts towards this formulation's, and
  // so does the budget).
  // Everything runs with the clock at 0 at the planning time (the decoupled start included),
  // and the plan is moved to the planning time at the end: Ipopt and the passes' decisions
  // see the same numbers whenever a mission is planned, so the plan shifts exactly with it.
  PlanningState rel = state;
  rel.time = 0.0;
  TeamPlan base = DecoupledFormulation().plan(s, rel);
  const FlightEnvironment env = flight_environment(s, state.known_threats);
  JointPasses passes(s, rel, base, env, options_);
  passes.run(deadline);

  TeamPlan plan;
  if (passes.best_pass == 0) {
    // Honest fallback: the decoupled plan, labelled as such (planned at the planning time:
    // its functions and times are the vehicles' own).
    plan = DecoupledFormulation().plan(s, state);
    const std::string base_notes = plan.notes;
    plan.notes = "returned the decoupled plan: no pass gave a cheaper plan with equal TOTs (" + passes.last_reject + ")" +
                 (base_notes.empty() ? "" : "; " + base_notes);
  } else {
    plan = optimised_plan(passes, std::move(base), state);
  }
  plan.formulation = name();
  plan.notes += fmt::format("; {} Ipopt solve(s)", passes.passes);
  plan.timing.coordination_ms += passes.nlp_ms;
  plan.timing.search_ms += passes.nlp_ms;  // its team-level step: the warm start's TOT and the joint NLP
  plan.timing.trajectory_ms += passes.realise_ms;
  plan.solver_calls += passes.passes;
  for (const SolverReport& r : passes.reports) plan.solver_reports.push_back(r);
  plan.communication_bytes = centralized_uplink_bytes(state) + centralized_downlink_bytes(plan.vehicles);
  plan.timing.total_ms = ms_since(start);
  flag_lethal_crossings(plan);
  enforce_plan_invariants(s, state, plan);
  return plan;
}

}  // namespace cti
