#pragma once
// The one random-mission generator (experiments, tests and benchmarks): threats spread
// uniformly over the middle of a rectangular field, vehicles crossing it from the west edge
// to targets along the east edge. The same parameters and seed give the same scenario with
// the same standard library (std::mt19937_64 is portable; std::uniform_real_distribution is
// not specified bit for bit).
#include <optional>
#include <string>

#include "core/model/scenario.hpp"

namespace cti {

struct RandomScenarioParams {
  double width = 100.0, height = 100.0;  // field (m), origin at (0, 0)
  int threats = 30;                      // known threats
  int popups = 0;                        // pop-up threats, detected by a vehicle's sensor
  int vehicles = 3;
  double v_min = 1.0, v_max = 1.3;       // m/s
  double speed_spread = 0.0;             // each vehicle's range times U[1 - s, 1 + s]
  double psi_dot_max = 1.0;              // rad/s
  double lethal_radius = 2.0;            // of every threat
  double lethal_radius_spread = 0.0;     // each threat's lethal radius times U[1 - s, 1 + s]
  double strength = 1.0;                 // of every threat
  double sensor_range = 0.0;             // m; 0: 4.5 lethal radii
  bool straight = false;                 // each target level with its start (x = 5% and 95% of the width)
  int k = 10;                            // candidate paths (planner.k)
  double w_L = 1.0;
  std::optional<double> w_T;             // default: w_L a^4 / 32, a the mean threat spacing

  bool IsValid(std::string* why) const;
  // The weight in force for w_T (resolves the default).
  double w_T_or_default() const;
};

// The scenario for `seed`. Starts and targets are clear of every threat by construction; the
// scenario is not yet validated (validate_scenario, or the scenario reader after an
// experiment's overrides, does that). Throws InputError (key "generator") for invalid
// parameters or when starts or targets cannot be placed clear of the threats.
Scenario random_scenario(const RandomScenarioParams& p, unsigned seed, const std::string& name = "generated");

}  // namespace cti
