// "The plan is the flight", property-tested: random missions across the hard regimes (turn
// radius from 0.02 to 1 times the threat spacing, tight and wide speed ranges, extension on
// and off, w_F = 0 and > 0) are planned, and every plan is walked on its trajectory with
// checks of its own (not plan_check's): continuity, turn radius, length = speed x time,
// arrival at theta*, end at the target, distance to every threat, and the reported exposure
// against an independent adaptive quadrature. A mission either plans and passes, or fails
// with a PlanningError; the failing scenario's parameters are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>
#include <variant>

#include "core/model/planning_error.hpp"
#include "core/model/random_scenario.hpp"
#include "core/model/scenario_io.hpp"
#include "core/trajectory/flown_path.hpp"
#include "formulations/decoupled.hpp"
#include "plan_walk.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

struct Regime {
  double radius_over_spacing;
  double speed_ratio;  // v_max / v_min
  bool extension;
  double w_F;
};

std::string describe(const RandomScenarioParams& p, unsigned seed, const Regime& r) {
  std::ostringstream o;
  o << "seed " << seed << ": " << p.threats << " threats, " << p.vehicles << " vehicles, speeds [" << p.v_min << ", "
    << p.v_max << "], psi_dot_max " << p.psi_dot_max << " (R / spacing " << r.radius_over_spacing << "), extension "
    << (r.extension ? "on" : "off") << ", w_F " << r.w_F << ", k " << p.k;
  return o.str();
}

// Walks every vehicle's trajectory of `plan` with the tests' own checks (plan_walk.hpp, shared
// with the fuzz driver); returns the number of loiter loops flown.
int walk_plan(const Scenario& s, const PlanningState& st, const TeamPlan& plan, const std::string& tag) {
  const testing_support::WalkResult r = testing_support::walk_plan(s, st, plan);
  EXPECT_TRUE(r.ok()) << tag << ": " << r.summary();
  return r.loops;
}

TEST(PlanIsTheFlight, RandomMissionsAcrossTheHardRegimes) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int planned = 0, refused = 0, loops = 0;
  const int trials = 48;
  for (int trial = 0; trial < trials; ++trial) {
    RandomScenarioParams p;
    p.threats = 20 + trial % 5 * 6;
    p.vehicles = 2 + trial % 3;
    p.k = 4;
    p.lethal_radius = 2.0;
    const double spacing = std::sqrt(p.width * p.height / p.threats);
    Regime r;
    r.radius_over_spacing = std::pow(10.0, std::log10(0.02) + (0.0 - std::log10(0.02)) * u(rng));
    r.speed_ratio = trial % 2 ? 1.001 : 1.5;
    r.extension = trial % 4 < 2;
    r.w_F = trial % 3 == 0 ? 0.3 : 0.0;
    p.v_min = 1.0;
    p.v_max = r.speed_ratio;
    p.psi_dot_max = p.v_max / (r.radius_over_spacing * spacing);
    const unsigned seed = 100 + trial;
    Scenario s = random_scenario(p, seed, "property-" + std::to_string(trial));
    s.planner.allow_extension = r.extension;
    s.weights.w_F = r.w_F;
    validate_scenario(s);
    const std::string tag = describe(p, seed, r);
    const PlanningState st = PlanningState::initial(s);
    TeamPlan plan;
    try {
      plan = DecoupledFormulation().plan(s, st);
    } catch (const PlanningError& e) {
      ++refused;  // an honest refusal: exit 3 at the command line
      std::cout << "refused (" << tag << "): " << std::string(e.what()).substr(0, 160) << "\n";
      continue;
    }
    ++planned;
    loops += walk_plan(s, st, plan, tag);
  }
  std::cout << planned << " of " << trials << " random missions planned (every plan passed the walk), " << refused
            << " refused with a planning error; " << loops << " loiter loops flown\n";
  // The sample must exercise both outcomes and the extension.
  EXPECT_GT(planned, trials / 2);
  EXPECT_GT(loops, 0);
}


// The shipped scenarios, at their own speeds and at 3 and 10 times them (the turn radius grows
// with the speed until it is comparable to the threat spacing): each plans and passes the walk
// or is refused with a PlanningError.
TEST(PlanIsTheFlight, ShippedScenariosAtOneThreeAndTenTimesTheirSpeed) {
  const std::vector<std::string> files = {
      "experiments/scenarios/magicc_lab.yaml", "experiments/scenarios/magicc_full_scale.yaml",
      "experiments/scenarios/degenerate/collinear_threats.yaml", "experiments/scenarios/degenerate/duplicate_threats.yaml",
      "experiments/scenarios/degenerate/no_threats.yaml", "experiments/scenarios/degenerate/one_threat.yaml",
      "experiments/scenarios/degenerate/two_threats.yaml", "experiments/scenarios/degenerate/walled_target.yaml"};
  int planned = 0, refused = 0;
  for (const std::string& f : files) {
    for (double scale : {1.0, 3.0, 10.0}) {
      Scenario s = load_scenario(testing_support::source_path(f));
      for (VehicleSpec& v : s.vehicles) v.v_min *= scale, v.v_max *= scale;
      validate_scenario(s);
      const std::string tag = f + " at " + std::to_string(scale) + "x speed";
      const PlanningState st = PlanningState::initial(s);
      TeamPlan plan;
      try {
        plan = DecoupledFormulation().plan(s, st);
      } catch (const PlanningError& e) {
        ++refused;
        std::cout << "refused (" << tag << "): " << std::string(e.what()).substr(0, 200) << "\n";
        continue;
      }
      ++planned;
      walk_plan(s, st, plan, tag);
    }
  }
  std::cout << planned << " shipped scenario x speed cases planned and walked, " << refused << " refused\n";
  EXPECT_GE(planned, 10);
}

}  // namespace
}  // namespace cti
