#pragma once
// Random missions in experiment files (`generator:`): the parameters read from YAML, and the
// generated scenario (core/model/random_scenario.hpp) written as a scenario *document*, so
// that an experiment's key-path overrides and the scenario reader's validation apply to
// generated scenarios exactly as to scenario files.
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
//   lethal_radius_spread: s  each threat's lethal radius times U[1 - s, 1 + s] default 0
//   sensor_range             m; 0: 4.5 lethal radii                        default 0
//   crossing: any | straight any: starts and targets at random heights; straight: each
//                            target level with its start (x = 5% and 95% of the width),
//                            so path lengths are alike and a common TOT needs no detour
//                                                                          default any
//   k                        candidate paths (planner.k)                   default 10
//   w_L, w_T                 cost weights; w_T defaults to w_L a^4 / 32 with a the mean
//                            threat spacing, which makes exposure and length comparable
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/model/random_scenario.hpp"
#include "core/model/yaml_fields.hpp"

namespace cti {

using GeneratorParams = RandomScenarioParams;

// Strict reading: unknown keys and invalid values are InputErrors naming the key.
GeneratorParams read_generator_params(const YamlMap& m);

// random_scenario(p, seed, name) as a scenario document; the same parameters and seed give the
// same document. Throws InputError (key "generator") when starts or targets cannot be placed
// clear of threats.
YAML::Node generate_scenario_document(const GeneratorParams& p, unsigned seed, const std::string& name);

}  // namespace cti
