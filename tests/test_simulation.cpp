// Closed-loop simulation: the vehicle model, the tracking controller, the mission simulator
// (detections, replans, latency, metrics) and `cti simulate`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/threats/exposure.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "core/simulation/tracking_controller.hpp"
#include "core/simulation/vehicle_model.hpp"
#include "experiments/commands/commands.hpp"
#include "experiments/commands/simulate_command.hpp"
#include "core/planning/formulation.hpp"
#include "formulations/builtin.hpp"

namespace cti {
namespace {

constexpr double kPi = 3.14159265358979323846;
const char* const kMagicc = CTI_SOURCE_DIR "/experiments/scenarios/magicc_lab.yaml";

// ---------------------------------------------------------------------------------------
// Vehicle model

TEST(VehicleModel, ArcStepMatchesTheClosedFormCircle) {
  const VehicleModel m(0.5, 2.0, 1.0);
  const VehicleMotionState s0{{1.0, 2.0}, 0.3, 1.0};
  const double v = 1.5, u = 0.4, dt = 2.0;
  const VehicleMotionState s1 = m.step(s0, {v, u}, dt);
  // Centre of the turning circle to the left of the start, radius v / u.
  const double R = v / u;
  const Vec2 c = s0.position + R * Vec2(-std::sin(s0.heading), std::cos(s0.heading));
  const double a = s0.heading + u * dt;
  const Vec2 expect = c + R * Vec2(std::sin(a), -std::cos(a));
  EXPECT_NEAR((s1.position - expect).norm(), 0.0, 1e-13);
  EXPECT_NEAR(s1.heading, a, 1e-15);
  EXPECT_DOUBLE_EQ(s1.speed, v);
  // Exact integration composes: 200 small steps land where one big step does.
  VehicleMotionState s = s0;
  for (int k = 0; k < 200; ++k) s = m.step(s, {v, u}, dt / 200);
  EXPECT_NEAR((s.position - s1.position).norm(), 0.0, 1e-12);
}

TEST(VehicleModel, StraightStepAndSaturation) {
  const VehicleModel m(0.5, 2.0, 0.25);
  const VehicleMotionState s = m.step({{0, 0}, kPi / 2, 1.0}, {1.0, 0.0}, 3.0);
  EXPECT_NEAR(s.position.x(), 0.0, 1e-15);
  EXPECT_NEAR(s.position.y(), 3.0, 1e-15);
  const MotionCommand hi = m.saturate({5.0, 3.0});
  EXPECT_EQ(hi.speed, 2.0);
  EXPECT_EQ(hi.turn_rate, 0.25);
  const MotionCommand lo = m.saturate({-1.0, -3.0});
  EXPECT_EQ(lo.speed, 0.5);
  EXPECT_EQ(lo.turn_rate, -0.25);
  // A saturated command turns at most psi_dot_max dt per step.
  const VehicleMotionState t = m.step({{0, 0}, 0.0, 1.0}, {1.0, 10.0}, 2.0);
  EXPECT_NEAR(t.heading, 0.5, 1e-15);
  EXPECT_THROW(VehicleModel(0.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(VehicleModel(1.0, 0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(VehicleModel(0.5, 1.0, 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Tracking controller, at the MAGICC Lab scale: 0.0096-0.0117 m/s, 10 deg/s, 10 Hz.

struct TrackRun {
  double max_error_after = 0.0;  // max |p - p_d| once the transient is over
  double max_turn_rate = 0.0;
};

TrackRun fly(const Trajectory& traj, const VehicleModel& m, VehicleMotionState s, double settle,
             double rate_hz = 10.0) {
  const TrackingController ctl(m);
  TrackRun out;
  const double dt = 1.0 / rate_hz;
  const long ticks = static_cast<long>(std::floor(traj.duration() * rate_hz));
  for (long k = 0; k < ticks; ++k) {
    const double t = traj.start_time() + k * dt;
    const TrajectoryState d = traj.at(t);
    if (t >= settle) out.max_error_after = std::max(out.max_error_after, (s.position - d.position).norm());
    const TrackingOutput c = ctl.command(s, d, traj.speed());
    out.max_turn_rate = std::max(out.max_turn_rate, std::abs(c.command.turn_rate));
    s = m.step(s, c.command, dt);
  }
  return out;
}

TEST(TrackingController, ConvergesOntoAStraightLineFromAnOffset) {
  const double psi_dot = 10.0 * kPi / 180.0;
  const VehicleModel m(0.0096, 0.0117, psi_dot);
  const double v = 0.0107;
  const double R = v / psi_dot;  // 6.1 cm
  const Trajectory line({LineSegment{{0.0, 0.0}, {6.0, 0.0}}}, v, 0.0);
  // 5 cm to the side and 30 degrees off: after 250 s the error is below 1% of R (0.6 mm).
  const TrackRun r = fly(line, m, {{0.0, 0.05}, 30.0 * kPi / 180.0, v}, 250.0);
  EXPECT_LT(r.max_error_after, 0.01 * R);
  EXPECT_LE(r.max_turn_rate, psi_dot * (1 + 1e-12));
  // Behind the desired point (it starts 3 cm ahead of the vehicle): speeds up and catches up.
  const TrackRun behind = fly(line, m, {{-0.03, 0.0}, 0.0, v}, 250.0);
  EXPECT_LT(behind.max_error_after, 0.01 * R);
}

TEST(TrackingController, TracksACircleWiderThanTheMinimumTurn) {
  const double psi_dot = 10.0 * kPi / 180.0;
  const VehicleModel m(0.0096, 0.0117, psi_dot);
  const double v = 0.0107;
  const double Rmin = v / psi_dot;
  const double Rc = 3.0 * Rmin;
  // Three counter-clockwise turns starting at the bottom of the circle, heading +x.
  const ArcSegment arc{{0.0, 0.0}, Rc, -kPi / 2, 6.0 * kPi};
  const Trajectory circle({arc}, v, 0.0);
  const double period = 2.0 * kPi * Rc / v;  // about 108 s
  // Start 2 cm outside the circle (a third of R_min) and 20 degrees off; the last turn must
  // stay within 1% of the circle's radius of the desired point.
  const TrackRun r = fly(circle, m, {{0.0, -Rc - 0.02}, -20.0 * kPi / 180.0, v}, 2.0 * period);
  SCOPED_TRACE("Rc = " + std::to_string(Rc));
  EXPECT_LT(r.max_error_after, 0.01 * Rc);
  // A circle at the minimum radius can be held too once on it (feed-forward at the limit).
  const Trajectory tight({ArcSegment{{0.0, 0.0}, Rmin, -kPi / 2, 4.0 * kPi}}, v, 0.0);
  const TrackRun t = fly(tight, m, {{0.0, -Rmin}, 0.0, v}, 0.0);
  EXPECT_LT(t.max_error_after, 0.01 * Rmin);
}

TEST(TrackingController, OptionsAreChecked) {
  TrackingControllerOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.heading_gain = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("heading_gain"), std::string::npos) << why;
  EXPECT_THROW(TrackingController(VehicleModel(1, 2, 1), o), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// A formulation for the simulator's own tests: every vehicle flies straight to its target at
// its middle speed (so TOTs differ, which these tests do not need); can be told to fail.

class StraightLinePlanner : public Formulation {
 public:
  std::string name() const override { return "straight-line"; }
  TeamPlan plan(const Scenario& s, const PlanningState& st) const override {
    const int call = calls++;
    if (call == fail_on_call) throw PlanningError("told to fail on call " + std::to_string(call));
    TeamPlan p;
    p.formulation = name();
    p.communication_bytes = 100;
    for (size_t i = 0; i < s.vehicles.size(); ++i) {
      const VehicleSpec& v = s.vehicles[i];
      VehiclePlan vp;
      vp.vehicle = static_cast<int>(i);
      vp.id = v.id;
      vp.speed = v.v_mid();
      vp.waypoints = {st.vehicles[i].position, v.target};
      vp.trajectory = Trajectory({LineSegment{st.vehicles[i].position, v.target}}, vp.speed, st.time);
      vp.length = vp.trajectory.length();
      vp.tot = vp.trajectory.end_time();
      p.tot = std::max(p.tot, vp.tot);
      p.vehicles.push_back(std::move(vp));
    }
    return p;
  }
  mutable int calls = 0;
  int fail_on_call = -1;
};

// One vehicle crossing a 20 m field along y = 0 at 1 m/s.
Scenario straight_scenario() {
  Scenario s;
  s.name = "straight";
  s.field = {0.0, -5.0, 20.0, 5.0};
  VehicleSpec v;
  v.id = "A";
  v.start = {0.0, 0.0};
  v.start_heading = 0.0;
  v.v_min = 0.9;
  v.v_max = 1.1;
  v.psi_dot_max = 0.5;
  v.sensor_range = 1.0;
  v.target = {10.0, 0.0};
  v.capture_radius = 0.1;
  s.vehicles.push_back(v);
  return s;
}

Threat threat(const std::string& id, Vec2 p, double lethal, Detection d = Detection::Known, double when = 0.0) {
  Threat t;
  t.id = id;
  t.position = p;
  t.lethal_radius = lethal;
  t.detection = d;
  t.detect_time = when;
  return t;
}

TEST(Simulator, TimeExposureOfAStraightFlightMatchesTheClosedForm) {
  Scenario s = straight_scenario();
  s.threats.push_back(threat("K", {4.0, 1.0}, 0.2));
  s.threats.push_back(threat("U", {7.0, -2.0}, 0.2, Detection::Sensor));  // never detected, counted
  StraightLinePlanner f;
  const SimulationResult r = simulate(s, f, s.simulation);
  ASSERT_TRUE(r.all_arrived());
  const VehicleMetrics& m = r.vehicles[0];
  ASSERT_TRUE(m.arrival_time.has_value());
  EXPECT_NEAR(*m.arrival_time, 10.0, 1e-9);  // exact tracking: time over target = L / v
  EXPECT_LT(m.miss_distance, 1e-9);
  // integral of sum_j s_j / d^4 dt = (1 / v) * spatial exposure along the flown line.
  const double expect = (single_threat_exposure_closed_form(1.0, 1.0, 4.0, 10.0) +
                         single_threat_exposure_closed_form(1.0, 2.0, 7.0, 10.0)) / 1.0;
  EXPECT_NEAR(m.exposure, expect, 2e-3 * expect);
  EXPECT_NEAR(m.min_threat_distance, 1.0, 1e-9);
  EXPECT_EQ(m.closest_threat, "K");
  EXPECT_EQ(m.hits, 0);
  EXPECT_TRUE(r.detections.empty());  // U is 2 m away, the sensor reaches 1 m
  EXPECT_EQ(r.termination, Termination::AllArrived);
}

TEST(Simulator, CountsLethalEntriesNotTicks) {
  Scenario s = straight_scenario();
  // Two lethal circles on the path (0.2 m for about 0.5 s each, 5 ticks inside) and a third
  // whose edge the line only grazes from outside.
  s.threats.push_back(threat("H1", {3.0, 0.05}, 0.25));
  s.threats.push_back(threat("H2", {6.0, -0.05}, 0.25));
  s.threats.push_back(threat("M", {8.0, 0.35}, 0.3));
  StraightLinePlanner f;
  const SimulationResult r = simulate(s, f, s.simulation);
  const VehicleMetrics& m = r.vehicles[0];
  EXPECT_EQ(m.hits, 2);
  ASSERT_EQ(m.hit_threats.size(), 2u);
  EXPECT_EQ(m.hit_threats[0], "H1");
  EXPECT_EQ(m.hit_threats[1], "H2");
  EXPECT_NEAR(m.min_threat_distance, 0.05, 1e-9);
  EXPECT_EQ(r.total_hits, 2);
}

TEST(Simulator, HoldsTheLastCommandDuringLatencyAndQueuesASecondDetection) {
  Scenario s = straight_scenario();
  s.vehicles[0].start_heading = kPi / 2;  // starts pointing 90 degrees off: turning hard
  s.threats.push_back(threat("P1", {15.0, 4.0}, 0.1, Detection::Scheduled, 1.0));
  s.threats.push_back(threat("P2", {15.0, -4.0}, 0.1, Detection::Scheduled, 2.0));
  SimulationOptions o = s.simulation;
  o.latency = LatencyModel::Fixed;
  o.latency_s = 3.0;
  StraightLinePlanner f;
  const SimulationResult r = simulate(s, f, o);
  ASSERT_EQ(r.detections.size(), 2u);
  ASSERT_EQ(r.replans.size(), 2u);
  // P1 at 1 s: replan computed from the state at 1 s, applied at 4 s. P2 at 2 s arrives while
  // the planner is busy: its replan starts when the first is applied (4 s), applies at 7 s.
  EXPECT_NEAR(r.replans[0].requested_time, 1.0, 1e-9);
  EXPECT_NEAR(r.replans[0].applied_time, 4.0, 1e-9);
  EXPECT_NEAR(r.replans[1].requested_time, 4.0, 1e-9);
  EXPECT_NEAR(r.replans[1].applied_time, 7.0, 1e-9);
  EXPECT_EQ(r.replans[0].known_threats, 1);
  EXPECT_EQ(r.replans[1].known_threats, 2);
  ASSERT_EQ(r.plans.size(), 3u);
  EXPECT_NEAR(r.plans[1].plan.vehicles[0].trajectory.start_time(), 1.0, 1e-9);  // stale by 3 s
  // Inside the latency window the command is frozen: equal heading increments and speed.
  std::vector<const SimulationSample*> win;
  for (const SimulationSample& smp : r.samples)
    if (smp.time > 1.0 + 1e-9 && smp.time < 7.0 - 1e-9) {
      EXPECT_TRUE(smp.in_latency) << "t = " << smp.time;
      win.push_back(&smp);
    } else if (smp.time < 1.0 - 1e-9) {
      EXPECT_FALSE(smp.in_latency) << "t = " << smp.time;
    }
  ASSERT_GT(win.size(), 20u);
  const double step0 = wrap_angle(win[1]->heading - win[0]->heading);
  EXPECT_GT(std::abs(step0), 1e-3);  // it was turning when the command froze
  for (size_t k = 1; k + 1 < win.size(); ++k) {
    EXPECT_NEAR(wrap_angle(win[k + 1]->heading - win[k]->heading), step0, 1e-12) << "t = " << win[k]->time;
    EXPECT_EQ(win[k]->speed, win[0]->speed);
  }
  // Three seconds behind a plan it gains on at only 0.1 m/s, the vehicle misses its target
  // here: no arrival is asserted, only what the plans cost to send.
  EXPECT_EQ(r.communication_bytes, 300u);
}

TEST(Simulator, MeasuredLatencyIsPlannerTimeTimesTheFactor) {
  Scenario s = straight_scenario();
  s.threats.push_back(threat("P", {5.0, 3.0}, 0.1, Detection::Scheduled, 2.0));
  SimulationOptions o = s.simulation;
  o.latency = LatencyModel::Measured;
  o.latency_factor = 1000.0;  // a millisecond planner becomes a second of latency
  StraightLinePlanner f;
  const SimulationResult r = simulate(s, f, o);
  ASSERT_EQ(r.replans.size(), 1u);
  const ReplanEvent& e = r.replans[0];
  EXPECT_DOUBLE_EQ(e.latency_s, 1e-3 * e.planner_ms * 1000.0);
  // Applied at the first tick at or after the delay.
  EXPECT_GE(e.applied_time, e.requested_time + e.latency_s - 1e-9);
  EXPECT_LT(e.applied_time, e.requested_time + e.latency_s + r.control_period + 1e-9);
}

TEST(Simulator, AFailedReplanKeepsThePreviousPlan) {
  Scenario s = straight_scenario();
  s.threats.push_back(threat("P", {5.0, 3.0}, 0.1, Detection::Scheduled, 2.0));
  StraightLinePlanner f;
  f.fail_on_call = 1;  // the initial plan works, the replan fails
  const SimulationResult r = simulate(s, f, s.simulation);
  ASSERT_EQ(r.replans.size(), 1u);
  EXPECT_EQ(r.replans[0].status, ReplanStatus::NoPlan);
  EXPECT_NE(r.replans[0].message.find("told to fail"), std::string::npos);
  EXPECT_EQ(r.replan_failures, 1);
  EXPECT_EQ(r.plans.size(), 1u);
  ASSERT_TRUE(r.vehicles[0].arrival_time.has_value());
  EXPECT_NEAR(*r.vehicles[0].arrival_time, 10.0, 1e-9);
  // The initial plan failing is the run failing.
  StraightLinePlanner g;
  g.fail_on_call = 0;
  EXPECT_THROW(simulate(s, g, s.simulation), PlanningError);
}

TEST(Simulator, AReplanAfterAnArrivalPlansOnlyTheVehiclesStillFlying) {
  Scenario s = straight_scenario();
  VehicleSpec b = s.vehicles[0];
  b.id = "B";
  b.start = {0.0, 2.0};
  b.target = {15.0, 2.0};
  s.vehicles[0].target = {5.0, 0.0};  // A arrives at 5 s
  s.vehicles.push_back(b);
  s.threats.push_back(threat("P", {18.0, -4.0}, 0.1, Detection::Scheduled, 7.0));
  StraightLinePlanner f;
  const SimulationResult r = simulate(s, f, s.simulation);
  ASSERT_EQ(r.replans.size(), 1u);
  ASSERT_EQ(r.plans.size(), 2u);
  ASSERT_EQ(r.plans[1].plan.vehicles.size(), 1u);
  EXPECT_EQ(r.plans[1].plan.vehicles[0].vehicle, 1);
  EXPECT_EQ(r.plans[1].plan.vehicles[0].id, "B");
  ASSERT_TRUE(r.all_arrived());
  EXPECT_NEAR(*r.vehicles[0].arrival_time, 5.0, 1e-9);
  EXPECT_NEAR(*r.vehicles[1].arrival_time, 15.0, 1e-9);
  EXPECT_NEAR(r.tot_spread, 10.0, 1e-9);
  double last_a = 0.0;  // no samples of A after it arrived
  for (const SimulationSample& smp : r.samples)
    if (smp.vehicle == 0) last_a = std::max(last_a, smp.time);
  EXPECT_NEAR(last_a, 5.0, 1e-9);
}

TEST(Simulator, StopsAtTheTimeLimit) {
  Scenario s = straight_scenario();
  SimulationOptions o = s.simulation;
  o.time_limit = 4.0;
  StraightLinePlanner f;
  const SimulationResult r = simulate(s, f, o);
  EXPECT_EQ(r.termination, Termination::TimeLimit);
  EXPECT_FALSE(r.vehicles[0].arrival_time.has_value());
  EXPECT_TRUE(std::isnan(r.tot_spread));
  EXPECT_NEAR(r.samples.back().time, 4.0, 1e-9);
  o.control_rate_hz = 0.0;
  EXPECT_THROW(simulate(s, f, o), std::invalid_argument);
}

TEST(Simulator, SpeedScaleScalesTheRangeNotTheTurnRate) {
  const Scenario s = load_scenario(kMagicc);
  const Scenario x3 = scale_speeds(s, 3.0);
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    EXPECT_DOUBLE_EQ(x3.vehicles[i].v_min, 3.0 * s.vehicles[i].v_min);
    EXPECT_DOUBLE_EQ(x3.vehicles[i].v_max, 3.0 * s.vehicles[i].v_max);
    EXPECT_EQ(x3.vehicles[i].psi_dot_max, s.vehicles[i].psi_dot_max);
  }
}

// ---------------------------------------------------------------------------------------
// The MAGICC Lab mission with the decoupled planner.

std::unique_ptr<Formulation> decoupled() { return builtin_formulations().create("decoupled"); }

std::string describe(const SimulationResult& r) {
  std::ostringstream o;
  for (const DetectionEvent& d : r.detections)
    o << "detected " << r.scenario.threats[d.threat].id << " by "
      << (d.vehicle < 0 ? std::string("schedule") : r.scenario.vehicles[d.vehicle].id) << " at " << d.time << " s\n";
  for (const ReplanEvent& e : r.replans)
    o << "replan at " << e.requested_time << " s: " << to_string(e.status) << " " << e.message << "\n";
  for (const VehicleMetrics& m : r.vehicles)
    o << "vehicle " << m.id << ": arrival " << (m.arrival_time ? std::to_string(*m.arrival_time) : "-")
      << ", planned " << m.planned_tot << ", hits " << m.hits << " (min distance " << m.min_threat_distance
      << " to " << m.closest_threat << ")\n";
  o << "TOT spread " << r.tot_spread << " s\n";
  return o.str();
}

TEST(MagiccLab, WithoutPopupsEveryVehicleArrivesWithinOneControlPeriodOfItsTot) {
  Scenario s = load_scenario(kMagicc);
  std::vector<Threat> known;
  for (const Threat& t : s.threats)
    if (t.detection == Detection::Known) known.push_back(t);
  s.threats = known;
  const SimulationResult r = simulate(s, *decoupled(), s.simulation);
  SCOPED_TRACE(describe(r));
  ASSERT_TRUE(r.all_arrived());
  EXPECT_TRUE(r.replans.empty());
  ASSERT_EQ(r.plans.size(), 1u);
  for (const VehiclePlan& vp : r.plans[0].plan.vehicles) {
    const VehicleMetrics& m = r.vehicles[vp.vehicle];
    ASSERT_TRUE(m.arrival_time.has_value()) << m.id;
    EXPECT_LE(std::abs(*m.arrival_time - vp.tot), r.control_period) << "vehicle " << m.id;
    EXPECT_LT(m.miss_distance, capture_radius(r.scenario, r.scenario.vehicles[vp.vehicle])) << m.id;
  }
}

TEST(MagiccLab, NoLatencyArrivesTogetherWithoutHitsAfterThreeReplans) {
  const Scenario s = load_scenario(kMagicc);
  SimulationOptions o = s.simulation;
  o.latency = LatencyModel::None;
  o.position_noise_std = 0.0;
  o.speed_scale = 1.0;
  const SimulationResult r = simulate(s, *decoupled(), o);
  SCOPED_TRACE(describe(r));
  EXPECT_EQ(r.detections.size(), 3u);
  EXPECT_EQ(r.replans.size(), 3u);
  EXPECT_EQ(r.replan_failures, 0);
  ASSERT_TRUE(r.all_arrived());
  // Measured: vehicle 3 arrives 0.083 s off its last plan's TOT, the others within 1e-3 s,
  // so the spread is 0.083 s. Bound: 0.15 s, one and a half control periods (0.1 s at 10 Hz),
  // a margin of 0.07 s over the measurement.
  constexpr double kBound = 0.15;
  // The simulator's part: every vehicle over its target when its last plan said.
  for (const VehicleMetrics& m : r.vehicles) EXPECT_LT(m.tot_error, kBound) << "vehicle " << m.id;
  // The mission's: simultaneous arrival and no threat hit.
  EXPECT_LT(r.tot_spread, kBound);
  EXPECT_EQ(r.total_hits, 0);
}

// The paper: "the faster the nominal speed of the robots, the greater the degradation due to
// computational latency"; at three times their speed the lab robots missed the simultaneous
// arrival. Measured (no noise), without latency -> with 10 s of latency:
//   lab speed:  the TOT spread widens by 0.05 s, no hits either way;
//   3x speed:   TOT spread 0.154 s -> 0.075 s, hits 0 -> 3: the pop-ups are seen 2-13 s later,
//               when the replans need loiter loops to keep a common time and two vehicles can
//               no longer turn clear of the threats they detected (arrival 80 s later).
// (Before crowded corners were fitted jointly the degradation at 3x was a wider spread,
// 1.1 s -> 20.6 s, with hits in both runs.) Bounds: at lab speed the latency adds no hit and
// widens the spread by under half a second (five control periods); at 3x without latency
// the spread stays under 2 s with no hit, and the latency degrades the mission: a hit more or
// a spread wider by over 10 s.
TEST(MagiccLab, TenSecondsOfLatencyAtThreeTimesTheSpeedDegradesTheMission) {
  const Scenario s = load_scenario(kMagicc);
  SimulationOptions o = s.simulation;
  o.position_noise_std = 0.0;
  struct Runs {
    SimulationResult quick, slow;
  };
  auto run = [&](double speed_scale) {
    o.speed_scale = speed_scale;
    o.latency = LatencyModel::None;
    Runs r{simulate(s, *decoupled(), o), {}};
    o.latency = LatencyModel::Fixed;
    o.latency_s = 10.0;
    r.slow = simulate(s, *decoupled(), o);
    return r;
  };
  const Runs lab = run(1.0), fast = run(3.0);
  for (const Runs* r : {&lab, &fast}) {
    SCOPED_TRACE("no latency:\n" + describe(r->quick) + "10 s latency:\n" + describe(r->slow));
    ASSERT_TRUE(r->quick.all_arrived());
    ASSERT_TRUE(r->slow.all_arrived());
  }
  SCOPED_TRACE("lab speed, no latency:\n" + describe(lab.quick) + "10 s latency:\n" + describe(lab.slow) +
               "3x speed, no latency:\n" + describe(fast.quick) + "10 s latency:\n" + describe(fast.slow));
  EXPECT_LT(lab.quick.tot_spread, 0.15);
  EXPECT_EQ(lab.quick.total_hits, 0);
  EXPECT_EQ(lab.slow.total_hits, 0);
  EXPECT_LT(lab.slow.tot_spread - lab.quick.tot_spread, 0.5);
  EXPECT_LT(fast.quick.tot_spread, 2.0);
  EXPECT_EQ(fast.quick.total_hits, 0);
  EXPECT_TRUE(fast.slow.total_hits > fast.quick.total_hits || fast.slow.tot_spread - fast.quick.tot_spread > 10.0);
}

// A pop-up straight ahead of vehicle A, seen 2 m out: with no latency the replan steers
// clear; with 3 s of latency at three times the speed (about 3.3 m flown blind) A holds
// its last command straight through it, as the MAGICC robots did at three times the speed.
const char* const kPopupAhead = R"(
name: popup_ahead
field: {x_min: 0.0, y_min: 0.0, x_max: 10.0, y_max: 10.0}
weights: {w_L: 1.0, w_T: 0.05, w_F: 0.0}
planner: {k: 6, m: 3, exposure: three_point, allow_extension: true}
threats:
  - {id: K1, position: [4.5, 9.0], lethal_radius: 0.4}
  - {id: K2, position: [5.5, 5.0], lethal_radius: 0.4}
  - {id: K3, position: [4.5, 1.0], lethal_radius: 0.4}
  - {id: P, position: [5.0, 7.0], lethal_radius: 0.4, popup: {detect: sensor}}
vehicles:
  - {id: A, start: [0.5, 7.0], heading_deg: 0, v_min: 0.3, v_max: 0.37, psi_dot_max_deg: 60,
     sensor_range: 2.0, target: [7.0, 7.0], capture_radius: 0.2}
  - {id: B, start: [0.5, 3.0], heading_deg: 0, v_min: 0.3, v_max: 0.37, psi_dot_max_deg: 60,
     sensor_range: 2.0, target: [7.0, 3.0], capture_radius: 0.2}
)";

TEST(Simulator, LatencyAtSpeedFliesIntoAPopupThatNoLatencyAvoids) {
  const Scenario s = load_scenario_from_string(kPopupAhead, "popup_ahead");
  SimulationOptions o = s.simulation;
  o.speed_scale = 3.0;
  const SimulationResult quick = simulate(s, *decoupled(), o);
  o.latency = LatencyModel::Fixed;
  o.latency_s = 3.0;
  const SimulationResult slow = simulate(s, *decoupled(), o);
  SCOPED_TRACE("no latency:\n" + describe(quick) + "3 s latency:\n" + describe(slow));
  ASSERT_EQ(quick.detections.size(), 1u);
  ASSERT_EQ(slow.detections.size(), 1u);
  EXPECT_EQ(quick.replan_failures, 0);
  EXPECT_EQ(quick.vehicles[0].hits, 0);
  EXPECT_GE(slow.vehicles[0].hits, 1);
  EXPECT_EQ(slow.vehicles[0].hit_threats.front(), "P");
}

TEST(Simulator, SameSeedSameRunOtherSeedOtherRun) {
  const Scenario s = load_scenario(kMagicc);
  SimulationOptions o = s.simulation;
  o.position_noise_std = 0.002;
  o.latency = LatencyModel::Fixed;
  o.latency_s = 5.0;
  o.seed = 7;
  const auto f = decoupled();
  const SimulationResult a = simulate(s, *f, o);
  const SimulationResult b = simulate(s, *f, o);
  o.seed = 8;
  const SimulationResult c = simulate(s, *f, o);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) {
    const SimulationSample &x = a.samples[k], &y = b.samples[k];
    ASSERT_TRUE(x.time == y.time && x.vehicle == y.vehicle && x.position == y.position &&
                x.heading == y.heading && x.speed == y.speed && x.desired == y.desired &&
                x.in_latency == y.in_latency)
        << "sample " << k << " differs at t = " << x.time;
  }
  EXPECT_EQ(a.replans.size(), b.replans.size());
  bool differs = a.samples.size() != c.samples.size();
  for (size_t k = 0; !differs && k < a.samples.size(); ++k) differs = a.samples[k].position != c.samples[k].position;
  EXPECT_TRUE(differs) << "seeds 7 and 8 gave the same run";
  // Without noise the seed does not matter.
  o.position_noise_std = 0.0;
  const SimulationResult d = simulate(s, *f, o);
  o.seed = 9;
  const SimulationResult e = simulate(s, *f, o);
  ASSERT_EQ(d.samples.size(), e.samples.size());
  for (size_t k = 0; k < d.samples.size(); ++k) ASSERT_EQ(d.samples[k].position, e.samples[k].position) << k;
}

// ---------------------------------------------------------------------------------------
// cti simulate

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = std::string(CTI_BINARY_DIR) + "/test_simulation_out/" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(SimulateCommand, WritesTheSummaryTablesAndFigures) {
  const std::string dir = fresh_dir("magicc");
  SimulateArgs a;
  a.scenario = kMagicc;
  a.latency = "2.5";
  a.out_dir = dir;
  std::ostringstream out, err;
  const int rc = run_guarded({out, err}, [&] { return cmd_simulate(a, {out, err}); });
  ASSERT_EQ(rc, kExitOk) << err.str();
  const nlohmann::json j = nlohmann::json::parse(read_text(dir + "/summary.json"));
  for (const char* key : {"planned_tot", "tot_spread_s", "replans", "planner_ms_mean", "planner_ms_max",
                          "communication_bytes", "vehicles", "final_planned_tot", "termination", "formulation"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["latency"]["model"], "fixed");
  EXPECT_DOUBLE_EQ(j["latency"]["latency_s"].get<double>(), 2.5);
  ASSERT_EQ(j["vehicles"].size(), 3u);
  for (const auto& v : j["vehicles"])
    for (const char* key : {"id", "arrival_time", "exposure", "min_threat_distance", "hits"})
      EXPECT_TRUE(v.contains(key)) << key;
  const std::string traj = read_text(dir + "/trajectory.csv");
  EXPECT_EQ(traj.substr(0, traj.find('\n')),
            "time,vehicle,x,y,heading,speed,desired_x,desired_y,range_to_target,in_latency");
  EXPECT_NE(traj.find(",1\n"), std::string::npos);  // some samples flown during latency
  const std::string ev = read_text(dir + "/events.csv");
  EXPECT_EQ(ev.substr(0, ev.find('\n')), "time,type,vehicle,threat,planner_ms,latency_s,detail");
  EXPECT_NE(ev.find(",detection,"), std::string::npos);
  EXPECT_NE(ev.find(",replan,"), std::string::npos);
  for (const char* svg : {"/map.svg", "/range.svg"}) {
    const std::string text = read_text(dir + svg);
    EXPECT_EQ(text.rfind("<svg", 0), 0u) << svg;
    EXPECT_NE(text.find("</svg>"), std::string::npos) << svg;
  }
  EXPECT_NE(out.str().find("TOT spread"), std::string::npos) << out.str();
}

TEST(SimulateCommand, BadOptionsAreBadInputAndWriteNothing) {
  for (const std::string lat : {"soon", "-3", "measured:x", "measured3", "nan"}) {
    const std::string dir = fresh_dir("bad_latency");
    SimulateArgs a;
    a.scenario = kMagicc;
    a.latency = lat;
    a.out_dir = dir;
    std::ostringstream out, err;
    EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_simulate(a, {out, err}); }), kExitBadInput) << lat;
    EXPECT_NE(err.str().find("--latency"), std::string::npos) << err.str();
    EXPECT_FALSE(std::filesystem::exists(dir)) << lat;
  }
  const std::string dir = fresh_dir("bad_scenario");
  SimulateArgs a;
  a.scenario = std::string(CTI_BINARY_DIR) + "/no_such_scenario.yaml";
  a.out_dir = dir;
  std::ostringstream out, err;
  EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_simulate(a, {out, err}); }), kExitBadInput);
  EXPECT_FALSE(std::filesystem::exists(dir));
  a.scenario = kMagicc;
  a.speed_scale = -1.0;
  EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_simulate(a, {out, err}); }), kExitBadInput);
  EXPECT_NE(err.str().find("--speed-scale"), std::string::npos) << err.str();
  a.speed_scale.reset();
  a.formulation = "nonsense";
  EXPECT_EQ(run_guarded({out, err}, [&] { return cmd_simulate(a, {out, err}); }), kExitBadInput);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace cti
