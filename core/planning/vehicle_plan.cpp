#include "core/planning/vehicle_plan.hpp"

#include <algorithm>
#include <cmath>

#include "core/trajectory/path_jog.hpp"

namespace cti {

double path_cost(const CostParameters& w, double length, double exposure, double speed) {
  const double r = speed / w.v_ref;
  return w.w_L * length + w.w_T * exposure / r + w.w_F * length * r * r;
}

namespace {

// Builds the trajectory for turn radius v_geom / psi_dot_max and flies it at `speed`
// (speed <= v_geom keeps the turn rate within its limit).
VehiclePlan finish(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                   std::vector<Vec2> waypoints, int candidate, double speed, double v_geom,
                   bool extended, const ThreatField& threats) {
  const VehicleSpec& spec = s.vehicles[vehicle];
  VehiclePlan p;
  p.vehicle = vehicle;
  p.id = spec.id;
  p.candidate = candidate;
  p.extended = extended;
  p.speed = speed;
  p.waypoints = std::move(waypoints);
  TrajectoryBuild tb = build_length_matched_trajectory(p.waypoints, state.heading, v_geom,
                                                       spec.psi_dot_max, t0);
  p.trajectory = speed == v_geom ? std::move(tb.trajectory)
                                 : Trajectory(tb.trajectory.segments(), speed, t0);
  p.trajectory_report = std::move(tb.report);
  p.length = p.trajectory.length();
  p.tot = t0 + p.length / speed;
  p.exposure = polyline_exposure(threats, p.waypoints, s.planner.exposure);
  p.cost = path_cost(cost_parameters(s, spec), p.length, p.exposure, speed);
  return p;
}

}  // namespace

VehiclePlan realise_vehicle_plan(const Scenario& s, int vehicle, const VehicleState& state,
                                 double t0, const CandidatePath& path, int candidate,
                                 double theta, int jog_segment, double jog_side,
                                 const ThreatField& threats) {
  const VehicleSpec& spec = s.vehicles[vehicle];
  const double tau = theta - t0;
  std::vector<Vec2> wp = path.waypoints;
  wp.front() = state.position;
  if (jog_segment >= 0) {
    // Fly at v_min and lengthen the path until the trajectory is v_min tau long. The
    // trajectory grows one for one with the jog except through the start turn: iterate.
    const double want = spec.v_min * tau;
    double extra = want - path.length;
    std::vector<Vec2> jogged = wp;
    for (int it = 0; it < 8; ++it) {
      jogged = insert_jog(wp, jog_segment, jog_side, extra);
      const TrajectoryBuild tb = build_length_matched_trajectory(jogged, state.heading, spec.v_min,
                                                                 spec.psi_dot_max, t0);
      const double err = want - tb.trajectory.length();
      if (std::abs(err) <= 1e-12 * want) break;
      extra += err;
    }
    return finish(s, vehicle, state, t0, jogged, candidate, spec.v_min, spec.v_min, true, threats);
  }
  // The trajectory's length L(v) depends on the speed through the turn radius: solve
  // L(v) = v tau on [v_min, v_max]. A fixed point v <- L(v) / tau converges in a few steps when
  // L depends on v weakly (the usual case); bisection takes over when it does not.
  auto flown = [&](double v) {
    return build_length_matched_trajectory(wp, state.heading, v, spec.psi_dot_max, t0)
        .trajectory.length();
  };
  double v = std::clamp(path.length / tau, spec.v_min, spec.v_max);
  bool solved = false;
  for (int it = 0; it < 12 && !solved; ++it) {
    const double next = std::clamp(flown(v) / tau, spec.v_min, spec.v_max);
    solved = std::abs(next - v) <= 1e-13 * v;
    v = next;
  }
  if (solved) return finish(s, vehicle, state, t0, wp, candidate, v, v, false, threats);

  // L(v) jumps where a change of turn radius changes which corners fit: there may be no exact
  // root. Bisect to the jump and take the geometry on its short side, L(v_geom) < v_geom tau;
  // flying it a little slower, at L(v_geom) / tau, meets the TOT exactly with a turn rate
  // below the limit (the radius was sized for the faster speed).
  double lo = spec.v_min, hi = spec.v_max;
  const double g_lo = flown(lo) - lo * tau;
  const double g_hi = flown(hi) - hi * tau;
  if (g_lo <= 0.0)  // too short even at v_min: arrives early at v_min
    return finish(s, vehicle, state, t0, wp, candidate, lo, lo, false, threats);
  if (g_hi >= 0.0)  // too long even at v_max: arrives late at v_max
    return finish(s, vehicle, state, t0, wp, candidate, hi, hi, false, threats);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (flown(mid) - mid * tau > 0.0 ? lo : hi) = mid;
  }
  const double speed = std::max(spec.v_min, flown(hi) / tau);
  return finish(s, vehicle, state, t0, wp, candidate, speed, hi, false, threats);
}

VehiclePlan realise_vehicle_plan_at_speed(const Scenario& s, int vehicle,
                                          const VehicleState& state, double t0,
                                          const CandidatePath& path, int candidate, double speed,
                                          const ThreatField& threats) {
  std::vector<Vec2> wp = path.waypoints;
  wp.front() = state.position;
  return finish(s, vehicle, state, t0, wp, candidate, speed, speed, false, threats);
}

}  // namespace cti
