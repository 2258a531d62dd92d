#pragma once
// The closed-loop settings a user may override over a scenario's `simulation:` section, as
// `cti simulate` takes them (--latency, --speed-scale, --seed, --noise) and as the Python
// module's simulate() does: one reading, so both report a bad value the same way.
#include <optional>
#include <string>

#include "core/model/scenario.hpp"

namespace cti {

struct SimulationOverrides {
  std::string latency;                // "" keeps the scenario's; "none", "measured[:FACTOR]", or seconds
  std::optional<double> speed_scale;  // simulation.speed_scale
  std::optional<unsigned> seed;       // simulation.seed
  std::optional<double> noise;        // simulation.position_noise_std, m
};

// What the caller calls the overrides, for messages: the command line's flags, or the Python
// module's keyword arguments.
struct SimulationOverrideNames {
  std::string latency = "--latency", speed_scale = "--speed-scale", noise = "--noise";
};

// `base` with the overrides applied. Throws InputError naming the option (as `names` call it)
// and the problem for a value that makes no sense.
SimulationOptions apply_simulation_overrides(SimulationOptions base, const SimulationOverrides& overrides,
                                             const SimulationOverrideNames& names = {});

}  // namespace cti
