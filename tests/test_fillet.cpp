// Length-matched fillet trajectories: the corner formulas against the design's check values and
// independent oracles, trajectory invariants (continuity, turn-rate limit, length, timing),
// the joint fit of crowded corners, the start turn, and the least-squares adapter.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/trajectory/fillet_corner.hpp"
#include "core/model/geometry.hpp"
#include "core/trajectory/trajectory.hpp"
#include "core/trajectory/trajectory_builder.hpp"
#include "solvers/least_squares.hpp"

namespace cti {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string describe(const std::vector<Vec2>& pts) {
  std::ostringstream os;
  os.precision(17);
  for (const Vec2& p : pts) os << "(" << p.x() << ", " << p.y() << ") ";
  return os.str();
}

Vec2 unit(double angle) { return Vec2(std::cos(angle), std::sin(angle)); }

// g as the design writes it, in long double: an oracle independent of the stable form.
long double naive_gap(long double l, long double beta) {
  return 2.0L * (2.0L * std::cos(l) - 1.0L) * std::tan(beta / 2.0L) + 4.0L * std::sin(l) -
         4.0L * l - beta;
}

long double bisect_naive_root(double beta) {
  long double lo = 0.0L, hi = std::acos((1.0L + std::cos((long double)beta / 2.0L)) / 2.0L);
  for (int i = 0; i < 200; ++i) {
    const long double mid = 0.5L * (lo + hi);
    (naive_gap(mid, beta) > 0.0L ? lo : hi) = mid;
  }
  return 0.5L * (lo + hi);
}

// Continuity at every join, curvature within 1/R and |turn rate| within the limit.
::testing::AssertionResult trajectory_is_flyable(const Trajectory& traj, double psi_dot_max) {
  const auto& segs = traj.segments();
  const double R = traj.speed() / psi_dot_max;
  for (size_t i = 0; i < segs.size(); ++i) {
    const double len = segment_length(segs[i]);
    if (std::abs(segment_curvature(segs[i])) > (1.0 / R) * (1.0 + 1e-12))
      return ::testing::AssertionFailure() << "segment " << i << " curvature "
                                           << segment_curvature(segs[i]) << " > 1/R = " << 1.0 / R;
    if (i + 1 == segs.size()) break;
    const Vec2 end = segment_end(segs[i]);
    const Vec2 start = segment_start(segs[i + 1]);
    if ((end - start).norm() > 1e-9)
      return ::testing::AssertionFailure() << "position jump " << (end - start).norm()
                                           << " between segments " << i << " and " << i + 1;
    const double h_end = segment_heading(segs[i], len);
    const double h_start = segment_heading(segs[i + 1], 0.0);
    if (std::abs(wrap_angle(h_end - h_start)) > 1e-9)
      return ::testing::AssertionFailure() << "heading jump " << wrap_angle(h_end - h_start)
                                           << " between segments " << i << " and " << i + 1;
  }
  for (const TrajectoryState& st : traj.sample(20.0 * traj.speed() / R)) {
    if (std::abs(st.turn_rate) > psi_dot_max * (1.0 + 1e-12))
      return ::testing::AssertionFailure() << "turn rate " << st.turn_rate << " at t = " << st.t;
  }
  return ::testing::AssertionSuccess();
}

double sampled_length(const Trajectory& traj, double rate_hz) {
  const auto states = traj.sample(rate_hz);
  double len = 0.0;
  for (size_t i = 1; i < states.size(); ++i)
    len += (states[i].position - states[i - 1].position).norm();
  return len;
}

// Largest D_prev + D_next - L over the flown polyline's segments (<= 0: no overrun).
double max_overrun(const TrajectoryBuildReport& rep, double R) {
  const auto& pts = rep.flown_polyline;
  std::vector<double> D(pts.size(), 0.0);
  for (size_t i = 1; i + 1 < pts.size(); ++i) {
    FilletCorner c(pts[i], pts[i] - pts[i - 1], pts[i + 1] - pts[i], R);
    D[i] = c.tangent_distance(rep.corner_lambda[i - 1]);
  }
  double worst = -1e300;
  for (size_t j = 0; j + 1 < pts.size(); ++j)
    worst = std::max(worst, D[j] + D[j + 1] - (pts[j + 1] - pts[j]).norm());
  return worst;
}

// A polyline from the origin heading along +x with the given turns (rad, signed) and lengths.
std::vector<Vec2> polyline_from_turns(const std::vector<double>& lengths,
                                      const std::vector<double>& turns) {
  std::vector<Vec2> pts{Vec2(0.0, 0.0)};
  double heading = 0.0;
  for (size_t i = 0; i < lengths.size(); ++i) {
    if (i > 0) heading += turns[i - 1];
    pts.push_back(pts.back() + lengths[i] * unit(heading));
  }
  return pts;
}

// ---------------------------------------------------------------------------------------
// The design's check values for the length-matched corner.

struct CheckValue {
  double beta_deg, lambda_deg, D_over_R, s_over_R;
};

void PrintTo(const CheckValue& c, std::ostream* os) {
  *os << "beta " << c.beta_deg << " deg: lambda* " << c.lambda_deg << " deg, D/R " << c.D_over_R
      << ", s/R " << c.s_over_R;
}

class FilletCheckValues : public ::testing::TestWithParam<CheckValue> {};

TEST_P(FilletCheckValues, MatchesDesignTable) {
  const CheckValue cv = GetParam();
  const double beta = cv.beta_deg * kDeg;
  const double lambda = length_matching_lambda(beta);
  EXPECT_NEAR(lambda / kDeg, cv.lambda_deg, 5e-4);
  EXPECT_NEAR(fillet_tangent_distance(lambda, beta, 1.0), cv.D_over_R, 5e-5);
  EXPECT_NEAR(fillet_centre_distance(lambda, beta, 1.0), cv.s_over_R, 5e-5);
  EXPECT_NEAR(fillet_length_gap(lambda, beta), 0.0, 1e-12);
  EXPECT_GT(lambda, 0.0);
  EXPECT_LT(lambda, through_waypoint_lambda(beta));
  // Length matched: R (beta + 4 lambda) = 2 D, for any R.
  for (double R : {0.01, 1.0, 250.0}) {
    EXPECT_NEAR(fillet_transition_length(lambda, beta, R),
                2.0 * fillet_tangent_distance(lambda, beta, R), 1e-12 * R);
    const FilletCorner corner(Vec2(3.0, -2.0), unit(0.3), unit(0.3 + beta), R);
    EXPECT_DOUBLE_EQ(corner.lambda_star(), lambda);
    EXPECT_NEAR(corner.tangent_distance(lambda) / R, cv.D_over_R, 5e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(DesignTable, FilletCheckValues,
                         ::testing::Values(CheckValue{30, 8.017, 0.5416, 1.0150},
                                           CheckValue{60, 16.257, 1.0911, 1.0624},
                                           CheckValue{90, 24.988, 1.6577, 1.1495},
                                           CheckValue{120, 34.602, 2.2551, 1.2924},
                                           CheckValue{150, 45.778, 2.9070, 1.5257}),
                         [](const ::testing::TestParamInfo<CheckValue>& info) {
                           return "Beta" + std::to_string(static_cast<int>(info.param.beta_deg)) +
                                  "deg";
                         });

// ---------------------------------------------------------------------------------------
// Corner formulas.

TEST(FilletRoot, AgreesWithLongDoubleBisectionOfTheDesignFormula) {
  for (double beta_deg = 1.0; beta_deg < 179.5; beta_deg += 0.5) {
    const double beta = beta_deg * kDeg;
    SCOPED_TRACE("beta = " + std::to_string(beta_deg) + " deg");
    const double lambda = length_matching_lambda(beta);
    const double oracle = static_cast<double>(bisect_naive_root(beta));
    EXPECT_NEAR(lambda, oracle, 1e-13 * (1.0 + 1.0 / beta_deg));
    EXPECT_LT(lambda, through_waypoint_lambda(beta));
  }
}

TEST(FilletRoot, StableForTinyAndNearReversalTurns) {
  for (double beta : {1e-8, 1e-6, 1e-4, 1e-2, M_PI - 1e-3, M_PI - 1e-5}) {
    SCOPED_TRACE("beta = " + std::to_string(beta));
    const double lambda = length_matching_lambda(beta);
    ASSERT_GT(lambda, 0.0);
    ASSERT_LT(lambda, through_waypoint_lambda(beta));
    // g is O(beta^3): judge the residual against g(0) = 2 (tan(beta/2) - beta/2).
    const double g0 = fillet_length_gap(0.0, beta);
    EXPECT_GT(g0, 0.0);
    EXPECT_LE(std::abs(fillet_length_gap(lambda, beta)), 1e-12 * g0);
    // Small-angle limit: lambda* ~ c beta with c^2 + (2/3) c^3 = 1/12, c = 0.266044.
    if (beta < 1e-3) {
      EXPECT_NEAR(lambda / beta, 0.266044, 1e-5);
    }
  }
  EXPECT_THROW(length_matching_lambda(0.0), std::invalid_argument);
  EXPECT_THROW(length_matching_lambda(M_PI), std::invalid_argument);
}

TEST(FilletFormulas, ThroughWaypointLambdaAndDerivatives) {
  for (double beta_deg : {5.0, 45.0, 100.0, 140.0, 175.0}) {
    const double beta = beta_deg * kDeg;
    SCOPED_TRACE("beta = " + std::to_string(beta_deg) + " deg");
    EXPECT_NEAR(through_waypoint_lambda(beta), std::acos((1.0 + std::cos(beta / 2)) / 2.0), 1e-12);
    const double R = 2.5;
    for (double lambda :
         {0.0, 0.3 * through_waypoint_lambda(beta), through_waypoint_lambda(beta)}) {
      const double h = 1e-6;
      const double fd_D = (fillet_tangent_distance(lambda + h, beta, R) -
                           fillet_tangent_distance(lambda - h, beta, R)) /
                          (2 * h);
      const double fd_e =
          (fillet_length_excess(lambda + h, beta, R) - fillet_length_excess(lambda - h, beta, R)) /
          (2 * h);
      EXPECT_NEAR(fillet_tangent_distance_derivative(lambda, beta, R), fd_D,
                  1e-7 * (1 + std::abs(fd_D)));
      EXPECT_NEAR(fillet_length_excess_derivative(lambda, beta, R), fd_e,
                  1e-7 * (1 + std::abs(fd_e)));
      // The excess is the transition minus the 2 D it replaces.
      EXPECT_NEAR(
          fillet_length_excess(lambda, beta, R),
          fillet_transition_length(lambda, beta, R) - 2 * fillet_tangent_distance(lambda, beta, R),
          1e-12);
      EXPECT_GE(fillet_length_excess_derivative(lambda, beta, R), 0.0);
    }
    // Inscribed circle too short, through-the-waypoint too long.
    EXPECT_LT(fillet_length_excess(0.0, beta, R), 0.0);
    EXPECT_GT(fillet_length_excess(through_waypoint_lambda(beta), beta, R), 0.0);
  }
}

TEST(FilletCorner, ArcsJoinTheSegmentsAndEachOther) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), turn(0.05, M_PI - 0.05),
      unit01(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 w(20 * unit01(rng) - 10, 20 * unit01(rng) - 10);
    const double psi = angle(rng);
    const double beta = turn(rng) * (unit01(rng) < 0.5 ? 1.0 : -1.0);
    const double R = 0.1 + 5 * unit01(rng);
    const FilletCorner c(w, unit(psi), unit(psi + beta), R);
    const double lambda = c.lambda_w() * unit01(rng);
    SCOPED_TRACE(::testing::Message() << "w = " << w.transpose() << ", psi = " << psi << ", beta = "
                                      << beta << ", R = " << R << ", lambda = " << lambda);
    ASSERT_NEAR(c.beta(), std::abs(beta), 1e-12);
    ASSERT_EQ(c.turn_sign(), beta > 0 ? 1 : -1);
    const auto arcs = c.arcs(lambda);
    EXPECT_LT((segment_start(arcs[0]) - c.entry_point(lambda)).norm(), 1e-12 * (1 + w.norm()));
    EXPECT_NEAR(wrap_angle(segment_heading(arcs[0], 0.0) - psi), 0.0, 1e-12);
    EXPECT_LT((segment_end(arcs[2]) - c.exit_point(lambda)).norm(), 1e-12 * (1 + w.norm()));
    EXPECT_NEAR(wrap_angle(segment_heading(arcs[2], segment_length(arcs[2])) - psi - beta), 0.0,
                1e-12);
    double total = 0.0;
    for (int k = 0; k < 3; ++k) {
      total += segment_length(arcs[k]);
      EXPECT_DOUBLE_EQ(arcs[k].radius, R);
      if (k == 2) break;
      EXPECT_LT((segment_end(arcs[k]) - segment_start(arcs[k + 1])).norm(), 1e-12 * (1 + w.norm()));
      EXPECT_NEAR(wrap_angle(segment_heading(arcs[k], segment_length(arcs[k])) -
                             segment_heading(arcs[k + 1], 0.0)),
                  0.0, 1e-12);
    }
    EXPECT_NEAR(total, c.transition_length(lambda), 1e-12 * total);
    EXPECT_NEAR((c.main_centre(lambda) - w).norm(), c.centre_distance(lambda),
                1e-12 * (1 + w.norm()));
  }
}

TEST(FilletCorner, InscribedAndThroughWaypointTransitions) {
  const double R = 3.0, beta = 70 * kDeg;
  const FilletCorner c(Vec2(1, 2), unit(0.2), unit(0.2 - beta), R);  // a right turn
  EXPECT_EQ(c.turn_sign(), -1);
  const ArcSegment arc = c.inscribed_arc();
  // Tangent to both segment lines at D = R tan(beta/2).
  auto line_distance = [](const Vec2& p, const Vec2& a, const Vec2& dir) {
    const Vec2 d = p - a;
    return std::abs(d.x() * dir.y() - d.y() * dir.x());
  };
  EXPECT_NEAR(line_distance(arc.centre, c.waypoint(), c.dir_in()), R, 1e-12);
  EXPECT_NEAR(line_distance(arc.centre, c.waypoint(), c.dir_out()), R, 1e-12);
  EXPECT_NEAR(c.tangent_distance(0.0), R * std::tan(beta / 2), 1e-12);
  EXPECT_NEAR(std::abs(arc.sweep), beta, 1e-12);
  // The through-the-waypoint main circle passes through the waypoint.
  const auto thru = c.through_waypoint_arcs();
  EXPECT_NEAR((thru[1].centre - c.waypoint()).norm(), R, 1e-12);
}

TEST(FilletCorner, StraightPassAndReversal) {
  const FilletCorner straight(Vec2(0, 0), Vec2(1, 0), Vec2(2, 1e-12), 1.0);
  EXPECT_TRUE(straight.is_straight());
  EXPECT_EQ(straight.tangent_distance(0.3), 0.0);
  EXPECT_THROW(straight.arcs(0.0), std::logic_error);
  const FilletCorner reversal(Vec2(0, 0), Vec2(1, 0), Vec2(-1, 0), 1.0);
  EXPECT_TRUE(reversal.is_reversal());
  EXPECT_FALSE(reversal.has_transition());
  EXPECT_TRUE(std::isinf(reversal.min_tangent_distance()));
  // A sharp but not degenerate U-turn keeps a finite, length-matched transition.
  const FilletCorner uturn(Vec2(0, 0), Vec2(1, 0), unit(M_PI - 1e-3), 1.0);
  ASSERT_TRUE(uturn.has_transition());
  EXPECT_NEAR(uturn.length_excess(uturn.lambda_star()), 0.0, 1e-9);
  EXPECT_LT(uturn.min_tangent_distance(), 2.8);  // through the waypoint: ~(1 + sqrt 3) R
  EXPECT_THROW(FilletCorner(Vec2(0, 0), Vec2(0, 0), Vec2(1, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(FilletCorner(Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), -1.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Trajectory.

TEST(Trajectory, LineThenArcStatesAndClamping) {
  // 10 m east, then a quarter circle left of radius 2, at 2 m/s from t0 = 5.
  std::vector<PathSegment> segs{LineSegment{Vec2(0, 0), Vec2(10, 0)},
                                ArcSegment{Vec2(10, 2), 2.0, -M_PI / 2, M_PI / 2}};
  const Trajectory traj(segs, 2.0, 5.0);
  EXPECT_NEAR(traj.length(), 10 + M_PI, 1e-12);
  EXPECT_NEAR(traj.duration(), (10 + M_PI) / 2, 1e-12);
  const TrajectoryState mid_line = traj.at(7.0);
  EXPECT_LT((mid_line.position - Vec2(4, 0)).norm(), 1e-12);
  EXPECT_NEAR(mid_line.heading, 0.0, 1e-12);
  EXPECT_EQ(mid_line.turn_rate, 0.0);
  const TrajectoryState on_arc = traj.at(5.0 + (10 + M_PI / 2) / 2);  // half-way round
  EXPECT_LT((on_arc.position - (Vec2(10, 2) + 2 * unit(-M_PI / 4))).norm(), 1e-12);
  EXPECT_NEAR(on_arc.heading, M_PI / 4, 1e-12);
  EXPECT_NEAR(on_arc.turn_rate, 1.0, 1e-12);
  const TrajectoryState before = traj.at(0.0);
  EXPECT_LT((before.position - Vec2(0, 0)).norm(), 1e-15);
  EXPECT_EQ(before.s, 0.0);
  const TrajectoryState after = traj.at(traj.end_time() + 3.0);  // 6 m past the end, heading north
  EXPECT_LT((after.position - Vec2(12, 8)).norm(), 1e-12);
  EXPECT_NEAR(after.heading, M_PI / 2, 1e-12);
  EXPECT_EQ(after.turn_rate, 0.0);
  const auto samples = traj.sample(10.0);
  EXPECT_EQ(samples.size(), static_cast<size_t>(std::floor(traj.duration() * 10.0)) + 2);
  EXPECT_NEAR(samples.back().t, traj.end_time(), 1e-12);
  EXPECT_THROW(traj.sample(0.0), std::invalid_argument);
}

TEST(Trajectory, RejectsGapsAndBadSpeed) {
  std::vector<PathSegment> gap{LineSegment{Vec2(0, 0), Vec2(1, 0)},
                               LineSegment{Vec2(1, 1e-6), Vec2(2, 0)}};
  EXPECT_THROW(Trajectory(gap, 1.0, 0.0), std::invalid_argument);
  std::vector<PathSegment> ok{LineSegment{Vec2(0, 0), Vec2(1, 0)}};
  EXPECT_THROW(Trajectory(ok, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(Trajectory(ok, 1.0, NAN), std::invalid_argument);
  std::vector<PathSegment> bad_arc{ArcSegment{Vec2(0, 0), -1.0, 0.0, 1.0}};
  EXPECT_THROW(Trajectory(bad_arc, 1.0, 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Length-matched trajectories.

TEST(LengthMatchedTrajectory, RandomUncrowdedPolylinesKeepTheirLength) {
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
    for (int i = 0; i < corners; ++i)
      turns.push_back((0.05 + 2.5 * unit01(rng)) * (unit01(rng) < 0.5 ? -1 : 1));
    std::vector<Vec2> wps = polyline_from_turns(lengths, turns);
    const Vec2 offset(1000 * unit01(rng), -500 * unit01(rng));
    for (Vec2& p : wps) p += offset;
    SCOPED_TRACE(::testing::Message()
                 << "trial " << trial << ", speed " << speed << ", psi_dot_max " << psi_dot_max
                 << ", waypoints " << describe(wps));
    const double t0 = 100 * unit01(rng);
    const double heading = std::atan2(wps[1].y() - wps[0].y(), wps[1].x() - wps[0].x());
    const TrajectoryBuild b = build_length_matched_trajectory(wps, heading, speed, psi_dot_max, t0);
    const double poly = polyline_length(wps);
    ASSERT_TRUE(b.report.length_matched) << b.report.message;
    EXPECT_EQ(b.report.crowded_corners, 0);
    EXPECT_FALSE(b.report.used_joint_fit);
    EXPECT_EQ(b.report.removed_waypoints, 0);
    EXPECT_TRUE(b.report.message.empty()) << b.report.message;
    EXPECT_NEAR(b.report.start_turn_extra, 0.0, 1e-9 * poly);
    EXPECT_NEAR(b.trajectory.length(), poly, 1e-9 * poly);
    EXPECT_DOUBLE_EQ(b.report.trajectory_length, b.trajectory.length());
    // Numerical arc length from fine samples: on arcs the chords fall short by ds^2 / (24 R^2)
    // relative, 1.7e-7 at ds = R / 500.
    const double rate = 500.0 * speed / R;
    EXPECT_NEAR(sampled_length(b.trajectory, rate), poly, 1e-6 * poly);
    EXPECT_TRUE(trajectory_is_flyable(b.trajectory, psi_dot_max));
    // Arrival: at t0 + length / speed the point is at the final waypoint.
    EXPECT_NEAR(b.trajectory.end_time(), t0 + poly / speed, 1e-9 * (t0 + poly / speed));
    EXPECT_LT((b.trajectory.at(b.trajectory.end_time()).position - wps.back()).norm(),
              1e-9 * (1 + offset.norm()));
    for (size_t i = 0; i < b.report.corner_lambda.size(); ++i) {
      const FilletCorner c(wps[i + 1], wps[i + 1] - wps[i], wps[i + 2] - wps[i + 1], R);
      EXPECT_DOUBLE_EQ(b.report.corner_lambda[i], c.lambda_star());
    }
  }
}

TEST(LengthMatchedTrajectory, ForcedJointFitReturnsLambdaStarWhenNothingIsCrowded) {
  const std::vector<Vec2> wps = polyline_from_turns({30, 25, 40, 30, 35}, {1.2, -0.8, 2.0, -2.4});
  FilletOptions opt;
  opt.force_joint_fit = true;
  const double speed = 2.0, psi_dot_max = 0.5;  // R = 4
  const TrajectoryBuild b = build_length_matched_trajectory(wps, 0.0, speed, psi_dot_max, 0.0, opt);
  ASSERT_TRUE(b.report.used_joint_fit);
  EXPECT_TRUE(b.report.length_matched);
  EXPECT_EQ(b.report.crowded_corners, 0);
  std::vector<FilletCorner> corners;
  std::vector<double> seg;
  for (size_t i = 1; i + 1 < wps.size(); ++i)
    corners.emplace_back(wps[i], wps[i] - wps[i - 1], wps[i + 1] - wps[i], 4.0);
  for (size_t i = 0; i + 1 < wps.size(); ++i) seg.push_back((wps[i + 1] - wps[i]).norm());
  ASSERT_EQ(b.report.corner_lambda.size(), corners.size());
  for (size_t i = 0; i < corners.size(); ++i)
    EXPECT_NEAR(b.report.corner_lambda[i], corners[i].lambda_star(), 1e-9);

  // From a start far from lambda*, the fit comes back to it.
  std::vector<double> start;
  for (const auto& c : corners)
    start.push_back(0.5 * c.lambda_w() +
                    (c.lambda_star() < 0.5 * c.lambda_w() ? 0.4 : -0.4) * c.lambda_w());
  const CornerFit fit = fit_corner_lambdas(corners, seg, 0.0, start);
  EXPECT_TRUE(fit.report.ok()) << fit.report.BriefReport();
  for (size_t i = 0; i < corners.size(); ++i)
    EXPECT_NEAR(fit.lambda[i], corners[i].lambda_star(), 1e-9) << "corner " << i;
  EXPECT_NEAR(fit.length_error, 0.0, 1e-12 * polyline_length(wps));
  EXPECT_LE(fit.max_overrun, 0.0);
}

TEST(LengthMatchedTrajectory, CrowdedCornersKeepLengthWithoutOverrun) {
  const double speed = 1.0, psi_dot_max = 1.0;  // R = 1
  struct Case {
    std::string name;
    std::vector<double> lengths, turns;
  };
  // Each case has a segment too short for its corners at lambda* and corners elsewhere
  // with room to make up the length (a cramped mild corner loses length, a cramped sharp one
  // gains it by going wide; the roomy sharp corners can give up or add the most).
  const double d = kDeg;
  const std::vector<Case> cases{
      {"two 90s on a short leg", {10, 2.6, 10, 10, 10}, {90 * d, 90 * d, -150 * d, 150 * d}},
      {"90 then -90 (S-bend)", {10, 2.4, 10, 10, 10}, {90 * d, -90 * d, 150 * d, -150 * d}},
      {"sharp 150s going wide", {12, 5.4, 12, 12, 12}, {150 * d, -150 * d, 120 * d, -120 * d}},
      {"crowded zigzag", {8, 2.2, 2.5, 2.3, 8, 8}, {1.2, -1.3, 1.1, -1.0, 0.9}},
      {"short first leg", {1.2, 10, 10, 10}, {90 * d, -140 * d, 140 * d}},
      {"short last leg", {10, 10, 10, 1.3}, {-140 * d, 140 * d, 90 * d}},
      {"four 60s on short legs",
       {10, 1.8, 1.8, 1.8, 10, 10, 10},
       {60 * d, -60 * d, 60 * d, -60 * d, 150 * d, -150 * d}},
  };
  for (const Case& c : cases) {
    const std::vector<Vec2> wps = polyline_from_turns(c.lengths, c.turns);
    SCOPED_TRACE(c.name + ": " + describe(wps));
    FilletOptions opt;
    opt.honour_start_heading = false;
    const TrajectoryBuild b =
        build_length_matched_trajectory(wps, 0.0, speed, psi_dot_max, 0.0, opt);
    const double poly = polyline_length(wps);
    EXPECT_GT(b.report.crowded_corners, 0);
    EXPECT_TRUE(b.report.used_joint_fit);
    EXPECT_EQ(b.report.removed_waypoints, 0) << b.report.message;
    EXPECT_TRUE(b.report.length_matched) << b.report.message << " / " << b.report.fit.BriefReport();
    EXPECT_NEAR(b.trajectory.length(), poly, 1e-9 * poly);
    EXPECT_NEAR(sampled_length(b.trajectory, 1000.0), poly, 1e-6 * poly);
    EXPECT_LE(max_overrun(b.report, 1.0), 0.0);
    EXPECT_TRUE(trajectory_is_flyable(b.trajectory, psi_dot_max));
    EXPECT_LT((b.trajectory.at(b.trajectory.end_time()).position - wps.back()).norm(), 1e-9);
  }
}

TEST(LengthMatchedTrajectory, RandomCrowdedPolylinesStayFlyableAndHonest) {
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  int unmatched = 0, removed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int corners = 2 + static_cast<int>(9 * unit01(rng));
    std::vector<double> lengths, turns;
    for (int i = 0; i <= corners; ++i) lengths.push_back(0.3 + 6.0 * unit01(rng));
    for (int i = 0; i < corners; ++i)
      turns.push_back((0.1 + 2.9 * unit01(rng)) * (unit01(rng) < 0.5 ? -1 : 1));
    const std::vector<Vec2> wps = polyline_from_turns(lengths, turns);
    const double heading = M_PI * (2 * unit01(rng) - 1);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", heading " << heading
                                      << ", waypoints " << describe(wps));
    const TrajectoryBuild b = build_length_matched_trajectory(wps, heading, 1.0, 1.0, 0.0);
    const TrajectoryBuildReport& r = b.report;
    EXPECT_DOUBLE_EQ(r.trajectory_length, b.trajectory.length());
    EXPECT_NEAR(sampled_length(b.trajectory, 1000.0), r.trajectory_length,
                1e-6 * r.trajectory_length);
    EXPECT_NEAR(r.target_length,
                polyline_length(wps) + start_turn_extra_length(wps[0], heading, wps[1], 1.0),
                1e-12);
    EXPECT_EQ(r.length_matched,
              std::abs(r.trajectory_length - r.target_length) <= 1e-9 * r.target_length);
    if (!r.length_matched) {
      ++unmatched;
      EXPECT_NE(r.message.find("achievable length"), std::string::npos) << r.message;
    }
    if (r.removed_waypoints > 0) {
      ++removed;
      EXPECT_FALSE(r.message.empty());
    }
    EXPECT_TRUE(trajectory_is_flyable(b.trajectory, 1.0));
    EXPECT_LT((b.trajectory.at(b.trajectory.end_time()).position - wps.back()).norm(), 1e-9);
    EXPECT_NEAR(wrap_angle(b.trajectory.at(0.0).heading - heading), 0.0, 1e-9);
  }
  // The checks inside `if` must run: seed 777 gives 51 unmatched and 53 with removed
  // waypoints of the 60 trials, and 9 matched ones.
  EXPECT_GT(unmatched, 0);
  EXPECT_LT(unmatched, 60);
  EXPECT_GT(removed, 0);
}

TEST(LengthMatchedTrajectory, ImpossibleCaseIsReportedWithTheTrueLength) {
  // A 90-degree corner 0.1 m before the target with R = 1: no transition fits, and once the
  // corner is dropped nothing can make up the lost length.
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(10, 0), Vec2(10, 0.1)};
  FilletOptions opt;
  opt.honour_start_heading = false;
  const TrajectoryBuild b = build_length_matched_trajectory(wps, 0.0, 1.0, 1.0, 0.0, opt);
  const TrajectoryBuildReport& r = b.report;
  EXPECT_FALSE(r.length_matched);
  EXPECT_EQ(r.removed_waypoints, 1);
  EXPECT_NE(r.message.find("waypoint 1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("achievable length"), std::string::npos) << r.message;
  EXPECT_NEAR(r.polyline_length, 10.1, 1e-12);
  EXPECT_NEAR(r.trajectory_length, std::hypot(10.0, 0.1), 1e-12);  // the straight shortcut
  EXPECT_DOUBLE_EQ(r.trajectory_length, b.trajectory.length());
  EXPECT_NEAR(sampled_length(b.trajectory, 10.0), r.trajectory_length, 1e-9);
  EXPECT_TRUE(trajectory_is_flyable(b.trajectory, 1.0));
}

TEST(LengthMatchedTrajectory, TooLittleRoomToMakeUpLengthIsReported) {
  // Two sharp corners whose short leg forces them wide gain length nothing can give back;
  // two 90s on a short leg lose length with no roomy corner to make it up.
  struct Case {
    std::vector<double> lengths, turns;
    bool too_long;
  };
  for (const Case& c : {Case{{2.8, 5.3, 2.8}, {160 * kDeg, 160 * kDeg}, true},
                        Case{{10, 2.6, 10}, {90 * kDeg, 90 * kDeg}, false}}) {
    const std::vector<Vec2> wps = polyline_from_turns(c.lengths, c.turns);
    SCOPED_TRACE(describe(wps));
    FilletOptions opt;
    opt.honour_start_heading = false;
    const TrajectoryBuild b = build_length_matched_trajectory(wps, 0.0, 1.0, 1.0, 0.0, opt);
    const TrajectoryBuildReport& r = b.report;
    ASSERT_EQ(r.removed_waypoints, 0) << r.message;
    EXPECT_FALSE(r.length_matched);
    EXPECT_EQ(r.trajectory_length > r.target_length, c.too_long);
    EXPECT_NE(r.message.find("achievable length"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("waypoint 1 (beta = "), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("waypoint 2 (beta = "), std::string::npos) << r.message;
    EXPECT_DOUBLE_EQ(r.trajectory_length, b.trajectory.length());
    EXPECT_NEAR(sampled_length(b.trajectory, 1000.0), r.trajectory_length,
                1e-6 * r.trajectory_length);
    EXPECT_LE(max_overrun(r, 1.0), 0.0);
    EXPECT_TRUE(trajectory_is_flyable(b.trajectory, 1.0));
  }
}

TEST(LengthMatchedTrajectory, ReversalWaypointIsDroppedGracefully) {
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(20, 0), Vec2(12, 0), Vec2(12, 15)};
  const TrajectoryBuild b = build_length_matched_trajectory(wps, 0.0, 1.0, 1.0, 0.0);
  EXPECT_GE(b.report.removed_waypoints, 1);
  EXPECT_NE(b.report.message.find("reverses"), std::string::npos) << b.report.message;
  EXPECT_TRUE(trajectory_is_flyable(b.trajectory, 1.0));
  EXPECT_DOUBLE_EQ(b.report.trajectory_length, b.trajectory.length());
}

TEST(LengthMatchedTrajectory, StartHeadingOppositeToFirstLeg) {
  const double speed = 3.0, psi_dot_max = 0.6, R = speed / psi_dot_max;  // R = 5
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(60, 0), Vec2(60, 50), Vec2(120, 50)};
  const double heading = M_PI;
  const double t0 = 12.0;
  const TrajectoryBuild b = build_length_matched_trajectory(wps, heading, speed, psi_dot_max, t0);
  const TrajectoryBuildReport& r = b.report;
  const double extra = start_turn_extra_length(wps[0], heading, wps[1], R);
  EXPECT_NEAR(r.start_turn_extra, extra, 1e-12);

  // Oracle: turn at radius R (either side) by the angle theta that makes the heading point
  // at the next waypoint, found by bisection on the bearing, then fly straight.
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
  const double oracle = std::min(path_length(1.0), path_length(-1.0)) - 60.0;
  EXPECT_NEAR(extra, oracle, 1e-9);
  EXPECT_GT(extra, 0.0);

  EXPECT_TRUE(r.length_matched) << r.message;
  EXPECT_NEAR(b.trajectory.length(), polyline_length(wps) + extra, 1e-9 * b.trajectory.length());
  const TrajectoryState s0 = b.trajectory.at(t0);
  EXPECT_LT(s0.position.norm(), 1e-12);
  EXPECT_NEAR(wrap_angle(s0.heading - heading), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(s0.turn_rate), psi_dot_max, 1e-12);  // it starts by turning
  EXPECT_TRUE(trajectory_is_flyable(b.trajectory, psi_dot_max));
  EXPECT_LT((b.trajectory.at(t0 + b.trajectory.length() / speed).position - wps.back()).norm(),
            1e-9);
  EXPECT_NEAR(b.trajectory.duration(), r.target_length / speed, 1e-9 * r.target_length / speed);

  // Already aimed: no extra length; ignoring the heading: none either.
  EXPECT_EQ(start_turn_extra_length(wps[0], 0.0, wps[1], R), 0.0);
  FilletOptions ignore;
  ignore.honour_start_heading = false;
  const TrajectoryBuild straight =
      build_length_matched_trajectory(wps, heading, speed, psi_dot_max, t0, ignore);
  EXPECT_EQ(straight.report.start_turn_extra, 0.0);
  EXPECT_NEAR(straight.trajectory.length(), polyline_length(wps), 1e-9 * polyline_length(wps));
}

TEST(LengthMatchedTrajectory, StartTurnAvoidsAWaypointInsideTheTurningCircle) {
  // The next waypoint sits inside the left circle: only the right turn reaches it.
  const double R = 2.0;
  const Vec2 start(0, 0), next(0.5, 1.0);
  const StartTurn st = plan_start_turn(start, 0.0, next, R);
  ASSERT_TRUE(st.turns);
  EXPECT_LT(st.arc.sweep, 0.0);
  // The tangent line really is tangent and reaches the waypoint.
  const double end_heading = segment_heading(st.arc, segment_length(st.arc));
  const Vec2 to = next - st.tangent_point;
  EXPECT_NEAR(wrap_angle(std::atan2(to.y(), to.x()) - end_heading), 0.0, 1e-12);
  EXPECT_NEAR(st.length, segment_length(st.arc) + to.norm(), 1e-12);
  EXPECT_THROW(plan_start_turn(start, 0.0, start, R), std::invalid_argument);
}

TEST(LengthMatchedTrajectory, ArrivesOnTimeAndContinuesStraight) {
  const std::vector<Vec2> wps{Vec2(5, 5), Vec2(40, 10), Vec2(45, 50), Vec2(90, 55)};
  const double speed = 0.0117, psi_dot_max = 10 * kDeg, t0 = 3.0;  // the paper's robots
  const TrajectoryBuild b = build_length_matched_trajectory(wps, 1.0, speed, psi_dot_max, t0);
  ASSERT_TRUE(b.report.length_matched) << b.report.message;
  const double T = b.report.target_length / speed;
  EXPECT_NEAR(b.trajectory.duration(), T, 1e-9 * T);
  EXPECT_LT((b.trajectory.at(t0 + b.trajectory.duration()).position - wps.back()).norm(), 1e-9);
  const Vec2 last_dir = (wps[3] - wps[2]).normalized();
  const TrajectoryState later = b.trajectory.at(t0 + b.trajectory.duration() + 100.0);
  EXPECT_LT((later.position - (wps.back() + 100.0 * speed * last_dir)).norm(), 1e-9);
  EXPECT_NEAR(later.heading, std::atan2(last_dir.y(), last_dir.x()), 1e-12);
  EXPECT_TRUE(trajectory_is_flyable(b.trajectory, psi_dot_max));
}

TEST(LengthMatchedTrajectory, RejectsBadInput) {
  const std::vector<Vec2> wps{Vec2(0, 0), Vec2(1, 0)};
  EXPECT_THROW(build_length_matched_trajectory({Vec2(0, 0)}, 0, 1, 1, 0), std::invalid_argument);
  EXPECT_THROW(build_length_matched_trajectory({Vec2(0, 0), Vec2(0, 0)}, 0, 1, 1, 0),
               std::invalid_argument);
  EXPECT_THROW(build_length_matched_trajectory(wps, 0, 0.0, 1, 0), std::invalid_argument);
  EXPECT_THROW(build_length_matched_trajectory(wps, 0, 1, -1, 0), std::invalid_argument);
  FilletOptions bad;
  bad.length_rel_tol = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("length_rel_tol"), std::string::npos);
  EXPECT_THROW(build_length_matched_trajectory(wps, 0, 1, 1, 0, bad), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The least-squares adapter.

TEST(LeastSquares, BoundedProblemReachesTheBoundOptimum) {
  // min (x0 - 3)^2 + (x1 + 1)^2 + (x0 x1 - 1)^2 / 10 with x1 >= 0: at x1 = 0 the optimum in
  // x0 is (x0 - 3)^2 + 1/10 -> x0 = 3, and d/dx1 > 0 there, so the bound is active.
  BoundedLeastSquaresProblem p;
  p.num_parameters = 2;
  p.num_residuals = 3;
  p.lower = {-10.0, 0.0};
  p.upper = {10.0, 10.0};
  const double k = 1.0 / std::sqrt(10.0);
  p.evaluate = [k](const double* x, double* r, double* J) {
    r[0] = x[0] - 3.0;
    r[1] = x[1] + 1.0;
    r[2] = k * (x[0] * x[1] - 1.0);
    if (J == nullptr) return;
    J[0] = 1;
    J[1] = 0;
    J[2] = 0;
    J[3] = 1;
    J[4] = k * x[1];
    J[5] = k * x[0];
  };
  std::vector<double> x{0.0, 5.0};
  const SolverReport rep = solve_least_squares(p, x, {});
  EXPECT_TRUE(rep.ok()) << rep.BriefReport();
  EXPECT_EQ(rep.solver, "ceres");
  EXPECT_NEAR(x[0], 3.0, 1e-8);
  EXPECT_NEAR(x[1], 0.0, 1e-12);
  EXPECT_NEAR(rep.objective, 0.5 * (1.0 + 0.1), 1e-10);
}

TEST(LeastSquares, InvalidInputAndThrowingCallbacksAreReported) {
  BoundedLeastSquaresProblem p;
  p.num_parameters = 1;
  p.num_residuals = 1;
  std::vector<double> x{0.0};
  EXPECT_EQ(solve_least_squares(p, x).status, SolverStatus::InvalidInput);  // no callback
  p.evaluate = [](const double*, double*, double*) { throw std::runtime_error("boom"); };
  p.lower = {1.0};
  p.upper = {0.0};
  EXPECT_EQ(solve_least_squares(p, x).status, SolverStatus::InvalidInput);
  p.lower.clear();
  p.upper.clear();
  const SolverReport rep = solve_least_squares(p, x);
  EXPECT_FALSE(rep.ok());
  EXPECT_NE(rep.message.find("boom"), std::string::npos) << rep.message;
  LeastSquaresOptions opt;
  opt.max_iterations = 0;
  std::string why;
  EXPECT_FALSE(opt.IsValid(&why));
  EXPECT_NE(why.find("max_iterations"), std::string::npos);
}

}  // namespace
}  // namespace cti
