#include "core/vehicle_plan.hpp"

#include <algorithm>
#include <cmath>

namespace cti {

double path_cost(const CostParameters& w, double length, double exposure, double speed) {
  const double r = speed / w.v_ref;
  return w.w_L * length + w.w_T * exposure / r + w.w_F * length * r * r;
}

namespace {

// Replaces segment [a, b] by [a, j, b], j on the perpendicular bisector, so that the segment
// grows by `extra`. Takes the side with less exposure that stays in the field.
std::vector<Vec2> insert_jog(const std::vector<Vec2>& wp, int seg, double extra, const Rect& field,
                             const ThreatField& threats, const ExposureOptions& opts) {
  if (extra <= 0.0) return wp;
  const Vec2 a = wp[seg], b = wp[seg + 1];
  const double Ls = (b - a).norm();
  const double half = 0.5 * (Ls + extra);
  const double h = std::sqrt(std::max(0.0, half * half - 0.25 * Ls * Ls));
  const Vec2 mid = 0.5 * (a + b);
  const Vec2 n = Vec2(-(b - a).y(), (b - a).x()) / Ls;
  std::vector<Vec2> best;
  double best_e = INFINITY;
  for (double side : {1.0, -1.0}) {
    const Vec2 j = mid + side * h * n;
    if (!field.contains(j)) continue;
    const double e = segment_exposure(threats, a, j, opts) + segment_exposure(threats, j, b, opts);
    if (e < best_e) {
      best_e = e;
      best = wp;
      best.insert(best.begin() + seg + 1, j);
    }
  }
  if (best.empty()) {  // neither side fits in the field: take the one closer to its centre
    const Vec2 c((field.x_min + field.x_max) / 2, (field.y_min + field.y_max) / 2);
    const double side = (mid + h * n - c).norm() < (mid - h * n - c).norm() ? 1.0 : -1.0;
    best = wp;
    best.insert(best.begin() + seg + 1, mid + side * h * n);
  }
  return best;
}

VehiclePlan finish(const Scenario& s, int vehicle, const VehicleState& state, double t0,
                   std::vector<Vec2> waypoints, int candidate, double speed, bool extended,
                   const ThreatField& threats) {
  const VehicleSpec& spec = s.vehicles[vehicle];
  VehiclePlan p;
  p.vehicle = vehicle;
  p.id = spec.id;
  p.candidate = candidate;
  p.extended = extended;
  p.speed = speed;
  p.waypoints = std::move(waypoints);
  TrajectoryBuild tb = build_length_matched_trajectory(p.waypoints, state.heading, speed,
                                                       spec.psi_dot_max, t0);
  p.trajectory = std::move(tb.trajectory);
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
                                 double theta, int jog_segment, const ThreatField& threats) {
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
      jogged = insert_jog(wp, jog_segment, extra, s.field, threats, s.planner.exposure);
      const TrajectoryBuild tb = build_length_matched_trajectory(jogged, state.heading, spec.v_min,
                                                                 spec.psi_dot_max, t0);
      const double err = want - tb.trajectory.length();
      if (std::abs(err) <= 1e-12 * want) break;
      extra += err;
    }
    return finish(s, vehicle, state, t0, jogged, candidate, spec.v_min, true, threats);
  }
  // The start turn's length depends on the turn radius, hence on the speed: a fixed point
  // v = L(v) / tau, which converges in a few steps because L depends on v only weakly.
  double v = path.length / tau;
  for (int it = 0; it < 20; ++it) {
    const double vc = std::clamp(v, spec.v_min, spec.v_max);
    const TrajectoryBuild tb =
        build_length_matched_trajectory(wp, state.heading, vc, spec.psi_dot_max, t0);
    const double next = tb.trajectory.length() / tau;
    if (std::abs(next - v) <= 1e-13 * v) {
      v = next;
      break;
    }
    v = next;
  }
  v = std::clamp(v, spec.v_min, spec.v_max);
  return finish(s, vehicle, state, t0, wp, candidate, v, false, threats);
}

VehiclePlan realise_vehicle_plan_at_speed(const Scenario& s, int vehicle,
                                          const VehicleState& state, double t0,
                                          const CandidatePath& path, int candidate, double speed,
                                          const ThreatField& threats) {
  std::vector<Vec2> wp = path.waypoints;
  wp.front() = state.position;
  return finish(s, vehicle, state, t0, wp, candidate, speed, false, threats);
}

}  // namespace cti
