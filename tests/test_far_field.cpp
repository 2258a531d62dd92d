// FarField against the plain sum over every threat: on seeded random fields (uniform,
// clustered, mixed strengths, every order and near zone) the exact intensity lies in
// [value, value + gap] at every query, and on uniform fields the gap is small enough to be of
// use (the point of the method). ThreatField::intensity, which uses it on large fields, stays
// within its tolerance, never above the full sum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/threats/exposure.hpp"
#include "core/threats/arc_exposure.hpp"
#include "core/threats/far_field.hpp"
#include "core/threats/line_exposure.hpp"
#include "core/trajectory/segment_exposure_cache.hpp"

namespace cti {
namespace {

double full_sum(const std::vector<Threat>& th, const Vec2& p, double floor) {
  double s = 0.0;
  for (const Threat& t : th) {
    const double d2 = std::max((t.position - p).squaredNorm(), floor * floor);
    s += t.strength / (d2 * d2);
  }
  return s;
}

std::vector<Threat> random_field(std::mt19937_64& rng, int n, double side, bool clustered) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec2> centres;
  for (int c = 0; c < 6; ++c) centres.emplace_back(side * u(rng), side * u(rng));
  std::vector<Threat> th;
  for (int j = 0; j < n; ++j) {
    Threat t;
    if (clustered && j % 3 != 0) {
      const Vec2& c = centres[j % centres.size()];
      t.position = c + 0.05 * side * Vec2(g(rng), g(rng));
    } else {
      t.position = Vec2(side * u(rng), side * u(rng));
    }
    t.lethal_radius = 0.5;
    t.strength = 0.2 + 5.0 * u(rng);
    th.push_back(t);
  }
  return th;
}

TEST(FarField, ExactSumLiesInsideTheCertifiedInterval) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 200 + static_cast<int>(3800 * u(rng) * u(rng));
    const double side = std::sqrt(static_cast<double>(n)) * 10.0;
    const bool clustered = trial % 3 == 1;
    const std::vector<Threat> th = random_field(rng, n, side, clustered);
    FarField::Options o;
    o.order = trial % 9;
    o.near_cells = 1 + trial % 6;
    o.threats_per_cell = 0.5 + 4.0 * u(rng);
    const double floor = trial % 7 == 0 ? 0.5 : 0.05;
    const FarField ff(th, floor, o);
    ASSERT_TRUE(ff.usable()) << "trial " << trial;
    for (int q = 0; q < 50; ++q) {
      // Inside the threats, next to one of them, and just beyond their extent.
      Vec2 p(side * (1.1 * u(rng) - 0.05), side * (1.1 * u(rng) - 0.05));
      if (q % 10 == 0) p = th[q % th.size()].position + Vec2(0.01, -0.02);
      FarField::Value v;
      if (!ff.intensity(p, v)) continue;
      const double exact = full_sum(th, p, floor);
      const std::string what = "trial " + std::to_string(trial) + " (" + std::to_string(n) + " threats, order " +
                               std::to_string(o.order) + ", near " + std::to_string(o.near_cells) + ", " +
                               (clustered ? "clustered" : "uniform") + ") at (" + std::to_string(p.x()) + ", " +
                               std::to_string(p.y()) + ")";
      EXPECT_LE(v.value, exact * (1.0 + 1e-12)) << what;
      EXPECT_LE(exact, (v.value + v.gap) * (1.0 + 1e-12)) << what;
      EXPECT_GE(v.gap, 0.0) << what;
      EXPECT_LE(v.visited, n) << what;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1500);
}

TEST(FarField, GapIsSmallOnUniformFieldsAtTheOptionsForEachTolerance) {
  // One threat per 100 m^2 as in the scaling experiment: the options chosen for a tolerance
  // must certify it at nearly every point, or the far field buys nothing.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 20000;
  const double side = std::sqrt(static_cast<double>(n)) * 10.0;
  const std::vector<Threat> th = random_field(rng, n, side, false);
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    FarField::Options o;
    ASSERT_TRUE(FarField::options_for(tol, o));
    const FarField ff(th, 0.05, o);
    ASSERT_TRUE(ff.usable());
    int certified = 0, queries = 0;
    double worst = 0.0;
    long visited = 0;
    for (int q = 0; q < 300; ++q) {
      const Vec2 p(side * u(rng), side * u(rng));
      FarField::Value v;
      ASSERT_TRUE(ff.intensity(p, v));
      const double exact = full_sum(th, p, 0.05);
      ASSERT_LE(v.value, exact * (1.0 + 1e-12)) << "tol " << tol;
      ASSERT_LE(exact, (v.value + v.gap) * (1.0 + 1e-12)) << "tol " << tol;
      worst = std::max(worst, v.gap / v.value);
      certified += v.gap <= tol * v.value;
      visited += v.visited;
      ++queries;
    }
    EXPECT_GE(certified, queries * 95 / 100) << "tol " << tol << ": worst gap " << worst << " of the value";
    // The near zone is a small share of the field.
    EXPECT_LT(visited / queries, n / 20) << "tol " << tol;
  }
  FarField::Options o;
  EXPECT_FALSE(FarField::options_for(1e-9, o));
  EXPECT_EQ(FarField::shared(th, 0.05, 1e-9), nullptr);
  EXPECT_EQ(FarField::shared(th, 0.05, 1e-4), FarField::shared(th, 0.05, 1e-4)) << "one field per threat list";
}

TEST(FarField, SegmentExposureLiesInsideTheCertifiedInterval) {
  // Segments of every length against the closed form over every threat: short ones inside a
  // cell, long diagonals across the field, axis-aligned ones along cell edges, ones passing
  // next to a threat, and zero-length ones.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0, certified = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 300 + static_cast<int>(3000 * u(rng));
    const double side = std::sqrt(static_cast<double>(n)) * 10.0;
    const bool clustered = trial % 3 == 2;
    const std::vector<Threat> th = random_field(rng, n, side, clustered);
    FarField::Options o;
    o.order = 2 + trial % 7;
    o.near_cells = 2 + trial % 5;
    o.threats_per_cell = 0.5 + 3.0 * u(rng);
    const double floor = trial % 5 == 0 ? 0.5 : 0.05;
    const FarField ff(th, floor, o);
    ASSERT_TRUE(ff.usable()) << "trial " << trial;
    const double w = ff.cell_width();
    for (int q = 0; q < 40; ++q) {
      Vec2 a(side * u(rng), side * u(rng));
      Vec2 b;
      switch (q % 5) {
        case 0: b = a + 0.3 * w * Vec2(u(rng) - 0.5, u(rng) - 0.5); break;
        case 1: b = Vec2(side * u(rng), side * u(rng)); break;
        case 2: a.y() = 0.0, b = Vec2(side * u(rng), 0.0); break;  // on the threats' lower edge
        case 3: a = th[q % th.size()].position + Vec2(0.2, 0.0), b = a + Vec2(3.0 * w, 1.0 * w); break;
        default: b = a; break;
      }
      FarField::Value v;
      if (!ff.segment(a, b, v)) continue;
      const double exact = line_exposure(th, a, b, floor);
      const std::string what = "trial " + std::to_string(trial) + " (" + std::to_string(n) + " threats, order " +
                               std::to_string(o.order) + ", near " + std::to_string(o.near_cells) + ") from (" +
                               std::to_string(a.x()) + ", " + std::to_string(a.y()) + ") to (" + std::to_string(b.x()) +
                               ", " + std::to_string(b.y()) + ")";
      const double slack = 1e-12 * exact + 1e-300;
      EXPECT_LE(v.value, exact + slack) << what;
      EXPECT_LE(exact, v.value + v.gap + slack) << what;
      EXPECT_GE(v.gap, 0.0) << what;
      ++checked;
      certified += exact > 0.0 && v.gap <= 1e-4 * v.value;
    }
  }
  EXPECT_GT(checked, 800);
  EXPECT_GT(certified, checked / 2);  // the default-like settings certify most of them
}

TEST(FarField, ArcExposureLiesInsideTheCertifiedInterval) {
  // Arcs and full circles of radius 0.05-2 cells against circular_arc_exposure over every
  // threat, both at a quadrature tolerance far below the interval's width.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double rel_tol = 1e-9;  // the planner's arc tolerance (FlownPathOptions::arc_rel_tol)
  int checked = 0, certified = 0;
  for (int trial = 0; trial < 18; ++trial) {
    const int n = 300 + static_cast<int>(2500 * u(rng));
    const double side = std::sqrt(static_cast<double>(n)) * 10.0;
    const std::vector<Threat> th = random_field(rng, n, side, trial % 3 == 2);
    FarField::Options o;
    o.order = 2 + trial % 7;
    o.near_cells = 2 + trial % 4;
    o.threats_per_cell = 0.5 + 3.0 * u(rng);
    const double floor = trial % 5 == 0 ? 0.5 : 0.05;
    const FarField ff(th, floor, o);
    ASSERT_TRUE(ff.usable()) << "trial " << trial;
    const double w = ff.cell_width();
    for (int q = 0; q < 25; ++q) {
      const double r = w * (q % 5 == 4 ? 2.0 : 0.05 + 1.5 * u(rng));
      Vec2 c(side * u(rng), side * u(rng));
      if (q % 7 == 3) c = th[q % th.size()].position + Vec2(r + 0.02, 0.0);  // grazes a threat
      const double start = 2.0 * M_PI * (u(rng) - 0.5);
      const double sweep = q % 4 == 0 ? 2.0 * M_PI : (q % 2 ? -1.0 : 1.0) * 2.0 * M_PI * u(rng);
      FarField::Value v;
      if (!ff.arc(c, r, start, sweep, rel_tol, v)) continue;
      const double exact = circular_arc_exposure(th, c, r, start, sweep, floor, rel_tol);
      const std::string what = "trial " + std::to_string(trial) + " (" + std::to_string(n) + " threats, order " +
                               std::to_string(o.order) + ", near " + std::to_string(o.near_cells) + "): centre (" +
                               std::to_string(c.x()) + ", " + std::to_string(c.y()) + "), r " + std::to_string(r) +
                               ", from " + std::to_string(start) + " over " + std::to_string(sweep);
      const double slack = 1e-7 * exact;  // the two quadratures' own tolerance, with room
      EXPECT_LE(v.value, exact + slack) << what;
      EXPECT_LE(exact, v.value + v.gap + slack) << what;
      EXPECT_GE(v.gap, 0.0) << what;
      ++checked;
      certified += v.gap <= 1e-4 * v.value;
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(certified, checked / 2);
  // Radii beyond two cells and sweeps beyond a turn are left to the caller.
  std::mt19937_64 rng2(1);
  const std::vector<Threat> th = random_field(rng2, 1000, 316.0, false);
  const FarField ff(th, 0.05);
  FarField::Value v;
  EXPECT_FALSE(ff.arc(Vec2(150, 150), 2.5 * ff.cell_width(), 0.0, 1.0, 1e-9, v));
  EXPECT_FALSE(ff.arc(Vec2(150, 150), 1.0, 0.0, 7.0, 1e-9, v));
}

TEST(FarField, RefusesWhatItCannotBound) {
  std::mt19937_64 rng(3);
  const std::vector<Threat> th = random_field(rng, 1000, 300.0, false);
  // A floor that reaches past the near zone: the far kernel would not be 1 / d^4.
  EXPECT_FALSE(FarField(th, 1e4).usable());
  // No threats, and points far outside the grid.
  EXPECT_FALSE(FarField({}, 0.1).usable());
  const FarField ff(th, 0.1);
  ASSERT_TRUE(ff.usable());
  FarField::Value v;
  EXPECT_FALSE(ff.intensity(Vec2(-1e4, 0.0), v));
  EXPECT_FALSE(ff.intensity(Vec2(std::nan(""), 0.0), v));
  EXPECT_THROW(FarField(th, 0.1, FarField::Options{-1, 5, 2.0}), std::invalid_argument);
  EXPECT_THROW(FarField(th, 0.1, FarField::Options{6, 0, 2.0}), std::invalid_argument);
}

TEST(FarField, ThreatFieldIntensityOnALargeFieldStaysWithinItsTolerance) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = ThreatField::far_field_min_threats() + 500;
  const double side = std::sqrt(static_cast<double>(n)) * 10.0;
  const std::vector<Threat> th = random_field(rng, n, side, true);
  for (double tol : {1e-2, 1e-4, 1e-6}) {
    const ThreatField field(th, 0.05, tol);
    for (int q = 0; q < 100; ++q) {
      const Vec2 p(side * (1.2 * u(rng) - 0.1), side * (1.2 * u(rng) - 0.1));
      const double exact = full_sum(th, p, 0.05);
      const double got = field.intensity(p);
      EXPECT_LE(got, exact * (1.0 + 1e-12)) << "tol " << tol << " at (" << p.x() << ", " << p.y() << ")";
      EXPECT_GE(got, exact * (1.0 - tol) * (1.0 - 1e-12)) << "tol " << tol << " at (" << p.x() << ", " << p.y() << ")";
    }
  }
}


TEST(FarField, ExposureCacheStaysWithinItsToleranceOnALargeField) {
  // What the trajectories see: lines, arcs and loops of a cache on a field large enough for
  // the far field, against the sums over every threat: never above, at most tail_tol below.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = ThreatField::far_field_min_threats() + 500;
  const double side = std::sqrt(static_cast<double>(n)) * 10.0;
  const std::vector<Threat> th = random_field(rng, n, side, false);
  const double floor = 0.05, rel_tol = 1e-9, tol = 1e-4;
  SegmentExposureCache cache(th, floor, rel_tol, tol);
  for (int q = 0; q < 60; ++q) {
    const Vec2 a(side * u(rng), side * u(rng));
    PathSegment seg;
    double exact;
    std::string what;
    if (q % 3 == 0) {
      const Vec2 b = a + 30.0 * Vec2(u(rng) - 0.5, u(rng) - 0.5);
      seg = LineSegment{a, b};
      exact = line_exposure(th, a, b, floor);
      what = "line from (" + std::to_string(a.x()) + ", " + std::to_string(a.y()) + ")";
    } else if (q % 3 == 1) {
      ArcSegment arc;
      arc.centre = a;
      arc.radius = 2.0 + 10.0 * u(rng);
      arc.start_angle = 6.0 * u(rng);
      arc.sweep = 3.0 * (u(rng) - 0.5);
      seg = arc;
      exact = circular_arc_exposure(th, arc.centre, arc.radius, arc.start_angle, arc.sweep, floor, rel_tol);
      what = "arc about (" + std::to_string(a.x()) + ", " + std::to_string(a.y()) + ")";
    } else {
      const double r = 2.0 + 10.0 * u(rng);
      const double got = cache.circle(a, r);
      exact = circle_exposure(th, a, r, floor, rel_tol);
      EXPECT_LE(got, exact * (1.0 + 1e-7)) << "circle about (" << a.x() << ", " << a.y() << ")";
      EXPECT_GE(got, exact * (1.0 - tol) * (1.0 - 1e-7)) << "circle about (" << a.x() << ", " << a.y() << ")";
      continue;
    }
    const double got = cache.segment(seg);
    EXPECT_LE(got, exact * (1.0 + 1e-7)) << what;
    EXPECT_GE(got, exact * (1.0 - tol) * (1.0 - 1e-7)) << what;
  }
}

}  // namespace
}  // namespace cti
