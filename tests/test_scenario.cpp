#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/model/scenario_io.hpp"
#include "core/threats/cost_balance.hpp"

namespace cti {
namespace {

const std::string kValid = R"(name: small
field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}
weights: {w_L: 0.5, w_T: 2.0}
planner: {k: 4, m: 2, exposure: gauss_legendre}
threats:
  - {id: T1, position: [5, 5], lethal_radius: 0.5}
  - {id: P1, position: [6, 2], popup: {detect: scheduled, time: 12.5}}
  - {id: P2, position: [2, 6], popup: {detect: sensor}}
vehicles:
  - id: A
    start: [1, 1]
    heading_deg: 90
    v_min: 1.0
    v_max: 2.0
    psi_dot_max_deg: 10
    sensor_range: 1.5
    target: [9, 9]
)";

TEST(Scenario, ReadsAValidFileInSiUnits) {
  const Scenario s = load_scenario_from_string(kValid, "small.yaml");
  EXPECT_EQ(s.name, "small");
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_NEAR(s.vehicles[0].start_heading, M_PI / 2, 1e-15);
  EXPECT_NEAR(s.vehicles[0].psi_dot_max, 10 * M_PI / 180, 1e-15);
  EXPECT_EQ(s.planner.k, 4);
  EXPECT_EQ(s.planner.m, 2);
  EXPECT_EQ(s.planner.exposure.rule, ExposureRule::GaussLegendre);
  ASSERT_EQ(s.threats.size(), 3u);
  EXPECT_EQ(s.threats[1].detection, Detection::Scheduled);
  EXPECT_DOUBLE_EQ(s.threats[1].detect_time, 12.5);
  EXPECT_EQ(s.threats[2].detection, Detection::Sensor);
  EXPECT_EQ(s.known_threats().size(), 1u);
  EXPECT_DOUBLE_EQ(s.weights.v_ref_for(s.vehicles[0]), 1.5);
}

struct BadInputCase {
  std::string name;
  std::string from, to;   // text replacement applied to kValid
  int line;               // expected line, 1-based
  std::string key;        // expected key path
  std::string problem;    // expected substring of the problem
};

std::ostream& operator<<(std::ostream& os, const BadInputCase& c) { return os << c.name; }

class ScenarioBadInput : public testing::TestWithParam<BadInputCase> {};

TEST_P(ScenarioBadInput, NamesFileLineKeyAndProblem) {
  const BadInputCase& c = GetParam();
  std::string text = kValid;
  const auto pos = text.find(c.from);
  ASSERT_NE(pos, std::string::npos) << c.from;
  text.replace(pos, c.from.size(), c.to);
  try {
    load_scenario_from_string(text, "bad.yaml");
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(e.problem().find(c.problem), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml:" + std::to_string(c.line)), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioBadInput,
    testing::Values(
        BadInputCase{"MissingKey", "    v_max: 2.0\n", "", 10, "vehicles[0].v_max", "missing required key"},
        BadInputCase{"WrongType", "v_min: 1.0", "v_min: fast", 13, "vehicles[0].v_min", "expected a number"},
        BadInputCase{"NaN", "v_max: 2.0", "v_max: .nan", 14, "vehicles[0].v_max", "finite"},
        BadInputCase{"Infinity", "[9, 9]", "[9, .inf]", 17, "vehicles[0].target", "finite"},
        BadInputCase{"UnknownKeyWithSuggestion", "sensor_range: 1.5", "sensor_rnage: 1.5", 16,
                     "vehicles[0].sensor_rnage", "did you mean 'sensor_range'"},
        BadInputCase{"UnknownTopLevelKey", "name: small", "name: small\nplaner: {k: 3}", 2, "planer",
                     "unknown key"},
        BadInputCase{"NonPositiveVmin", "v_min: 1.0", "v_min: 0", 13, "vehicles[0].v_min", "must be > 0"},
        BadInputCase{"VminAboveVmax", "v_min: 1.0", "v_min: 3.0", 13, "vehicles[0].v_min", "must not exceed v_max"},
        BadInputCase{"NonPositiveHeadingRate", "psi_dot_max_deg: 10", "psi_dot_max_deg: -1", 15,
                     "vehicles[0].psi_dot_max_deg", "must be > 0"},
        BadInputCase{"BothHeadingRateKeys", "psi_dot_max_deg: 10", "psi_dot_max_deg: 10\n    psi_dot_max: 0.2", 15,
                     "vehicles[0].psi_dot_max_deg", "not both"},
        BadInputCase{"StartOutsideField", "start: [1, 1]", "start: [-1, 1]", 11, "vehicles[0].start",
                     "outside the field"},
        BadInputCase{"TargetInsideLethalRadius", "target: [9, 9]", "target: [5.2, 5.1]", 17,
                     "vehicles[0].target", "inside the lethal radius of threat 'T1'"},
        BadInputCase{"DuplicateThreatIds", "id: P2", "id: T1", 8, "threats[2].id", "duplicate threat id 'T1'"},
        BadInputCase{"NetworkLossOutOfRange", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {loss: 1.5}", 5, "network.loss", "in [0, 1)"},
        BadInputCase{"NetworkBadTopology", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {topology: mesh}", 5, "network.topology", "must be 'all-to-all', 'range' or 'edges'"},
        BadInputCase{"NetworkRangeWithoutRadius", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {topology: range}", 5, "network.topology", "needs 'range'"},
        BadInputCase{"NetworkNonPositiveRange", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {range: 0}", 5, "network.range", "must be > 0"},
        BadInputCase{"NetworkEdgeToAnUnknownVehicle", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {topology: edges, edges: [[A, Z]]}", 5, "network.edges[0]", "'Z' is not a vehicle"},
        BadInputCase{"NetworkEdgeNotAPair", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {topology: edges, edges: [[A]]}", 5, "network.edges", "not a pair of vehicle ids"},
        BadInputCase{"NetworkDelayRangeReversed", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {delay_s: 0.5, delay_max_s: 0.1}", 5, "network.delay_max_s", "must be >= delay_s"},
        BadInputCase{"NetworkNegativeBandwidth", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {bandwidth_bytes_per_s: -1}", 5, "network.bandwidth_bytes_per_s", "must be >= 0"},
        BadInputCase{"NetworkUnknownKey", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: 4, m: 2, exposure: gauss_legendre}\nnetwork: {los: 0.1}", 5, "network.los", "did you mean 'loss'"},
        BadInputCase{"BadPopupRule", "detect: sensor", "detect: radar", 8, "threats[2].popup.detect",
                     "must be 'sensor' or 'scheduled'"},
        BadInputCase{"BadExposureRule", "exposure: gauss_legendre", "exposure: simpson", 4, "planner.exposure",
                     "three_point"},
        BadInputCase{"NotAMapping", "field: {x_min: 0, y_min: 0, x_max: 10, y_max: 10}", "field: [0, 10]", 2,
                     "field", "expected a mapping"},
        BadInputCase{"MalformedYaml", "  - {id: T1, position: [5, 5], lethal_radius: 0.5}",
                     "  - {id: T1, position: [5, 5, lethal_radius: 0.5}", 6, "", "malformed YAML"},
        BadInputCase{"NegativeLengthScale", "weights: {w_L: 0.5, w_T: 2.0}",
                     "weights: {w_L: 0.5, w_T: 2.0, length_scale: -1}", 3, "weights.length_scale", "must be > 0"},
        BadInputCase{"Alias", "planner: {k: 4, m: 2, exposure: gauss_legendre}",
                     "planner: {k: &k 4, m: *k, exposure: gauss_legendre}", 4, "",
                     "aliases (*name) are not allowed"}),
    [](const testing::TestParamInfo<BadInputCase>& info) { return info.param.name; });

TEST(Scenario, LengthScaleGivesTheSIWeights) {
  // Lengths in units of l: w_L per l of path, exposure (length^-3) times l^3.
  std::string text = kValid;
  text.replace(text.find("weights: {w_L: 0.5, w_T: 2.0}"), 29, "weights: {w_L: 0.5, w_T: 2.0, w_F: 3.0, length_scale: 4}");
  const Scenario s = load_scenario_from_string(text, "scaled.yaml");
  EXPECT_DOUBLE_EQ(s.weights.w_L, 0.5 / 4.0);
  EXPECT_DOUBLE_EQ(s.weights.w_F, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.weights.w_T, 2.0 * 64.0);
  std::string bad = kValid;
  bad.replace(bad.find("weights: {w_L: 0.5, w_T: 2.0}"), 29, "weights: {w_L: 0.5, w_T: 2.0, length_scale: 1e40}");
  try {
    load_scenario_from_string(bad, "huge.yaml");
    FAIL() << "a length scale that overflows w_T was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "weights.length_scale");
    EXPECT_NE(e.problem().find("makes w_T 2e+120"), std::string::npos) << e.problem();
  }
}

TEST(Scenario, AStarThatIsNoAliasIsText) {
  // Only a real alias is refused: a '*' in a quoted string, a plain scalar or a comment is text.
  std::string text = kValid;
  text.replace(text.find("planner:"), 0, "# weights * 2, see *notes\n");
  text.replace(text.find("name: "), 0, "description: \"*starred* description\"\n");
  const Scenario s = load_scenario_from_string(text, "stars.yaml");
  EXPECT_EQ(s.description, "*starred* description");
}

TEST(Scenario, DuplicateVehicleIdsAreRejected) {
  std::string text = kValid + R"(  - {id: A, start: [2, 1], v_min: 1, v_max: 2, psi_dot_max: 0.2, target: [8, 9]}
)";
  try {
    load_scenario_from_string(text, "dup.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "vehicles[1].id");
    EXPECT_EQ(e.line(), 18);
    EXPECT_NE(e.problem().find("duplicate vehicle id 'A'"), std::string::npos);
  }
}

TEST(Scenario, ReadsTheNetworkSection) {
  const Scenario plain = load_scenario_from_string(kValid, "plain.yaml");
  EXPECT_EQ(plain.network.topology, NetworkTopology::AllToAll);  // the default: a perfect network
  EXPECT_EQ(plain.network.loss, 0.0);
  EXPECT_EQ(plain.network.bandwidth, 0.0);
  std::string text = kValid;
  text.replace(text.find("planner:"), 0,
               "network: {topology: range, range: 250, loss: 0.25, delay_s: 0.01, delay_max_s: 0.05, "
               "bandwidth_bytes_per_s: 1e5, seed: 7}\n");
  const Scenario s = load_scenario_from_string(text, "net.yaml");
  EXPECT_EQ(s.network.topology, NetworkTopology::Range);
  EXPECT_EQ(s.network.range, 250.0);
  EXPECT_EQ(s.network.loss, 0.25);
  EXPECT_EQ(s.network.delay_s, 0.01);
  EXPECT_EQ(s.network.delay_max_s, 0.05);
  EXPECT_TRUE(s.network.random_delay());
  EXPECT_EQ(s.network.bandwidth, 1e5);
  EXPECT_EQ(s.network.seed, 7u);
}

TEST(Scenario, MissingFileIsAnInputError) {
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), InputError);
}

// Every scenario shipped with the project must load.
TEST(Scenario, ShippedScenariosAreValid) {
  namespace fs = std::filesystem;
  int count = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(CTI_SOURCE_DIR) / "experiments" / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    Scenario s;
    EXPECT_NO_THROW(s = load_scenario(e.path().string()));
    // ... and say nothing that looks like a mistake.
    for (const InputWarning& w : s.warnings) ADD_FAILURE() << w.text();
    for (const InputWarning& w : cost_balance_warnings(s)) ADD_FAILURE() << w.text();
    ++count;
  }
  EXPECT_GE(count, 8);
}

}  // namespace
}  // namespace cti
