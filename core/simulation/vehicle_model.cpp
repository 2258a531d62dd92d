#include "core/simulation/vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cti {

namespace {

// sin(x) / x, accurate near 0.
double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

}  // namespace

VehicleModel::VehicleModel(const VehicleSpec& spec)
    : VehicleModel(spec.v_min, spec.v_max, spec.psi_dot_max) {}

VehicleModel::VehicleModel(double v_min, double v_max, double psi_dot_max)
    : v_min_(v_min), v_max_(v_max), psi_dot_max_(psi_dot_max) {
  if (!(v_min > 0.0) || !(v_max >= v_min) || !std::isfinite(v_max))
    throw std::invalid_argument("VehicleModel: speed range [" + std::to_string(v_min) + ", " +
                                std::to_string(v_max) + "] must satisfy 0 < v_min <= v_max");
  if (!(psi_dot_max > 0.0) || !std::isfinite(psi_dot_max))
    throw std::invalid_argument("VehicleModel: psi_dot_max = " + std::to_string(psi_dot_max) +
                                " must be positive");
}

MotionCommand VehicleModel::saturate(const MotionCommand& c) const {
  if (!std::isfinite(c.speed) || !std::isfinite(c.turn_rate))
    throw std::invalid_argument("VehicleModel::saturate: command (" + std::to_string(c.speed) + ", " +
                                std::to_string(c.turn_rate) + ") is not finite");
  return {std::clamp(c.speed, v_min_, v_max_), std::clamp(c.turn_rate, -psi_dot_max_, psi_dot_max_)};
}

VehicleMotionState VehicleModel::step(const VehicleMotionState& s, const MotionCommand& c,
                                      double dt) const {
  if (!(dt >= 0.0)) throw std::invalid_argument("VehicleModel::step: dt = " + std::to_string(dt) + " < 0");
  const MotionCommand sat = saturate(c);
  return integrate_arc(s, sat.speed, sat.turn_rate, dt);
}

VehicleMotionState integrate_arc(const VehicleMotionState& s, double v, double u, double dt) {
  // The chord of an arc turned by a = u dt has length v dt sinc(a / 2) and points along the
  // mean heading psi + a / 2; this form is exact and stays accurate as u -> 0.
  const double a = u * dt;
  const double chord = v * dt * sinc(0.5 * a);
  const double mid = s.heading + 0.5 * a;
  VehicleMotionState n;
  n.position = s.position + chord * Vec2(std::cos(mid), std::sin(mid));
  n.heading = wrap_angle(s.heading + a);
  n.speed = v;
  return n;
}

}  // namespace cti
