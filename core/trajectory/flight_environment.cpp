#include "core/trajectory/flight_environment.hpp"

#include <stdexcept>

namespace cti {

FlightEnvironment flight_environment(const Scenario& s, const std::vector<Threat>& known_threats) {
  FlightEnvironment env;
  env.threats = &known_threats;
  env.field = s.field;
  env.distance_floor = s.distance_floor();
  env.default_capture_radius = s.default_capture_radius();
  env.clearance_margin = s.planner.clearance_margin;
  env.keep_in_field = !s.planner.allow_leaving_field;
  env.transition = s.planner.transitions;
  env.joint_fit = s.planner.joint_fit;
  env.tail_tol = s.planner.exposure.tail_tol;
  env.exposure_cache = std::make_shared<SegmentExposureCache>(known_threats, env.distance_floor, env.arc_rel_tol, env.tail_tol);
  env.corner_fits = std::make_shared<CornerFitCache>();
  return env;
}

// A loop must not pass through the target's capture radius (twice it, for tracking error):
// the vehicle would count as arrived there, before its time.
double capture_radius_of(const VehicleSpec& spec, const FlightEnvironment& env) {
  return spec.capture_radius > 0.0 ? spec.capture_radius : env.default_capture_radius;
}

KeepAway target_keep_away(const VehicleSpec& spec, const FlightEnvironment& env) {
  return {spec.target, 2.0 * capture_radius_of(spec, env)};
}

// The geometry options of this vehicle's flown paths, loops and detours in `env`: its largest
// turn radius, the exposure settings, the clearance margin and the field rule.
FlownPathOptions flown_path_options(const VehicleSpec& spec, const CostParameters& cost, const FlightEnvironment& env) {
  FlownPathOptions o;
  o.radius = spec.v_max / spec.psi_dot_max;
  o.distance_floor = env.distance_floor;
  o.arc_rel_tol = env.arc_rel_tol;
  o.tail_tol = env.tail_tol;
  o.clearance_margin = env.clearance_margin;
  o.keep_in_field = env.keep_in_field;
  o.transition = env.transition;
  o.joint_fit = env.joint_fit;
  o.w_L = cost.w_L;
  o.w_T = cost.w_T;
  return o;
}

FlownPath flown_path_for(const VehicleSpec& spec, const VehicleState& state, std::vector<Vec2> waypoints,
                         const CostParameters& cost, const FlightEnvironment& env) {
  if (env.threats == nullptr) throw std::invalid_argument("flown_path_for: no threat list");
  if (waypoints.empty()) throw std::invalid_argument("flown_path_for: no waypoints");
  const FlownPathOptions o = flown_path_options(spec, cost, env);
  waypoints.front() = state.position;
  return build_flown_path(waypoints, state.heading, *env.threats,
                          flight_field(env.field, state.position, state.heading, o.radius), o, env.exposure_cache.get(),
                          env.corner_fits.get());
}

}  // namespace cti
