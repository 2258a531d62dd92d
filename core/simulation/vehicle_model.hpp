#pragma once
// The vehicle as the simulator flies it: a planar unicycle (a constant-altitude UAV or a
// wheeled robot emulating one) with a bounded heading rate and a bounded speed.
//
//   x' = v cos psi,  y' = v sin psi,  psi' = u,   |u| <= psi_dot_max,  v_min <= v <= v_max
//
// The speed is commanded directly (no acceleration model): over one control period the
// commanded (v, u) are held, and the state is integrated exactly along the resulting arc.
#include "core/model/geometry.hpp"
#include "core/model/scenario.hpp"

namespace cti {

struct VehicleMotionState {
  Vec2 position = Vec2::Zero();
  double heading = 0.0;  // rad, (-pi, pi]
  double speed = 0.0;    // m/s
};

// What the controller sends the vehicle for one control period.
struct MotionCommand {
  double speed = 0.0;      // m/s
  double turn_rate = 0.0;  // rad/s, > 0 turns left
};

class VehicleModel {
 public:
  // Limits from the spec (already speed-scaled by the caller when that applies). Throws
  // std::invalid_argument naming the value when 0 < v_min <= v_max and psi_dot_max > 0 fail.
  explicit VehicleModel(const VehicleSpec& spec);
  VehicleModel(double v_min, double v_max, double psi_dot_max);

  double v_min() const { return v_min_; }
  double v_max() const { return v_max_; }
  double psi_dot_max() const { return psi_dot_max_; }

  // The command the vehicle can actually fly: speed clamped to [v_min, v_max], turn rate to
  // [-psi_dot_max, psi_dot_max]. Non-finite entries are a std::invalid_argument.
  MotionCommand saturate(const MotionCommand& c) const;

  // The state after `dt` seconds of the saturated command held constant: an exact arc of
  // radius v / u (a straight line when u = 0). Throws std::invalid_argument if dt < 0.
  VehicleMotionState step(const VehicleMotionState& s, const MotionCommand& c, double dt) const;

 private:
  double v_min_, v_max_, psi_dot_max_;
};

// Exact arc integration of the unicycle for constant (v, u) over dt, no limits applied.
VehicleMotionState integrate_arc(const VehicleMotionState& s, double v, double u, double dt);

}  // namespace cti
