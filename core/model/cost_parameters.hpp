#pragma once
// One vehicle's cost weights: J(P, v) = w_L L + w_T E v_ref / v + w_F L (v / v_ref)^2.
#include "core/model/scenario.hpp"

namespace cti {

struct CostParameters {
  double w_L = 0.0, w_T = 1.0, w_F = 0.0, v_ref = 1.0;
};

// The scenario's weights, with the vehicle's reference speed.
inline CostParameters cost_parameters(const Scenario& s, const VehicleSpec& v) {
  return {s.weights.w_L, s.weights.w_T, s.weights.w_F, s.weights.v_ref_for(v)};
}

}  // namespace cti
