#pragma once
// The low-level tracking controller that flies a vehicle along its desired trajectory: a
// look-ahead (cross-track) heading law with turn-rate feed-forward, and a speed law that
// closes the along-track (timing) error, both saturated to what the vehicle can fly.
//
// With the desired state at time t (position p_d, heading psi_d, turn rate w_d, planned
// speed v_p) and the measured state (p, psi):
//
//   along-track error  e_a = (p_d - p) . t_d        > 0: the desired point is ahead
//   cross-track error  e_c = (p - p_d) . n_d        > 0: the vehicle is left of the path
//   (t_d = (cos psi_d, sin psi_d), n_d = (-sin psi_d, cos psi_d))
//
//   speed      v = clamp(v_p + k_v e_a, v_min, v_max)
//   heading    psi_c = psi_d - atan(e_c / Delta),   Delta = n_R * v_p / psi_dot_max
//   turn rate  u = clamp(w_d * v / v_p + k_psi wrap(psi_c - psi), -psi_dot_max, psi_dot_max)
//
// The look-ahead distance Delta is a multiple of the planned minimum turn radius, so the
// cross-track error decays with time constant about Delta / v = n_R / psi_dot_max whatever
// the speed scale, and at most 90 degrees of approach angle is ever asked for. The
// feed-forward is the desired path curvature times the commanded speed (the turn rate that
// keeps the vehicle on the desired arc at the speed it really flies). The heading loop
// (1 / k_psi) must be several times faster than the cross-track loop for the two to
// separate; the defaults give 1 s against about 8.6 s at 10 deg/s.
#include <string>

#include "core/trajectory/trajectory.hpp"
#include "core/simulation/vehicle_model.hpp"

namespace cti {

struct TrackingControllerOptions {
  double lookahead_turn_radii = 1.5;  // Delta in units of v_p / psi_dot_max
  double heading_gain = 1.0;          // k_psi, 1/s
  double speed_gain = 0.1;            // k_v, (m/s) per metre of along-track error = 1/s
  bool feed_forward = true;           // add the desired path's turn rate

  bool IsValid(std::string* why) const;
};

// One control decision and the errors it was made from (for logs and tests).
struct TrackingOutput {
  MotionCommand command;       // already saturated
  double along_error = 0.0;    // m, > 0: desired point ahead
  double cross_error = 0.0;    // m, > 0: vehicle left of the desired path
  double heading_error = 0.0;  // rad, wrap(psi_d - psi)
  bool turn_saturated = false;
};

class TrackingController {
 public:
  // Throws std::invalid_argument with the reason when the options are not valid.
  TrackingController(const VehicleModel& vehicle, const TrackingControllerOptions& options = {});

  // The command for one control period. `planned_speed` is the speed the trajectory is timed
  // for (Trajectory::speed()); throws std::invalid_argument if it is not positive.
  TrackingOutput command(const VehicleMotionState& measured, const TrajectoryState& desired,
                         double planned_speed) const;

  const VehicleModel& vehicle() const { return vehicle_; }
  const TrackingControllerOptions& options() const { return options_; }

 private:
  VehicleModel vehicle_;
  TrackingControllerOptions options_;
};

}  // namespace cti
