#include "core/planning/vehicle_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/model/planning_error.hpp"

namespace cti {

double path_cost(const CostParameters& w, double length, double exposure, double speed) {
  const double r = speed / w.v_ref;
  return w.w_L * length + w.w_T * exposure / r + w.w_F * length * r * r;
}


namespace {

VehiclePlan fly(const Scenario& s, int vehicle, double t0, const CoordinationPiece& piece,
                double speed) {
  const VehicleSpec& spec = s.vehicles[vehicle];
  const FlownPath& fp = *piece.flown;
  VehiclePlan p;
  p.vehicle = vehicle;
  p.id = spec.id;
  p.candidate = piece.candidate;
  p.extended = piece.loops > 0 || piece.detour > 0.0;
  p.loops = piece.loops;
  p.detour = piece.detour;
  p.speed = speed;
  p.waypoints = fp.waypoints;
  p.trajectory = Trajectory(piece.loops > 0 ? segments_with_loops(fp, *piece.loop, piece.loops) : fp.segments,
                            speed, t0);
  p.length = p.trajectory.length();
  p.tot = t0 + p.length / speed;
  p.exposure = piece.exposure;
  p.clearance = std::min(fp.clearance, piece.loop ? piece.loop->clearance : fp.clearance);
  p.nearest_threat = fp.nearest_threat;
  p.lethal_crossing = p.clearance < 0.0;
  p.cost = path_cost(cost_parameters(s, spec), p.length, p.exposure, speed);
  FlownPathReport& r = p.trajectory_report;
  r.length_matched = fp.length_matched && fp.removed_waypoints == 0;
  r.polyline_length = polyline_length(fp.waypoints);
  r.target_length = r.polyline_length + fp.start_turn_extra;
  r.trajectory_length = p.length;
  r.start_turn_extra = fp.start_turn_extra;
  r.crowded_corners = fp.crowded_corners;
  r.used_joint_fit = fp.joint_fit;
  r.removed_waypoints = fp.removed_waypoints;
  r.corner_lambda = fp.corner_lambda;
  r.message = fp.message;
  return p;
}

}  // namespace

VehiclePlan realise_piece(const Scenario& s, int vehicle, double t0,
                          const CoordinationPiece& piece, double theta) {
  const VehicleSpec& spec = s.vehicles[vehicle];
  if (!piece.flown) throw std::invalid_argument("realise_piece: the piece carries no flown path");
  const double tau = theta - t0;
  double v = piece.length / tau;
  // The piece's interval ends are L / v_max and L / v_min, so inside it v is in range up to
  // rounding; anything more is a caller's error that must not be flown silently.
  const double tol = 1e-12 * spec.v_max;
  if (!(tau > 0.0) || v > spec.v_max + tol || v < spec.v_min - tol)
    throw PlanningError(fmt::format(
        "vehicle {}: flying {:.9g} m in {:.9g} s needs {:.9g} m/s, outside [{:.9g}, {:.9g}] m/s",
        spec.id, piece.length, tau, v, spec.v_min, spec.v_max));
  v = std::clamp(v, spec.v_min, spec.v_max);
  return fly(s, vehicle, t0, piece, v);
}

VehiclePlan realise_piece_at_speed(const Scenario& s, int vehicle, double t0,
                                   const CoordinationPiece& piece, double speed) {
  const VehicleSpec& spec = s.vehicles[vehicle];
  if (!piece.flown) throw std::invalid_argument("realise_piece_at_speed: the piece carries no flown path");
  if (!(speed >= spec.v_min && speed <= spec.v_max))
    throw PlanningError(fmt::format("vehicle {}: speed {:.9g} m/s is outside [{:.9g}, {:.9g}] m/s",
                                    spec.id, speed, spec.v_min, spec.v_max));
  return fly(s, vehicle, t0, piece, speed);
}

VehiclePlan realise_waypoints(const Scenario& s, int vehicle, const VehicleState& state,
                              double t0, const std::vector<Vec2>& waypoints, double theta,
                              const FlightEnvironment& env) {
  const VehicleSpec& spec = s.vehicles[vehicle];
  const CostParameters w = cost_parameters(s, spec);
  auto fp = std::make_shared<const FlownPath>(flown_path_for(spec, state, waypoints, w, env));
  if (!fp->flyable) throw PlanningError(fmt::format("vehicle {}: the path cannot be flown: {}", spec.id, fp->message));
  if (fp->clearance < env.clearance_margin && !s.planner.allow_lethal_crossing)
    throw PlanningError(fmt::format("vehicle {}: the flown path enters the lethal radius of threat {} by {:.6g} m",
                                    spec.id, fp->nearest_threat, -fp->clearance));
  if (!fp->inside_field && env.keep_in_field)
    throw PlanningError(fmt::format("vehicle {}: the flown path leaves the field", spec.id));
  CoordinationPiece piece;
  piece.length = fp->length;
  piece.exposure = fp->exposure;
  piece.flown = fp;
  return realise_piece(s, vehicle, t0, piece, theta);
}

}  // namespace cti
