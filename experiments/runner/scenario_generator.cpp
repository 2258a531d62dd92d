#include "experiments/runner/scenario_generator.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/model/input_error.hpp"
#include "core/model/input_limits.hpp"

namespace cti {

GeneratorParams read_generator_params(const YamlMap& m) {
  GeneratorParams p;
  if (m.has("field")) {
    const Vec2 f = m.point("field");
    p.width = f.x(), p.height = f.y();
    if (!(p.width > 0.0) || !(p.height > 0.0))
      m.fail("field", fmt::format("width and height must be > 0, got [{:g}, {:g}]", p.width, p.height));
  }
  auto count = [&](const std::string& key, int fallback, int lo, double hi) {
    const int v = m.integer_or(key, fallback);
    if (v < lo) m.fail(key, fmt::format("must be >= {}, got {}", lo, v));
    if (v > hi) m.fail(key, fmt::format("must be at most {:g}, got {}", hi, v));
    return v;
  };
  p.threats = count("threats", p.threats, 0, limits::kMaxGeneratedThreats);
  p.popups = count("popups", p.popups, 0, limits::kMaxGeneratedThreats - p.threats);
  p.vehicles = count("vehicles", p.vehicles, 1, limits::kMaxVehicles);
  p.k = count("k", p.k, 1, limits::kMaxK);
  if (m.has("speed")) {
    const Vec2 v = m.point("speed");
    p.v_min = v.x(), p.v_max = v.y();
    if (!(p.v_min > 0.0) || p.v_max < p.v_min)
      m.fail("speed", fmt::format("must be [v_min, v_max] with 0 < v_min <= v_max, got [{:g}, {:g}]", p.v_min, p.v_max));
  }
  p.lethal_radius_spread = m.number_or("lethal_radius_spread", p.lethal_radius_spread);
  if (!(p.lethal_radius_spread >= 0.0 && p.lethal_radius_spread < 1.0))
    m.fail("lethal_radius_spread", fmt::format("must be in [0, 1), got {}", p.lethal_radius_spread));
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
  const Scenario s = random_scenario(p, seed, name);
  YAML::Node doc(YAML::NodeType::Map);
  doc["name"] = s.name;
  doc["description"] = s.description;
  YAML::Node field(YAML::NodeType::Map);
  field["x_min"] = num(s.field.x_min);
  field["y_min"] = num(s.field.y_min);
  field["x_max"] = num(s.field.x_max);
  field["y_max"] = num(s.field.y_max);
  doc["field"] = field;
  YAML::Node weights(YAML::NodeType::Map);
  weights["w_L"] = num(s.weights.w_L);
  weights["w_T"] = num(s.weights.w_T);
  doc["weights"] = weights;
  YAML::Node planner(YAML::NodeType::Map);
  planner["k"] = std::to_string(s.planner.k);
  doc["planner"] = planner;

  YAML::Node threats(YAML::NodeType::Sequence);
  for (const Threat& th : s.threats) {
    YAML::Node t(YAML::NodeType::Map);
    t["id"] = th.id;
    t["position"] = point_node(th.position);
    t["strength"] = num(th.strength);
    t["lethal_radius"] = num(th.lethal_radius);
    if (th.detection == Detection::Sensor) {
      YAML::Node pop(YAML::NodeType::Map);
      pop["detect"] = "sensor";
      t["popup"] = pop;
    }
    threats.push_back(t);
  }
  doc["threats"] = threats;

  YAML::Node vehicles(YAML::NodeType::Sequence);
  for (const VehicleSpec& vs : s.vehicles) {
    YAML::Node v(YAML::NodeType::Map);
    v["id"] = vs.id;
    v["start"] = point_node(vs.start);
    v["heading"] = num(vs.start_heading);
    v["v_min"] = num(vs.v_min);
    v["v_max"] = num(vs.v_max);
    v["psi_dot_max"] = num(vs.psi_dot_max);
    v["sensor_range"] = num(vs.sensor_range);
    v["target"] = point_node(vs.target);
    vehicles.push_back(v);
  }
  doc["vehicles"] = vehicles;
  return doc;
}

}  // namespace cti
