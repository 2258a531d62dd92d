#include "core/model/random_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/model/input_error.hpp"
#include "core/model/input_limits.hpp"

namespace cti {

bool RandomScenarioParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (!(width > 0.0) || !(height > 0.0)) return fail(fmt::format("field [{}, {}] must be positive", width, height));
  if (threats < 0) return fail(fmt::format("threats must be >= 0, got {}", threats));
  if (popups < 0) return fail(fmt::format("popups must be >= 0, got {}", popups));
  if (static_cast<double>(threats) + popups > limits::kMaxGeneratedThreats)
    return fail(fmt::format("threats + popups = {} is more than the {} a generated scenario may have",
                            static_cast<double>(threats) + popups, limits::kMaxGeneratedThreats));
  if (vehicles > limits::kMaxVehicles)
    return fail(fmt::format("vehicles must be at most {:g}, got {}", limits::kMaxVehicles, vehicles));
  if (vehicles < 1) return fail(fmt::format("vehicles must be >= 1, got {}", vehicles));
  if (!(v_min > 0.0) || !(v_max >= v_min)) return fail(fmt::format("speed [{}, {}] must satisfy 0 < v_min <= v_max", v_min, v_max));
  if (!(speed_spread >= 0.0 && speed_spread < 1.0)) return fail(fmt::format("speed_spread must be in [0, 1), got {}", speed_spread));
  if (!(psi_dot_max > 0.0)) return fail(fmt::format("heading-rate limit must be > 0, got {}", psi_dot_max));
  if (!(lethal_radius >= 0.0)) return fail(fmt::format("lethal_radius must be >= 0, got {}", lethal_radius));
  if (!(lethal_radius_spread >= 0.0 && lethal_radius_spread < 1.0))
    return fail(fmt::format("lethal_radius_spread must be in [0, 1), got {}", lethal_radius_spread));
  if (!(strength > 0.0)) return fail(fmt::format("strength must be > 0, got {}", strength));
  if (!(sensor_range >= 0.0)) return fail(fmt::format("sensor_range must be >= 0, got {}", sensor_range));
  if (k < 1) return fail(fmt::format("k must be >= 1, got {}", k));
  if (!(w_L >= 0.0)) return fail(fmt::format("w_L must be >= 0, got {}", w_L));
  if (w_T && !(*w_T >= 0.0)) return fail(fmt::format("w_T must be >= 0, got {}", *w_T));
  if (w_L + w_T_or_default() <= 0.0) return fail("at least one of w_L, w_T must be positive");
  return true;
}

namespace {
// Threats fill the middle band of the field; starts and targets lie in strips west and east of it.
constexpr double kBandLo = 0.12, kBandHi = 0.88;
}  // namespace

double RandomScenarioParams::w_T_or_default() const {
  if (w_T) return *w_T;
  const double area = (kBandHi - kBandLo) * width * height;
  const double a = std::sqrt(area / std::max(threats, 1));
  return std::max(w_L, 1.0) * std::pow(a, 4) / 32.0;
}

Scenario random_scenario(const RandomScenarioParams& p, unsigned seed, const std::string& name) {
  std::string why;
  if (!p.IsValid(&why)) throw InputError("<generator>", 0, "generator", why);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double w = p.width, h = p.height;

  std::vector<Vec2> threat_pos;
  threat_pos.reserve(p.threats + p.popups);
  for (int j = 0; j < p.threats + p.popups; ++j)
    threat_pos.emplace_back(w * (kBandLo + (kBandHi - kBandLo) * u(rng)), h * (0.02 + 0.96 * u(rng)));

  // Starts and targets keep a margin of one lethal radius (and 1% of the field) beyond the
  // lethal radius of every threat. Only threats near the strips can interfere.
  const double largest_lethal = p.lethal_radius * (1.0 + p.lethal_radius_spread);
  const double clear = 2.0 * largest_lethal + 0.01 * std::min(w, h);
  auto is_clear = [&](const Vec2& q) {
    for (const Vec2& t : threat_pos)
      if ((q - t).norm() < clear) return false;
    return true;
  };
  auto place = [&](double x_lo, double x_hi, const std::string& what, std::optional<double> y = std::nullopt) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const Vec2 q(w * (x_lo + (x_hi - x_lo) * u(rng)), y ? *y : h * (0.05 + 0.9 * u(rng)));
      if (is_clear(q)) return q;
      if (y) break;
    }
    throw InputError("<generator>", 0, "generator",
                     fmt::format("cannot place a {} clear of the threats (lethal_radius {:g} m is too large for "
                                 "the field)", what, p.lethal_radius));
  };

  Scenario s;
  s.name = name;
  s.description = fmt::format("generated: {} threats, {} pop-ups, {} vehicles in a {:g} m x {:g} m field, seed {}",
                              p.threats, p.popups, p.vehicles, w, h, seed);
  s.field = {0.0, 0.0, w, h};
  s.weights.w_L = p.w_L;
  s.weights.w_T = p.w_T_or_default();
  s.planner.k = p.k;

  const double sensor = p.sensor_range > 0.0 ? p.sensor_range : 4.5 * p.lethal_radius;
  // Spread radii from a stream of their own, so that a spread of 0 leaves every other draw
  // (and so every earlier experiment) as it was.
  std::mt19937_64 radius_rng(static_cast<std::uint64_t>(seed) ^ 0x9e3779b97f4a7c15ULL);
  for (int j = 0; j < p.threats + p.popups; ++j) {
    Threat t;
    const bool popup = j >= p.threats;
    t.id = popup ? fmt::format("P{}", j - p.threats + 1) : fmt::format("T{}", j + 1);
    t.position = threat_pos[j];
    t.strength = p.strength;
    t.lethal_radius = p.lethal_radius;
    if (p.lethal_radius_spread > 0.0)
      t.lethal_radius *= 1.0 + p.lethal_radius_spread * (2.0 * u(radius_rng) - 1.0);
    if (popup) t.detection = Detection::Sensor;
    s.threats.push_back(t);
  }

  for (int i = 0; i < p.vehicles; ++i) {
    Vec2 start, target;
    if (p.straight) {
      // Level pairs: retry the height until both ends are clear.
      for (int attempt = 0;; ++attempt) {
        const double y = h * (0.05 + 0.9 * u(rng));
        try {
          start = place(0.05, 0.05, "start", y);
          target = place(0.95, 0.95, "target", y);
          break;
        } catch (const InputError&) {
          if (attempt > 1000) throw;
        }
      }
    } else {
      start = place(0.02, 0.08, "start");
      target = place(0.92, 0.98, "target");
    }
    const double scale = 1.0 + p.speed_spread * (2.0 * u(rng) - 1.0);
    const Vec2 d = target - start;
    VehicleSpec v;
    v.id = fmt::format("V{}", i + 1);
    v.start = start;
    v.start_heading = std::atan2(d.y(), d.x()) + 0.8 * (u(rng) - 0.5);
    v.v_min = p.v_min * scale;
    v.v_max = p.v_max * scale;
    v.psi_dot_max = p.psi_dot_max;
    v.sensor_range = sensor;
    v.target = target;
    s.vehicles.push_back(v);
  }
  return s;
}

}  // namespace cti
