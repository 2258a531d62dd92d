#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/threats/exposure.hpp"

namespace cti {
namespace {

Threat threat_at(double x, double y, double s = 1.0) {
  Threat t;
  t.position = Vec2(x, y);
  t.strength = s;
  return t;
}

// One threat at perpendicular distance h from a segment along the x axis: the adaptive
// quadrature must reproduce the closed form, for the foot point inside and outside the segment.
TEST(Exposure, GaussLegendreMatchesClosedFormForOneThreat) {
  for (double h : {0.05, 0.3, 1.0, 4.0}) {
    for (double t0 : {-1.0, 0.0, 0.7, 1.5, 3.0}) {
      const ThreatField field({threat_at(t0, h, 2.5)}, 1e-6);
      const double L = 2.0;
      const double exact = single_threat_exposure_closed_form(2.5, h, t0, L);
      const double gl = segment_exposure_gauss_legendre(field, Vec2(0, 0), Vec2(L, 0), 1e-12);
      SCOPED_TRACE(testing::Message() << "h = " << h << ", t0 = " << t0);
      EXPECT_NEAR(gl, exact, 1e-10 * exact);
    }
  }
}

TEST(Exposure, ClosedFormIsTheIntegral) {
  // Independent check of the oracle itself with a fine midpoint rule.
  const double h = 0.4, t0 = 0.3, L = 1.7, s = 1.3;
  const int n = 200000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * L / n;
    const double d2 = (t - t0) * (t - t0) + h * h;
    sum += s / (d2 * d2);
  }
  sum *= L / n;
  EXPECT_NEAR(single_threat_exposure_closed_form(s, h, t0, L), sum, 1e-8 * sum);
}

// The three-point rule is a quadrature of order 2 on each edge: splitting a path into ever
// shorter pieces makes it converge to the accurate integral.
TEST(Exposure, ThreePointRuleConvergesToGaussLegendreAsSegmentsShrink) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<Threat> threats;
  for (int i = 0; i < 20; ++i) threats.push_back(threat_at(u(rng), u(rng), 1.0 + i % 3));
  const ThreatField field(threats, 1e-3);
  const Vec2 a(0.5, 1.0), b(9.0, 8.5);
  const double oracle = segment_exposure_gauss_legendre(field, a, b, 1e-13);
  double prev_err = INFINITY;
  for (int pieces : {256, 1024, 4096, 16384}) {
    double sum = 0.0;
    for (int i = 0; i < pieces; ++i)
      sum += segment_exposure_three_point(field, a + (b - a) * (double(i) / pieces),
                                          a + (b - a) * (double(i + 1) / pieces));
    const double err = std::abs(sum - oracle) / oracle;
    SCOPED_TRACE(testing::Message() << pieces << " pieces: rel err " << err);
    EXPECT_LT(err, prev_err);
    prev_err = err;
  }
  EXPECT_LT(prev_err, 1e-7);
}

TEST(Exposure, ThreePointRuleIsThePapersFormula) {
  const ThreatField field({threat_at(1.0, 1.0), threat_at(3.0, -0.5, 2.0)}, 1e-3);
  const Vec2 a(0, 0), b(3, 0);
  double expected = 0.0;
  for (double sigma : {1.0 / 6.0, 0.5, 5.0 / 6.0}) {
    const Vec2 p = a + sigma * (b - a);
    const double d1 = (p - Vec2(1, 1)).norm(), d2 = (p - Vec2(3, -0.5)).norm();
    expected += 1.0 / std::pow(d1, 4) + 2.0 / std::pow(d2, 4);
  }
  expected *= 3.0 / 3.0;
  EXPECT_NEAR(segment_exposure_three_point(field, a, b), expected, 1e-12 * expected);
}

TEST(Exposure, DistanceFloorKeepsTheIntegrandFinite) {
  const double floor = 0.01;
  const ThreatField field({threat_at(1.0, 0.0)}, floor);
  EXPECT_DOUBLE_EQ(field.intensity(Vec2(1.0, 0.0)), 1.0 / std::pow(floor, 4));
  const double e = segment_exposure_gauss_legendre(field, Vec2(0, 0), Vec2(2, 0), 1e-10);
  EXPECT_TRUE(std::isfinite(e));
  // Within the floor the integrand is flat at floor^-4 over a length of 2 * floor.
  const double inner = segment_exposure_gauss_legendre(field, Vec2(1 - floor, 0), Vec2(1 + floor, 0), 1e-12);
  EXPECT_NEAR(inner, 2 * floor / std::pow(floor, 4), 1e-9 * inner);
}

TEST(Exposure, PolylineIsTheSumOfItsEdges) {
  const ThreatField field({threat_at(2.0, 2.0), threat_at(5.0, 1.0)}, 1e-3);
  const std::vector<Vec2> pts = {{0, 0}, {3, 0}, {3, 4}, {6, 4}};
  ExposureOptions o;
  double sum = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) sum += segment_exposure(field, pts[i - 1], pts[i], o);
  EXPECT_DOUBLE_EQ(polyline_exposure(field, pts, o), sum);
  EXPECT_EQ(segment_exposure(field, pts[0], pts[0], o), 0.0);
}

TEST(Exposure, RejectsNonPositiveFloor) {
  EXPECT_THROW(ThreatField({threat_at(0, 0)}, 0.0), std::invalid_argument);
  EXPECT_THROW(ThreatField({threat_at(0, 0)}, NAN), std::invalid_argument);
}

}  // namespace
}  // namespace cti
