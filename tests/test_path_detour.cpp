// Detours (core/trajectory/path_detour.hpp): the closed forms against the segments they
// produce, seeded random shapes; best_detour against a dense walk of the path it returns
// (length, tangent continuity, clearance, the field, exposure by quadrature); and teams
// whose only common TOT needs a lengthening no loiter loop can give (a bulge; a pushed
// waypoint where no bulge fits), planned and walked.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "core/model/planning_error.hpp"
#include "formulations/decoupled.hpp"
#include "core/model/scenario_io.hpp"
#include "core/trajectory/path_detour.hpp"
#include "plan_walk.hpp"

namespace cti {
namespace {

double total_length(const std::vector<PathSegment>& segs) {
  double L = 0.0;
  for (const PathSegment& s : segs) L += segment_length(s);
  return L;
}

// Joins are continuous in position and heading (to tol), and the headings wrap-compare.
::testing::AssertionResult continuous(const std::vector<PathSegment>& segs, double tol) {
  for (size_t i = 0; i + 1 < segs.size(); ++i) {
    const Vec2 e = segment_end(segs[i]), b = segment_start(segs[i + 1]);
    const double he = segment_heading(segs[i], segment_length(segs[i]));
    const double hb = segment_heading(segs[i + 1], 0.0);
    if ((e - b).norm() > tol || std::abs(wrap_angle(he - hb)) > 1e-9)
      return ::testing::AssertionFailure() << "join " << i << ": gap " << (e - b).norm() << " m, heading jump "
                                           << wrap_angle(he - hb) << " rad";
  }
  return ::testing::AssertionSuccess();
}

TEST(PathDetour, ClosedFormsMatchTheSegmentsOnRandomShapes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    PathDetour d;
    d.radius = 0.1 + 50.0 * u(rng);
    d.angle = 1e-3 + (M_PI / 2.0 - 1e-3) * u(rng);
    d.leg = trial % 3 == 0 ? 0.0 : 100.0 * u(rng);
    d.side = trial % 2 ? 1.0 : -1.0;
    d.from = 10.0 * u(rng);
    const double heading = 2.0 * M_PI * u(rng);
    const Vec2 u_dir(std::cos(heading), std::sin(heading));
    const LineSegment line{Vec2(3.0, -2.0), Vec2(3.0, -2.0) + (d.from + d.chord() + 5.0) * u_dir};
    const std::vector<PathSegment> segs = detour_segments(line, d);
    std::ostringstream tag;
    tag << "trial " << trial << ": r " << d.radius << ", a " << d.angle << ", h " << d.leg << ", side " << d.side;
    const double scale = d.radius + d.leg;
    EXPECT_NEAR(total_length(segs) - d.chord(), d.extra_length(), 1e-12 * (scale + d.chord())) << tag.str();
    const Vec2 leave = line.p0 + d.from * u_dir, rejoin = leave + d.chord() * u_dir;
    EXPECT_LT((segment_start(segs.front()) - leave).norm(), 1e-12 * (1.0 + scale)) << tag.str();
    EXPECT_LT((segment_end(segs.back()) - rejoin).norm(), 1e-9 * (1.0 + scale)) << tag.str();
    EXPECT_NEAR(wrap_angle(segment_heading(segs.front(), 0.0) - heading), 0.0, 1e-12) << tag.str();
    EXPECT_NEAR(wrap_angle(segment_heading(segs.back(), segment_length(segs.back())) - heading), 0.0, 1e-9)
        << tag.str();
    EXPECT_TRUE(continuous(segs, 1e-9 * (1.0 + scale))) << tag.str();
    // The furthest point off the line, sampled, is offset() and on `side`.
    const Vec2 n(-u_dir.y(), u_dir.x());
    double furthest = -INFINITY, nearest = INFINITY;
    for (const PathSegment& s : segs)
      for (int k = 0; k <= 256; ++k) {
        const double off = (segment_point(s, segment_length(s) * k / 256.0) - leave).dot(n) * d.side;
        furthest = std::max(furthest, off);
        nearest = std::min(nearest, off);
      }
    EXPECT_NEAR(furthest, d.offset(), 1e-9 * (1.0 + scale)) << tag.str();
    EXPECT_GT(nearest, -1e-9 * (1.0 + scale)) << tag.str();
  }
}

TEST(PathDetour, ShapeInversesGiveTheAskedLength) {
  for (double r : {0.5, 7.0, 300.0})
    for (double extra : {1e-6, 0.01, 1.0, 10.0, 1000.0}) {
      const double a = detour_angle_without_legs(extra, r);
      if (extra > 4.0 * r * (M_PI / 2.0 - 1.0)) {
        EXPECT_TRUE(std::isnan(a)) << r << " " << extra;
      } else {
        EXPECT_NEAR(4.0 * r * (a - std::sin(a)), extra, 1e-9 * extra) << r << " " << extra;
      }
      for (double angle : {M_PI / 12.0, M_PI / 4.0, M_PI / 2.0}) {
        PathDetour d;
        d.radius = r;
        d.angle = angle;
        d.leg = detour_leg_for(extra, r, angle);
        if (d.leg < 0.0) continue;
        EXPECT_NEAR(d.extra_length(), extra, 1e-9 * (extra + r)) << r << " " << extra << " " << angle;
      }
    }
}

// Exposure of one segment by composite Simpson with n intervals (the tests' own quadrature).
double simpson_exposure(const PathSegment& seg, const std::vector<Threat>& threats, double floor, int n) {
  const double L = segment_length(seg);
  const auto f = [&](double s) {
    const Vec2 p = segment_point(seg, s);
    double v = 0.0;
    for (const Threat& t : threats) v += t.strength / std::pow(std::max((p - t.position).norm(), floor), 4);
    return v;
  };
  double sum = f(0.0) + f(L);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * f(L * k / n);
  return sum * L / (3.0 * n);
}

TEST(PathDetour, BestDetourIsExactAndClearOnRandomLines) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Rect field{0.0, 0.0, 200.0, 100.0};
    std::vector<Threat> threats;
    for (int j = 0; j < 6; ++j) {
      Threat t;
      t.id = "T" + std::to_string(j);
      t.position = Vec2(200.0 * u(rng), 100.0 * u(rng));
      t.lethal_radius = 3.0 + 8.0 * u(rng);
      threats.push_back(t);
    }
    FlownPathOptions o;
    o.radius = 2.0 + 30.0 * u(rng);
    o.clearance_margin = 0.5;
    const Vec2 a(10.0, 10.0 + 80.0 * u(rng)), b(190.0, 10.0 + 80.0 * u(rng));
    const FlownPath path = build_flown_path({a, b}, std::atan2((b - a).y(), (b - a).x()), threats, field, o);
    ASSERT_TRUE(path.flyable);
    const double extra = 0.01 + 20.0 * u(rng);
    const KeepAway keep{b, 2.0};
    std::ostringstream tag;
    tag << "trial " << trial << ": R " << o.radius << ", extra " << extra;
    const std::optional<DetouredPath> d = best_detour(path, extra, threats, field, o, keep);
    if (!d) continue;
    ++found;
    const FlownPath& f = d->path;
    EXPECT_NEAR(f.length, path.length + extra, 1e-9 * path.length) << tag.str();
    EXPECT_NEAR(total_length(f.segments), f.length, 1e-9 * f.length) << tag.str();
    EXPECT_TRUE(continuous(f.segments, 1e-9 * 200.0)) << tag.str();
    EXPECT_LT((segment_end(f.segments.back()) - b).norm(), 1e-9 * 200.0) << tag.str();
    // Walk it: clearance, the field and the keep-away circle, sampled densely.
    double clearance = INFINITY, exposure = 0.0;
    for (const PathSegment& s : f.segments) {
      const double L = segment_length(s);
      for (int k = 0; k <= 400; ++k) {
        const Vec2 p = segment_point(s, L * k / 400.0);
        EXPECT_TRUE(field.contains(p, 1e-9)) << tag.str() << ": leaves the field at " << p.transpose();
        for (const Threat& t : threats) clearance = std::min(clearance, (p - t.position).norm() - t.lethal_radius);
      }
      exposure += simpson_exposure(s, threats, o.distance_floor, 2000);
    }
    EXPECT_GE(clearance, std::min(path.clearance, o.clearance_margin) - 1e-9) << tag.str();
    EXPECT_LE(f.clearance, clearance + 1e-9) << tag.str();  // sampled distances are never below the exact one
    EXPECT_NEAR(f.exposure, exposure, 1e-6 * exposure) << tag.str();
  }
  EXPECT_GT(found, 30);
}

// Two vehicles along a 100 m x 40 m field, A on y = 20 and B on y = 5, each flying straight
// from its start (heading east) to its target at [1, 1.02] m/s with a 15 m turn radius; one
// small threat near the top border.
Scenario two_lines(const std::string& name, double a_from, double a_to, double b_from, double b_to) {
  const std::string yaml = "name: " + name + R"(
field: {x_min: 0.0, y_min: 0.0, x_max: 100.0, y_max: 40.0}
weights: {w_L: 1.0, w_T: 1.0}
threats:
  - {id: T1, position: [50.0, 38.0], strength: 1.0, lethal_radius: 0.5}
planner: {k: 1, allow_extension: true}
vehicles:
  - {id: A, start: [)" + std::to_string(a_from) + R"(, 20.0], heading_deg: 0, v_min: 1.0, v_max: 1.02, psi_dot_max: 0.068, target: [)" +
                           std::to_string(a_to) + R"(, 20.0], capture_radius: 0.5}
  - {id: B, start: [)" + std::to_string(b_from) + R"(, 5.0], heading_deg: 0, v_min: 1.0, v_max: 1.02, psi_dot_max: 0.068, target: [)" +
                           std::to_string(b_to) + R"(, 5.0], capture_radius: 0.5}
)";
  return load_scenario_from_string(yaml, name);
}

// The plan of s, walked; A's plan.
VehiclePlan planned_and_walked(const Scenario& s) {
  const PlanningState st = PlanningState::initial(s);
  TeamPlan plan;
  EXPECT_NO_THROW(plan = DecoupledFormulation().plan(s, st));
  if (plan.vehicles.size() != 2) {
    ADD_FAILURE() << "no plan of two vehicles";
    return {};
  }
  const testing_support::WalkResult w = testing_support::walk_plan(s, st, plan);
  EXPECT_TRUE(w.ok()) << w.summary();
  return plan.vehicles[0];
}

// A flies 80 m and B 88 m: TOTs [78.4, 80] s and [86.3, 88] s have no common point. A needs
// 6.3 to 8 m more, and a loop of its radius (a disc 30 m across) on its line at y = 20 does
// not fit in the 40 m high field. A detour without legs adds 6.3 m over a 46 m chord, 10 m
// off the line.
TEST(PathDetour, TeamMeetsThroughADetourWhereNoLoopFits) {
  const Scenario s = two_lines("detour_only", 10.0, 90.0, 5.0, 93.0);
  const VehiclePlan a = planned_and_walked(s);
  EXPECT_TRUE(a.extended);
  EXPECT_EQ(a.loops, 0);
  EXPECT_GT(a.detour, 6.0);
  // Without extension no plan lengthens a path (the field's corner routes, alternatives to
  // the best path, may still meet).
  Scenario off = s;
  off.planner.allow_extension = false;
  try {
    const TeamPlan p = DecoupledFormulation().plan(off, PlanningState::initial(off));
    for (const VehiclePlan& v : p.vehicles) EXPECT_FALSE(v.extended) << v.id;
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("no common time-over-target"), std::string::npos) << e.what();
  }
}

// A flies 50 m, B 62 m: A must add 10.8 to 12 m. A bulge adding that spans more than 51 m of
// line at A's 15 m radius, and no loop fits; a waypoint pushed off the middle of A's line (a
// tent, its corner flown with a fillet) does.
TEST(PathDetour, TeamMeetsThroughAPushedWaypointWhereNoBulgeFits) {
  const VehiclePlan a = planned_and_walked(two_lines("tent_only", 25.0, 75.0, 19.0, 81.0));
  EXPECT_TRUE(a.extended);
  EXPECT_EQ(a.loops, 0);
  EXPECT_GT(a.detour, 10.7);
  EXPECT_EQ(a.waypoints.size(), 3u);  // the pushed waypoint is flown
}

}  // namespace
}  // namespace cti
