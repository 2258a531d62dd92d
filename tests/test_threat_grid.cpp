// ThreatGrid::nearest against a brute force over every threat, for lines and arcs inside and
// outside the threats' extent and for degenerate threat sets; the nearest-first sums (point
// intensity, line, arc and circle exposure) against the full sum over every threat.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "core/threats/arc_exposure.hpp"
#include "core/threats/exposure.hpp"
#include "core/threats/line_exposure.hpp"
#include "core/threats/threat_grid.hpp"
#include "core/trajectory/flown_path.hpp"

namespace cti {
namespace {

Threat threat(const Vec2& p, double lethal) {
  Threat t;
  t.position = p;
  t.lethal_radius = lethal;
  return t;
}

ThreatGrid::Nearest brute(const std::vector<Threat>& th, const SegmentDistance& d) {
  ThreatGrid::Nearest n;
  for (size_t k = 0; k < th.size(); ++k) {
    const double v = d(th[k].position) - th[k].lethal_radius;
    if (v < n.value) n.value = v, n.index = static_cast<int>(k);
  }
  return n;
}

std::pair<Vec2, Vec2> box(const PathSegment& s) {
  if (const auto* l = std::get_if<LineSegment>(&s)) return {l->p0.cwiseMin(l->p1), l->p0.cwiseMax(l->p1)};
  const ArcSegment& a = std::get<ArcSegment>(s);
  return {a.centre - Vec2::Constant(a.radius), a.centre + Vec2::Constant(a.radius)};
}

void check(const std::vector<Threat>& th, const PathSegment& seg, const std::string& what) {
  const ThreatGrid grid(th);
  const SegmentDistance d(seg);
  const auto [lo, hi] = box(seg);
  const ThreatGrid::Nearest got = grid.nearest(lo, hi, d), want = brute(th, d);
  ASSERT_EQ(got.index, want.index) << what << " got " << got.value << " want " << want.value;
  EXPECT_EQ(got.value, want.value) << what;
}

TEST(ThreatGrid, NearestIsTheBruteForceNearest) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(300 * u(rng));
    std::vector<Threat> th;
    for (int j = 0; j < n; ++j) th.push_back(threat(Vec2(100 * u(rng), 100 * u(rng)), 3.0 * u(rng)));
    // Segments inside, across and far outside the threats' extent.
    const double spread = trial % 4 == 0 ? 400.0 : 120.0;
    const Vec2 a(spread * u(rng) - 0.5 * (spread - 100), spread * u(rng) - 0.5 * (spread - 100));
    const Vec2 b = a + Vec2(20 * u(rng) - 10, 20 * u(rng) - 10);
    check(th, LineSegment{a, b}, "line, trial " + std::to_string(trial));
    const ArcSegment arc{a, 0.1 + 10 * u(rng), 2 * M_PI * u(rng), 4 * M_PI * (u(rng) - 0.5)};
    check(th, arc, "arc, trial " + std::to_string(trial));
  }
}

TEST(ThreatGrid, DegenerateThreatSets) {
  const LineSegment seg{Vec2(-3, 1), Vec2(4, 2)};
  check({threat(Vec2(1, 1), 0.5)}, seg, "one threat");
  check({threat(Vec2(1, 1), 0.5), threat(Vec2(1, 1), 0.7), threat(Vec2(1, 1), 0.2)}, seg, "duplicates");
  std::vector<Threat> row;
  for (int j = 0; j < 50; ++j) row.push_back(threat(Vec2(j, 0.0), 0.1 * (j % 3)));
  check(row, seg, "collinear");
  check(row, LineSegment{Vec2(200, 50), Vec2(210, 60)}, "collinear, far segment");
  const ThreatGrid empty(std::vector<Threat>{});
  EXPECT_EQ(empty.nearest(Vec2::Zero(), Vec2::Ones(), [](const Vec2&) { return 0.0; }).index, -1);
}

// The nearest-first sum leaves out only what its bound covers: value <= full sum <= value +
// tail_bound, tail_bound <= tail_tol * value. The full sum is the same integral over every
// threat (tail_tol = 0). Fields of 50 to 3,000 threats of random strength; queries inside the
// field, near its border and outside it.
TEST(ThreatGridSum, LeavesOutOnlyWhatTheBoundCertifies) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double floor = 0.05;
  int truncated = 0, queries = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 50 + static_cast<int>(2950 * u(rng) * u(rng));
    const double side = std::sqrt(static_cast<double>(n)) * 10.0;  // about 10 m between threats
    std::vector<Threat> th;
    for (int j = 0; j < n; ++j) {
      Threat t = threat(Vec2(side * u(rng), side * u(rng)), 0.5);
      t.strength = 0.2 + 5.0 * u(rng);
      th.push_back(t);
    }
    const ThreatGrid grid(th);
    for (double tol : {1e-2, 1e-4, 1e-6}) {
      const double spread = trial % 5 == 0 ? 1.6 * side : side;
      const Vec2 a(spread * u(rng) - 0.5 * (spread - side), spread * u(rng) - 0.5 * (spread - side));
      const Vec2 b = a + Vec2(60 * u(rng) - 30, 60 * u(rng) - 30);
      const double r = 0.5 + 20 * u(rng), start = 2 * M_PI * u(rng), sweep = 3 * M_PI * (u(rng) - 0.5);
      const std::string what = "trial " + std::to_string(trial) + ", " + std::to_string(n) +
                               " threats, tol " + std::to_string(tol) + ", a (" + std::to_string(a.x()) +
                               ", " + std::to_string(a.y()) + ")";
      auto expect_within = [&](double got, double full, const char* kind) {
        EXPECT_LE(got, full * (1.0 + 1e-12)) << kind << ", " << what;
        EXPECT_GE(got, full * (1.0 - tol) * (1.0 - 1e-12)) << kind << ", " << what;
        ++queries;
        if (got < full * (1.0 - 1e-12)) ++truncated;
      };
      expect_within(ThreatField(th, floor, tol).intensity(a), ThreatField(th, floor, 0.0).intensity(a), "intensity");
      expect_within(line_exposure(grid, a, b, floor, tol), line_exposure(th, a, b, floor), "line");
      expect_within(circular_arc_exposure(grid, a, r, start, sweep, floor, 1e-10, tol),
                    circular_arc_exposure(th, a, r, start, sweep, floor, 1e-10), "arc");
      expect_within(circle_exposure(grid, a, r, floor, 1e-10, tol), circle_exposure(th, a, r, floor, 1e-10), "circle");
      // The reported bound covers what was left out.
      const auto share = [&](const Vec2& q, double s) {
        const double d2 = std::max((q - a).squaredNorm(), floor * floor);
        return s / (d2 * d2);
      };
      const auto per_strength = [&](double d) { return 1.0 / std::pow(std::max(d, floor), 4); };
      const ThreatGrid::Sum sum = grid.sum_nearest_first(a, a, tol, share, per_strength);
      const double full = ThreatField(th, floor, 0.0).intensity(a);
      EXPECT_LE(full - sum.value, sum.tail_bound * (1.0 + 1e-9) + 1e-12 * full) << what;
      EXPECT_LE(sum.tail_bound, tol * sum.value) << what;
      EXPECT_LE(sum.visited, n) << what;
    }
  }
  // At the loose tolerances most sums leave threats out; otherwise the test checks nothing.
  EXPECT_GT(truncated, queries / 4) << truncated << " of " << queries << " sums left threats out";
}

TEST(ThreatGridSum, ZeroToleranceVisitsEveryThreat) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Threat> th;
  for (int j = 0; j < 500; ++j) th.push_back(threat(Vec2(200 * u(rng), 200 * u(rng)), 0.5));
  const ThreatGrid grid(th);
  const auto share = [](const Vec2&, double s) { return s; };
  const auto per_strength = [](double) { return 1.0; };
  for (const Vec2& p : {Vec2(100, 100), Vec2(-50, 10), Vec2(190, 400)}) {
    const ThreatGrid::Sum sum = grid.sum_nearest_first(p, p, 0.0, share, per_strength);
    EXPECT_EQ(sum.visited, 500);
    EXPECT_DOUBLE_EQ(sum.value, 500.0);
    EXPECT_EQ(sum.tail_bound, 0.0);
  }
}

// A share may keep state (the arcs set threats aside for quadrature): each threat is shared at
// most once, whatever the tolerance and wherever the walk switches to whole rows.
TEST(ThreatGridSum, SharesEachThreatAtMostOnce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Threat> th;
    const int n = 20 + static_cast<int>(2000 * u(rng));
    for (int j = 0; j < n; ++j) th.push_back(threat(Vec2(300 * u(rng), 300 * u(rng)), 0.5));
    const ThreatGrid grid(th);
    for (double tol : {0.0, 1e-9, 1e-6, 1e-3, 1e-1}) {
      std::map<std::pair<double, double>, int> shared;
      const auto share = [&](const Vec2& q, double) {
        ++shared[{q.x(), q.y()}];
        return 1.0 / (1.0 + (q - Vec2(150, 150)).squaredNorm());
      };
      const auto per_strength = [](double d) { return 1.0 / std::max(1.0, d * d); };
      const Vec2 p(400 * u(rng) - 50, 400 * u(rng) - 50);
      const ThreatGrid::Sum sum = grid.sum_nearest_first(p, p, tol, share, per_strength);
      int total = 0;
      for (const auto& [pos, count] : shared) {
        EXPECT_EQ(count, 1) << "trial " << trial << ", tol " << tol;
        total += count;
      }
      EXPECT_EQ(total, sum.visited) << "trial " << trial << ", tol " << tol;
      if (tol == 0.0) EXPECT_EQ(sum.visited, n);
    }
  }
}

}  // namespace
}  // namespace cti
