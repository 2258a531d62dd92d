#include "fuzz/fuzz_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <memory>
#include <new>
#include <sstream>
#include <cstring>
#include <thread>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <map>

#include "experiments/replay/replay_data.hpp"
#include "core/model/input_error.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/planning/plan_check.hpp"
#include "core/simulation/simulator.hpp"
#include "formulations/builtin.hpp"
#include "plan_walk.hpp"

namespace cti::fuzz {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Ok: return "ok";
    case Outcome::InputError: return "input_error";
    case Outcome::NoPlan: return "no_plan";
    case Outcome::Budget: return "budget";
    case Outcome::InternalError: return "internal_error";
    case Outcome::InvariantBroken: return "invariant_broken";
    case Outcome::BadMessage: return "bad_message";
    case Outcome::Crash: return "crash";
    case Outcome::Sanitizer: return "sanitizer";
    case Outcome::Timeout: return "timeout";
    case Outcome::Oom: return "oom";
  }
  return "?";
}

bool outcome_from_string(const std::string& name, Outcome* out) {
  for (int i = 0; i < kOutcomeCount; ++i)
    if (name == to_string(static_cast<Outcome>(i))) {
      *out = static_cast<Outcome>(i);
      return true;
    }
  return false;
}

bool is_failure(Outcome o) {
  return !(o == Outcome::Ok || o == Outcome::InputError || o == Outcome::NoPlan || o == Outcome::Budget);
}

int exit_code(Outcome o) {
  switch (o) {
    case Outcome::Ok: return 0;
    case Outcome::InputError: return 2;
    case Outcome::NoPlan: return 3;
    case Outcome::Budget: return 4;
    case Outcome::InternalError: return 1;
    case Outcome::InvariantBroken: return 5;
    case Outcome::BadMessage: return 6;
    default: return 7;  // decided by the parent, never a child's own status
  }
}

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

bool id_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; }

// Whether `id` occurs in `text` as a whole token.
bool mentions(const std::string& text, const std::string& id) {
  if (id.empty()) return false;
  for (size_t at = text.find(id); at != std::string::npos; at = text.find(id, at + 1)) {
    const bool left = at == 0 || !id_char(text[at - 1]);
    const size_t end = at + id.size();
    const bool right = end >= text.size() || !id_char(text[end]) ||
                       (text[end] == '.' && (end + 1 >= text.size() || !id_char(text[end + 1])));
    if (left && right) return true;
  }
  return false;
}

std::string strip(std::string w) {
  while (!w.empty() && std::strchr("([{\"'", w.front())) w.erase(0, 1);
  while (!w.empty() && std::strchr(",;:.)]}\"'", w.back())) w.pop_back();
  return w;
}

bool all_digits(const std::string& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

// Empty when an exit-3 message names vehicles as it should: by id, at least one of them, and
// never by an index ("vehicles 0 and 1", "vehicle #2", "vehicle index 3") that is no
// vehicle's id.
std::string vehicle_naming_problem(const std::string& msg, const Scenario& s) {
  std::vector<std::string> words;
  std::istringstream in(msg);
  for (std::string w; in >> w;) words.push_back(w);
  for (size_t i = 0; i < words.size(); ++i) {
    std::string w = strip(words[i]);
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (w != "vehicle" && w != "vehicles" && w != "uav" && w != "uavs" && w != "robot" && w != "robots") continue;
    // The numbers right after the word: "vehicles 0, 1 and 2", "vehicle #3", "vehicle index 4"
    // (not the numbers of what follows, "vehicles 10 ([133, 146.3] s) and 13").
    size_t j = i + 1;
    if (j < words.size() && (words[j] == "index" || words[j] == "#")) ++j;
    while (j < words.size()) {
      std::string t = words[j];
      const bool comma = !t.empty() && t.back() == ',';
      while (!t.empty() && std::strchr(",;:.)", t.back())) t.pop_back();
      if (!t.empty() && t.front() == '#') t.erase(0, 1);
      if (!all_digits(t)) break;
      if (!s.find_vehicle(t)) return "names a vehicle by the number " + t + ", no vehicle's id (\"" + words[i] + " " + words[j] + "\")";
      ++j;
      if (comma) continue;
      if (j < words.size() && words[j] == "and") {
        ++j;
        continue;
      }
      break;
    }
  }
  for (const VehicleSpec& v : s.vehicles)
    if (mentions(msg, v.id)) return "";
  return "names no vehicle by its id";
}

struct Classified {
  Outcome outcome;
  std::string message;
};

// The CLI's exit code for an exception (run_guarded), refined by the message rules.
Classified classify_exception(std::exception_ptr e, const std::string& file, const Scenario* s) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    const std::string what = x.what();
    if (x.file() != file || what.find(file) == std::string::npos)
      return {Outcome::BadMessage, "exit 2 names the file '" + x.file() + "', not " + file + ": " + what};
    if (x.key().empty()) return {Outcome::BadMessage, "exit 2 names no key: " + what};
    return {Outcome::InputError, what};
  } catch (const TimeBudgetExceeded& x) {
    const std::string what = x.what();
    if (x.stage().empty()) return {Outcome::BadMessage, "a time budget error names no stage: " + what};
    if (s && !x.vehicle().empty() && !s->find_vehicle(x.vehicle()))
      return {Outcome::BadMessage, "a time budget error names vehicle '" + x.vehicle() + "', no vehicle's id: " + what};
    return {Outcome::Budget, what};
  } catch (const PlanningError& x) {
    const std::string what = x.what();
    if (s) {
      const std::string problem = vehicle_naming_problem(what, *s);
      if (!problem.empty()) return {Outcome::BadMessage, "exit 3 " + problem + ": " + what};
    }
    return {Outcome::NoPlan, what};
  } catch (const std::bad_alloc& x) {
    return {Outcome::InternalError, std::string("std::bad_alloc: ") + x.what()};
  } catch (const std::exception& x) {
    return {Outcome::InternalError, x.what()};
  } catch (...) {
    return {Outcome::InternalError, "an exception that is no std::exception"};
  }
}

bool finite(const Vec2& p) { return p.allFinite(); }

// The closed-loop outputs: finite, speeds in range, and (no pop-ups, no noise, the loop not cut
// short) every vehicle over its target at the TOT of the plan it flew.
std::vector<std::string> check_simulation(const SimulationResult& r, bool arrival_expected) {
  std::vector<std::string> v;
  const Scenario& sc = r.scenario;
  auto id = [&](int i) { return i >= 0 && static_cast<size_t>(i) < sc.vehicles.size() ? sc.vehicles[i].id : std::to_string(i); };
  if (!std::isfinite(r.end_time)) v.push_back(fmt::format("the run ends at {}", r.end_time));
  if (!std::isfinite(r.planned_tot)) v.push_back(fmt::format("planned TOT {}", r.planned_tot));
  if (!std::isfinite(r.final_planned_tot)) v.push_back(fmt::format("final planned TOT {}", r.final_planned_tot));
  if (r.all_arrived() && !std::isfinite(r.tot_spread)) v.push_back(fmt::format("every vehicle arrived but the spread is {}", r.tot_spread));
  size_t bad_samples = 0, bad_speed = 0;
  std::string first_bad;
  for (const SimulationSample& x : r.samples) {
    const bool ok = std::isfinite(x.time) && finite(x.position) && std::isfinite(x.heading) && std::isfinite(x.speed) &&
                    finite(x.desired) && std::isfinite(x.range_to_target);
    if (!ok && bad_samples++ == 0)
      first_bad = fmt::format("t {} vehicle {} at ({}, {}) heading {} speed {} desired ({}, {})", x.time, id(x.vehicle),
                              x.position.x(), x.position.y(), x.heading, x.speed, x.desired.x(), x.desired.y());
    if (x.vehicle >= 0 && static_cast<size_t>(x.vehicle) < sc.vehicles.size()) {
      const VehicleSpec& spec = sc.vehicles[x.vehicle];
      if (!(x.speed >= spec.v_min * (1 - 1e-9) && x.speed <= spec.v_max * (1 + 1e-9)) && bad_speed++ == 0)
        v.push_back(fmt::format("vehicle {} flies at {} m/s at t = {} s, outside [{}, {}]", spec.id, x.speed, x.time,
                                spec.v_min, spec.v_max));
    }
  }
  if (bad_samples) v.push_back(fmt::format("{} non-finite samples, the first: {}", bad_samples, first_bad));
  for (const VehicleMetrics& m : r.vehicles) {
    if (!std::isfinite(m.exposure) || m.exposure < 0) v.push_back(fmt::format("vehicle {}: exposure {}", m.id, m.exposure));
    if (!std::isfinite(m.flown_length)) v.push_back(fmt::format("vehicle {}: flown length {}", m.id, m.flown_length));
    if (!sc.threats.empty() && !std::isfinite(m.min_threat_distance))
      v.push_back(fmt::format("vehicle {}: min threat distance {}", m.id, m.min_threat_distance));
    if (m.arrival_time && (!std::isfinite(*m.arrival_time) || !std::isfinite(m.tot_error)))
      v.push_back(fmt::format("vehicle {}: arrives at {}, off by {}", m.id, *m.arrival_time, m.tot_error));
    if (!std::isfinite(m.planned_tot)) v.push_back(fmt::format("vehicle {}: planned TOT {}", m.id, m.planned_tot));
  }
  for (const ReplanEvent& e : r.replans) {
    if (!std::isfinite(e.planner_ms) || !std::isfinite(e.requested_time))
      v.push_back(fmt::format("a replan at {} s took {} ms", e.requested_time, e.planner_ms));
    if (e.status == ReplanStatus::Ok && !std::isfinite(e.planned_tot))
      v.push_back(fmt::format("the replan at {} s planned TOT {}", e.requested_time, e.planned_tot));
  }
  if (arrival_expected && !r.plans.empty()) {
    const TeamPlan& plan = r.plans.front().plan;
    // Tracking without noise: within a few control periods of the plan (MagiccLab's bound is
    // 1.5 periods), plus 1 % of the flight: the vehicle at v_max (the TOT is the earliest
    // time the team can make) cannot make up the lag each corner at the turn-rate limit costs
    // it (measured: up to 0.8 % at a tick's turn of 0.1 rad).
    const double tol = 3.0 * r.control_period + 1e-2 * (plan.tot - r.plans.front().applied_time);
    for (const VehiclePlan& vp : plan.vehicles) {
      if (vp.vehicle < 0 || static_cast<size_t>(vp.vehicle) >= r.vehicles.size()) continue;
      const VehicleMetrics& m = r.vehicles[vp.vehicle];
      if (!m.arrival_time)
        v.push_back(fmt::format("vehicle {} never arrives (plan TOT {} s, run ended at {} s, miss {} m, capture {} m)", m.id,
                                vp.tot, r.end_time, m.miss_distance, capture_radius(sc, sc.vehicles[vp.vehicle])));
      else if (!(std::abs(*m.arrival_time - vp.tot) <= tol))
        v.push_back(fmt::format("vehicle {} arrives at {} s, its plan's TOT is {} s (tolerance {} s)", m.id,
                                *m.arrival_time, vp.tot, tol));
    }
  }
  return v;
}

std::string join(const std::vector<std::string>& v, const std::string& prefix = "") {
  std::string out;
  for (const std::string& x : v) out += (out.empty() ? "" : "; ") + prefix + x;
  return out;
}

}  // namespace

const std::vector<std::string>& injections() {
  static const std::vector<std::string> names = {"speed", "tot", "cost", "threat", "sim_nan", "throw", "bad_alloc",
                                                 "index_message", "keyless_input", "crash", "abort", "hang", "memory",
                                                 "exit", "heap_overflow", "signed_overflow"};
  return names;
}

namespace {

// Faults in the process itself, at the planning stage.
void inject_process_fault(const std::string& what, const Scenario& s) {
  if (what == "throw") throw std::runtime_error("injected: an internal check failed");
  if (what == "bad_alloc") throw std::bad_alloc();
  if (what == "index_message") throw PlanningError("injected: vehicles 0 and 1 have no common TOT");
  if (what == "keyless_input") throw InputError(s.source_file, 0, "", "injected: a problem without a key");
  if (what == "crash") std::raise(SIGSEGV);
  if (what == "abort") std::abort();
  if (what == "exit") std::exit(1);  // library code that exits
  if (what == "hang")
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  if (what == "memory") {  // grows until the parent's limit stops it
    std::vector<std::vector<char>> hog;
    for (;;) {
      hog.emplace_back(16 << 20, 'x');
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  if (what == "heap_overflow") {  // AddressSanitizer: heap-buffer-overflow
    volatile char* p = new char[8];
    volatile int i = 8;
    p[i] = 1;
    delete[] p;
  }
  if (what == "signed_overflow") {  // UndefinedBehaviorSanitizer: signed integer overflow
    volatile int big = std::numeric_limits<int>::max();
    volatile int one = 1;
    volatile int sum = big + one;
    (void)sum;
  }
}

// Faults in a plan that exits 0: each must break an invariant the checks see.
void inject_plan_fault(const std::string& what, TeamPlan& plan, PlanningState& st) {
  if (plan.vehicles.empty()) return;
  VehiclePlan& v = plan.vehicles.front();
  if (what == "speed") {  // 10 % over v_max, arriving early
    v.speed *= 1.1;
    v.trajectory = Trajectory(v.trajectory.segments(), v.trajectory.speed() * 1.1, v.trajectory.start_time());
  } else if (what == "tot") {  // the team told one time, the trajectories another
    plan.tot += 1e-3 * (plan.tot - st.time) + 1e-9;
  } else if (what == "cost") {  // a cost that is not J(L, E, v) of the trajectory
    v.cost *= 1.01;
    plan.team_cost += 0.01 * v.cost / 1.01;
  } else if (what == "threat") {  // a known threat on the path, as if the planner ignored it
    const PathSegment& mid = v.trajectory.segments()[v.trajectory.segments().size() / 2];
    Threat t;
    t.id = "INJECTED";
    t.position = segment_point(mid, 0.5 * segment_length(mid));
    t.lethal_radius = 1e-6 * std::max(1.0, v.length);
    st.known_threats.push_back(t);
  }
}

}  // namespace

CaseResult run_case(const GeneratedScenario& g, const CaseOptions& o) {
  CaseResult res;
  auto fail_with = [&res](const Classified& c) {
    res.outcome = c.outcome;
    res.message = c.message;
    return res;
  };
  Scenario s;
  try {
    s = load_scenario_from_string(g.yaml, g.file);
  } catch (...) {
    return fail_with(classify_exception(std::current_exception(), g.file, nullptr));
  }
  std::unique_ptr<Formulation> f;
  PlanningState st = PlanningState::initial(s);
  TeamPlan plan;
  const auto t0 = Clock::now();
  try {
    f = builtin_formulations().create(o.formulation, s.formulation_options, "--formulation");
    inject_process_fault(o.inject, s);
    plan = f->plan(s, st);
  } catch (...) {
    res.plan_ms = ms_since(t0);
    const Classified c = classify_exception(std::current_exception(), g.file, &s);
    if (c.outcome == Outcome::NoPlan && c.message.find("the plan is not what the vehicles would fly") != std::string::npos)
      res.notes = "self-check";  // the formulation's own plan check refused its plan (exit 3)
    return fail_with(c);
  }
  res.plan_ms = ms_since(t0);
  if (!o.inject.empty()) inject_plan_fault(o.inject, plan, st);

  // The plan as it would exit 0: the planner's own check and the independent walk.
  std::vector<std::string> broken;
  const bool coordinated = o.formulation != "independent";
  PlanCheckOptions pc;
  pc.simultaneous = coordinated;
  const PlanCheck check = check_plan(s, st, plan, pc);
  if (!check.ok()) broken.push_back("check_plan: " + check.summary(s));
  testing_support::WalkOptions wo;
  wo.simultaneous = coordinated;
  wo.check_exposure = o.check_exposure && static_cast<int>(st.known_threats.size()) <= o.max_exposure_threats;
  wo.max_oracle_threat_evaluations = 2e7;  // about 0.1 s per vehicle
  const testing_support::WalkResult walk = testing_support::walk_plan(s, st, plan, wo);
  if (!walk.notes.empty()) res.notes += "exposure oracle over budget; ";
  if (!walk.ok()) broken.push_back("walk: " + walk.summary());
  if (!broken.empty()) {
    res.outcome = Outcome::InvariantBroken;
    res.message = join(broken);
    return res;
  }
  if (!o.simulate) return res;

  // The closed loop, short: the driver's bound on ticks unless the family set the simulation
  // options to extremes that must be flown as given.
  SimulationOptions so = s.simulation;
  bool cut_short = false;
  bool popups = false;
  for (const Threat& t : s.threats) popups = popups || t.detection != Detection::Known;
  if (g.bound_simulation && std::isfinite(plan.tot) && plan.tot > 0.0) {
    const double horizon = so.time_limit > 0.0 ? so.time_limit : (popups ? 4.0 : 2.0) * plan.tot / so.speed_scale;
    double psi = 0.0;
    for (const VehicleSpec& v : s.vehicles) psi = std::max(psi, v.psi_dot_max);
    if (horizon * so.control_rate_hz > static_cast<double>(o.max_ticks)) {
      const double rate = o.max_ticks / horizon;
      if (rate >= 5.0 * psi) {
        so.control_rate_hz = rate;
        res.notes += fmt::format("control rate lowered to {:.6g} Hz; ", rate);
      } else {
        so.time_limit = o.max_ticks / so.control_rate_hz;
        cut_short = true;
        res.notes += fmt::format("simulation cut short at {:.6g} s; ", so.time_limit);
      }
    } else if (popups && so.time_limit == 0.0) {
      so.time_limit = horizon;  // replans may move the TOT later: the bound holds regardless
    }
  }
  // Extreme simulation options (a time limit of 1e-300 s) may end the run before anyone arrives.
  const bool arrival_expected = g.bound_simulation && !popups && so.position_noise_std == 0.0 && !cut_short;
  const auto t1 = Clock::now();
  SimulationResult r;
  try {
    r = simulate(s, *f, so);
  } catch (...) {
    res.simulate_ms = ms_since(t1);
    Classified c = classify_exception(std::current_exception(), g.file, &s);
    c.message = "simulate: " + c.message;
    return fail_with(c);
  }
  res.simulate_ms = ms_since(t1);
  if (o.inject == "sim_nan" && !r.samples.empty()) r.samples.back().position.x() = std::nan("");
  for (const ReplanEvent& e : r.replans)
    if (e.status == ReplanStatus::Error) {
      res.outcome = Outcome::InternalError;
      res.message = fmt::format("simulate: the replan at {} s failed with an internal error: {}", e.requested_time, e.message);
      return res;
    }
  const std::vector<std::string> sim = check_simulation(r, arrival_expected);
  if (!sim.empty()) {
    res.outcome = Outcome::InvariantBroken;
    res.message = join(sim, "simulate: ");
    return res;
  }
  // The mission's replay holds every sample, rounded to its quantum and no further.
  try {
    const nlohmann::json d = replay_data(r);
    const double q = d.at("quantum").get<double>();
    // (An arrival at the very start of a tick gives two samples at one time.)
    std::multimap<std::pair<int, double>, Vec2> held;
    for (const ReplayTrackPoint& p : replay_track_points(d)) held.insert({{p.vehicle, p.time}, p.position});
    size_t off = 0;
    for (const SimulationSample& smp : r.samples) {
      const double tol = 0.5 * q * (1.0 + 1e-9) + 1e-12 * smp.position.norm();
      bool found = false;
      for (auto it = held.lower_bound({smp.vehicle, smp.time - 1e-9 * r.control_period});
           it != held.end() && it->first.first == smp.vehicle && it->first.second <= smp.time + 1e-9 * r.control_period; ++it)
        found = found || (it->second - smp.position).lpNorm<Eigen::Infinity>() <= tol;
      if (!found) ++off;
    }
    if (off > 0 || held.size() != r.samples.size()) {
      res.outcome = Outcome::InvariantBroken;
      res.message = fmt::format("replay: {} of {} samples not held as flown ({} held)", off, r.samples.size(), held.size());
      return res;
    }
  } catch (const std::exception& e) {
    res.outcome = Outcome::InternalError;
    res.message = std::string("replay: ") + e.what();
    return res;
  }
  if (r.total_hits > 0) res.notes += fmt::format("{} hits in the closed loop; ", r.total_hits);
  if (r.replan_failures > 0) res.notes += fmt::format("{} replans failed; ", r.replan_failures);
  return res;
}

}  // namespace cti::fuzz
