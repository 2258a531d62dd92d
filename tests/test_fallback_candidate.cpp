// The searched candidates of core/planning/fallback_candidate.hpp that make refusals rarer:
// loiter circles (each one clear, checked here point against disc), and paths of a wanted
// length for a vehicle whose times miss the team's (appended as candidates and pieces, each
// flyable, clear, inside the field and of the length asked for).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/coordination/extension_pieces.hpp"
#include "core/coordination/coordination_function.hpp"
#include "core/planning/fallback_candidate.hpp"
#include "core/planning/formulation.hpp"
#include "core/planning/vehicle_plan.hpp"
#include "core/threats/threat_grid.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

Threat disc(const std::string& id, double x, double y, double r) {
  Threat t;
  t.id = id, t.position = Vec2(x, y), t.lethal_radius = r;
  return t;
}

TEST(LoiterCircles, EveryCircleIsClearInsideTheFieldAndApart) {
  int with_circles = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Threat> threats;
    const int n = 10 + static_cast<int>(40 * u(rng));
    for (int j = 0; j < n; ++j) threats.push_back(disc("T" + std::to_string(j), 100 * u(rng), 100 * u(rng), 1 + 6 * u(rng)));
    const ThreatGrid grid(threats);
    const Rect field{0, 0, 100, 100};
    const double R = 2.0 + 15.0 * u(rng), margin = 0.5, keep_away = 3.0;
    const Vec2 start(5, 50), target(95, 50);
    const std::vector<TangentGoal> circles = loiter_circles(start, target, field, grid, R, margin, keep_away, 4);
    EXPECT_LE(circles.size(), 8u);
    with_circles += circles.empty() ? 0 : 1;
    for (size_t i = 0; i < circles.size(); ++i) {
      const TangentGoal& c = circles[i];
      const std::string where = "seed " + std::to_string(seed) + ", R " + std::to_string(R) + ", circle " + std::to_string(i);
      EXPECT_EQ(c.radius, R) << where;
      EXPECT_TRUE(c.side == 1.0 || c.side == -1.0) << where;
      EXPECT_TRUE(field.contains(c.centre - Vec2::Constant(R)) && field.contains(c.centre + Vec2::Constant(R))) << where;
      for (const Threat& t : threats)
        EXPECT_GE((t.position - c.centre).norm() - t.lethal_radius, R + margin) << where << " against " << t.id;
      EXPECT_GE((target - c.centre).norm() - R, keep_away) << where;
      // Each centre comes both ways round, and different centres lie 2 R apart.
      for (size_t j = 0; j < i; ++j) {
        const double d = (circles[j].centre - c.centre).norm();
        if (d == 0.0) EXPECT_NE(circles[j].side, c.side) << where;
        else EXPECT_GE(d, 2.0 * R) << where;
      }
    }
  }
  EXPECT_GE(with_circles, 10);
  // A field packed with discs has none; an empty one has some.
  std::vector<Threat> packed;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) packed.push_back(disc("P", 10.0 * i, 10.0 * j, 4.0));
  EXPECT_TRUE(loiter_circles(Vec2(5, 5), Vec2(95, 95), Rect{0, 0, 100, 100}, ThreatGrid(packed), 3.0, 0.0, 0.0, 4).empty());
  const std::vector<Threat> none;
  EXPECT_FALSE(loiter_circles(Vec2(5, 5), Vec2(95, 95), Rect{0, 0, 100, 100}, ThreatGrid(none), 3.0, 0.0, 0.0, 4).empty());
}

// A vehicle asked for a path 30-40 % longer than the straight line: every path appended has
// such a length (or, from a waypoint, at most the window's end), is flyable, clear and inside
// the field, and comes with its piece.
TEST(TimedRoute, PathsOfTheWantedLengthAreAppendedWithTheirPieces) {
  int found = 0, cases = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    Scenario s = testing_support::random_scenario(seed, 25, 1, 4);
    s.planner.allow_extension = true;
    const PlanningState st = PlanningState::initial(s);
    const FlightEnvironment env = flight_environment(s, st.known_threats);
    const VehicleSpec& v = s.vehicles[0];
    const double direct = (v.target - v.start).norm();
    const std::vector<Interval> wanted{{1.3 * direct, 1.4 * direct}};
    std::vector<CandidatePath> candidates;
    CoordinationFunction f(0, 0.0, {});
    ++cases;
    const TimedRoute r = add_timed_route_candidates(s, 0, st.vehicles[0], 0.0, env, wanted, candidates, f);
    EXPECT_TRUE(r.ran);
    ASSERT_EQ(static_cast<int>(candidates.size()), r.found) << "seed " << seed;
    ASSERT_EQ(static_cast<int>(f.pieces().size()), r.found) << "seed " << seed;
    found += r.found > 0 ? 1 : 0;
    for (const CoordinationPiece& p : f.pieces()) {
      ASSERT_TRUE(p.flown) << "seed " << seed;
      const FlownPath& fp = *p.flown;
      EXPECT_TRUE(fp.flyable) << "seed " << seed;
      EXPECT_GE(fp.clearance, s.planner.clearance_margin) << "seed " << seed;
      EXPECT_TRUE(fp.inside_field) << "seed " << seed;
      EXPECT_LE(fp.length, wanted[0].hi) << "seed " << seed;
      if (r.searches > 0 && fp.message.find("waypoint") == std::string::npos) EXPECT_GE(fp.length, wanted[0].lo) << "seed " << seed;
      EXPECT_NEAR(p.length, fp.length, 1e-9 * fp.length) << "seed " << seed;
      EXPECT_TRUE((segment_end(fp.segments.back()) - v.target).norm() < 1e-9) << "seed " << seed;
    }
  }
  EXPECT_GE(found, cases * 3 / 4);
}

// Off without the fallback search (and, for loiter routes, without extension).
TEST(TimedRoute, NothingRunsWithTheFallbackSearchOff) {
  Scenario s = testing_support::random_scenario(3, 20, 1, 4);
  s.planner.fallback_search = false;
  s.planner.allow_extension = true;
  const PlanningState st = PlanningState::initial(s);
  const FlightEnvironment env = flight_environment(s, st.known_threats);
  std::vector<CandidatePath> candidates;
  CoordinationFunction f(0, 0.0, {});
  EXPECT_FALSE(add_timed_route_candidates(s, 0, st.vehicles[0], 0.0, env, {{100.0, 200.0}}, candidates, f).ran);
  EXPECT_FALSE(add_loiter_route_candidate(s, 0, st.vehicles[0], 0.0, env, candidates, f).ran);
  s.planner.fallback_search = true;
  s.planner.allow_extension = false;
  EXPECT_FALSE(add_loiter_route_candidate(s, 0, st.vehicles[0], 0.0, env, candidates, f).ran);
  EXPECT_TRUE(candidates.empty());
}

// A loiter route: through a clear circle on an open field, which then sits on the path's
// straight part, so a loop fits there.
TEST(LoiterRoute, AnOpenFieldGivesAPathWithRoomForALoop) {
  Scenario s = testing_support::random_scenario(5, 3, 1, 4);
  s.planner.allow_extension = true;
  const PlanningState st = PlanningState::initial(s);
  const FlightEnvironment env = flight_environment(s, st.known_threats);
  std::vector<CandidatePath> candidates;
  CoordinationFunction f(0, 0.0, {});
  const LoiterRoute r = add_loiter_route_candidate(s, 0, st.vehicles[0], 0.0, env, candidates, f);
  ASSERT_TRUE(r.found);
  ASSERT_EQ(f.pieces().size(), 1u);
  const FlownPath& fp = *f.pieces()[0].flown;
  EXPECT_TRUE(fp.flyable && fp.inside_field && fp.clearance >= s.planner.clearance_margin);
  // The circle's tangent point lies on the path.
  bool on_path = false;
  for (const PathSegment& seg : fp.segments)
    on_path = on_path || distance_to_segment(r.circle.centre, seg) <= r.circle.radius * (1.0 + 1e-9);
  EXPECT_TRUE(on_path);
  const VehicleSpec& v = s.vehicles[0];
  const CoordinationFunction looped =
      with_loiter_loops(f, v, cost_parameters(s, v), env, f.pieces()[0].tot_max + 10.0, CoordinationOptions{}.max_loops);
  EXPECT_GT(looped.pieces().size(), f.pieces().size());
}

}  // namespace
}  // namespace cti
