// One visual language: the palette compiled into the SVG figures is the package's
// palette.json, vehicles never take a threat's colour, and the figures and the replay page
// draw in the palette's colours (plus greys) only.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>

#include "core/model/scenario_io.hpp"
#include "core/simulation/simulator.hpp"
#include "experiments/figures/figures.hpp"
#include "experiments/figures/palette.hpp"
#include "experiments/figures/simulation_figures.hpp"
#include "experiments/records/simulation_hits.hpp"
#include "experiments/replay/replay_assets.hpp"
#include "experiments/replay/replay_data.hpp"
#include "formulations/builtin.hpp"

namespace cti {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

nlohmann::json palette_json() {
  std::ifstream in(std::string(CTI_SOURCE_DIR) + "/experiments/python/cti/figures/palette.json");
  return nlohmann::json::parse(in);
}

// A grey: #rgb or #rrggbb with equal channels.
bool is_grey(const std::string& hex) {
  const std::string h = lower(hex.substr(1));
  if (h.size() == 3) return h[0] == h[1] && h[1] == h[2];
  return h.size() == 6 && h.substr(0, 2) == h.substr(2, 2) && h.substr(2, 2) == h.substr(4, 2);
}

std::set<std::string> palette_colours() {
  const FigurePalette& p = figure_palette();
  std::set<std::string> out;
  for (const auto& c : p.vehicles) out.insert(lower(c));
  for (const auto& c : p.series) out.insert(lower(c));
  for (const auto* c : {&p.known_threat, &p.popup, &p.popup_edge, &p.hit, &p.failure, &p.reference}) out.insert(lower(*c));
  return out;
}

// Every #hex colour in `text` that is neither grey nor the palette's.
std::set<std::string> foreign_colours(const std::string& text) {
  static const std::regex hex("#[0-9a-fA-F]{6}\\b|#[0-9a-fA-F]{3}\\b");
  const std::set<std::string> known = palette_colours();
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), hex); it != std::sregex_iterator(); ++it) {
    const std::string c = lower(it->str());
    if (!is_grey(c) && !known.count(c)) out.insert(c);
  }
  return out;
}

TEST(FigurePalette, IsThePackagesPaletteJson) {
  const nlohmann::json j = palette_json();
  const FigurePalette& p = figure_palette();
  EXPECT_EQ(j["vehicles"].get<std::vector<std::string>>(), p.vehicles);
  EXPECT_EQ(j["series"].get<std::vector<std::string>>(), p.series);
  EXPECT_EQ(j["known_threat"], p.known_threat);
  EXPECT_EQ(j["popup"], p.popup);
  EXPECT_EQ(j["popup_edge"], p.popup_edge);
  EXPECT_EQ(j["hit"], p.hit);
  EXPECT_EQ(j["failure"], p.failure);
  EXPECT_EQ(j["reference"], p.reference);
}

TEST(FigurePalette, NoVehicleTakesAThreatsOrTheReferenceColour) {
  const FigurePalette& p = figure_palette();
  ASSERT_GE(p.vehicles.size(), 6u);
  for (size_t i = 0; i < 3 * p.vehicles.size(); ++i) {
    const std::string c = lower(vehicle_color(i));
    for (const std::string* other : {&p.known_threat, &p.popup, &p.popup_edge, &p.hit, &p.reference})
      EXPECT_NE(c, lower(*other)) << "vehicle " << i;
  }
  EXPECT_EQ(vehicle_color(0), vehicle_color(p.vehicles.size())) << "the colours cycle";
}

TEST(FigurePalette, TheSvgFiguresAndTheReplayUseNoOtherColour) {
  const Scenario s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  const TeamPlan plan = builtin_formulations().create("decoupled")->plan(s, PlanningState::initial(s));
  const std::string map = plan_map_figure(s, plan);
  EXPECT_EQ(foreign_colours(map), std::set<std::string>{});
  EXPECT_EQ(foreign_colours(coordination_figure(s, plan)), std::set<std::string>{});
  for (size_t i = 0; i < s.vehicles.size(); ++i)
    EXPECT_NE(lower(map).find(lower(vehicle_color(i))), std::string::npos) << "vehicle " << i << " drawn";
  EXPECT_NE(lower(map).find(lower(figure_palette().known_threat)), std::string::npos);

  SimulationOptions o = s.simulation;
  o.speed_scale = 10.0;
  o.latency = LatencyModel::Fixed;
  o.latency_s = 5.0;
  const SimulationResult r = simulate(s, *builtin_formulations().create("decoupled"), o);
  EXPECT_EQ(foreign_colours(simulation_map_figure(r)), std::set<std::string>{});
  EXPECT_EQ(foreign_colours(simulation_range_figure(r)), std::set<std::string>{});
  // The page is given the palette, and its script draws in it and in greys only.
  const nlohmann::json d = replay_data(r);
  EXPECT_EQ(d["palette"]["known_threat"], figure_palette().known_threat);
  EXPECT_EQ(d["palette"]["hit"], figure_palette().hit);
  EXPECT_EQ(d["vehicles"][1]["color"], vehicle_color(1));
  EXPECT_EQ(foreign_colours(std::string(replay_page_script())), std::set<std::string>{});
  static const std::regex rgba("rgba?\\(\\s*(\\d+)\\s*,\\s*(\\d+)\\s*,\\s*(\\d+)");
  const std::string js(replay_page_script());
  for (auto it = std::sregex_iterator(js.begin(), js.end(), rgba); it != std::sregex_iterator(); ++it)
    EXPECT_TRUE((*it)[1] == (*it)[2] && (*it)[2] == (*it)[3]) << "a colour outside the palette: " << it->str();
}

// The closed-loop map marks each hit its title counts: an x in the hit colour.
TEST(FigurePalette, TheSimulationMapMarksEveryHit) {
  const Scenario s = load_scenario(std::string(CTI_SOURCE_DIR) + "/experiments/scenarios/magicc_lab.yaml");
  SimulationOptions o = s.simulation;
  o.speed_scale = 10.0;
  o.latency = LatencyModel::Fixed;
  o.latency_s = 5.0;
  const SimulationResult r = simulate(s, *builtin_formulations().create("decoupled"), o);
  ASSERT_GT(r.total_hits, 0) << "the mission this test needs";
  const std::string svg = simulation_map_figure(r);
  size_t marks = 0;
  const std::string stroke = "stroke=\"" + figure_palette().hit + "\"";
  for (size_t at = 0; (at = svg.find(stroke, at)) != std::string::npos; ++at) ++marks;
  EXPECT_EQ(marks, static_cast<size_t>(r.total_hits));
  EXPECT_EQ(simulation_hits(r).size(), static_cast<size_t>(r.total_hits));
}

}  // namespace
}  // namespace cti
