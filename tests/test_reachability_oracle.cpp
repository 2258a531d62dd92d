// The reachability oracle (reachability_oracle.hpp) that refusals of "no safe path" are
// checked against: its Dubins links end where they should, a path it finds is flyable (turns
// no tighter than R, heading continuous) and safe, and it refuses the scenarios built so that
// no such path exists. A found path is checked here from the contract alone, not with the
// oracle's own sampling or free-space code.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "reachability_oracle.hpp"

namespace cti::testing_support {
namespace {

struct Query {
  Vec2 start = Vec2::Zero();
  double heading = 0.0;
  Vec2 target = Vec2::Zero();
  std::vector<Threat> threats;
  Rect field{0.0, 0.0, 100.0, 100.0};
  OracleOptions options;

  // The whole scenario, so that a failure can be replayed.
  std::string describe() const {
    std::ostringstream s;
    s.precision(10);
    s << "field [" << field.x_min << ", " << field.x_max << "] x [" << field.y_min << ", " << field.y_max
      << "], start (" << start.x() << ", " << start.y() << ") heading " << heading << " rad, target ("
      << target.x() << ", " << target.y() << "), R " << options.radius << ", margin " << options.clearance_margin
      << ", capture " << options.capture_radius << ", keep_in_field " << options.keep_in_field << ", cell "
      << options.cell << ", headings " << options.headings << ", " << threats.size() << " threats:";
    for (const Threat& t : threats)
      s << " {" << t.id << " (" << t.position.x() << ", " << t.position.y() << ") r " << t.lethal_radius << "}";
    return s.str();
  }
  OracleResult run() const {
    return find_safe_flyable_path(start, heading, target, threats, field, options);
  }
};

Threat disc(const std::string& id, double x, double y, double r) {
  Threat t;
  t.id = id, t.position = Vec2(x, y), t.lethal_radius = r;
  return t;
}

OracleOptions options_with(double R, double margin = 0.5, double capture = 1.0) {
  OracleOptions o;
  o.radius = R, o.clearance_margin = margin, o.capture_radius = capture;
  return o;
}

double turn_between(const Vec2& a, const Vec2& b) {  // signed angle from a to b
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}

// What the contract asks of a found path, each broken rule a sentence.
std::vector<std::string> path_violations(const Query& q, const OracleResult& r) {
  std::vector<std::string> out;
  auto say = [&](const std::string& what, size_t i) {
    if (out.size() < 8) out.push_back(what + " at sample " + std::to_string(i));
  };
  const auto& s = r.samples;
  if (s.size() < 2) return {"fewer than two samples"};
  if ((s.front() - q.start).norm() > 1e-9) say("does not start at the start", 0);
  if ((s.back() - q.target).norm() > 1e-9) say("does not end at the target", s.size() - 1);
  const double R = q.options.radius;
  const double max_spacing = std::min(R / 100.0, r.cell / 10.0) * (1.0 + 1e-9);
  double polyline = 0.0;
  for (size_t i = 1; i < s.size(); ++i) {
    const double d = (s[i] - s[i - 1]).norm();
    polyline += d;
    if (d > max_spacing) say("spacing " + std::to_string(d) + " m over " + std::to_string(max_spacing), i);
    if (d <= 0.0) say("repeated sample", i);
  }
  // Discrete curvature: the turn between consecutive chords over their mean length. An arc of
  // radius R sampled at spacing delta gives 1/R (1 + delta^2 / 24 R^2); a kink gives far more.
  for (size_t i = 1; i + 1 < s.size(); ++i) {
    const Vec2 a = s[i] - s[i - 1], b = s[i + 1] - s[i];
    const double kappa = std::abs(turn_between(a, b)) / (0.5 * (a.norm() + b.norm()));
    if (kappa > (1.0 + 1e-3) / R + 1e-9) say("curvature " + std::to_string(kappa) + " over 1/R", i);
  }
  for (size_t i = 0; i < s.size(); ++i) {
    for (const Threat& t : q.threats)
      if ((s[i] - t.position).norm() < t.lethal_radius + q.options.clearance_margin - 1e-9)
        say("inside " + t.id + "'s lethal radius + margin", i);
    if (q.options.keep_in_field && !q.field.contains(s[i], 1e-9)) say("outside the field", i);
  }
  // Within the capture radius only on the way in at the end.
  size_t first_in = s.size();
  for (size_t i = 0; i < s.size(); ++i)
    if ((s[i] - q.target).norm() < q.options.capture_radius - 1e-9) {
      first_in = i;
      break;
    }
  for (size_t i = first_in; i < s.size(); ++i)
    if ((s[i] - q.target).norm() > q.options.capture_radius + 1e-9) say("leaves the capture disc again", i);
  if (!(polyline <= r.length * (1.0 + 1e-9) && polyline >= r.length * (1.0 - 1e-3)))
    out.push_back("length " + std::to_string(r.length) + " but the samples span " + std::to_string(polyline));
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : "; ") + s;
  return out;
}

#define EXPECT_VALID_PATH(q, r)                                                     \
  do {                                                                              \
    ASSERT_TRUE((r).found) << (q).describe() << "\n" << (r).describe();             \
    const auto broken = path_violations((q), (r));                                  \
    EXPECT_TRUE(broken.empty()) << joined(broken) << "\n" << (q).describe() << "\n" \
                                << (r).describe();                                  \
  } while (0)

// Every word the closed form gives must end at the asked pose, integrated here step by step
// rather than with the oracle's own closed-form pose.
TEST(OracleDubins, EveryWordEndsWhereAsked) {
  using namespace reach_detail;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int words = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double R = std::pow(10.0, u(rng));
    const Pose a{Vec2(10.0 * u(rng), 10.0 * u(rng)), M_PI * u(rng)};
    const Pose b{Vec2(10.0 * u(rng), 10.0 * u(rng)), M_PI * u(rng)};
    double shortest = std::numeric_limits<double>::infinity();
    for (int w = 0; w < 6; ++w) {
      const auto l = dubins_word(a, b, R, w);
      if (!l) continue;
      ++words;
      Vec2 p = a.p;
      double psi = a.psi;
      for (int i = 0; i < l->count; ++i) {
        const int n = 500;
        const double ds = l->pieces[i].length / n, dpsi = l->pieces[i].turn * ds / R;
        for (int k = 0; k < n; ++k) {  // chord of each step: its mid heading, its length by the sinc factor
          p += ds * Vec2(std::cos(psi + 0.5 * dpsi), std::sin(psi + 0.5 * dpsi)) *
               (dpsi == 0.0 ? 1.0 : std::sin(0.5 * dpsi) / (0.5 * dpsi));
          psi += dpsi;
        }
      }
      EXPECT_LT((p - b.p).norm(), 1e-6 * (1.0 + l->length)) << l->word << " R " << R << " trial " << trial;
      EXPECT_LT(std::abs(angle_diff(psi, b.psi)), 1e-9) << l->word << " trial " << trial;
      EXPECT_GE(l->length, (b.p - a.p).norm() - 1e-9);
      shortest = std::min(shortest, l->length);
    }
    const auto best = dubins_shortest(a, b, R);
    ASSERT_TRUE(best.has_value()) << "trial " << trial;
    EXPECT_NEAR(best->length, shortest, 1e-9);
  }
  EXPECT_GT(words, 4 * 300);  // LSL and RSR always exist; the others often
}

TEST(OracleDubins, KnownLengths) {
  using namespace reach_detail;
  const double R = 3.0;
  EXPECT_NEAR(dubins_shortest({Vec2(0, 0), 0.0}, {Vec2(7, 0), 0.0}, R)->length, 7.0, 1e-9);
  EXPECT_NEAR(dubins_shortest({Vec2(0, 0), 0.0}, {Vec2(0, 2 * R), M_PI}, R)->length, M_PI * R, 1e-9);
  // A quarter turn left then 2 m straight up.
  EXPECT_NEAR(dubins_shortest({Vec2(0, 0), 0.0}, {Vec2(R, R + 2), M_PI / 2}, R)->length, M_PI * R / 2 + 2, 1e-9);
}

TEST(OracleDubins, TurnThenStraightNeedsTheTargetOutsideItsCircle) {
  using namespace reach_detail;
  const double R = 5.0;
  const Pose a{Vec2(0, 0), 0.0};
  // (0, 4) is inside the left circle (centre (0, 5)) but reachable by turning right.
  EXPECT_FALSE(turn_then_straight(a, Vec2(0, 4), R, 1).has_value());
  const auto right = turn_then_straight(a, Vec2(0, 4), R, -1);
  ASSERT_TRUE(right.has_value());
  EXPECT_LT((link_end(*right, R).p - Vec2(0, 4)).norm(), 1e-9);
  // Straight ahead: no turn at all.
  const auto ahead = turn_then_straight(a, Vec2(20, 0), R, 1);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NEAR(ahead->length, 20.0, 1e-9);
}

TEST(Oracle, OpenFieldFindsAFlyablePath) {
  // Heading away from the target: it must turn round (2R = 24 m of the 50 m on either side).
  for (double R : {2.0, 5.0, 12.0}) {
    Query q;
    q.start = Vec2(50, 50), q.heading = 0.0, q.target = Vec2(15, 40);
    q.options = options_with(R);
    const OracleResult r = q.run();
    EXPECT_VALID_PATH(q, r);
  }
  // R = 30 cannot reverse inside 100 m from the middle; a right turn of more than 90 degrees
  // from the south-west corner fits.
  for (double R : {2.0, 30.0}) {
    Query q;
    q.start = Vec2(20, 20), q.heading = M_PI / 2, q.target = Vec2(80, 60);
    q.options = options_with(R);
    const OracleResult r = q.run();
    EXPECT_VALID_PATH(q, r);
  }
}

// With through_loop the path flies one full circle of radius R somewhere: it is as valid as
// any path, at least 2 pi R longer than the shortest, and absent where no circle fits.
TEST(Oracle, ThroughLoopFliesOneClearCircle) {
  for (double R : {3.0, 10.0}) {
    Query q;
    q.start = Vec2(10, 50), q.heading = 0.0, q.target = Vec2(90, 50);
    q.threats = {disc("T1", 50, 50, 8.0)};
    q.options = options_with(R);
    const OracleResult plain = q.run();
    EXPECT_VALID_PATH(q, plain);
    q.options.through_loop = true;
    const OracleResult looped = q.run();
    EXPECT_VALID_PATH(q, looped);
    EXPECT_GE(looped.length, plain.length + 2.0 * M_PI * R - 1e-6) << q.describe();
    // The samples turn through at least a full circle more than the shortest path's.
    auto total_turn = [](const std::vector<Vec2>& s) {
      double t = 0.0;
      for (size_t i = 1; i + 1 < s.size(); ++i) t += std::abs(turn_between(s[i] - s[i - 1], s[i + 1] - s[i]));
      return t;
    };
    EXPECT_GE(total_turn(looped.samples), 2.0 * M_PI - 1e-6) << q.describe();
  }
  // A corridor 1.8 R high: the straight path fits, no circle of radius R does.
  Query q;
  const double R = 10.0;
  q.field = Rect{0.0, 0.0, 100.0, 1.8 * R};
  q.start = Vec2(5, 0.9 * R), q.heading = 0.0, q.target = Vec2(95, 0.9 * R);
  q.options = options_with(R);
  EXPECT_VALID_PATH(q, q.run());
  q.options.through_loop = true;
  const OracleResult none = q.run();
  EXPECT_FALSE(none.found) << q.describe() << "\n" << none.describe();
}

// The lengths the lattice holds: the least is the shortest path's (to the bins' rounding), an
// open field gives every length from a little past it on, and a corridor too narrow to turn
// in gives only the straight run.
TEST(OracleLengths, OpenFieldReachesEveryLengthAndACorridorOnlyTheStraightRun) {
  Query q;
  q.start = Vec2(20, 50), q.heading = 0.0, q.target = Vec2(80, 50);
  q.threats = {disc("T1", 50, 20, 6.0)};
  q.options = options_with(5.0);
  q.options.headings = 16;
  const OracleResult shortest = q.run();
  ASSERT_TRUE(shortest.found);
  const double bin = 0.25, most = 200.0;
  const ReachableLengths r = reachable_lengths(q.start, q.heading, q.target, q.threats, q.field, q.options, most, bin);
  ASSERT_FALSE(r.lengths.empty()) << r.resolution;
  EXPECT_GE(r.lengths.front(), shortest.length - 1e-9) << r.resolution;
  EXPECT_LE(r.lengths.front(), shortest.length + 20 * bin) << r.resolution;
  EXPECT_LE(r.lengths.back(), most);
  double widest = 0.0, at = 0.0;
  for (size_t i = 1; i < r.lengths.size(); ++i)
    if (r.lengths[i] > shortest.length + 2.0 * M_PI * 5.0 && r.lengths[i] - r.lengths[i - 1] > widest)
      widest = r.lengths[i] - r.lengths[i - 1], at = r.lengths[i - 1];
  EXPECT_LE(widest, 1.0) << "a gap of " << widest << " m after " << at << " m; " << r.resolution;
  EXPECT_GE(r.lengths.back(), most - 1.0) << r.resolution;

  Query corridor;
  const double R = 10.0;
  corridor.field = Rect{0.0, 0.0, 100.0, 1.8 * R};
  corridor.start = Vec2(5, 0.9 * R), corridor.heading = 0.0, corridor.target = Vec2(95, 0.9 * R);
  corridor.options = options_with(R, 0.5, 1.0);
  corridor.options.headings = 16;
  const ReachableLengths c =
      reachable_lengths(corridor.start, corridor.heading, corridor.target, corridor.threats, corridor.field,
                        corridor.options, 400.0, bin);
  ASSERT_FALSE(c.lengths.empty()) << c.resolution;
  // Gentle weaves fit in 1.8 R, a turn back does not: nothing near 90 m + 2 pi R.
  EXPECT_LE(c.lengths.back(), 90.0 + M_PI * R) << c.resolution;
}

TEST(Oracle, AutomaticCellFollowsRAndTheField) {
  Query q;
  q.start = Vec2(10, 10), q.target = Vec2(90, 90);
  q.options = options_with(2.0);
  EXPECT_DOUBLE_EQ(q.run().cell, 2.0);  // R
  q.options = options_with(30.0);
  EXPECT_DOUBLE_EQ(q.run().cell, q.field.diagonal() / 60.0);  // the field's diagonal / 60
  q.options.cell = 3.0;
  const OracleResult given = q.run();
  EXPECT_DOUBLE_EQ(given.cell, 3.0);
  EXPECT_NE(given.resolution.find("lattice 3 m x 8 headings"), std::string::npos) << given.resolution;
}

TEST(Oracle, TargetInsideARingOfDiscsIsRefused) {
  Query q;
  q.start = Vec2(10, 10), q.heading = 0.3, q.target = Vec2(50, 50);
  for (int i = 0; i < 16; ++i) {  // neighbours 7.8 m apart, each 10 m across: no gap
    const double a = 2.0 * M_PI * i / 16;
    q.threats.push_back(disc("ring" + std::to_string(i), 50 + 20 * std::cos(a), 50 + 20 * std::sin(a), 5.0));
  }
  for (double R : {2.0, 10.0}) {
    q.options = options_with(R, 0.2);
    const OracleResult r = q.run();
    EXPECT_FALSE(r.found) << q.describe() << "\n" << r.describe();
  }
  // The same ring with one disc gone: found, through the opening.
  q.threats.erase(q.threats.begin() + 10);
  q.options = options_with(2.0, 0.2);
  const OracleResult open = q.run();
  EXPECT_VALID_PATH(q, open);
}

TEST(Oracle, WallWithOneGapIsCrossedThroughTheGap) {
  const double R = 4.0, r = 3.0, margin = 0.5;
  // Discs along x = 50 every 5 m (overlapping), but none at y = 65, 70, 75: the free opening
  // between the discs at 60 and 80 is 20 - 2 (r + margin) = 13 m > 2R.
  Query q;
  q.start = Vec2(10, 30), q.heading = 0.0, q.target = Vec2(90, 30);
  for (int y = -5; y <= 105; y += 5)
    if (y < 61 || y > 79) q.threats.push_back(disc("wall" + std::to_string(y), 50, y, r));
  q.options = options_with(R, margin);
  const OracleResult res = q.run();
  EXPECT_VALID_PATH(q, res);
  bool crossed_in_gap = false;
  for (size_t i = 1; i < res.samples.size(); ++i)
    if ((res.samples[i - 1].x() - 50) * (res.samples[i].x() - 50) <= 0.0)
      crossed_in_gap = crossed_in_gap || (res.samples[i].y() > 60 + r + margin && res.samples[i].y() < 80 - r - margin);
  EXPECT_TRUE(crossed_in_gap) << q.describe() << "\n" << res.describe();
}

TEST(Oracle, DiscAheadForcesATurn) {
  const double R = 5.0, r = 3.0, margin = 0.5;
  Query q;
  q.start = Vec2(5, 50), q.heading = 0.0, q.target = Vec2(60, 50);
  // Its near edge (with the margin) 1.5 m beyond R ahead: each turning circle misses it
  // (centre distance sqrt(10^2 + 5^2) = 11.2 > R + r + margin = 8.5).
  q.threats.push_back(disc("ahead", 5 + R + 1.5 + r + margin, 50, r));
  q.options = options_with(R, margin);
  const OracleResult res = q.run();
  EXPECT_VALID_PATH(q, res);
  double off_axis = 0.0;
  for (const Vec2& p : res.samples) off_axis = std::max(off_axis, std::abs(p.y() - 50));
  EXPECT_GT(off_axis, r + margin) << q.describe();
}

TEST(Oracle, DiscTooCloseToTurnAwayIsRefused) {
  const double R = 5.0, r = 6.0, margin = 0.5;
  Query q;
  // 1 m behind the start is the field's edge; 0.5 m ahead is the disc's margin, and both
  // turning circles cut deep into it (centre distance sqrt(7^2 + 5^2) = 8.6 < R + r + margin).
  q.start = Vec2(1, 50), q.heading = 0.0, q.target = Vec2(80, 50);
  q.threats.push_back(disc("close", 1 + 0.5 + r + margin, 50, r));
  q.options = options_with(R, margin);
  const OracleResult res = q.run();
  EXPECT_FALSE(res.found) << q.describe() << "\n" << res.describe();
  // Farther away (each turning circle clear of it) the same disc is avoided.
  q.threats[0].position.x() = 1 + R + 2.0 + r + margin;
  const OracleResult farther = q.run();
  EXPECT_VALID_PATH(q, farther);
}

TEST(Oracle, KeepInFieldRefusesAnOutwardStartWithLessThanRRoom) {
  // Heading west 3 m from the west edge with R = 5: any path first goes at least R further west
  // (its heading needs an arc of pi R / 2 to turn north or south), so it must leave the field.
  Query q;
  q.start = Vec2(3, 50), q.heading = M_PI, q.target = Vec2(60, 50);
  q.options = options_with(5.0);
  const OracleResult kept = q.run();
  EXPECT_FALSE(kept.found) << q.describe() << "\n" << kept.describe();
  q.options.keep_in_field = false;
  const OracleResult free = q.run();
  EXPECT_VALID_PATH(q, free);
  double west = 0.0;
  for (const Vec2& p : free.samples) west = std::min(west, p.x());
  EXPECT_LT(west, 3.0 - 5.0 + 1e-3) << q.describe();  // it went at least R west, out of the field
  // With R of room it turns inside the field.
  q.options = options_with(5.0);
  q.start.x() = 5.0 + 0.5;
  const OracleResult roomy = q.run();
  EXPECT_VALID_PATH(q, roomy);
}

TEST(Oracle, StartInsideALethalRadiusIsRefused) {
  Query q;
  q.start = Vec2(20, 20), q.target = Vec2(80, 80);
  q.threats.push_back(disc("on-start", 21, 20, 3.0));
  q.options = options_with(3.0);
  EXPECT_FALSE(q.run().found) << q.describe();
}

TEST(Oracle, PathNearTheTargetStaysOutOfTheCaptureDiscUntilTheEnd) {
  // Starting 6 m from the target, heading away: the way back must not graze the capture disc.
  Query q;
  q.start = Vec2(50, 50), q.heading = 0.0, q.target = Vec2(44, 50);
  q.options = options_with(4.0, 0.5, 3.0);
  const OracleResult r = q.run();
  EXPECT_VALID_PATH(q, r);
}

// Random fields of 30-60 threats: each found path is valid, and each query is quick enough
// for CI (the time is printed; the bound is loose for sanitizer builds).
TEST(Oracle, RandomThreatFieldsGiveValidPathsQuickly) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int found = 0, queries = 0;
  double slowest = 0.0, total = 0.0;
  for (double R : {2.0, 5.0, 10.0, 20.0, 30.0})
    for (int trial = 0; trial < 4; ++trial) {
      Query q;
      q.start = Vec2(5 + 10 * u(rng), 5 + 90 * u(rng)), q.heading = 2.0 * M_PI * u(rng);
      q.target = Vec2(85 + 10 * u(rng), 5 + 90 * u(rng));
      const int n = 30 + static_cast<int>(31 * u(rng));
      for (int j = 0; q.threats.size() < static_cast<size_t>(n) && j < 10000; ++j) {
        const Threat t = disc("t" + std::to_string(j), 100 * u(rng), 100 * u(rng), 1.0 + 4.0 * u(rng));
        if ((t.position - q.start).norm() > t.lethal_radius + 3 && (t.position - q.target).norm() > t.lethal_radius + 3)
          q.threats.push_back(t);
      }
      q.options = options_with(R, 0.5, 1.0);
      q.options.keep_in_field = trial % 2 == 0;
      const auto t0 = std::chrono::steady_clock::now();
      const OracleResult r = q.run();
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      slowest = std::max(slowest, secs), total += secs, ++queries;
      std::printf("R %4.1f keep_in_field %d threats %2zu: %6.3f s, %s\n", R, q.options.keep_in_field,
                  q.threats.size(), secs, r.describe().c_str());
      if (r.found) {
        ++found;
        EXPECT_VALID_PATH(q, r);
      }
      EXPECT_LT(secs, 5.0) << q.describe();
    }
  std::printf("%d of %d found; mean %.3f s, slowest %.3f s\n", found, queries, total / queries, slowest);
  EXPECT_GT(found, queries / 4);  // the fields are random but mostly passable
}

}  // namespace
}  // namespace cti::testing_support
