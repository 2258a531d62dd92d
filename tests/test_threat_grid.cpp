// ThreatGrid::nearest against a brute force over every threat, for lines and arcs inside and
// outside the threats' extent and for degenerate threat sets.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

}  // namespace
}  // namespace cti
