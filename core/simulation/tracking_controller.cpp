#include "core/simulation/tracking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cti {

bool TrackingControllerOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(lookahead_turn_radii > 0.0) || !std::isfinite(lookahead_turn_radii))
    return fail("lookahead_turn_radii = " + std::to_string(lookahead_turn_radii) + " must be positive");
  if (!(heading_gain > 0.0) || !std::isfinite(heading_gain))
    return fail("heading_gain = " + std::to_string(heading_gain) + " must be positive");
  if (!(speed_gain >= 0.0) || !std::isfinite(speed_gain))
    return fail("speed_gain = " + std::to_string(speed_gain) + " must be >= 0");
  return true;
}

TrackingController::TrackingController(const VehicleModel& vehicle,
                                       const TrackingControllerOptions& options)
    : vehicle_(vehicle), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("TrackingController: " + why);
}

TrackingOutput TrackingController::command(const VehicleMotionState& measured,
                                           const TrajectoryState& desired,
                                           double planned_speed) const {
  if (!(planned_speed > 0.0) || !std::isfinite(planned_speed))
    throw std::invalid_argument("TrackingController::command: planned_speed = " +
                                std::to_string(planned_speed) + " must be positive");
  const Vec2 t_d(std::cos(desired.heading), std::sin(desired.heading));
  const Vec2 n_d(-t_d.y(), t_d.x());
  const Vec2 e = desired.position - measured.position;

  TrackingOutput out;
  out.along_error = e.dot(t_d);
  out.cross_error = -e.dot(n_d);
  out.heading_error = wrap_angle(desired.heading - measured.heading);

  const double v = std::clamp(planned_speed + options_.speed_gain * out.along_error, vehicle_.v_min(),
                              vehicle_.v_max());
  const double lookahead = options_.lookahead_turn_radii * planned_speed / vehicle_.psi_dot_max();
  const double psi_c = desired.heading - std::atan(out.cross_error / lookahead);
  const double ff = options_.feed_forward ? desired.turn_rate * v / planned_speed : 0.0;
  const double u = ff + options_.heading_gain * wrap_angle(psi_c - measured.heading);
  out.command = vehicle_.saturate({v, u});
  out.turn_saturated = std::abs(u) > vehicle_.psi_dot_max();
  return out;
}

}  // namespace cti
