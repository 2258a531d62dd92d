#pragma once
// Shared helpers for the test suites: random scenarios built in code, repository paths.
#include <random>
#include <string>

#include "core/model/scenario.hpp"
#include "core/model/scenario_io.hpp"

namespace cti::testing_support {

inline std::string source_path(const std::string& rel) { return std::string(CTI_SOURCE_DIR) + "/" + rel; }

// A random mission in a 100 m x 100 m field: threats spread uniformly, vehicles crossing from
// the west edge to the east edge. Valid by construction (starts and targets clear of threats).
inline Scenario random_scenario(unsigned seed, int n_threats, int n_vehicles, int k = 6) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario s;
  s.name = "random-" + std::to_string(seed);
  s.field = {0, 0, 100, 100};
  s.weights.w_L = 1.0;
  s.weights.w_T = 200.0;
  s.planner.k = k;
  for (int j = 0; j < n_threats; ++j) {
    Threat t;
    t.id = "T" + std::to_string(j);
    t.position = Vec2(15 + 70 * u(rng), 5 + 90 * u(rng));
    t.lethal_radius = 2.0;
    s.threats.push_back(t);
  }
  for (int i = 0; i < n_vehicles; ++i) {
    VehicleSpec v;
    v.id = "V" + std::to_string(i);
    v.start = Vec2(3 + 6 * u(rng), 10 + 80 * u(rng));
    v.start_heading = (u(rng) - 0.5) * 1.5;
    v.target = Vec2(91 + 6 * u(rng), 10 + 80 * u(rng));
    v.v_min = 1.0 + 0.2 * u(rng);
    v.v_max = v.v_min * (1.15 + 0.3 * u(rng));
    v.psi_dot_max = 1.0;
    s.vehicles.push_back(v);
  }
  validate_scenario(s);
  return s;
}

}  // namespace cti::testing_support
