// A refusal is a claim and a plan is the optimum, property-tested on random missions across
// the hard regimes (turn radius 0.02 to 1 times the threat spacing, lethal radius 0.1 to 0.6
// times it, tight and wide speed ranges, extension on and off):
// - every "no safe path" refusal is checked against the tests' own curvature-bounded search
//   (reachability_oracle.hpp, Dubins links over a lattice; no code shared with the planner's
//   fallback): where it finds a safe flyable path the refusal is false;
// - every "no common TOT" refusal is checked against the same search: where the paths it
//   finds for the vehicles (the shortest, and with extension on the shortest through a
//   loiter loop, flown once or more), each at some speed in range, share a time, the refusal
//   is false (one-sided: it does not try detours or other lengthenings);
// - at turn radius = threat spacing with extension on, where loops seldom fit, every "no
//   common TOT" refusal is checked against every length the independent lattice holds for
//   each vehicle (reachable_lengths: any safe curvature-bounded path, however it wanders),
//   those that say "not a proof" (a search stopped at its budget) counted and bounded;
// - every plan passes the walk of plan_walk.hpp, the field included;
// - more loop counts than the planner offers find no cheaper team;
// - the team cost does not rise with k on nested candidate lists;
// - every formulation plans a mission whose team-feasible set is a single point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

#include "core/coordination/team_tot.hpp"
#include "core/model/planning_error.hpp"
#include "core/model/random_scenario.hpp"
#include "core/model/scenario_io.hpp"
#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/decoupled.hpp"
#include "formulations/independent.hpp"
#include "plan_walk.hpp"
#include "reachability_oracle.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

struct Mission {
  Scenario scenario;
  std::string tag;
};

// Mission `trial` of the regimes above, from the one generator.
Mission regime_mission(int trial, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomScenarioParams p;
  p.threats = 30;
  p.vehicles = 2 + trial % 3;
  p.k = 6;
  const double spacing = std::sqrt(p.width * p.height / p.threats);
  const double radius_ratio = std::pow(10.0, std::log10(0.02) + (0.0 - std::log10(0.02)) * u(rng));
  const double lethal_ratio = 0.1 + 0.5 * u(rng);
  const double speed_ratio = trial % 2 ? 1.02 : 1.5;
  const bool extension = trial % 4 < 2;
  p.lethal_radius = lethal_ratio * spacing;
  p.v_min = 1.0;
  p.v_max = speed_ratio;
  p.psi_dot_max = p.v_max / (radius_ratio * spacing);
  const unsigned seed = 500 + static_cast<unsigned>(trial);
  Mission m;
  std::ostringstream o;
  o << "seed " << seed << ": " << p.threats << " threats, " << p.vehicles << " vehicles, R / spacing " << radius_ratio
    << ", lethal / spacing " << lethal_ratio << ", v_max / v_min " << speed_ratio << ", extension "
    << (extension ? "on" : "off");
  m.tag = o.str();
  try {
    m.scenario = random_scenario(p, seed, "completeness-" + std::to_string(trial));
  } catch (const std::exception& e) {
    m.tag += std::string(" (not generated: ") + e.what() + ")";
    return m;
  }
  m.scenario.planner.allow_extension = extension;
  return m;
}

testing_support::OracleOptions oracle_options(const Scenario& s, const VehicleSpec& v) {
  testing_support::OracleOptions o;
  o.radius = v.v_max / v.psi_dot_max;
  o.clearance_margin = s.planner.clearance_margin;
  o.capture_radius = s.capture_radius_of(v);
  o.keep_in_field = !s.planner.allow_leaving_field;
  o.headings = 16;
  return o;
}

TEST(Completeness, NoSafePathRefusalsAreConfirmedByAnIndependentSearch) {
  std::mt19937 rng(2027);
  int planned = 0, no_path = 0, no_tot = 0, generated = 0, confirmed = 0;
  const int trials = 48;
  for (int trial = 0; trial < trials; ++trial) {
    Mission m = regime_mission(trial, rng);
    if (m.scenario.vehicles.empty()) continue;
    ++generated;
    const Scenario& s = m.scenario;
    validate_scenario(s);
    const PlanningState st = PlanningState::initial(s);
    try {
      const TeamPlan plan = DecoupledFormulation().plan(s, st);
      ++planned;
      const testing_support::WalkResult w = testing_support::walk_plan(s, st, plan);
      EXPECT_TRUE(w.ok()) << m.tag << ": " << w.summary();
    } catch (const PlanningError& e) {
      const std::string what = e.what();
      bool named = false;
      for (const VehicleSpec& v : s.vehicles) {
        if (what.find("vehicle " + v.id + " has no safe path") == std::string::npos) continue;
        named = true;
        const testing_support::OracleResult r =
            testing_support::find_safe_flyable_path(v.start, v.start_heading, v.target, st.known_threats, s.field,
                                                    oracle_options(s, v));
        EXPECT_FALSE(r.found) << m.tag << ": the planner says vehicle " << v.id
                              << " has no safe path, the independent search found one (" << r.describe()
                              << "); the refusal: " << what;
        if (!r.found) ++confirmed;
      }
      if (named) {
        ++no_path;
      } else {
        // The other refusal: no common TOT, which extension (when on) could not reach. The
        // independent search's shortest path of every vehicle, flown at any speed in range,
        // spans [L / v_max, L / v_min]; with extension on, so does its shortest path through
        // a loiter loop of radius R, flown with 1, 2, ... loops. Where those spans share a
        // time for every vehicle, that plan exists and the refusal is false.
        EXPECT_NE(what.find("no common time-over-target"), std::string::npos) << m.tag << ": " << what;
        std::vector<std::pair<double, double>> common{{-INFINITY, INFINITY}};
        std::string spans;
        for (const VehicleSpec& v : s.vehicles) {
          std::vector<std::pair<double, double>> own;
          testing_support::OracleOptions oo = oracle_options(s, v);
          const testing_support::OracleResult r =
              testing_support::find_safe_flyable_path(v.start, v.start_heading, v.target, st.known_threats, s.field, oo);
          if (r.found) own.push_back({r.length / v.v_max, r.length / v.v_min});
          if (s.planner.allow_extension) {
            oo.through_loop = true;
            const testing_support::OracleResult l =
                testing_support::find_safe_flyable_path(v.start, v.start_heading, v.target, st.known_threats, s.field, oo);
            const double loop = 2.0 * M_PI * oo.radius;
            // 200 loop counts: far past the times any other vehicle reaches.
            for (int n = 0; l.found && n < 200; ++n) own.push_back({(l.length + n * loop) / v.v_max, (l.length + n * loop) / v.v_min});
            if (l.found) spans += " " + v.id + " through a loop: " + std::to_string(l.length) + " m;";
          }
          if (r.found) spans += " " + v.id + ": " + std::to_string(r.length) + " m;";
          std::vector<std::pair<double, double>> next;
          for (const auto& a : common)
            for (const auto& b : own)
              if (std::max(a.first, b.first) <= std::min(a.second, b.second))
                next.push_back({std::max(a.first, b.first), std::min(a.second, b.second)});
          common = std::move(next);
        }
        EXPECT_TRUE(common.empty()) << m.tag << ": the planner finds no common TOT, but the independent search's "
                                    << "paths all make " << (common.empty() ? 0.0 : common.front().first) << " s ("
                                    << spans << "); the refusal: " << what;
        ++no_tot;
      }
      std::cout << "refused (" << m.tag << "): " << what.substr(0, 200) << "\n";
    }
  }
  std::cout << generated << " missions: " << planned << " planned, " << no_path << " refused for want of a safe path ("
            << confirmed << " vehicles confirmed by the independent search), " << no_tot
            << " for want of a common TOT\n";
  EXPECT_GT(planned, generated / 2);
}

// The hardest regime for timing: turn radius equal to the threat spacing, lethal radius 0.25
// to 0.4 of it, extension on. Where loops seldom fit, a refusal for want of a common TOT is
// checked against every length the independent lattice holds for each vehicle (any
// curvature-bounded safe path, however it wanders; reachable_lengths), within a horizon of
// twice the slowest vehicle's shortest time: where the spans [L / v_max, L / v_min] of those
// lengths share a time for all vehicles, a plan existed and the refusal is false. A refusal
// whose length search stopped at its budget says "not a proof": it is checked the same way
// and counted, and their number is bounded.
TEST(Completeness, NoCommonTotRefusalsWithExtensionAreConfirmedByEveryPathLength) {
  std::mt19937 rng(4051);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int planned = 0, refused = 0, no_tot = 0, generated = 0, unproven = 0, unproven_false = 0;
  for (int trial = 0; trial < 160; ++trial) {
    RandomScenarioParams p;
    p.threats = 30;
    p.vehicles = 2 + trial % 2;
    p.k = 10;
    const double spacing = std::sqrt(p.width * p.height / p.threats);
    const double lethal_ratio = 0.25 + 0.15 * u(rng);
    p.lethal_radius = lethal_ratio * spacing;
    p.v_min = 1.0;
    p.v_max = trial % 3 == 0 ? 1.02 : 1.3;
    p.psi_dot_max = p.v_max / spacing;
    const unsigned seed = 9000 + static_cast<unsigned>(trial);
    std::ostringstream tag;
    tag << "seed " << seed << ": " << p.vehicles << " vehicles, R = spacing = " << spacing << " m, lethal / spacing "
        << lethal_ratio << ", v_max " << p.v_max;
    Scenario s;
    try {
      s = random_scenario(p, seed, "timing-" + std::to_string(trial));
    } catch (const std::exception&) {
      continue;
    }
    s.planner.allow_extension = true;
    validate_scenario(s);
    ++generated;
    const PlanningState st = PlanningState::initial(s);
    try {
      const TeamPlan plan = DecoupledFormulation().plan(s, st);
      ++planned;
      const testing_support::WalkResult w = testing_support::walk_plan(s, st, plan);
      EXPECT_TRUE(w.ok()) << tag.str() << ": " << w.summary();
      continue;
    } catch (const PlanningError& e) {
      ++refused;
      const std::string what = e.what();
      if (what.find("no common time-over-target") == std::string::npos) {
        // The other refusal: a vehicle with no safe path, which the independent search must confirm.
        bool named = false;
        for (const VehicleSpec& v : s.vehicles) {
          if (what.find("vehicle " + v.id + " has no safe path") == std::string::npos) continue;
          named = true;
          const testing_support::OracleResult r = testing_support::find_safe_flyable_path(
              v.start, v.start_heading, v.target, st.known_threats, s.field, oracle_options(s, v));
          EXPECT_FALSE(r.found) << tag.str() << ": the planner says vehicle " << v.id
                                << " has no safe path, the independent search found one (" << r.describe() << ")";
        }
        EXPECT_TRUE(named) << tag.str() << ": " << what;
        continue;
      }
      ++no_tot;
      double horizon = 0.0;
      std::vector<double> shortest;
      for (const VehicleSpec& v : s.vehicles) {
        const testing_support::OracleResult r = testing_support::find_safe_flyable_path(
            v.start, v.start_heading, v.target, st.known_threats, s.field, oracle_options(s, v));
        shortest.push_back(r.found ? r.length : INFINITY);
        horizon = std::max(horizon, 2.0 * (r.found ? r.length : 0.0) / v.v_min);
      }
      // A refusal whose length search stopped at its budget says so ("not a proof"); only
      // the others claim that no plan exists, and those must hold. The unproven ones are
      // counted, each checked the same way, and bounded below.
      const bool claimed = what.find("not a proof") == std::string::npos;
      if (!claimed) ++unproven;
      if (std::any_of(shortest.begin(), shortest.end(), [](double L) { return std::isinf(L); })) {
        // The independent search has no path for some vehicle: no plan by it either.
        if (!claimed) std::cout << "unproven refusal (" << tag.str() << "): the independent search finds no safe path for a vehicle\n";
        continue;
      }
      std::vector<std::pair<double, double>> common{{-INFINITY, INFINITY}};
      std::string spans;
      for (const VehicleSpec& v : s.vehicles) {
        const double most = v.v_max * horizon;
        const testing_support::ReachableLengths r = testing_support::reachable_lengths(
            v.start, v.start_heading, v.target, st.known_threats, s.field, oracle_options(s, v), most,
            std::max(0.25, most / 1000.0));
        std::vector<std::pair<double, double>> next;
        for (double L : r.lengths)
          for (const auto& a : common) {
            const double lo = std::max(a.first, L / v.v_max), hi = std::min(a.second, L / v.v_min);
            if (lo <= hi) next.push_back({lo, hi});
          }
        common = std::move(next);
        spans += " " + v.id + ": " + std::to_string(r.lengths.size()) + " lengths from " +
                 (r.lengths.empty() ? std::string("-") : std::to_string(r.lengths.front())) + " m;";
        if (common.empty()) break;
      }
      if (claimed) {
        EXPECT_TRUE(common.empty()) << tag.str() << ": the planner finds no common TOT, but the independent lattice has "
                                    << "paths for every vehicle that arrive at " << (common.empty() ? 0.0 : common.front().first)
                                    << " s (" << spans << "); the refusal: " << what;
      } else {
        if (!common.empty()) ++unproven_false;
        std::cout << "unproven refusal (" << tag.str() << "): the independent lattice "
                  << (common.empty() ? "finds no common time either" : "has a plan at " + std::to_string(common.front().first) + " s")
                  << "\n";
      }
      std::cout << "refused (" << tag.str() << "): " << what.substr(0, 160) << "\n";
    }
  }
  std::cout << generated << " missions at R = spacing with extension: " << planned << " planned, " << refused
            << " refused, " << no_tot << " of them for want of a common TOT (" << unproven
            << " unproven: a length search stopped at its budget; " << unproven_false
            << " of those had a plan by the independent lattice)\n";
  EXPECT_GT(planned, generated / 3);
  // No refusal where the independent lattice has a plan, proven or not. Measured: 2 unproven
  // refusals of 160 missions: for seed 9093 the lattice finds no common time either, for
  // seed 9064 no safe path for one vehicle. More is a regression of the length search.
  EXPECT_EQ(unproven_false, 0);
  EXPECT_LE(unproven, 2);
}

// The plan's functions with every loop flown up to three times as often as offered: the
// exact team optimum over them is no cheaper.
TEST(Completeness, MoreLoopCountsFindNoCheaperTeam) {
  int checked = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    Scenario s = testing_support::random_scenario(seed, 25, 2 + seed % 3, 4);
    s.planner.allow_extension = true;
    if (seed % 2) s.weights.w_F = 0.2;
    const PlanningState st = PlanningState::initial(s);
    TeamPlan plan;
    try {
      plan = DecoupledFormulation().plan(s, st);
    } catch (const PlanningError&) {
      continue;
    }
    std::vector<CoordinationFunction> more;
    for (size_t i = 0; i < plan.coordination.size(); ++i) {
      const CoordinationFunction& f = plan.coordination[i];
      const VehicleSpec& spec = s.vehicles[i];
      std::vector<CoordinationPiece> pieces = f.pieces();
      for (const CoordinationPiece& p : f.pieces()) {
        if (!p.extension || !p.loop) continue;
        const auto base = std::find_if(f.pieces().begin(), f.pieces().end(), [&](const CoordinationPiece& q) {
          return !q.extension && q.candidate == p.candidate;
        });
        ASSERT_NE(base, f.pieces().end());
        for (int n = p.loops + 1; n <= 3 * p.loops + 3; ++n)
          pieces.push_back(looped_piece(*base, spec, cost_parameters(s, spec), f.t0(), *p.loop, n));
      }
      more.emplace_back(f.vehicle(), f.t0(), std::move(pieces));
    }
    const TotSolution wider = solve_team_tot(more, TotMethod::Exact);
    ASSERT_TRUE(wider.report.ok());
    EXPECT_GE(wider.team_cost, plan.team_cost * (1.0 - 1e-9)) << "seed " << seed;
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

// Candidate lists of the k-best search are nested in k; the plan's cost then never rises.
TEST(Completeness, TeamCostDoesNotRiseWithK) {
  int compared = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    double previous = INFINITY;
    std::vector<std::vector<CandidatePath>> previous_candidates;
    for (int k : {1, 2, 4, 8, 16}) {
      Scenario s = testing_support::random_scenario(seed, 25, 3, k);
      s.planner.allow_extension = true;
      const PlanningState st = PlanningState::initial(s);
      TeamPlan plan;
      try {
        plan = DecoupledFormulation().plan(s, st);
      } catch (const PlanningError&) {
        previous = INFINITY;
        previous_candidates.clear();
        continue;
      }
      bool nested = !previous_candidates.empty();
      for (size_t i = 0; nested && i < previous_candidates.size(); ++i) {
        const auto& a = previous_candidates[i];
        const auto& b = plan.candidates[i];
        nested = a.size() <= b.size();
        for (size_t c = 0; nested && c < a.size(); ++c)
          nested = a[c].waypoints == b[c].waypoints && !a[c].from_search && !b[c].from_search;
      }
      if (nested) {
        EXPECT_LE(plan.team_cost, previous * (1.0 + 1e-9)) << "seed " << seed << ", k = " << k;
        ++compared;
      }
      previous = plan.team_cost;
      previous_candidates = plan.candidates;
    }
  }
  EXPECT_GE(compared, 20);
}

// Two vehicles whose TOT ranges meet in one point: A flies 7.3 m at [0.73, 1] m/s (TOTs
// [7.3, 10] s), B 13.7 m at [1, 13.7 / 10] m/s (TOTs [10, 13.7] s).
TEST(Completeness, EveryFormulationPlansASinglePointFeasibleSet) {
  const char* const yaml = R"(
name: single_point
field: {x_min: 0.0, y_min: 0.0, x_max: 20.0, y_max: 10.0}
weights: {w_L: 1.0, w_T: 1.0}
planner: {k: 2, allow_extension: false}
vehicles:
  - {id: A, start: [1.0, 3.0], heading_deg: 0, v_min: 0.73, v_max: 1.0, psi_dot_max: 1.0, target: [8.3, 3.0], capture_radius: 0.05}
  - {id: B, start: [1.0, 7.0], heading_deg: 0, v_min: 1.0, v_max: 1.3699999999999999, psi_dot_max: 1.0, target: [14.7, 7.0], capture_radius: 0.05}
)";
  const Scenario s = load_scenario_from_string(yaml, "single_point");
  const PlanningState st = PlanningState::initial(s);
  const std::vector<std::pair<std::string, std::shared_ptr<const Formulation>>> all = {
      {"decoupled", std::make_shared<DecoupledFormulation>()},
      {"centralized-enum", std::make_shared<CentralizedEnumFormulation>()},
      {"centralized-trajectory", std::make_shared<CentralizedTrajectoryFormulation>()},
      {"independent", std::make_shared<IndependentFormulation>()}};
  for (const auto& [name, f] : all) {
    SCOPED_TRACE(name);
    TeamPlan plan;
    ASSERT_NO_THROW(plan = f->plan(s, st));
    testing_support::WalkOptions o;
    o.simultaneous = name != "independent";
    const testing_support::WalkResult w = testing_support::walk_plan(s, st, plan, o);
    EXPECT_TRUE(w.ok()) << w.summary();
    if (o.simultaneous) {
      EXPECT_NEAR(plan.tot, 10.0, 1e-9 * 10.0);
    }
  }
}

}  // namespace
}  // namespace cti
