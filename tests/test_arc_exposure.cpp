// circular_arc_exposure against an independent adaptive quadrature of the intensity along the
// arc, over the regimes where a closed form can go wrong: threats far and near, inside the
// circle, at its centre, on it (within the floor), grazing the arc's ends, sweeps of both
// signs, tiny and of several full turns.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/threats/arc_exposure.hpp"
#include "core/trajectory/trajectory.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

using testing_support::segment_exposure_oracle;

struct Case {
  Vec2 centre;
  double radius, start, sweep, floor;
  std::vector<Threat> threats;
};

std::string describe(const Case& c) {
  std::string s = "arc centre (" + std::to_string(c.centre.x()) + ", " + std::to_string(c.centre.y()) +
                  ") r " + std::to_string(c.radius) + " start " + std::to_string(c.start) + " sweep " +
                  std::to_string(c.sweep) + " floor " + std::to_string(c.floor) + "; threats:";
  for (const Threat& t : c.threats)
    s += " (" + std::to_string(t.position.x()) + ", " + std::to_string(t.position.y()) + ", s " + std::to_string(t.strength) + ")";
  return s;
}

Threat at(const Vec2& p, double s = 1.0) {
  Threat t;
  t.position = p;
  t.strength = s;
  return t;
}

void expect_matches_oracle(const Case& c, double rel_tol) {
  const ArcSegment arc{c.centre, c.radius, c.start, c.sweep};
  const double want = segment_exposure_oracle(arc, c.threats, c.floor);
  const double got = circular_arc_exposure(c.threats, c.centre, c.radius, c.start, c.sweep, c.floor, 1e-9);
  EXPECT_NEAR(got, want, rel_tol * want) << describe(c);
}

TEST(CircularArcExposure, MatchesQuadratureOnRandomArcsAndThreats) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    Case c;
    c.centre = Vec2(10.0 * u(rng) - 5.0, 10.0 * u(rng) - 5.0);
    c.radius = std::pow(10.0, -2.0 + 3.0 * u(rng));  // 0.01 .. 10
    c.start = 4.0 * M_PI * (u(rng) - 0.5);
    const int kind = trial % 3;
    c.sweep = (u(rng) < 0.5 ? -1.0 : 1.0) *
              (kind == 0 ? 1e-3 + 0.3 * u(rng) : kind == 1 ? 2.0 * M_PI * u(rng) : 2.0 * M_PI * (1.0 + 2.0 * u(rng)));
    c.floor = 1e-3;
    for (int j = 0; j < 4; ++j) {
      // Mostly at distances comparable to the radius, where the closed form is least
      // comfortable; some far.
      const double ang = 2.0 * M_PI * u(rng);
      const double rho = c.radius * (j == 3 ? 5.0 + 50.0 * u(rng) : 0.05 + 2.0 * u(rng));
      c.threats.push_back(at(c.centre + rho * Vec2(std::cos(ang), std::sin(ang)), 0.5 + u(rng)));
    }
    expect_matches_oracle(c, 1e-8);
  }
}

TEST(CircularArcExposure, ThreatAtTheNearestPointOrTheEndsOrTheCentre) {
  const Vec2 c(1.0, 2.0);
  const double r = 0.7, start = 0.3, sweep = 1.9;
  const Vec2 mid_dir(std::cos(start + 0.5 * sweep), std::sin(start + 0.5 * sweep));
  const Vec2 start_dir(std::cos(start), std::sin(start)), end_dir(std::cos(start + sweep), std::sin(start + sweep));
  for (double rho : {0.0, 0.2, 0.69, 0.71, 1.4, 30.0}) {
    for (const Vec2& d : {mid_dir, start_dir, end_dir, Vec2(-mid_dir)}) {
      Case k{c, r, start, sweep, 1e-3, {at(c + rho * d)}};
      expect_matches_oracle(k, 1e-8);
      k.sweep = -sweep;
      k.start = start + sweep;  // the same arc traversed the other way
      expect_matches_oracle(k, 1e-8);
    }
  }
}

TEST(CircularArcExposure, ThreatOnTheCircleIsClampedByTheFloor) {
  // Distance below the floor: the integrand is 1 / floor^4 there, as the oracle has it.
  const Vec2 c(0.0, 0.0);
  for (double floor : {1e-3, 0.05}) {
    Case k{c, 1.0, 0.0, 1.0, floor, {at(Vec2(std::cos(0.4), std::sin(0.4)) * (1.0 + 0.3 * floor))}};
    expect_matches_oracle(k, 1e-8);
  }
}

TEST(CircularArcExposure, FullTurnIsTheClosedFormAndAdditive) {
  // One threat at distance rho from the centre of a circle of radius r:
  // integral = r * 2 pi (rho^2 + r^2) / |rho^2 - r^2|^3.
  const double r = 2.0, rho = 3.5, s = 1.7;
  const std::vector<Threat> th{at(Vec2(rho, 0.0), s)};
  const double want = s * r * 2.0 * M_PI * (rho * rho + r * r) / std::pow(std::abs(rho * rho - r * r), 3);
  EXPECT_NEAR(circle_exposure(th, Vec2::Zero(), r, 1e-3, 1e-9), want, 1e-13 * want);
  EXPECT_NEAR(circular_arc_exposure(th, Vec2::Zero(), r, 0.4, -6.0 * M_PI, 1e-3, 1e-9), 3.0 * want, 1e-12 * want);
  const double a = circular_arc_exposure(th, Vec2::Zero(), r, 0.1, 2.5, 1e-3, 1e-9);
  const double b = circular_arc_exposure(th, Vec2::Zero(), r, 2.6, 2.0 * M_PI - 2.5, 1e-3, 1e-9);
  EXPECT_NEAR(a + b, want, 1e-12 * want);
}

TEST(CircularArcExposure, RejectsBadArguments) {
  const std::vector<Threat> th{at(Vec2(3.0, 0.0))};
  EXPECT_THROW(circular_arc_exposure(th, Vec2::Zero(), 1.0, 0.0, 1.0, 0.0, 1e-9), std::invalid_argument);
  EXPECT_THROW(circular_arc_exposure(th, Vec2::Zero(), 0.0, 0.0, 1.0, 1e-3, 1e-9), std::invalid_argument);
  EXPECT_THROW(circular_arc_exposure(th, Vec2::Zero(), 1.0, 0.0, NAN, 1e-3, 1e-9), std::invalid_argument);
  EXPECT_EQ(circular_arc_exposure(th, Vec2::Zero(), 1.0, 0.0, 0.0, 1e-3, 1e-9), 0.0);
  EXPECT_EQ(circular_arc_exposure({}, Vec2::Zero(), 1.0, 0.0, 1.0, 1e-3, 1e-9), 0.0);
}

}  // namespace
}  // namespace cti
