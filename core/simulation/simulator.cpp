#include "core/simulation/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "core/model/interrupt.hpp"
#include "core/threats/exposure.hpp"
#include "core/model/input_error.hpp"
#include "core/model/input_limits.hpp"
#include "core/model/scenario_io.hpp"
#include "core/model/planning_error.hpp"

namespace cti {

const char* to_string(ReplanStatus s) {
  switch (s) {
    case ReplanStatus::Ok: return "ok";
    case ReplanStatus::NoPlan: return "no_plan";
    case ReplanStatus::Error: return "error";
  }
  return "?";
}

const char* to_string(Termination t) {
  switch (t) {
    case Termination::AllArrived: return "all_arrived";
    case Termination::TimeLimit: return "time_limit";
  }
  return "?";
}

Scenario scale_speeds(const Scenario& s, double speed_scale) {
  if (!(speed_scale > 0.0) || !std::isfinite(speed_scale))
    throw std::invalid_argument("scale_speeds: speed_scale = " + std::to_string(speed_scale) +
                                " must be positive");
  Scenario out = s;
  for (VehicleSpec& v : out.vehicles) {
    v.v_min *= speed_scale;
    v.v_max *= speed_scale;
  }
  // An explicit reference speed scales with the range so that the cost trade-off between
  // length and time exposure is the same at every scale.
  if (out.weights.v_ref) *out.weights.v_ref *= speed_scale;
  return out;
}

double capture_radius(const Scenario& s, const VehicleSpec& v) {
  return s.capture_radius_of(v);
}

void check_simulation_options(const SimulationOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("simulation options: " + what); };
  if (!(o.control_rate_hz > 0.0) || !std::isfinite(o.control_rate_hz))
    bad("control_rate_hz = " + std::to_string(o.control_rate_hz) + " must be positive");
  if (!(o.time_limit >= 0.0) || !std::isfinite(o.time_limit))
    bad("time_limit = " + std::to_string(o.time_limit) + " must be >= 0 (0: twice the planned TOT)");
  if (!(o.position_noise_std >= 0.0) || !std::isfinite(o.position_noise_std))
    bad("position_noise_std = " + std::to_string(o.position_noise_std) + " must be >= 0");
  if (!(o.latency_s >= 0.0) || !std::isfinite(o.latency_s))
    bad("latency_s = " + std::to_string(o.latency_s) + " must be >= 0");
  if (!(o.latency_factor >= 0.0) || !std::isfinite(o.latency_factor))
    bad("latency_factor = " + std::to_string(o.latency_factor) + " must be >= 0");
  if (!(o.speed_scale > 0.0) || !std::isfinite(o.speed_scale))
    bad("speed_scale = " + std::to_string(o.speed_scale) + " must be positive");
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Where a vehicle's plan in force lives: plans[plan].plan.vehicles[entry].
struct PlanRef {
  int plan = -1;
  int entry = -1;
};

// One vehicle's running state and scores.
struct VehicleRun {
  VehicleMotionState state;
  MotionCommand last_command;
  PlanRef plan;
  bool active = true;
  std::vector<bool> inside;  // per threat: inside its lethal radius at the last sample
};

// A replan that has been computed but not yet applied.
struct PendingReplan {
  int event = -1;  // index into SimulationResult::replans
  double apply_time = 0.0;
  std::optional<TeamPlan> plan;  // empty when planning failed
};

class MissionRun {
 public:
  MissionRun(const Scenario& s, const Formulation& f, const SimulationOptions& o,
             const TrackingControllerOptions& ctl)
      : f_(f), rng_(o.seed), noise_(0.0, o.position_noise_std > 0.0 ? o.position_noise_std : 1.0) {
    check_simulation_options(o);
    r_.scenario = scale_speeds(s, o.speed_scale);
    if (o.position_noise_std > limits::kMaxReachDiagonals * s.field.diagonal())
      throw InputError(scenario_file_label(s), 0, "simulation.position_noise_std",
                       fmt::format("{:g} m is more than {:g} field diagonals", o.position_noise_std,
                                   limits::kMaxReachDiagonals));
    if (o.speed_scale != 1.0) {
      // The scaled speeds must be ones cti plans for, like the file's own.
      try {
        validate_scenario(r_.scenario);
      } catch (const InputError& e) {
        throw InputError(e.file(), 0, "simulation.speed_scale",
                         fmt::format("{:g} scales the speed ranges out of bounds: {}: {}", o.speed_scale, e.key(), e.problem()));
      }
    }
    r_.options = o;
    r_.formulation = f.name();
    r_.control_period = 1.0 / o.control_rate_hz;
    const Scenario& sc = r_.scenario;
    truth_ = ThreatField(sc.threats, sc.distance_floor(), sc.planner.exposure.tail_tol);
    detected_.assign(sc.threats.size(), false);
    for (const VehicleSpec& v : sc.vehicles) {
      models_.emplace_back(v);
      controllers_.emplace_back(models_.back(), ctl);
    }
  }

  SimulationResult run() {
    const Scenario& sc = r_.scenario;
    const size_t n = sc.vehicles.size();
    runs_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      runs_[i].state = {sc.vehicles[i].start, wrap_angle(sc.vehicles[i].start_heading), 0.0};
      runs_[i].inside.assign(sc.threats.size(), false);
      for (size_t j = 0; j < sc.threats.size(); ++j)
        runs_[i].inside[j] = (sc.vehicles[i].start - sc.threats[j].position).norm() < sc.threats[j].lethal_radius;
    }
    r_.vehicles.resize(n);
    for (size_t i = 0; i < n; ++i) {
      r_.vehicles[i].id = sc.vehicles[i].id;
      r_.vehicles[i].min_threat_distance = std::numeric_limits<double>::infinity();
      r_.vehicles[i].tot_error = kNaN;
    }

    // The initial plan: made before the mission starts, so it costs no latency. Its failure
    // is the run's failure.
    std::vector<VehicleState> starts;
    for (size_t i = 0; i < n; ++i) starts.push_back({runs_[i].state.position, runs_[i].state.heading});
    std::vector<int> everyone(n);
    for (size_t i = 0; i < n; ++i) everyone[i] = static_cast<int>(i);
    const auto t0 = Clock::now();
    TeamPlan first = plan_for(everyone, starts, 0.0);
    r_.initial_planner_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    r_.planned_tot = first.tot;
    install(std::move(first), 0.0, 0.0);
    for (size_t i = 0; i < n; ++i) {
      const VehiclePlan& vp = plan_of(i);
      runs_[i].state.speed = vp.speed;
      runs_[i].last_command = {vp.speed, 0.0};
    }
    if (r_.options.time_limit > 0.0) r_.time_limit = r_.options.time_limit;
    if (!(r_.time_limit > 0.0) || !std::isfinite(r_.time_limit))
      throw std::runtime_error("simulate: the initial plan's TOT " + std::to_string(r_.planned_tot) +
                               " gives no usable time limit");
    check_sample_count();

    const double dt = r_.control_period;
    std::vector<Vec2> measured(n);
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) * dt;
      if ((k & 63) == 0) check_interrupt("simulation");  // Ctrl-C; 64 steps take well under a millisecond
      for (size_t i = 0; i < n; ++i)
        if (runs_[i].active) measured[i] = measure(runs_[i].state.position);

      // A plan whose latency has elapsed takes over; detections queued meanwhile replan now.
      if (pending_ && t >= pending_->apply_time - 1e-9 * dt) {
        apply_pending(t);
        if (queued_) {
          queued_ = false;
          request_replan(t, measured, std::move(queued_threats_));
          queued_threats_.clear();
        }
      }
      std::vector<int> found = detect(t);
      if (!found.empty()) {
        if (pending_) {
          queued_ = true;
          queued_threats_.insert(queued_threats_.end(), found.begin(), found.end());
        } else {
          request_replan(t, measured, std::move(found));
        }
      }

      const bool waiting = pending_.has_value();
      std::vector<MotionCommand> commands(n);
      for (size_t i = 0; i < n; ++i) {
        VehicleRun& vr = runs_[i];
        if (!vr.active) continue;
        const Trajectory& traj = plan_of(i).trajectory;
        const TrajectoryState desired = traj.at(t);
        if (!waiting) {
          VehicleMotionState m = vr.state;
          m.position = measured[i];
          vr.last_command = controllers_[i].command(m, desired, traj.speed()).command;
        }
        commands[i] = vr.last_command;
        record(t, i, desired.position, waiting);
      }
      if (k >= static_cast<long>(std::ceil(r_.time_limit / dt - 1e-9))) {
        r_.termination = Termination::TimeLimit;
        r_.end_time = t;
        break;
      }

      bool any_active = false;
      for (size_t i = 0; i < n; ++i) {
        if (!runs_[i].active) continue;
        fly(t, i, commands[i], waiting);
        any_active = any_active || runs_[i].active;
      }
      if (!any_active) {
        r_.termination = Termination::AllArrived;
        r_.end_time = t;  // the last arrival, within this period
        for (const ArrivalEvent& a : r_.arrivals) r_.end_time = std::max(r_.end_time, a.time);
        break;
      }
    }
    if (pending_) {  // the mission ended with a replan still being computed
      r_.replans[pending_->event].applied_time = kNaN;
      pending_.reset();
    }
    finish();
    return std::move(r_);
  }

 private:
  const VehiclePlan& plan_of(size_t i) const {
    const PlanRef& p = runs_[i].plan;
    return r_.plans[p.plan].plan.vehicles[p.entry];
  }

  Vec2 measure(const Vec2& truth) {
    if (!(r_.options.position_noise_std > 0.0)) return truth;
    const double dx = noise_(rng_);
    const double dy = noise_(rng_);
    return truth + r_.options.position_noise_std * Vec2(dx, dy);
  }

  // Plans for the vehicles `who` (Scenario indices) from `states` (one per entry of `who`)
  // with the threats known now; the plan's vehicle indices are mapped back to the scenario.
  TeamPlan plan_for(const std::vector<int>& who, const std::vector<VehicleState>& states, double t) const {
    const Scenario& sc = r_.scenario;
    Scenario sub = sc;
    sub.vehicles.clear();
    for (int i : who) sub.vehicles.push_back(sc.vehicles[i]);
    PlanningState ps;
    ps.time = t;
    ps.vehicles = states;
    for (size_t j = 0; j < sc.threats.size(); ++j)
      if (sc.threats[j].detection == Detection::Known || detected_[j]) ps.known_threats.push_back(sc.threats[j]);
    TeamPlan plan = f_.plan(sub, ps);
    if (plan.vehicles.size() != who.size())
      throw std::runtime_error("formulation '" + f_.name() + "' returned " + std::to_string(plan.vehicles.size()) +
                               " vehicle plans for " + std::to_string(who.size()) + " vehicles");
    for (VehiclePlan& vp : plan.vehicles) {
      if (vp.vehicle < 0 || vp.vehicle >= static_cast<int>(who.size()))
        throw std::runtime_error("formulation '" + f_.name() + "' returned a plan for vehicle index " +
                                 std::to_string(vp.vehicle));
      vp.vehicle = who[vp.vehicle];
      if (vp.trajectory.empty())
        throw std::runtime_error("formulation '" + f_.name() + "' returned an empty trajectory for vehicle " + vp.id);
    }
    return plan;
  }

  // The recorded samples, vehicles x time_limit x control_rate_hz, within limits (checked
  // before they are allocated, and again when a replan moves the automatic limit later).
  void check_sample_count() const {
    const Scenario& sc = r_.scenario;
    const double samples = static_cast<double>(sc.vehicles.size()) * std::ceil(r_.time_limit / r_.control_period);
    const bool automatic = !(r_.options.time_limit > 0.0);
    if (r_.time_limit < r_.control_period)
      throw InputError(scenario_file_label(sc), 0,
                       automatic ? "simulation.control_rate_hz" : "simulation.time_limit",
                       fmt::format("the time limit ({:g} s{}) is shorter than one control period (1 / {:g} Hz): the "
                                   "simulation would end before its first step",
                                   r_.time_limit, automatic ? ", twice the planned TOT" : "",
                                   r_.options.control_rate_hz));
    if (samples <= limits::kMaxSimulationSamples) return;
    throw InputError(
        scenario_file_label(sc), 0,
        automatic ? "simulation.control_rate_hz" : "simulation.time_limit",
        fmt::format("{} vehicles x {:g} s x {:g} Hz is {:.3g} samples, more than the {:g} a simulation records; "
                    "lower control_rate_hz{}",
                    sc.vehicles.size(), r_.time_limit, r_.options.control_rate_hz, samples,
                    limits::kMaxSimulationSamples,
                    automatic ? fmt::format(" or set time_limit (now twice the planned TOT, {:g} s)", r_.time_limit)
                              : " or time_limit"));
  }

  void install(TeamPlan plan, double requested, double applied, std::vector<std::string>* kept = nullptr) {
    r_.communication_bytes += plan.communication_bytes;
    r_.final_planned_tot = plan.tot;
    // The automatic limit follows a replan that moves the TOT later: twice the latest TOT.
    if (!(r_.options.time_limit > 0.0) && std::isfinite(plan.tot) && 2.0 * plan.tot > r_.time_limit) {
      r_.time_limit = 2.0 * plan.tot;
      if (!r_.plans.empty()) check_sample_count();
    }
    r_.plans.push_back({requested, applied, std::move(plan)});
    const int idx = static_cast<int>(r_.plans.size()) - 1;
    const TeamPlan& p = r_.plans.back().plan;
    const bool replan = idx > 0;
    for (size_t e = 0; e < p.vehicles.size(); ++e) {
      const int i = p.vehicles[e].vehicle;
      // A vehicle that did not agree on a replan has not heard it: it keeps its last plan.
      if (replan && !p.vehicles[e].adopted) {
        if (kept) kept->push_back(p.vehicles[e].id);
        continue;
      }
      runs_[i].plan = {idx, static_cast<int>(e)};
      r_.vehicles[i].planned_tot = p.vehicles[e].tot;
    }
  }

  std::vector<int> detect(double t) {
    const Scenario& sc = r_.scenario;
    std::vector<int> found;
    for (size_t j = 0; j < sc.threats.size(); ++j) {
      const Threat& th = sc.threats[j];
      if (th.detection == Detection::Known || detected_[j]) continue;
      DetectionEvent ev;
      ev.time = t;
      ev.threat = static_cast<int>(j);
      if (th.detection == Detection::Scheduled) {
        if (t < th.detect_time - 1e-9 * r_.control_period) continue;
      } else {
        // The nearest active vehicle whose sensor reaches the threat centre sees it.
        double best = std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < runs_.size(); ++i) {
          if (!runs_[i].active) continue;
          const double d = (runs_[i].state.position - th.position).norm();
          if (d <= sc.vehicles[i].sensor_range && d < best) best = d, ev.vehicle = static_cast<int>(i);
        }
        if (ev.vehicle < 0) continue;
        ev.range = best;
      }
      detected_[j] = true;
      r_.detections.push_back(ev);
      found.push_back(static_cast<int>(j));
    }
    return found;
  }

  void request_replan(double t, const std::vector<Vec2>& measured, std::vector<int> threats) {
    const Scenario& sc = r_.scenario;
    std::vector<int> who;
    std::vector<VehicleState> states;
    for (size_t i = 0; i < runs_.size(); ++i) {
      if (!runs_[i].active) continue;
      who.push_back(static_cast<int>(i));
      states.push_back({measured[i], runs_[i].state.heading});
    }
    ReplanEvent ev;
    ev.requested_time = t;
    ev.threats = std::move(threats);
    for (size_t j = 0; j < sc.threats.size(); ++j)
      ev.known_threats += sc.threats[j].detection == Detection::Known || detected_[j];
    PendingReplan pr;
    const auto start = Clock::now();
    try {
      pr.plan = plan_for(who, states, t);
      ev.status = ReplanStatus::Ok;
      ev.planned_tot = pr.plan->tot;
      if (!pr.plan->solver_reports.empty()) ev.message = pr.plan->solver_reports.back().BriefReport();
      if (!pr.plan->notes.empty()) ev.message += (ev.message.empty() ? "" : "; ") + pr.plan->notes;
    } catch (const InputError&) {
      throw;  // a configuration problem, not a planning outcome
    } catch (const Interrupted&) {
      throw;  // Ctrl-C ends the flight, not the replan alone
    } catch (const PlanningError& e) {
      ev.status = ReplanStatus::NoPlan;
      ev.message = e.what();
      ev.planned_tot = kNaN;
    } catch (const std::exception& e) {
      // Mid-mission states can defeat parts of the planner (a waypoint inside the start
      // turning circle, say); the mission goes on with the previous plan and says why.
      ev.status = ReplanStatus::Error;
      ev.message = e.what();
      ev.planned_tot = kNaN;
    }
    ev.planner_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    switch (r_.options.latency) {
      case LatencyModel::None: ev.latency_s = 0.0; break;
      case LatencyModel::Fixed: ev.latency_s = r_.options.latency_s; break;
      case LatencyModel::Measured: ev.latency_s = 1e-3 * ev.planner_ms * r_.options.latency_factor; break;
    }
    if (pr.plan) ev.agreement_s = pr.plan->agreement_s;
    pr.event = static_cast<int>(r_.replans.size());
    pr.apply_time = t + ev.latency_s + ev.agreement_s;
    r_.replans.push_back(std::move(ev));
    pending_ = std::move(pr);
    if (pending_->apply_time <= t + 1e-9 * r_.control_period) apply_pending(t);
  }

  void apply_pending(double t) {
    ReplanEvent& ev = r_.replans[pending_->event];
    ev.applied_time = t;
    if (pending_->plan) {
      install(std::move(*pending_->plan), ev.requested_time, t, &ev.kept_previous);
      ev.plan = static_cast<int>(r_.plans.size()) - 1;
      r_.kept_previous_plans += static_cast<int>(ev.kept_previous.size());
    }
    pending_.reset();
  }

  void record(double t, size_t i, const Vec2& desired, bool waiting) {
    const VehicleRun& vr = runs_[i];
    SimulationSample s;
    s.time = t;
    s.vehicle = static_cast<int>(i);
    s.position = vr.state.position;
    s.heading = vr.state.heading;
    s.speed = vr.state.speed;
    s.desired = desired;
    s.range_to_target = (vr.state.position - r_.scenario.vehicles[i].target).norm();
    s.in_latency = waiting;
    r_.samples.push_back(s);
  }

  // Integrates vehicle i over one period from t and scores the chord it flew.
  void fly(double t, size_t i, const MotionCommand& c, bool waiting) {
    const Scenario& sc = r_.scenario;
    const VehicleSpec& spec = sc.vehicles[i];
    VehicleRun& vr = runs_[i];
    VehicleMetrics& m = r_.vehicles[i];
    const double dt = r_.control_period;
    const VehicleMotionState next = models_[i].step(vr.state, c, dt);
    const Vec2 a = vr.state.position;
    Vec2 b = next.position;
    const Vec2 d = b - a;

    // Time over target: the closest approach to the target, once inside the capture radius.
    // The chord is the flown arc to within (v dt)^2 psi_dot / 8, far below a millimetre.
    double frac = 1.0;
    bool arrived = false;
    const double dd = d.squaredNorm();
    const double f_close = dd > 0.0 ? std::clamp((spec.target - a).dot(d) / dd, 0.0, 1.0) : 0.0;
    const double miss = (a + f_close * d - spec.target).norm();
    if (f_close < 1.0 && miss <= capture_radius(sc, spec)) {
      arrived = true;
      frac = f_close;
      b = a + frac * d;
    }

    const double h = frac * dt;
    m.exposure += 0.5 * (truth_.intensity(a) + truth_.intensity(b)) * h;
    m.flown_length += (b - a).norm();
    for (size_t j = 0; j < sc.threats.size(); ++j) {
      const Threat& th = sc.threats[j];
      const double dist = point_segment_distance(th.position, a, b);
      if (dist < m.min_threat_distance) m.min_threat_distance = dist, m.closest_threat = th.id;
      if (dist < th.lethal_radius && !vr.inside[j]) {
        ++m.hits;
        m.hit_threats.push_back(th.id);
      }
      vr.inside[j] = (b - th.position).norm() < th.lethal_radius;
    }

    if (!arrived) {
      vr.state = next;
      return;
    }
    const double ta = t + h;
    vr.state = integrate_arc(vr.state, next.speed, models_[i].saturate(c).turn_rate, h);
    vr.state.position = b;  // the chord point, so that the range sample is the miss distance
    vr.active = false;
    m.arrival_time = ta;
    m.miss_distance = miss;
    r_.arrivals.push_back({ta, static_cast<int>(i), miss});
    record(ta, i, plan_of(i).trajectory.at(ta).position, waiting);
  }

  void finish() {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool all = true;
    for (VehicleMetrics& m : r_.vehicles) {
      if (!std::isfinite(m.min_threat_distance)) m.min_threat_distance = kNaN;  // no threats
      if (!m.arrival_time) {
        all = false;
        continue;
      }
      lo = std::min(lo, *m.arrival_time);
      hi = std::max(hi, *m.arrival_time);
      m.tot_error = std::abs(*m.arrival_time - m.planned_tot);
    }
    for (const VehicleMetrics& m : r_.vehicles) r_.total_hits += m.hits;
    r_.tot_spread = all && !r_.vehicles.empty() ? hi - lo : kNaN;
    double sum = 0.0;
    for (const ReplanEvent& e : r_.replans) {
      sum += e.planner_ms;
      r_.planner_ms_max = std::max(r_.planner_ms_max, e.planner_ms);
      r_.replan_failures += e.status != ReplanStatus::Ok;
    }
    r_.planner_ms_mean = r_.replans.empty() ? 0.0 : sum / static_cast<double>(r_.replans.size());
    std::stable_sort(r_.samples.begin(), r_.samples.end(),
                     [](const SimulationSample& x, const SimulationSample& y) { return x.time < y.time; });
  }

  const Formulation& f_;
  SimulationResult r_;
  ThreatField truth_;  // every threat that exists, detected or not
  std::vector<bool> detected_;
  std::vector<VehicleModel> models_;
  std::vector<TrackingController> controllers_;
  std::vector<VehicleRun> runs_;
  std::optional<PendingReplan> pending_;
  bool queued_ = false;
  std::vector<int> queued_threats_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace

SimulationResult simulate(const Scenario& s, const Formulation& formulation,
                          const SimulationOptions& options,
                          const TrackingControllerOptions& controller) {
  return MissionRun(s, formulation, options, controller).run();
}

SimulationResult simulate(const Scenario& s, const Formulation& formulation) {
  return simulate(s, formulation, s.simulation);
}

}  // namespace cti
