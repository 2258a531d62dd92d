#include "core/model/scenario_warnings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "core/model/number_text.hpp"
#include "core/model/yaml_document.hpp"
#include "core/model/yaml_fields.hpp"

namespace cti {

namespace {

constexpr double kFullTurn = 2.0 * M_PI;

// The number written under vehicles[index].key, when it is one.
std::optional<double> written_number(const YamlNode& root, size_t index, const char* key) {
  const YamlNode v = root["vehicles"][index][key];
  return v.IsScalar() ? parse_number(v.Scalar()) : std::nullopt;
}

// "T3, T4 and 12 more" for a list of ids.
std::string some_ids(const std::vector<std::string>& ids) {
  std::string out;
  const size_t shown = std::min<size_t>(ids.size(), 3);
  for (size_t i = 0; i < shown; ++i) out += (i == 0 ? "" : ", ") + ids[i];
  if (ids.size() > shown) out += fmt::format(" and {} more", ids.size() - shown);
  return out;
}

}  // namespace

std::vector<InputWarning> probable_mistakes(const Scenario& s, const YamlNode& root) {
  std::vector<InputWarning> out;
  const std::string& file = s.source_file;
  auto warn = [&](const std::string& key, std::string problem) {
    out.push_back({file, line_of_key_path(root, key), key, std::move(problem)});
  };

  // Degrees written in radian keys: a heading of 90 or a turn rate of 15 is valid in radians
  // and almost never meant.
  for (size_t i = 0; i < s.vehicles.size(); ++i) {
    const std::string v = fmt::format("vehicles[{}]", i);
    if (const auto h = written_number(root, i, "heading"); h && std::abs(*h) > kFullTurn)
      warn(v + ".heading",
           fmt::format("{:g} rad is more than a full turn; an angle in degrees goes in heading_deg", *h));
    if (const auto p = written_number(root, i, "psi_dot_max"); p && *p > kFullTurn)
      warn(v + ".psi_dot_max",
           fmt::format("{:g} rad/s is more than a full turn per second; a rate in degrees per second goes "
                       "in psi_dot_max_deg",
                       *p));
  }

  // A pop-up detected by sensor when no vehicle has a sensor never appears.
  const bool any_sensor = std::any_of(s.vehicles.begin(), s.vehicles.end(),
                                      [](const VehicleSpec& v) { return v.sensor_range > 0.0; });
  std::vector<std::string> unseen;
  size_t first_unseen = 0;
  for (size_t j = 0; j < s.threats.size(); ++j)
    if (s.threats[j].detection == Detection::Sensor && !any_sensor) {
      if (unseen.empty()) first_unseen = j;
      unseen.push_back(s.threats[j].id);
    }
  if (!unseen.empty())
    warn(fmt::format("threats[{}].popup.detect", first_unseen),
         fmt::format("no vehicle has a sensor_range, so the sensor pop-up{} {} can never be detected "
                     "(give the vehicles a sensor_range, or use detect: scheduled)",
                     unseen.size() == 1 ? "" : "s", some_ids(unseen)));

  // A threat without a lethal radius can never hit anything; it is usually a forgotten key.
  std::vector<std::string> harmless;
  size_t first_harmless = 0;
  for (size_t j = 0; j < s.threats.size(); ++j)
    if (!(s.threats[j].lethal_radius > 0.0)) {
      if (harmless.empty()) first_harmless = j;
      harmless.push_back(s.threats[j].id);
    }
  if (!harmless.empty()) {
    const bool given = [&] {
      return static_cast<bool>(root["threats"][first_harmless]["lethal_radius"]);
    }();
    warn(fmt::format("threats[{}]{}", first_harmless, given ? ".lethal_radius" : ""),
         fmt::format("the lethal radius of {} is {}: nothing can be hit by {} ({} exposure still counts)",
                     some_ids(harmless), given ? "0" : "not given, so 0",
                     harmless.size() == 1 ? "it" : "them", harmless.size() == 1 ? "its" : "their"));
  }

  // The reference speed weighs time and fuel; outside a vehicle's range it is a speed that
  // vehicle cannot fly.
  if (s.weights.v_ref) {
    for (const VehicleSpec& v : s.vehicles)
      if (*s.weights.v_ref < v.v_min || *s.weights.v_ref > v.v_max) {
        warn("weights.v_ref", fmt::format("{:g} m/s is outside vehicle {}'s speed range [{:g}, {:g}] m/s",
                                          *s.weights.v_ref, v.id, v.v_min, v.v_max));
        break;
      }
  }
  return out;
}

}  // namespace cti
