#pragma once
// The random missions the benchmarks time, shared so that their figures describe one mission.
#include <cmath>

#include "core/model/random_scenario.hpp"

namespace cti {

// The scaling experiment's random mission (experiments/configs/scaling.yaml): 10 km x 10 km,
// 3 UAVs at 20-26 m/s turning at 20 deg/s, straight crossings, lethal radius 10 m, k = 10.
inline RandomScenarioParams scaling_mission(int threats) {
  RandomScenarioParams p;
  p.width = p.height = 10000.0;
  p.threats = threats;
  p.vehicles = 3;
  p.v_min = 20.0;
  p.v_max = 26.0;
  p.psi_dot_max = 20.0 * M_PI / 180.0;
  p.lethal_radius = 10.0;
  p.straight = true;
  p.k = 10;
  return p;
}

}  // namespace cti
