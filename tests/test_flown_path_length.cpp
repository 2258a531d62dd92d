// Length matching of flown paths (build_flown_path): the trajectory a vehicle flies is as long
// as its waypoint path plus the start turn wherever the legs allow it, and honest where they do
// not. Each test walks the trajectory itself (continuity, turn rate, sampled length, arrival)
// and checks the reported fields against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "core/model/geometry.hpp"
#include "core/trajectory/fillet_corner.hpp"
#include "core/trajectory/flown_path.hpp"
#include "core/trajectory/start_turn.hpp"
#include "core/trajectory/trajectory.hpp"

namespace cti {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Rect kOpenField{-1e6, -1e6, 1e6, 1e6};  // no threats, no border in reach

std::string describe(const std::vector<Vec2>& pts) {
  std::ostringstream os;
  os.precision(17);
  for (const Vec2& p : pts) os << "(" << p.x() << ", " << p.y() << ") ";
  return os.str();
}

Vec2 unit(double angle) { return Vec2(std::cos(angle), std::sin(angle)); }

// A polyline from the origin heading along +x with the given turns (rad, signed) and lengths.
std::vector<Vec2> polyline_from_turns(const std::vector<double>& lengths, const std::vector<double>& turns) {
  std::vector<Vec2> pts{Vec2(0.0, 0.0)};
  double heading = 0.0;
  for (size_t i = 0; i < lengths.size(); ++i) {
    if (i > 0) heading += turns[i - 1];
    pts.push_back(pts.back() + lengths[i] * unit(heading));
  }
  return pts;
}

FlownPath fly(const std::vector<Vec2>& wps, double heading, double R, bool joint_fit = true) {
  FlownPathOptions o;
  o.radius = R;
  o.joint_fit = joint_fit;
  return build_flown_path(wps, heading, {}, kOpenField, o);
}

double aimed(const std::vector<Vec2>& wps) { return std::atan2(wps[1].y() - wps[0].y(), wps[1].x() - wps[0].x()); }

// Continuity at every join, curvature within 1/R and |turn rate| within the limit.
::testing::AssertionResult trajectory_is_flyable(const Trajectory& traj, double psi_dot_max) {
  const auto& segs = traj.segments();
  const double R = traj.speed() / psi_dot_max;
  for (size_t i = 0; i < segs.size(); ++i) {
    const double len = segment_length(segs[i]);
    if (std::abs(segment_curvature(segs[i])) > (1.0 / R) * (1.0 + 1e-12))
      return ::testing::AssertionFailure() << "segment " << i << " curvature " << segment_curvature(segs[i])
                                           << " > 1/R = " << 1.0 / R;
    if (i + 1 == segs.size()) break;
    const Vec2 end = segment_end(segs[i]);
    const Vec2 start = segment_start(segs[i + 1]);
    if ((end - start).norm() > 1e-9 * (1.0 + end.norm()))
      return ::testing::AssertionFailure() << "position jump " << (end - start).norm() << " between segments " << i
                                           << " and " << i + 1;
    const double h_end = segment_heading(segs[i], len);
    const double h_start = segment_heading(segs[i + 1], 0.0);
    if (std::abs(wrap_angle(h_end - h_start)) > 1e-9)
      return ::testing::AssertionFailure() << "heading jump " << wrap_angle(h_end - h_start) << " between segments "
                                           << i << " and " << i + 1;
  }
  for (const TrajectoryState& st : traj.sample(20.0 * traj.speed() / R))
    if (std::abs(st.turn_rate) > psi_dot_max * (1.0 + 1e-12))
      return ::testing::AssertionFailure() << "turn rate " << st.turn_rate << " at t = " << st.t;
  return ::testing::AssertionSuccess();
}

double sampled_length(const Trajectory& traj, double rate_hz) {
  const auto states = traj.sample(rate_hz);
  double len = 0.0;
  for (size_t i = 1; i < states.size(); ++i) len += (states[i].position - states[i - 1].position).norm();
  return len;
}

// Largest D_prev + D_next - L over the legs of the flown polyline (the start turn's tangent
// point, the waypoints after it, the target), from the corners' lambdas (<= 0: no overrun).
double max_overrun(const FlownPath& fp, double R) {
  std::vector<Vec2> pts = fp.waypoints;
  if (!fp.segments.empty() && std::holds_alternative<ArcSegment>(fp.segments.front()))
    pts.front() = segment_end(fp.segments.front());
  std::vector<double> D(pts.size(), 0.0);
  for (size_t i = 1; i + 1 < pts.size(); ++i)
    D[i] = FilletCorner(pts[i], pts[i] - pts[i - 1], pts[i + 1] - pts[i], R).tangent_distance(fp.corner_lambda[i - 1]);
  double worst = -1e300;
  for (size_t j = 0; j + 1 < pts.size(); ++j) worst = std::max(worst, D[j] + D[j + 1] - (pts[j + 1] - pts[j]).norm());
  return worst;
}

TEST(FlownPathLength, RandomUncrowdedPolylinesKeepTheirLength) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const double speed = 0.5 + 20 * unit01(rng);
    const double psi_dot_max = 0.05 + 0.5 * unit01(rng);
    const double R = speed / psi_dot_max;
    const int corners = 1 + static_cast<int>(8 * unit01(rng));
    std::vector<double> lengths, turns;
    // Segments long enough for two 150-degree corners (2 * 2.907 R) plus slack.
    for (int i = 0; i <= corners; ++i) lengths.push_back(R * (6.0 + 10.0 * unit01(rng)));
    for (int i = 0; i < corners; ++i) turns.push_back((0.05 + 2.5 * unit01(rng)) * (unit01(rng) < 0.5 ? -1 : 1));
    std::vector<Vec2> wps = polyline_from_turns(lengths, turns);
    const Vec2 offset(1000 * unit01(rng), -500 * unit01(rng));
    for (Vec2& p : wps) p += offset;
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", speed " << speed << ", psi_dot_max " << psi_dot_max
                                      << ", waypoints " << describe(wps));
    const double t0 = 100 * unit01(rng);
    const FlownPath fp = fly(wps, aimed(wps), R);
    ASSERT_TRUE(fp.flyable) << fp.message;
    const double poly = polyline_length(wps);
    EXPECT_TRUE(fp.length_matched) << fp.message;
    EXPECT_EQ(fp.crowded_corners, 0);
    EXPECT_FALSE(fp.joint_fit);
    EXPECT_EQ(fp.removed_waypoints, 0);
    EXPECT_TRUE(fp.message.empty()) << fp.message;
    EXPECT_NEAR(fp.start_turn_extra, 0.0, 1e-9 * poly);
    const Trajectory traj(fp.segments, speed, t0);
    EXPECT_NEAR(traj.length(), poly, 1e-9 * poly);
    EXPECT_NEAR(fp.length, traj.length(), 1e-12 * poly);
    // Numerical arc length from fine samples: on arcs the chords fall short by ds^2 / (24 R^2)
    // relative, 1.7e-7 at ds = R / 500.
    EXPECT_NEAR(sampled_length(traj, 500.0 * speed / R), poly, 1e-6 * poly);
    EXPECT_TRUE(trajectory_is_flyable(traj, psi_dot_max));
    EXPECT_NEAR(traj.end_time(), t0 + poly / speed, 1e-9 * (t0 + poly / speed));
    EXPECT_LT((traj.at(traj.end_time()).position - wps.back()).norm(), 1e-9 * (1 + offset.norm()));
    for (size_t i = 0; i < fp.corner_lambda.size(); ++i) {
      const FilletCorner c(wps[i + 1], wps[i + 1] - wps[i], wps[i + 2] - wps[i + 1], R);
      EXPECT_DOUBLE_EQ(fp.corner_lambda[i], c.lambda_star());
    }
  }
}

TEST(FlownPathLength, CrowdedCornersKeepTheLengthThroughTheJointFit) {
  const double R = 1.0, speed = 1.0;
  struct Case {
    std::string name;
    std::vector<double> lengths, turns;
  };
  // Each case has a leg too short for its corners at lambda* and corners elsewhere with room
  // to make up the length.
  const double d = kDeg;
  const std::vector<Case> cases{
      {"two 90s on a short leg", {10, 2.6, 10, 10, 10}, {90 * d, 90 * d, -150 * d, 150 * d}},
      {"90 then -90 (S-bend)", {10, 2.4, 10, 10, 10}, {90 * d, -90 * d, 150 * d, -150 * d}},
      {"crowded zigzag", {8, 2.2, 2.5, 2.3, 8, 8}, {1.2, -1.3, 1.1, -1.0, 0.9}},
      {"short last leg", {10, 10, 10, 1.3}, {-140 * d, 140 * d, 90 * d}},
      {"four 60s on short legs", {10, 1.8, 1.8, 1.8, 10, 10, 10}, {60 * d, -60 * d, 60 * d, -60 * d, 150 * d, -150 * d}},
  };
  for (const Case& c : cases) {
    const std::vector<Vec2> wps = polyline_from_turns(c.lengths, c.turns);
    SCOPED_TRACE(c.name + ": " + describe(wps));
    const FlownPath alone = fly(wps, 0.0, R, false);
    ASSERT_TRUE(alone.flyable) << alone.message;
    EXPECT_GT(alone.crowded_corners, 0);
    EXPECT_FALSE(alone.length_matched);  // one by one, the crowded corners shrink
    const FlownPath fp = fly(wps, 0.0, R);
    ASSERT_TRUE(fp.flyable) << fp.message;
    const double poly = polyline_length(wps);
    EXPECT_GT(fp.crowded_corners, 0);
    EXPECT_TRUE(fp.joint_fit) << fp.message;
    EXPECT_EQ(fp.removed_waypoints, 0) << fp.message;
    EXPECT_EQ(fp.reduced_corners, 0) << fp.message;
    EXPECT_TRUE(fp.length_matched) << fp.message;
    const Trajectory traj(fp.segments, speed, 0.0);
    EXPECT_NEAR(traj.length(), poly, 1e-9 * poly);
    EXPECT_NEAR(sampled_length(traj, 1000.0), poly, 1e-6 * poly);
    EXPECT_LE(max_overrun(fp, R), 0.0);
    EXPECT_TRUE(trajectory_is_flyable(traj, speed / R));
    EXPECT_LT((traj.at(traj.end_time()).position - wps.back()).norm(), 1e-9);
  }
}

TEST(FlownPathLength, RandomCrowdedPolylinesStayFlyableAndHonest) {
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  int unmatched = 0, removed = 0, fitted = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int corners = 2 + static_cast<int>(9 * unit01(rng));
    std::vector<double> lengths, turns;
    for (int i = 0; i <= corners; ++i) lengths.push_back(0.3 + 6.0 * unit01(rng));
    for (int i = 0; i < corners; ++i) turns.push_back((0.1 + 2.9 * unit01(rng)) * (unit01(rng) < 0.5 ? -1 : 1));
    const std::vector<Vec2> wps = polyline_from_turns(lengths, turns);
    const double heading = M_PI * (2 * unit01(rng) - 1);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", heading " << heading << ", waypoints " << describe(wps));
    const FlownPath fp = fly(wps, heading, 1.0);
    if (!fp.flyable) {
      EXPECT_FALSE(fp.message.empty());
      continue;
    }
    const Trajectory traj(fp.segments, 1.0, 0.0);
    EXPECT_NEAR(fp.length, traj.length(), 1e-12 * traj.length());
    EXPECT_NEAR(sampled_length(traj, 1000.0), traj.length(), 1e-6 * traj.length());
    const double target = polyline_length(fp.waypoints) + fp.start_turn_extra;
    EXPECT_EQ(fp.length_matched, std::abs(fp.length - target) <= 1e-9 * std::max(fp.length, 1.0));
    if (!fp.length_matched) {
      ++unmatched;
      EXPECT_NE(fp.message.find("shorter transition"), std::string::npos) << fp.message << " length " << fp.length << " target " << target << " joint " << fp.joint_fit << " reduced " << fp.reduced_corners << " crowded " << fp.crowded_corners;
    }
    if (fp.removed_waypoints > 0) {
      ++removed;
      EXPECT_NE(fp.message.find("removed"), std::string::npos) << fp.message;
    }
    if (fp.joint_fit) {
      ++fitted;
      EXPECT_LE(max_overrun(fp, 1.0), 0.0);
    }
    EXPECT_TRUE(trajectory_is_flyable(traj, 1.0));
    EXPECT_LT((traj.at(traj.end_time()).position - wps.back()).norm(), 1e-9);
    EXPECT_NEAR(wrap_angle(traj.at(0.0).heading - heading), 0.0, 1e-9);
  }
  // Seed 777: each branch above runs.
  EXPECT_GT(unmatched, 0);
  EXPECT_GT(removed, 0);
  EXPECT_GT(fitted, 0);
}

TEST(FlownPathLength, ACornerWithNoRoomIsRemovedAndTheTrueLengthReported) {
  // A 90-degree corner 0.1 m before the target with R = 1: no transition fits; the waypoint
  // goes and the path runs straight to the target.
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(10, 0), Vec2(10, 0.1)};
  const FlownPath fp = fly(wps, aimed(wps), 1.0);
  ASSERT_TRUE(fp.flyable) << fp.message;
  EXPECT_EQ(fp.removed_waypoints, 1);
  EXPECT_NE(fp.message.find("removed"), std::string::npos) << fp.message;
  const Trajectory traj(fp.segments, 1.0, 0.0);
  // Straight to the target after a start turn of radius 1 towards it.
  EXPECT_GT(fp.start_turn_extra, 0.0);
  EXPECT_NEAR(traj.length(), std::hypot(10.0, 0.1) + fp.start_turn_extra, 1e-9);
  EXPECT_NEAR(sampled_length(traj, 100.0), traj.length(), 1e-6);
  EXPECT_TRUE(trajectory_is_flyable(traj, 1.0));
  EXPECT_LT((traj.at(traj.end_time()).position - wps.back()).norm(), 1e-9);
}

TEST(FlownPathLength, TooLittleRoomToMakeUpTheLengthIsReported) {
  // Two 90s on a short leg and no other corner to make up what they lose.
  const std::vector<Vec2> wps = polyline_from_turns({10, 2.6, 10}, {90 * kDeg, 90 * kDeg});
  const FlownPath fp = fly(wps, 0.0, 1.0);
  ASSERT_TRUE(fp.flyable) << fp.message;
  EXPECT_EQ(fp.removed_waypoints, 0) << fp.message;
  EXPECT_EQ(fp.crowded_corners, 2);
  EXPECT_FALSE(fp.joint_fit);
  EXPECT_FALSE(fp.length_matched);
  EXPECT_LT(fp.length, polyline_length(wps));
  EXPECT_NE(fp.message.find("2 corner(s) flown with a shorter transition"), std::string::npos) << fp.message;
  EXPECT_LE(max_overrun(fp, 1.0), 0.0);
  EXPECT_TRUE(trajectory_is_flyable(Trajectory(fp.segments, 1.0, 0.0), 1.0));
}

TEST(FlownPathLength, AReversalWaypointIsRemoved) {
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(20, 0), Vec2(12, 0), Vec2(12, 15)};
  const FlownPath fp = fly(wps, 0.0, 1.0);
  ASSERT_TRUE(fp.flyable) << fp.message;
  EXPECT_GE(fp.removed_waypoints, 1);
  EXPECT_NE(fp.message.find("reverses"), std::string::npos) << fp.message;
  EXPECT_TRUE(trajectory_is_flyable(Trajectory(fp.segments, 1.0, 0.0), 1.0));
}

TEST(FlownPathLength, StartHeadingOppositeToTheFirstLeg) {
  const double speed = 3.0, psi_dot_max = 0.6, R = speed / psi_dot_max;  // R = 5
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(60, 0), Vec2(60, 50), Vec2(120, 50)};
  const double heading = M_PI, t0 = 12.0;
  const FlownPath fp = fly(wps, heading, R);
  ASSERT_TRUE(fp.flyable) << fp.message;
  const double extra = start_turn_extra_length(wps[0], heading, wps[1], R);
  EXPECT_NEAR(fp.start_turn_extra, extra, 1e-12);
  // Oracle: turn at radius R (either side) by the angle theta that makes the heading point at
  // the next waypoint, found by bisection on the bearing, then fly straight.
  auto path_length = [&](double side) {
    const Vec2 c = Vec2(0, 0) + side * R * Vec2(-std::sin(heading), std::cos(heading));
    auto bearing_error = [&](double theta) {
      const Vec2 p = c + (Vec2(0, 0) - c).norm() * unit(std::atan2(-c.y(), -c.x()) + side * theta);
      const Vec2 to = wps[1] - p;
      return wrap_angle(std::atan2(to.y(), to.x()) - (heading + side * theta));
    };
    double lo = 0.5, hi = 2 * M_PI - 0.5;  // bracket the crossing away from the far side
    if (bearing_error(lo) * bearing_error(hi) > 0) return 1e300;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (bearing_error(lo) * bearing_error(mid) <= 0 ? hi : lo) = mid;
    }
    const Vec2 p = c + R * unit(std::atan2(-c.y(), -c.x()) + side * lo);
    return R * lo + (wps[1] - p).norm();
  };
  EXPECT_NEAR(extra, std::min(path_length(1.0), path_length(-1.0)) - 60.0, 1e-9);
  EXPECT_GT(extra, 0.0);
  EXPECT_TRUE(fp.length_matched) << fp.message;
  const Trajectory traj(fp.segments, speed, t0);
  EXPECT_NEAR(traj.length(), polyline_length(wps) + extra, 1e-9 * traj.length());
  const TrajectoryState s0 = traj.at(t0);
  EXPECT_LT(s0.position.norm(), 1e-12);
  EXPECT_NEAR(wrap_angle(s0.heading - heading), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(s0.turn_rate), psi_dot_max, 1e-12);  // it starts by turning
  EXPECT_TRUE(trajectory_is_flyable(traj, psi_dot_max));
  EXPECT_LT((traj.at(t0 + traj.length() / speed).position - wps.back()).norm(), 1e-9);
  // Already aimed: no extra length.
  EXPECT_EQ(start_turn_extra_length(wps[0], 0.0, wps[1], R), 0.0);
  EXPECT_EQ(fly(wps, 0.0, R).start_turn_extra, 0.0);
}

TEST(FlownPathLength, ArrivesOnTimeAndContinuesStraight) {
  const std::vector<Vec2> wps{Vec2(5, 5), Vec2(40, 10), Vec2(45, 50), Vec2(90, 55)};
  const double speed = 0.0117, psi_dot_max = 10 * kDeg, t0 = 3.0;  // the paper's robots
  const FlownPath fp = fly(wps, 1.0, speed / psi_dot_max);
  ASSERT_TRUE(fp.length_matched) << fp.message;
  const Trajectory traj(fp.segments, speed, t0);
  const double T = (polyline_length(wps) + fp.start_turn_extra) / speed;
  EXPECT_NEAR(traj.duration(), T, 1e-9 * T);
  EXPECT_LT((traj.at(t0 + traj.duration()).position - wps.back()).norm(), 1e-9);
  const Vec2 last_dir = (wps[3] - wps[2]).normalized();
  const TrajectoryState later = traj.at(t0 + traj.duration() + 100.0);
  EXPECT_LT((later.position - (wps.back() + 100.0 * speed * last_dir)).norm(), 1e-9);
  EXPECT_NEAR(later.heading, std::atan2(last_dir.y(), last_dir.x()), 1e-12);
  EXPECT_TRUE(trajectory_is_flyable(traj, psi_dot_max));
}

TEST(FlownPathLength, RejectsBadInput) {
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(1, 0)};
  EXPECT_THROW(fly({Vec2(0, 0)}, 0, 1), std::invalid_argument);
  EXPECT_THROW(fly({Vec2(0, 0), Vec2(NAN, 0)}, 0, 1), std::invalid_argument);
  EXPECT_THROW(fly(wps, NAN, 1), std::invalid_argument);
  EXPECT_THROW(fly(wps, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(fly(wps, 0, -1.0), std::invalid_argument);
  FlownPathOptions bad;
  bad.radius = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("radius"), std::string::npos) << why;
  // The start on the target: nothing to fly, said so.
  const FlownPath none = fly({Vec2(0, 0), Vec2(0, 0)}, 0, 1);
  EXPECT_FALSE(none.flyable);
  EXPECT_FALSE(none.message.empty());
}

}  // namespace
}  // namespace cti
