// Length-matched fillets: the corner formulas against their check values and independent
// oracles, trajectories (states, clamping, bad input), the start turn, and the least-squares
// adapter. Whole flown paths are tested in test_flown_path_length.cpp, the joint fit of
// crowded corners in test_corner_fit.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/trajectory/fillet_corner.hpp"
#include "core/model/geometry.hpp"
#include "core/trajectory/trajectory.hpp"
#include "core/trajectory/start_turn.hpp"
#include "solvers/least_squares.hpp"

namespace cti {
namespace {

constexpr double kDeg = M_PI / 180.0;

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
// The start turn (whole flown paths: test_flown_path_length.cpp).

TEST(StartTurn, AvoidsAWaypointInsideTheTurningCircle) {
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
