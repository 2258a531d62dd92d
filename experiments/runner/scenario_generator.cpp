#include "experiments/runner/scenario_generator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/model/scenario_io.hpp"

namespace cti {

bool GeneratorParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (!(width > 0.0) || !(height > 0.0)) return fail(fmt::format("field [{}, {}] must be positive", width, height));
  if (threats < 0) return fail(fmt::format("threats must be >= 0, got {}", threats));
  if (popups < 0) return fail(fmt::format("popups must be >= 0, got {}", popups));
  if (vehicles < 1) return fail(fmt::format("vehicles must be >= 1, got {}", vehicles));
  if (!(v_min > 0.0) || !(v_max >= v_min)) return fail(fmt::format("speed [{}, {}] must satisfy 0 < v_min <= v_max", v_min, v_max));
  if (!(speed_spread >= 0.0 && speed_spread < 1.0)) return fail(fmt::format("speed_spread must be in [0, 1), got {}", speed_spread));
  if (!(psi_dot_max > 0.0)) return fail(fmt::format("heading-rate limit must be > 0, got {}", psi_dot_max));
  if (!(lethal_radius >= 0.0)) return fail(fmt::format("lethal_radius must be >= 0, got {}", lethal_radius));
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

double GeneratorParams::w_T_or_default() const {
  if (w_T) return *w_T;
  const double area = (kBandHi - kBandLo) * width * height;
  const double a = std::sqrt(area / std::max(threats, 1));
  return std::max(w_L, 1.0) * std::pow(a, 4) / 32.0;
}

GeneratorParams read_generator_params(const YamlMap& m) {
  GeneratorParams p;
  if (m.has("field")) {
    const Vec2 f = m.point("field");
    p.width = f.x(), p.height = f.y();
    if (!(p.width > 0.0) || !(p.height > 0.0))
      m.fail("field", fmt::format("width and height must be > 0, got [{:g}, {:g}]", p.width, p.height));
  }
  auto count = [&](const std::string& key, int fallback, int lo) {
    const int v = m.integer_or(key, fallback);
    if (v < lo) m.fail(key, fmt::format("must be >= {}, got {}", lo, v));
    return v;
  };
  p.threats = count("threats", p.threats, 0);
  p.popups = count("popups", p.popups, 0);
  p.vehicles = count("vehicles", p.vehicles, 1);
  p.k = count("k", p.k, 1);
  if (m.has("speed")) {
    const Vec2 v = m.point("speed");
    p.v_min = v.x(), p.v_max = v.y();
    if (!(p.v_min > 0.0) || p.v_max < p.v_min)
      m.fail("speed", fmt::format("must be [v_min, v_max] with 0 < v_min <= v_max, got [{:g}, {:g}]", p.v_min, p.v_max));
  }
  p.speed_spread = m.number_or("speed_spread", p.speed_spread);
  if (!(p.speed_spread >= 0.0 && p.speed_spread < 1.0))
    m.fail("speed_spread", fmt::format("must be in [0, 1), got {}", p.speed_spread));
  if (m.has("psi_dot_max") && m.has("psi_dot_max_deg"))
    m.fail("psi_dot_max_deg", "give either 'psi_dot_max' (rad/s) or 'psi_dot_max_deg', not both");
  if (m.has("psi_dot_max_deg")) p.psi_dot_max = m.number("psi_dot_max_deg") * M_PI / 180.0;
  p.psi_dot_max = m.number_or("psi_dot_max", p.psi_dot_max);
  m.number_or("psi_dot_max_deg", 0.0);  // a known key
  if (!(p.psi_dot_max > 0.0))
    m.fail(m.has("psi_dot_max_deg") ? "psi_dot_max_deg" : "psi_dot_max", "heading-rate limit must be > 0");
  auto non_negative = [&](const std::string& key, double fallback) {
    const double v = m.number_or(key, fallback);
    if (v < 0.0) m.fail(key, fmt::format("must be >= 0, got {}", v));
    return v;
  };
  p.lethal_radius = non_negative("lethal_radius", p.lethal_radius);
  p.strength = m.number_or("strength", p.strength);
  if (!(p.strength > 0.0)) m.fail("strength", fmt::format("must be > 0, got {}", p.strength));
  p.sensor_range = non_negative("sensor_range", p.sensor_range);
  const std::string crossing = m.string_or("crossing", "any");
  if (crossing != "any" && crossing != "straight")
    m.fail("crossing", fmt::format("must be 'any' or 'straight', got '{}'", crossing));
  p.straight = crossing == "straight";
  p.w_L = non_negative("w_L", p.w_L);
  if (const auto wt = m.optional_number("w_T")) {
    if (*wt < 0.0) m.fail("w_T", fmt::format("must be >= 0, got {}", *wt));
    p.w_T = *wt;
  }
  if (p.w_L + p.w_T_or_default() <= 0.0) m.fail("w_L", "at least one of w_L, w_T must be positive");
  m.reject_unknown_keys();
  std::string why;
  if (!p.IsValid(&why)) throw InputError(m.file(), m.line(), "generator", why);
  return p;
}

namespace {

std::string num(double v) { return fmt::format("{:.17g}", v); }

YAML::Node point_node(const Vec2& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  n.push_back(num(p.x()));
  n.push_back(num(p.y()));
  return n;
}

}  // namespace

YAML::Node generate_scenario_document(const GeneratorParams& p, unsigned seed, const std::string& name) {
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
  const double clear = 2.0 * p.lethal_radius + 0.01 * std::min(w, h);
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

  YAML::Node doc(YAML::NodeType::Map);
  doc["name"] = name;
  doc["description"] = fmt::format(
      "generated: {} threats, {} pop-ups, {} vehicles in a {:g} m x {:g} m field, seed {}", p.threats, p.popups,
      p.vehicles, w, h, seed);
  YAML::Node field(YAML::NodeType::Map);
  field["x_min"] = "0";
  field["y_min"] = "0";
  field["x_max"] = num(w);
  field["y_max"] = num(h);
  doc["field"] = field;
  YAML::Node weights(YAML::NodeType::Map);
  weights["w_L"] = num(p.w_L);
  weights["w_T"] = num(p.w_T_or_default());
  doc["weights"] = weights;
  YAML::Node planner(YAML::NodeType::Map);
  planner["k"] = std::to_string(p.k);
  doc["planner"] = planner;

  const double sensor = p.sensor_range > 0.0 ? p.sensor_range : 4.5 * p.lethal_radius;
  YAML::Node threats(YAML::NodeType::Sequence);
  for (int j = 0; j < p.threats + p.popups; ++j) {
    YAML::Node t(YAML::NodeType::Map);
    const bool popup = j >= p.threats;
    t["id"] = popup ? fmt::format("P{}", j - p.threats + 1) : fmt::format("T{}", j + 1);
    t["position"] = point_node(threat_pos[j]);
    t["strength"] = num(p.strength);
    t["lethal_radius"] = num(p.lethal_radius);
    if (popup) {
      YAML::Node pop(YAML::NodeType::Map);
      pop["detect"] = "sensor";
      t["popup"] = pop;
    }
    threats.push_back(t);
  }
  doc["threats"] = threats;

  YAML::Node vehicles(YAML::NodeType::Sequence);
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
    const double heading = std::atan2(d.y(), d.x()) + 0.8 * (u(rng) - 0.5);
    YAML::Node v(YAML::NodeType::Map);
    v["id"] = fmt::format("V{}", i + 1);
    v["start"] = point_node(start);
    v["heading"] = num(heading);
    v["v_min"] = num(p.v_min * scale);
    v["v_max"] = num(p.v_max * scale);
    v["psi_dot_max"] = num(p.psi_dot_max);
    v["sensor_range"] = num(sensor);
    v["target"] = point_node(target);
    vehicles.push_back(v);
  }
  doc["vehicles"] = vehicles;
  return doc;
}

Scenario generate_scenario(const GeneratorParams& p, unsigned seed, const std::string& name) {
  return scenario_from_yaml(generate_scenario_document(p, seed, name), "<generated " + name + ">");
}

}  // namespace cti
