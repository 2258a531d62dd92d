// The curvature-bounded fallback search: every path it returns is checked here on its own
// geometry (dense samples, exact point-to-disc distances), apart from the library's checks.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "core/trajectory/curvature_search.hpp"
#include "core/trajectory/segment_exposure_cache.hpp"
#include "core/trajectory/start_turn.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

Threat disc(const Vec2& p, double r, const std::string& id) {
  Threat t;
  t.id = id;
  t.position = p;
  t.lethal_radius = r;
  return t;
}

struct Mission {
  Vec2 start = Vec2::Zero(), target = Vec2::Zero();
  double heading = 0.0;
  Rect field;
  std::vector<Threat> threats;
  CurvatureSearchOptions options;
};

// Everything a returned path must satisfy, checked independently of the library (except
// for lengths and exposures, which must equal the library's own sums exactly). Returns the
// failures, empty when the path holds.
std::string check_path(const Mission& m, const FlownPath& p, SegmentExposureCache& cache) {
  std::ostringstream bad;
  const CurvatureSearchOptions& o = m.options;
  const double R = o.radius;
  if (!p.flyable || p.segments.empty()) return "not flyable or no segments";
  if ((segment_start(p.segments.front()) - m.start).norm() > 1e-9) bad << "does not start at the start; ";
  if (std::abs(wrap_angle(segment_heading(p.segments.front(), 0.0) - m.heading)) > 1e-9) bad << "start heading differs; ";
  if (!(segment_end(p.segments.back()) == m.target)) bad << "does not end exactly at the target; ";
  try {
    Trajectory(p.segments, 1.0, 0.0);
  } catch (const std::exception& e) {
    bad << "segments do not join: " << e.what() << "; ";
  }
  double length = 0.0, exposure = 0.0;
  for (size_t k = 0; k < p.segments.size(); ++k) {
    const PathSegment& s = p.segments[k];
    length += segment_length(s);
    exposure += cache.segment(s);
    if (const auto* a = std::get_if<ArcSegment>(&s))
      if (!(a->radius >= R * (1.0 - 1e-12))) bad << "arc " << k << " has radius " << a->radius << " < R; ";
    if (k > 0) {
      const PathSegment& q = p.segments[k - 1];
      if ((segment_end(q) - segment_start(s)).norm() > 1e-9) bad << "gap at join " << k << "; ";
      const double dh = wrap_angle(segment_heading(q, segment_length(q)) - segment_heading(s, 0.0));
      if (std::abs(dh) > 1e-7) bad << "heading jumps by " << dh << " at join " << k << "; ";
    }
  }
  if (std::abs(length - p.length) > 1e-12 * length) bad << "length " << p.length << " != sum " << length << "; ";
  if (std::abs(exposure - p.exposure) > 1e-12 * exposure) bad << "exposure " << p.exposure << " != sum " << exposure << "; ";
  // Dense walk: spacing <= 1e-3 R.
  const double h = 1e-3 * R;
  double clearance = INFINITY, walked = 0.0;
  bool inside = true, entered = false, recedes = false;
  double last_d = INFINITY;
  for (const PathSegment& s : p.segments) {
    const double L = segment_length(s);
    const long n = std::max<long>(2, static_cast<long>(std::ceil(L / h)));
    // Threats that can matter for this segment: within (segment extent + the best so far).
    const Vec2 mid = segment_point(s, 0.5 * L);
    std::vector<const Threat*> near;
    for (const Threat& t : m.threats)
      if ((t.position - mid).norm() - t.lethal_radius <= 0.5 * L + std::min(clearance, 1e300)) near.push_back(&t);
    for (long i = 0; i <= n; ++i) {
      const double si = L * static_cast<double>(i) / static_cast<double>(n);
      const Vec2 q = segment_point(s, si);
      for (const Threat* t : near) clearance = std::min(clearance, (t->position - q).norm() - t->lethal_radius);
      if (o.keep_in_field && !m.field.contains(q, 1e-9)) inside = false;
      const double d = (q - m.target).norm();
      const double remaining = p.length - walked - si;
      if (o.capture_radius > 0.0) {
        if (d < o.capture_radius * (1.0 - 1e-9)) entered = true;
        // Inside the capture disc the distance must only fall (any rise follows a local
        // minimum inside the disc: an early arrival), up to rounding and the end.
        if (entered && d > last_d + 1e-9 * R && remaining > 1e-6 * R) recedes = true;
      }
      last_d = d;
    }
    walked += L;
  }
  if (!(clearance >= o.clearance_margin - 1e-9)) bad << "walked clearance " << clearance << " < margin " << o.clearance_margin << "; ";
  if (std::isfinite(clearance) && !(std::abs(clearance - p.clearance) <= h + 1e-9))
    bad << "reported clearance " << p.clearance << " but walked " << clearance << "; ";
  if (!(p.clearance >= o.clearance_margin)) bad << "reported clearance below the margin; ";
  if (!inside) bad << "leaves the field; ";
  if (o.keep_in_field && !p.inside_field) bad << "inside_field false; ";
  if (recedes) bad << "passes the capture disc before its end; ";
  if (o.capture_radius > 0.0 && remaining_at_first_capture(p.segments, m.target, o.capture_radius) > 1e-9 * p.length)
    bad << "remaining_at_first_capture > 0; ";
  if (!p.corner_lambda.empty()) bad << "corner_lambda not empty; ";
  if (p.waypoints.size() < 2 || !(p.waypoints.front() == m.start) || !(p.waypoints.back() == m.target)) bad << "waypoints; ";
  return bad.str();
}

struct Searched {
  CurvatureSearchResult result;
  std::string failures;
};
Searched search_mission(const Mission& m) {
  SegmentExposureCache cache(m.threats, 1e-3, 1e-9, 1e-6);
  Searched r;
  r.result = search_curvature_bounded_path(m.start, m.heading, m.target, m.field, cache, m.options);
  if (r.result.report.found) r.failures = check_path(m, r.result.path, cache);
  return r;
}

// A wall of overlapping discs across the field with one gap far from the straight line.
Mission wall_mission() {
  Mission m;
  m.field = Rect{0, 0, 100, 60};
  m.start = Vec2(10, 30);
  m.target = Vec2(90, 30);
  for (int i = 0; i <= 15; ++i) {
    const double y = 4.0 * i;
    if (y > 5.0 && y < 15.0) continue;  // discs at 4 and 16 leave a gap 6 m wide at y = 10
    m.threats.push_back(disc(Vec2(50, y), 3.0, "W" + std::to_string(i)));
  }
  m.options.radius = 3.0;
  return m;
}

TEST(CurvatureSearch, FindsTheGapInAWall) {
  Mission m = wall_mission();
  const Searched r = search_mission(m);
  ASSERT_TRUE(r.result.report.found) << r.result.path.message;
  EXPECT_EQ(r.failures, "");
  std::printf("wall: %s, %zu expansions, %.1f ms, %zu segments, length %.2f\n", r.result.report.resolution().c_str(),
              r.result.report.expansions, r.result.report.ms, r.result.path.segments.size(), r.result.path.length);
  // It crosses x = 50 through the gap.
  const Trajectory tr(r.result.path.segments, 1.0, 0.0);
  bool crossed = false;
  for (const TrajectoryState& s : tr.sample(100.0))
    if (std::abs(s.position.x() - 50.0) < 0.02) crossed = crossed || (s.position.y() > 7.0 && s.position.y() < 13.0);
  EXPECT_TRUE(crossed);
  EXPECT_LT(r.result.path.segments.size(), 40u) << "merging left many segments";
  EXPECT_NE(r.result.path.message.find("curvature-bounded"), std::string::npos);
  EXPECT_GT(r.result.report.cell, 0.0);
  // With a margin it still fits (the gap is 6 m wide), and the margin is kept.
  m.options.clearance_margin = 1.0;
  const Searched r2 = search_mission(m);
  ASSERT_TRUE(r2.result.report.found) << r2.result.path.message;
  EXPECT_EQ(r2.failures, "");
  // A margin that closes the gap: exhausted without a path.
  m.options.clearance_margin = 3.2;
  const Searched r3 = search_mission(m);
  EXPECT_FALSE(r3.result.report.found);
  EXPECT_TRUE(r3.result.report.exhausted);
}

TEST(CurvatureSearch, ExposureIsTheCacheSumAndMatchesAnIndependentOracle) {
  Mission m = wall_mission();
  m.options.w_T = 50.0;
  SegmentExposureCache cache(m.threats, 1e-3, 1e-9, 0.0);
  const CurvatureSearchResult res = search_curvature_bounded_path(m.start, m.heading, m.target, m.field, cache, m.options);
  ASSERT_TRUE(res.report.found);
  EXPECT_EQ(check_path(m, res.path, cache), "");
  double oracle = 0.0;
  for (const PathSegment& s : res.path.segments) oracle += testing_support::segment_exposure_oracle(s, m.threats, 1e-3);
  EXPECT_NEAR(res.path.exposure, oracle, 1e-6 * oracle);
}

TEST(CurvatureSearch, TurnsAwayFromADiscDeadAhead) {
  Mission m;
  m.field = Rect{0, 0, 100, 60};
  m.start = Vec2(20, 30);
  m.heading = 0.0;
  m.target = Vec2(80, 30);
  m.threats = {disc(Vec2(27, 30), 4.0, "A")};
  m.options.radius = 3.0;
  const Searched r = search_mission(m);
  ASSERT_TRUE(r.result.report.found) << r.result.path.message;
  EXPECT_EQ(r.failures, "");
  ASSERT_TRUE(std::holds_alternative<ArcSegment>(r.result.path.segments.front()));
  EXPECT_GE(r.result.path.clearance, 0.0);
  EXPECT_TRUE(r.result.path.safe());
}

TEST(CurvatureSearch, TheDirectShotIsTakenWhenClear) {
  Mission m;
  m.field = Rect{0, 0, 100, 60};
  m.start = Vec2(10, 10);
  m.heading = 1.0;
  m.target = Vec2(80, 40);
  m.options.radius = 5.0;
  const Searched r = search_mission(m);
  ASSERT_TRUE(r.result.report.found);
  EXPECT_EQ(r.failures, "");
  const StartTurn st = plan_start_turn(m.start, m.heading, m.target, m.options.radius);
  EXPECT_NEAR(r.result.path.length, st.length, 1e-9 * st.length);
  EXPECT_EQ(r.result.path.segments.size(), 2u);
  EXPECT_EQ(r.result.report.expansions, 0u);
}

// A ring of overlapping discs around the target: no path, and the search says so.
TEST(CurvatureSearch, AnEnclosedTargetExhaustsTheLattice) {
  Mission m;
  m.field = Rect{0, 0, 100, 60};
  m.start = Vec2(10, 30);
  m.target = Vec2(60, 30);
  for (int i = 0; i < 16; ++i) {
    const double a = 2.0 * M_PI * i / 16;
    m.threats.push_back(disc(m.target + 10.0 * Vec2(std::cos(a), std::sin(a)), 2.5, "R" + std::to_string(i)));
  }
  m.options.radius = 2.0;
  const Searched r = search_mission(m);
  EXPECT_FALSE(r.result.report.found);
  EXPECT_TRUE(r.result.report.exhausted);
  EXPECT_FALSE(r.result.path.flyable);
  // The first lattice, the same seeded with the start's links, then every refinement.
  EXPECT_EQ(r.result.report.searches, 2 + m.options.refinements);
  EXPECT_EQ(r.result.report.exhausted_cell, r.result.report.cell);
  EXPECT_GT(r.result.report.expansions, 100u);
  EXPECT_NE(r.result.report.resolution().find("16 headings"), std::string::npos);
  // A budget stops it short of the claim.
  m.options.max_expansions = 50;
  const Searched b = search_mission(m);
  EXPECT_FALSE(b.result.report.found);
  EXPECT_FALSE(b.result.report.exhausted);
  EXPECT_LE(b.result.report.expansions, 50u);
  // The interrupt ends it by its exception.
  m.options.max_expansions = 0;
  m.options.interrupt = [] { throw std::runtime_error("time is up"); };
  EXPECT_THROW(search_mission(m), std::runtime_error);
}

TEST(CurvatureSearch, NoPathWhereTheStartOrTargetIsInsideADiscOrOutsideTheField) {
  Mission m = wall_mission();
  m.target = Vec2(50, 0.5);  // inside disc W0
  Searched r = search_mission(m);
  EXPECT_FALSE(r.result.report.found);
  EXPECT_TRUE(r.result.report.exhausted);
  m = wall_mission();
  m.target = Vec2(120, 30);
  r = search_mission(m);
  EXPECT_FALSE(r.result.report.found);
  EXPECT_TRUE(r.result.report.exhausted);
  // Outside the field is allowed when asked.
  m.options.keep_in_field = false;
  r = search_mission(m);
  EXPECT_TRUE(r.result.report.found) << r.result.path.message;
  EXPECT_EQ(r.failures, "");
}

TEST(CurvatureSearch, HonoursTheCaptureRadius) {
  // The target sits just behind the start: the direct turn would sweep through the capture
  // disc before reaching the target.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int found = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Mission m;
    m.field = Rect{0, 0, 60, 60};
    m.start = Vec2(30, 30);
    m.heading = 2.0 * M_PI * u(rng);
    const double a = m.heading + M_PI * (0.6 + 0.8 * u(rng));
    m.target = m.start + (4.0 + 8.0 * u(rng)) * Vec2(std::cos(a), std::sin(a));
    m.options.radius = 2.0 + 3.0 * u(rng);
    m.options.capture_radius = 1.0 + 3.0 * u(rng);
    const Searched r = search_mission(m);
    if (!r.result.report.found) continue;
    ++found;
    EXPECT_EQ(r.failures, "") << "trial " << trial;
  }
  EXPECT_GE(found, 15);
}

struct RandomCase {
  Mission mission;
  std::string describe;
};

RandomCase random_case(std::uint64_t seed, int n_override = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomCase rc;
  Mission& m = rc.mission;
  m.field = Rect{0, 0, 100, 100};
  const int n = n_override > 0 ? n_override : 30 + static_cast<int>(71 * u(rng));
  const double spacing = std::sqrt(100.0 * 100.0 / n);
  for (int j = 0; j < n; ++j)
    m.threats.push_back(disc(Vec2(100 * u(rng), 100 * u(rng)), spacing * (0.1 + 0.5 * u(rng)), "T" + std::to_string(j)));
  m.options.radius = spacing * 0.02 * std::pow(50.0, u(rng));  // 0.02 to 1 spacing
  m.options.clearance_margin = u(rng) < 0.5 ? 0.0 : 0.1 * spacing * u(rng);
  m.options.capture_radius = u(rng) < 0.5 ? 0.0 : 0.5 * spacing * u(rng);
  m.options.w_T = u(rng) < 0.7 ? 0.0 : 200.0;
  auto clear_point = [&](double x0, double x1) {
    for (;;) {
      const Vec2 p(x0 + (x1 - x0) * u(rng), 5 + 90 * u(rng));
      bool ok = true;
      for (const Threat& t : m.threats) ok = ok && (t.position - p).norm() - t.lethal_radius > m.options.clearance_margin + 0.05 * spacing;
      if (ok) return p;
    }
  };
  m.start = clear_point(2, 15);
  m.target = clear_point(85, 98);
  m.heading = 2.0 * M_PI * (u(rng) - 0.5);
  std::ostringstream d;
  d << "seed " << seed << ": " << n << " threats (spacing " << spacing << "), R = " << m.options.radius
    << ", margin = " << m.options.clearance_margin << ", capture = " << m.options.capture_radius
    << ", w_T = " << m.options.w_T << ", start (" << m.start.x() << ", " << m.start.y() << ") heading " << m.heading
    << ", target (" << m.target.x() << ", " << m.target.y() << ")";
  rc.describe = d.str();
  return rc;
}

TEST(CurvatureSearch, EveryPathOnRandomFieldsHoldsUp) {
  int found = 0, exhausted = 0, cases = 0;
  double worst_ms = 0.0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const RandomCase rc = random_case(seed);
    const Searched r = search_mission(rc.mission);
    ++cases;
    worst_ms = std::max(worst_ms, r.result.report.ms);
    if (r.result.report.exhausted) ++exhausted;
    if (!r.result.report.found) continue;
    ++found;
    EXPECT_EQ(r.failures, "") << rc.describe;
  }
  std::printf("random fields: %d of %d found, %d exhausted without a path, slowest %.1f ms\n", found, cases, exhausted, worst_ms);
  EXPECT_GE(found, cases * 3 / 4);
}

// To a circle: the path ends on it, its last segment the tangent line, heading the circle's
// way round; and it holds up like any path (checked with the end as its target).
TEST(CurvatureSearch, JoinsAGoalCircleTangentiallyOnRandomFields) {
  int found = 0, cases = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const RandomCase rc = random_case(seed);
    Mission m = rc.mission;
    const double R = m.options.radius;
    std::mt19937_64 rng(seed * 7919);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // A clear circle of radius R (found by trying centres; none on some fields).
    TangentGoal goal;
    goal.radius = R;
    goal.side = seed % 2 ? 1.0 : -1.0;
    bool have = false;
    for (int t = 0; t < 2000 && !have; ++t) {
      const Vec2 c(R + (100 - 2 * R) * u(rng), R + (100 - 2 * R) * u(rng));
      bool ok = R < 50.0;
      for (const Threat& th : m.threats) ok = ok && (th.position - c).norm() - th.lethal_radius >= R + m.options.clearance_margin + 1e-6;
      if (ok) goal.centre = c, have = true;
    }
    if (!have) continue;
    ++cases;
    SegmentExposureCache cache(m.threats, 1e-3, 1e-9, 1e-6);
    const CurvatureSearchResult r =
        search_curvature_bounded_path_to_circle(m.start, m.heading, goal, m.target, m.field, cache, m.options);
    if (!r.report.found) continue;
    ++found;
    const FlownPath& p = r.path;
    const Vec2 end = segment_end(p.segments.back());
    const auto* line = std::get_if<LineSegment>(&p.segments.back());
    ASSERT_NE(line, nullptr) << rc.describe;
    const Vec2 u_dir = (line->p1 - line->p0).normalized(), to_centre = goal.centre - end;
    EXPECT_NEAR(to_centre.norm(), R, 1e-9 * 100) << rc.describe;
    EXPECT_NEAR(u_dir.dot(to_centre), 0.0, 1e-9 * 100) << rc.describe;
    EXPECT_GT(goal.side * (u_dir.x() * to_centre.y() - u_dir.y() * to_centre.x()), 0.0) << "the wrong way round; " << rc.describe;
    // The capture rule is the target's, which the path must keep out of before any end.
    if (m.options.capture_radius > 0.0)
      EXPECT_FALSE(remaining_at_first_capture(p.segments, m.target, m.options.capture_radius) > 1e-9 * p.length) << rc.describe;
    Mission at_end = m;
    at_end.target = end;
    at_end.options.capture_radius = 0.0;
    EXPECT_EQ(check_path(at_end, p, cache), "") << rc.describe;
  }
  std::printf("goal circles: %d of %d found\n", found, cases);
  EXPECT_GE(found, cases / 2);
}

// A length window: the path returned is that long, and holds up like any path.
TEST(CurvatureSearch, ALengthWindowGivesAPathOfThatLength) {
  int found = 0, cases = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    RandomCase rc = random_case(seed);
    Mission& m = rc.mission;
    const Searched shortest = search_mission(m);
    if (!shortest.result.report.found) continue;
    ++cases;
    const double L0 = shortest.result.path.length;
    m.options.min_length = 1.3 * L0;
    m.options.max_length = 1.4 * L0;
    const Searched r = search_mission(m);
    if (!r.result.report.found) continue;
    ++found;
    EXPECT_GE(r.result.path.length, m.options.min_length) << rc.describe;
    EXPECT_LE(r.result.path.length, m.options.max_length) << rc.describe;
    EXPECT_EQ(r.failures, "") << rc.describe;
  }
  std::printf("length windows [1.3, 1.4] x the shortest: %d of %d found\n", found, cases);
  EXPECT_GE(found, cases * 2 / 3);
}

TEST(CurvatureSearch, IsDeterministic) {
  for (std::uint64_t seed : {3u, 11u, 17u}) {
    const RandomCase rc = random_case(seed);
    const Searched a = search_mission(rc.mission);
    // Through a warm cache the same.
    SegmentExposureCache cache(rc.mission.threats, 1e-3, 1e-9, 1e-6);
    const Mission& m = rc.mission;
    search_curvature_bounded_path(m.start, m.heading, m.target, m.field, cache, m.options);
    const CurvatureSearchResult b = search_curvature_bounded_path(m.start, m.heading, m.target, m.field, cache, m.options);
    ASSERT_EQ(a.result.report.found, b.report.found) << rc.describe;
    EXPECT_EQ(a.result.report.expansions, b.report.expansions) << rc.describe;
    ASSERT_EQ(a.result.path.segments.size(), b.path.segments.size()) << rc.describe;
    for (size_t k = 0; k < b.path.segments.size(); ++k) {
      const PathSegment &x = a.result.path.segments[k], &y = b.path.segments[k];
      ASSERT_EQ(x.index(), y.index());
      if (const auto* l = std::get_if<LineSegment>(&x)) {
        const LineSegment& l2 = std::get<LineSegment>(y);
        EXPECT_TRUE(l->p0 == l2.p0 && l->p1 == l2.p1) << rc.describe << ", segment " << k;
      } else {
        const ArcSegment &a1 = std::get<ArcSegment>(x), &a2 = std::get<ArcSegment>(y);
        EXPECT_TRUE(a1.centre == a2.centre && a1.radius == a2.radius && a1.start_angle == a2.start_angle && a1.sweep == a2.sweep)
            << rc.describe << ", segment " << k;
      }
    }
    EXPECT_EQ(a.result.path.exposure, b.path.exposure);
    EXPECT_EQ(a.result.path.clearance, b.path.clearance);
  }
}

// A 2,000-threat field (the size the lattice cap is made for): paths hold up and the search
// stays within its time scale.
TEST(CurvatureSearch, LargeFieldsStayFast) {
  double total = 0.0, worst = 0.0;
  int found = 0;
  for (std::uint64_t seed = 104; seed <= 107; ++seed) {
    RandomCase rc = random_case(seed, 2000);
    rc.mission.options.w_T = 0.0;
    const Searched r = search_mission(rc.mission);
    total += r.result.report.ms;
    worst = std::max(worst, r.result.report.ms);
    if (!r.result.report.found) continue;
    ++found;
    EXPECT_EQ(r.failures, "") << rc.describe;
  }
  std::printf("2,000 threats: %d of 4 found, mean %.1f ms, slowest %.1f ms\n", found, total / 4, worst);
  EXPECT_GE(found, 3);
  EXPECT_LT(worst, 10000.0);
}

TEST(CurvatureSearch, OptionsNameTheirWrongValue) {
  CurvatureSearchOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("radius"), std::string::npos);
  o.radius = 2.0;
  EXPECT_TRUE(o.IsValid(&why));
  auto bad = [&](auto edit, const std::string& name) {
    CurvatureSearchOptions b = o;
    edit(b);
    std::string w;
    EXPECT_FALSE(b.IsValid(&w)) << name;
    EXPECT_NE(w.find(name), std::string::npos) << w;
  };
  bad([](CurvatureSearchOptions& b) { b.radius = INFINITY; }, "radius");
  bad([](CurvatureSearchOptions& b) { b.clearance_margin = -1.0; }, "clearance_margin");
  bad([](CurvatureSearchOptions& b) { b.cell = NAN; }, "cell");
  bad([](CurvatureSearchOptions& b) { b.headings = 2; }, "headings");
  bad([](CurvatureSearchOptions& b) { b.refinements = -1; }, "refinements");
  bad([](CurvatureSearchOptions& b) { b.w_L = -1.0; }, "w_L");
  bad([](CurvatureSearchOptions& b) { b.w_T = NAN; }, "w_T");
  bad([](CurvatureSearchOptions& b) { b.capture_radius = -0.5; }, "capture_radius");
  bad([](CurvatureSearchOptions& b) { b.ranking_tail_tol = 1.0; }, "ranking_tail_tol");
  bad([](CurvatureSearchOptions& b) { b.min_length = -1.0; }, "min_length");
  bad([](CurvatureSearchOptions& b) { b.min_length = 5.0, b.max_length = 5.0; }, "max_length");
  // Invalid options and non-finite inputs throw.
  std::vector<Threat> none;
  SegmentExposureCache cache(none, 1e-3, 1e-9);
  const Rect field{0, 0, 10, 10};
  CurvatureSearchOptions zero;
  EXPECT_THROW(search_curvature_bounded_path(Vec2(1, 1), 0.0, Vec2(9, 9), field, cache, zero), std::invalid_argument);
  EXPECT_THROW(search_curvature_bounded_path(Vec2(NAN, 1), 0.0, Vec2(9, 9), field, cache, o), std::invalid_argument);
  EXPECT_THROW(search_curvature_bounded_path(Vec2(1, 1), INFINITY, Vec2(9, 9), field, cache, o), std::invalid_argument);
  EXPECT_THROW(search_curvature_bounded_path(Vec2(1, 1), 0.0, Vec2(9, 9), Rect{0, 0, 0, 10}, cache, o), std::invalid_argument);
}

}  // namespace
}  // namespace cti
