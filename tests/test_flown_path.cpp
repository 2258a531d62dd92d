// The flown-path model: exact line exposure, arc quadrature, and the geometry built at the
// largest turn radius, each checked against an independent oracle on the output itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <variant>

#include "core/threats/exposure.hpp"
#include "core/threats/line_exposure.hpp"
#include "core/trajectory/fillet_corner.hpp"
#include "core/trajectory/flown_path.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

double clamped_integrand(double x, double h, double floor) {
  const double d2 = std::max(x * x + h * h, floor * floor);
  return 1.0 / (d2 * d2);
}

TEST(LineExposure, KernelMatchesDenseQuadratureAcrossRegimes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const double floor = std::pow(10.0, -3.0 + 2.0 * u(rng));
    // h from far below the floor (clamped core) to far above it.
    const double h = trial % 10 == 0 ? 0.0 : floor * std::pow(10.0, -2.0 + 4.0 * u(rng));
    const double x0 = (u(rng) - 0.7) * 20.0 * std::max(h, floor);
    const double x1 = x0 + u(rng) * 30.0 * std::max(h, floor);
    // Split the oracle at the clamp kinks so Simpson sees smooth pieces.
    std::vector<double> cuts{x0, x1};
    if (h < floor) {
      const double w = std::sqrt(floor * floor - h * h);
      for (double c : {-w, w})
        if (c > x0 && c < x1) cuts.push_back(c);
    }
    if (0.0 > x0 && 0.0 < x1) cuts.push_back(0.0);
    std::sort(cuts.begin(), cuts.end());
    double oracle = 0.0;
    for (size_t i = 0; i + 1 < cuts.size(); ++i)
      oracle += testing_support::integrate_simpson([&](double x) { return clamped_integrand(x, h, floor); }, cuts[i], cuts[i + 1], 20000);
    const double got = line_exposure_kernel(x0, x1, h, floor);
    EXPECT_NEAR(got, oracle, 1e-8 * oracle + 1e-300)
        << "trial " << trial << ": x0 = " << x0 << ", x1 = " << x1 << ", h = " << h << ", floor = " << floor;
  }
}

TEST(LineExposure, AgreesWithTheSingleThreatClosedFormAndIsAdditive) {
  std::vector<Threat> th(1);
  th[0].position = Vec2(3.0, 2.0);
  th[0].strength = 2.5;
  const Vec2 a(0.0, 0.0), b(10.0, 0.0);
  const double want = single_threat_exposure_closed_form(2.5, 2.0, 3.0, 10.0);
  EXPECT_NEAR(line_exposure(th, a, b, 1e-3), want, 1e-12 * want);
  const Vec2 m(4.2, 0.0);
  EXPECT_NEAR(line_exposure(th, a, m, 1e-3) + line_exposure(th, m, b, 1e-3), want, 1e-12 * want);
  // Far away the integrand is tiny but the closed form stays accurate (no cancellation).
  th[0].position = Vec2(5.0, 1e4);
  const double far = line_exposure(th, a, b, 1e-3);
  EXPECT_NEAR(far, 2.5 * 10.0 / std::pow(1e4, 4), 1e-6 * far);
}

TEST(ArcExposure, MatchesDenseQuadrature) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Threat> th(5);
    for (Threat& t : th) t.position = Vec2(10.0 * u(rng), 10.0 * u(rng)), t.strength = 0.5 + u(rng);
    const ArcSegment arc{Vec2(5, 5), 0.2 + 3.0 * u(rng), 2.0 * M_PI * u(rng), (u(rng) - 0.5) * 4.0 * M_PI};
    const double floor = 1e-2;
    auto f = [&](double ang) {
      const Vec2 p = arc.centre + arc.radius * Vec2(std::cos(ang), std::sin(ang));
      return testing_support::exposure_intensity(th, p, floor) * arc.radius;
    };
    const double lo = std::min(arc.start_angle, arc.start_angle + arc.sweep);
    const double hi = std::max(arc.start_angle, arc.start_angle + arc.sweep);
    const double oracle = testing_support::integrate_simpson(f, lo, hi, 200000);
    const double got = arc_exposure(th, arc, floor, 1e-9);
    EXPECT_NEAR(got, oracle, 1e-6 * oracle) << "trial " << trial;
  }
}

// A dense walk along the segments: the oracle for exposure and clearance.
struct Walk {
  double exposure = 0.0, clearance = INFINITY;
};
Walk walk(const std::vector<PathSegment>& segs, const std::vector<Threat>& th, double floor) {
  Walk w;
  for (const PathSegment& seg : segs) {
    const double L = segment_length(seg);
    w.exposure += testing_support::segment_exposure_oracle(seg, th, floor);
    for (int i = 0; i <= 4000; ++i) {
      const Vec2 p = segment_point(seg, L * i / 4000.0);
      for (const Threat& t : th) w.clearance = std::min(w.clearance, (t.position - p).norm() - t.lethal_radius);
    }
  }
  return w;
}

TEST(FlownPath, RandomPathsGiveContinuousGeometryWithinTheRadiusAndExactMetrics) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int removals = 0, reduced = 0, joint = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Rect field{0, 0, 100, 100};
    std::vector<Threat> th(8);
    for (size_t j = 0; j < th.size(); ++j) {
      th[j].id = "T" + std::to_string(j);
      th[j].position = Vec2(20 + 60 * u(rng), 20 + 60 * u(rng));
      th[j].lethal_radius = 1.0;
    }
    std::vector<Vec2> wp{Vec2(5, 50)};
    const int n = 2 + static_cast<int>(6 * u(rng));
    for (int i = 0; i < n; ++i) wp.emplace_back(10 + 80.0 * (i + u(rng)) / n, 20 + 60 * u(rng));
    wp.emplace_back(95, 50);
    FlownPathOptions o;
    // Turn radii from 0.02 to about one waypoint spacing.
    o.radius = 15.0 * std::pow(10.0, -1.7 * u(rng));
    o.w_L = 1.0;
    o.w_T = 100.0;
    // Every transition, and length matching with and without the joint fit of crowded corners.
    const CornerTransition kinds[] = {CornerTransition::LengthMatched, CornerTransition::LengthMatched,
                                      CornerTransition::Inscribed, CornerTransition::ThroughWaypoint};
    o.transition = kinds[trial % 4];
    o.joint_fit = trial % 4 == 1;
    const double heading = (u(rng) - 0.5) * 2.0 * M_PI;
    const FlownPath fp = build_flown_path(wp, heading, th, field, o);
    const std::string tag = "trial " + std::to_string(trial) + ", R = " + std::to_string(o.radius) + ", " +
                            to_string(o.transition) + (o.joint_fit ? " with the joint fit" : "");
    ASSERT_TRUE(fp.flyable) << tag << ": " << fp.message;
    removals += fp.removed_waypoints;
    reduced += fp.reduced_corners;
    // Continuity: position and heading at every join; arcs of exactly the radius.
    ASSERT_NO_THROW(Trajectory(fp.segments, 1.0, 0.0)) << tag;
    EXPECT_LT((segment_start(fp.segments.front()) - wp.front()).norm(), 1e-9) << tag;
    EXPECT_LT((segment_end(fp.segments.back()) - wp.back()).norm(), 1e-9) << tag;
    EXPECT_NEAR(wrap_angle(segment_heading(fp.segments.front(), 0.0) - heading), 0.0, 1e-9) << tag;
    double length = 0.0;
    for (size_t k = 0; k < fp.segments.size(); ++k) {
      length += segment_length(fp.segments[k]);
      if (const auto* a = std::get_if<ArcSegment>(&fp.segments[k])) {
        EXPECT_NEAR(a->radius, o.radius, 1e-12 * o.radius) << tag;
      }
      if (k == 0) continue;
      const PathSegment& prev = fp.segments[k - 1];
      EXPECT_LT((segment_end(prev) - segment_start(fp.segments[k])).norm(), 1e-9) << tag << ", join " << k;
      EXPECT_NEAR(wrap_angle(segment_heading(prev, segment_length(prev)) - segment_heading(fp.segments[k], 0.0)), 0.0, 1e-7)
          << tag << ", join " << k << " of " << fp.segments.size() << ": " << fp.segments[k - 1].index()
          << " -> " << fp.segments[k].index() << ", " << fp.message;
    }
    EXPECT_NEAR(fp.length, length, 1e-12 * length) << tag;
    // Length matched means exactly the waypoint path's length plus the start turn's extra.
    double polyline = 0.0;
    for (size_t i = 0; i + 1 < fp.waypoints.size(); ++i) polyline += (fp.waypoints[i + 1] - fp.waypoints[i]).norm();
    if (fp.length_matched) EXPECT_NEAR(fp.length, polyline + fp.start_turn_extra, 1e-9 * fp.length) << tag;
    if (o.transition == CornerTransition::LengthMatched && fp.reduced_corners == 0)
      EXPECT_TRUE(fp.length_matched) << tag << ": " << fp.length << " m flown, " << polyline + fp.start_turn_extra << " m of waypoint path";
    if (o.transition == CornerTransition::Inscribed && fp.waypoints.size() > 2) EXPECT_LT(fp.length, polyline + fp.start_turn_extra) << tag;
    joint += fp.joint_fit;
    const Walk w = walk(fp.segments, th, o.distance_floor);
    EXPECT_NEAR(fp.exposure, w.exposure, 1e-6 * w.exposure) << tag;
    // The dense walk can only find a larger minimum distance than the exact one.
    EXPECT_LE(fp.clearance, w.clearance + 1e-12) << tag;
    EXPECT_NEAR(fp.clearance, w.clearance, 1e-3 * (1.0 + std::abs(w.clearance))) << tag;
  }
  // The sample spans the hard regime: some paths needed removals and shortened transitions,
  // and some crowded ones were fitted jointly.
  EXPECT_GT(removals, 0);
  EXPECT_GT(reduced, 0);
  EXPECT_GT(joint, 0);
}

// Two 90-degree corners 3 m apart at R = 1 need 3.3 m of leg for their length-matched
// transitions. Alone each shrinks and the path comes out short; fitted jointly with the
// right-angle corners around them, some take more than lambda*, and the flown path is
// exactly as long as the waypoint path again.
TEST(FlownPath, CrowdedCornersKeepTheLengthOnlyThroughTheJointFit) {
  const std::vector<Vec2> wp{Vec2(0, 0), Vec2(10, 0), Vec2(10, 3), Vec2(0, 3), Vec2(0, 13), Vec2(10, 13)};
  const Rect field{-5, -5, 20, 20};
  FlownPathOptions o;
  o.radius = 1.0;
  o.joint_fit = false;
  const FlownPath alone = build_flown_path(wp, 0.0, {}, field, o);
  ASSERT_TRUE(alone.flyable) << alone.message;
  EXPECT_EQ(alone.crowded_corners, 2);
  EXPECT_EQ(alone.reduced_corners, 2);
  EXPECT_FALSE(alone.joint_fit);
  EXPECT_FALSE(alone.length_matched);
  EXPECT_LT(alone.length, 43.0 - 0.1);  // the waypoint path is 10 + 3 + 10 + 10 + 10 = 43 m
  o.joint_fit = true;
  const FlownPath fitted = build_flown_path(wp, 0.0, {}, field, o);
  ASSERT_TRUE(fitted.flyable) << fitted.message;
  EXPECT_EQ(fitted.crowded_corners, 2);
  EXPECT_EQ(fitted.reduced_corners, 0);
  EXPECT_TRUE(fitted.joint_fit);
  EXPECT_TRUE(fitted.length_matched);
  EXPECT_NEAR(fitted.length, 43.0, 1e-9 * 43.0);
  EXPECT_EQ(fitted.removed_waypoints, 0);
  ASSERT_EQ(fitted.corner_lambda.size(), 4u);
  const double lambda_star = FilletCorner(Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), 1.0).lambda_star();
  // Lambda traded between the corners: some below lambda* (shorter than the cut), some above.
  const auto [least, most] = std::minmax_element(fitted.corner_lambda.begin(), fitted.corner_lambda.end());
  EXPECT_LT(*least, lambda_star);
  EXPECT_GT(*most, lambda_star);
  // Flyable as built: continuous, every arc of the radius, inside the field.
  ASSERT_NO_THROW(Trajectory(fitted.segments, 1.0, 0.0));
  for (const PathSegment& seg : fitted.segments)
    if (const auto* a = std::get_if<ArcSegment>(&seg)) EXPECT_NEAR(a->radius, 1.0, 1e-12);
  EXPECT_TRUE(fitted.inside_field);
}

TEST(FlownPath, LoopsAddExactlyTheirLengthAndExposure) {
  std::vector<Threat> th(3);
  th[0].position = Vec2(30, 40), th[1].position = Vec2(60, 70), th[2].position = Vec2(50, 20);
  for (Threat& t : th) t.lethal_radius = 2.0, t.id = "T";
  FlownPathOptions o;
  o.radius = 3.0;
  const Rect field{0, 0, 100, 100};
  const FlownPath fp = build_flown_path({Vec2(5, 50), Vec2(50, 50), Vec2(95, 50)}, 0.0, th, field, o);
  ASSERT_TRUE(fp.safe()) << fp.message;
  const auto loop = best_loiter_loop(fp, th, field, o);
  ASSERT_TRUE(loop.has_value());
  for (int n : {1, 2, 5}) {
    const std::vector<PathSegment> segs = segments_with_loops(fp, *loop, n);
    const Trajectory t(segs, 1.0, 0.0);  // joins checked by the constructor
    EXPECT_NEAR(t.length(), fp.length + 2.0 * M_PI * o.radius * n, 1e-9);
    double e = 0.0;
    for (const PathSegment& s : segs) e += path_segment_exposure(th, s, o.distance_floor, 1e-10);
    EXPECT_NEAR(e, fp.exposure + n * loop->exposure, 1e-8 * e);
  }
}

TEST(FlownPath, ReportsALethalCrossingItCannotAvoid) {
  std::vector<Threat> th(1);
  th[0].id = "T0";
  th[0].position = Vec2(50, 50.5);
  th[0].lethal_radius = 2.0;
  FlownPathOptions o;
  o.radius = 1.0;
  const FlownPath fp = build_flown_path({Vec2(5, 50), Vec2(95, 50)}, 0.0, th, Rect{0, 0, 100, 100}, o);
  ASSERT_TRUE(fp.flyable);
  EXPECT_FALSE(fp.safe());
  EXPECT_NEAR(fp.clearance, 0.5 - 2.0, 1e-12);
  EXPECT_EQ(fp.nearest_threat, "T0");
}

}  // namespace
}  // namespace cti

namespace cti {
namespace {

// remaining_at_first_capture against a dense walk along random paths of lines and arcs with
// continuous heading: the first sampled local minimum of the distance within the radius.
TEST(FirstCapture, MatchesADenseWalkOnRandomPaths) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int passes = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<PathSegment> segs;
    Vec2 p(10.0 * u(rng), 10.0 * u(rng));
    double h = 2.0 * M_PI * u(rng);
    for (int k = 0; k < 4; ++k) {
      if (k % 2 == 0) {
        const Vec2 q = p + (0.5 + 5.0 * u(rng)) * Vec2(std::cos(h), std::sin(h));
        segs.emplace_back(LineSegment{p, q});
        p = q;
      } else {
        const double R = 0.2 + 3.0 * u(rng), sweep = (u(rng) - 0.5) * 3.0 * M_PI;
        const double side = sweep > 0.0 ? 1.0 : -1.0;
        const Vec2 c = p + side * R * Vec2(-std::sin(h), std::cos(h));
        const ArcSegment arc{c, R, std::atan2(p.y() - c.y(), p.x() - c.x()), sweep};
        segs.emplace_back(arc);
        p = segment_end(arc);
        h += sweep;
      }
    }
    const Vec2 target(10.0 * u(rng), 10.0 * u(rng));
    const double r = 0.3 + 3.0 * u(rng);
    std::vector<double> at, dist;
    for (const PathSegment& s : segs) {
      const double L = segment_length(s), s0 = at.empty() ? 0.0 : at.back();
      const int n = std::max(1, static_cast<int>(std::ceil(L / 4e-4)));
      for (int i = at.empty() ? 0 : 1; i <= n; ++i) {
        at.push_back(s0 + L * i / n);
        dist.push_back((segment_point(s, L * i / n) - target).norm());
      }
    }
    const double total = at.back();
    double want = 0.0;
    for (size_t i = 1; i + 1 < at.size(); ++i)
      if (dist[i] <= r && dist[i] <= dist[i - 1] && dist[i] < dist[i + 1]) {
        want = total - at[i];
        ++passes;
        break;
      }
    EXPECT_NEAR(remaining_at_first_capture(segs, target, r), want, 2e-3) << "trial " << trial;
  }
  EXPECT_GT(passes, 30);
}

}  // namespace
}  // namespace cti
