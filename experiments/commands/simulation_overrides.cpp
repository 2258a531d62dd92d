#include "experiments/commands/simulation_overrides.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/model/input_error.hpp"
#include "core/model/number_text.hpp"

namespace cti {

namespace {

// --latency none | measured[:FACTOR] | SECONDS (a fixed delay).
void apply_latency_option(const std::string& text, SimulationOptions& o, const std::string& name) {
  if (text.empty()) return;
  auto bad = [&](const std::string& why) {
    throw InputError(name, 0, "",
                     fmt::format("'{}' {}; use none, measured, measured:FACTOR or a number of seconds", text, why));
  };
  if (text == "none") {
    o.latency = LatencyModel::None;
    return;
  }
  if (text.rfind("measured", 0) == 0) {
    const std::string rest = text.substr(8);
    if (!rest.empty()) {
      if (rest[0] != ':') bad("is not a latency model");
      const std::optional<double> f = parse_number(rest.substr(1));
      if (!f) bad("has no number after 'measured:'");
      if (*f < 0.0) bad("has a negative factor");
      o.latency_factor = *f;
    }
    o.latency = LatencyModel::Measured;
    return;
  }
  const std::optional<double> sec = parse_number(text);
  if (!sec) bad("is not a latency model or a number of seconds");
  if (*sec < 0.0) bad("is a negative delay");
  o.latency = LatencyModel::Fixed;
  o.latency_s = *sec;
}

}  // namespace

SimulationOptions apply_simulation_overrides(SimulationOptions o, const SimulationOverrides& a,
                                             const SimulationOverrideNames& names) {
  apply_latency_option(a.latency, o, names.latency);
  if (a.speed_scale) {
    if (!(*a.speed_scale > 0.0) || !std::isfinite(*a.speed_scale))
      throw InputError(names.speed_scale, 0, "", fmt::format("must be positive, got {}", *a.speed_scale));
    o.speed_scale = *a.speed_scale;
  }
  if (a.seed) o.seed = *a.seed;
  if (a.noise) {
    if (!(*a.noise >= 0.0) || !std::isfinite(*a.noise))
      throw InputError(names.noise, 0, "", fmt::format("must be >= 0, got {}", *a.noise));
    o.position_noise_std = *a.noise;
  }
  return o;
}

}  // namespace cti
