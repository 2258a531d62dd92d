#pragma once
// Random missions from a few parameters, for experiments over many scenarios: threats spread
// uniformly over the middle of a rectangular field, vehicles crossing it from the west edge
// to targets along the east edge. The generator writes a scenario *document* (YAML), so that
// an experiment's key-path overrides and the scenario reader's validation apply to generated
// scenarios exactly as to scenario files.
//
// Generator keys (experiment files, `generator:`):
//   field: [w, h]            field size (m), origin at (0, 0)              default [100, 100]
//   threats: N               known threats                                 default 30
//   popups: N                pop-up threats, detected by a vehicle's sensor default 0
//   vehicles: N                                                            default 3
//   speed: [v_min, v_max]    m/s                                           default [1.0, 1.3]
//   speed_spread: s          each vehicle's range times U[1 - s, 1 + s]    default 0
//   psi_dot_max_deg | psi_dot_max   heading-rate limit                     default 1 rad/s
//   lethal_radius, strength  of every threat                               default 2, 1
//   sensor_range             m; 0: 4.5 lethal radii                        default 0
//   crossing: any | straight any: starts and targets at random heights; straight: each
//                            target level with its start (x = 5% and 95% of the width),
//                            so path lengths are alike and a common TOT needs no detour
//                                                                          default any
//   k                        candidate paths (planner.k)                   default 10
//   w_L, w_T                 cost weights; w_T defaults to w_L a^4 / 32 with a the mean
//                            threat spacing, which makes exposure and length comparable
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/model/scenario.hpp"
#include "core/model/yaml_fields.hpp"

namespace cti {

struct GeneratorParams {
  double width = 100.0, height = 100.0;
  int threats = 30;
  int popups = 0;
  int vehicles = 3;
  double v_min = 1.0, v_max = 1.3;
  double speed_spread = 0.0;
  double psi_dot_max = 1.0;  // rad/s
  double lethal_radius = 2.0;
  double strength = 1.0;
  double sensor_range = 0.0;
  bool straight = false;  // crossing: straight
  int k = 10;
  double w_L = 1.0;
  std::optional<double> w_T;

  bool IsValid(std::string* why) const;
  // The weight in force for w_T (resolves the default).
  double w_T_or_default() const;
};

// Strict reading: unknown keys and invalid values are InputErrors naming the key.
GeneratorParams read_generator_params(const YamlMap& m);

// The scenario document for `seed`; the same parameters and seed give the same document.
// Throws InputError (key "generator") when starts or targets cannot be placed clear of threats.
YAML::Node generate_scenario_document(const GeneratorParams& p, unsigned seed, const std::string& name);
Scenario generate_scenario(const GeneratorParams& p, unsigned seed, const std::string& name = "generated");

}  // namespace cti
