// The joint fit of crowded corners (corner_fit.hpp) against independent oracles: the inverse
// of D against bisection, every fit it reports as met against the length and the legs, and
// every refusal it certifies against a brute-force search over a dense grid of lambdas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <vector>

#include "core/trajectory/corner_fit.hpp"
#include "core/trajectory/fillet_corner.hpp"

namespace cti {
namespace {

// Corners on a polyline from the origin with the given signed turns and leg lengths.
std::vector<FilletCorner> corners_of(const std::vector<double>& legs, const std::vector<double>& turns, double R) {
  std::vector<FilletCorner> out;
  Vec2 p(0.0, 0.0);
  double heading = 0.0;
  for (size_t i = 0; i < turns.size(); ++i) {
    p += legs[i] * Vec2(std::cos(heading), std::sin(heading));
    const Vec2 in(std::cos(heading), std::sin(heading));
    heading += turns[i];
    out.emplace_back(p, in, Vec2(std::cos(heading), std::sin(heading)), R);
  }
  return out;
}

// Over every choice of a grid of `points` lambdas per corner (0 to lambda_w) that fits on the
// usable legs: the least and the most total excess (+-inf when none fits), and whether one
// connected set of fitting choices (neighbours differ by one grid step in one corner) has
// excesses on both sides of the target, so that a fit of the target exists on it (to the
// grid's resolution). Fitting sets need not be connected: D is not monotone in lambda above
// a turn of 106 deg.
struct GridRange {
  double lo = INFINITY, hi = -INFINITY;
  bool connected_across = false;
};
GridRange brute_force_range(const std::vector<FilletCorner>& corners, const std::vector<double>& legs, int points,
                            double target, double margin) {
  const size_t n = corners.size();
  std::vector<double> usable;
  for (double l : legs) usable.push_back(usable_leg_length(l));
  std::vector<std::vector<double>> D(n), e(n);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < points; ++k) {
      const double l = corners[i].lambda_w() * k / (points - 1);
      D[i].push_back(corners[i].tangent_distance(l));
      e[i].push_back(corners[i].length_excess(l));
    }
  size_t total = 1;
  for (size_t i = 0; i < n; ++i) total *= static_cast<size_t>(points);
  std::vector<int> c(n);
  const auto decode = [&](size_t id) {
    for (size_t i = 0; i < n; ++i) c[i] = static_cast<int>(id % points), id /= points;
  };
  std::vector<char> fits(total, 0);
  std::vector<double> excess(total, 0.0);
  GridRange r;
  for (size_t id = 0; id < total; ++id) {
    decode(id);
    bool ok = D[0][c[0]] <= usable[0] && D[n - 1][c[n - 1]] <= usable[n];
    double sum = 0.0;
    for (size_t i = 0; i < n && ok; ++i) {
      if (i > 0) ok = D[i - 1][c[i - 1]] + D[i][c[i]] <= usable[i];
      sum += e[i][c[i]];
    }
    if (!ok) continue;
    fits[id] = 1, excess[id] = sum;
    r.lo = std::min(r.lo, sum), r.hi = std::max(r.hi, sum);
  }
  // Connected sets by union-find over grid neighbours that both fit.
  std::vector<size_t> parent(total);
  for (size_t id = 0; id < total; ++id) parent[id] = id;
  const std::function<size_t(size_t)> root = [&](size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  size_t stride = 1;
  for (size_t i = 0; i < n; ++i, stride *= static_cast<size_t>(points))
    for (size_t id = 0; id < total; ++id) {
      if (!fits[id] || (id / stride) % points + 1 >= static_cast<size_t>(points) || !fits[id + stride]) continue;
      parent[root(id)] = root(id + stride);
    }
  std::vector<double> lo(total, INFINITY), hi(total, -INFINITY);
  for (size_t id = 0; id < total; ++id) {
    if (!fits[id]) continue;
    const size_t a = root(id);
    lo[a] = std::min(lo[a], excess[id]), hi[a] = std::max(hi[a], excess[id]);
    if (lo[a] < target - margin && target + margin < hi[a]) r.connected_across = true;
  }
  return r;
}

TEST(FilletCornerInverse, RisingAndFallingRootsAgreeWithBisection) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double beta = 0.01 + 3.1 * u(rng), R = 0.1 + 50.0 * u(rng);
    const FilletCorner k(Vec2(0, 0), Vec2(1, 0), Vec2(std::cos(beta), std::sin(beta)), R);
    if (!k.has_transition()) continue;
    const double peak = 0.5 * M_PI - 0.5 * beta;
    const double d = k.tangent_distance(0.0) + u(rng) * (k.tangent_distance(peak) - k.tangent_distance(0.0));
    SCOPED_TRACE(::testing::Message() << "beta " << beta << ", R " << R << ", d " << d);
    const double rising = k.rising_lambda_at_tangent_distance(d);
    EXPECT_LE(k.tangent_distance(rising), d);
    // Oracle: bisection on [0, peak], where D rises.
    double lo = 0.0, hi = peak;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (k.tangent_distance(mid) <= d ? lo : hi) = mid;
    }
    EXPECT_NEAR(rising, lo, 1e-9 * (1.0 + peak));
    const double falling = k.falling_lambda_at_tangent_distance(d);
    EXPECT_LE(k.tangent_distance(falling), d);
    EXPECT_GE(falling, peak);
    // Oracle on [peak, peak + pi/2], where D falls.
    lo = peak, hi = peak + 0.5 * M_PI;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (k.tangent_distance(mid) <= d ? hi : lo) = mid;
    }
    EXPECT_NEAR(falling, hi, 1e-9 * (1.0 + hi));
  }
}

TEST(CornerFit, MetFitsAreExactAndRefusalsHaveNoGridFitAcross) {
  std::mt19937 rng(97);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int met = 0, refused = 0, unmet_with_grid_fit = 0, compared = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const size_t n = 1 + trial % 6;  // the brute force below for up to 3 corners
    const double R = 0.5 + 5.0 * u(rng);
    std::vector<double> legs, turns;
    for (size_t i = 0; i <= n; ++i) legs.push_back(R * (0.2 + 4.0 * u(rng)));
    for (size_t i = 0; i < n; ++i) turns.push_back((0.1 + 2.8 * u(rng)) * (u(rng) < 0.5 ? -1 : 1));
    const std::vector<FilletCorner> corners = corners_of(legs, turns, R);
    const double target = trial % 4 == 0 ? R * (u(rng) - 0.5) : 0.0;
    std::ostringstream tag;
    tag << "trial " << trial << ": R " << R << ", target " << target << ", legs";
    for (double l : legs) tag << " " << l;
    tag << ", turns";
    for (double t : turns) tag << " " << t;
    SCOPED_TRACE(tag.str());
    const CornerFit fit = fit_corner_lambdas(corners, legs, target);
    double total = 0.0;
    for (double l : legs) total += l;
    const bool is_met = fit.report.status == SolverStatus::Converged && std::abs(fit.length_error) <= 1e-9 * total &&
                        fit.max_overrun <= 0.0;
    if (fit.report.solver == "exact") {
      // The exact constructions report only what they meet.
      EXPECT_TRUE(is_met) << fit.report.BriefReport() << " error " << fit.length_error << " overrun " << fit.max_overrun;
    }
    for (size_t i = 0; i < n; ++i) {
      EXPECT_GE(fit.lambda[i], 0.0);
      EXPECT_LE(fit.lambda[i], corners[i].lambda_w());
    }
    if (fit.report.solver == "bound") ++refused;
    if (is_met) ++met;
    if (n > 3) continue;
    const GridRange grid = brute_force_range(corners, legs, n == 3 ? 60 : 300, target, 1e-6 * R);
    ++compared;
    const bool grid_across = grid.lo <= target && target <= grid.hi;
    if (fit.report.solver == "bound") {
      EXPECT_EQ(fit.report.status, SolverStatus::Infeasible);
      // A refusal says every fit's excess lies on one side of the target.
      EXPECT_FALSE(grid_across) << "the grid has fits with excess " << grid.lo << " .. " << grid.hi << ": "
                                << fit.report.message;
    }
    // Where one connected set of fitting choices has excesses on both sides of the target, a
    // fit of it exists; count where none was found.
    if (!is_met && grid.connected_across) {
      ++unmet_with_grid_fit;
      ADD_FAILURE() << "not met although connected grid fits cross the target; all range over " << grid.lo << " .. " << grid.hi << ": "
                    << fit.report.BriefReport() << ", error " << fit.length_error;
    }
  }
  // Seed 97: both outcomes occur (so both checks above ran).
  EXPECT_GT(met, 50);
  EXPECT_GT(refused, 100);
  EXPECT_EQ(compared, 300);
  EXPECT_EQ(unmet_with_grid_fit, 0);
}

TEST(CornerFit, ShortLegsBetweenRoomyCornersAreMetByTheChainOrTheShares) {
  // Two 90-degree corners 2.6 R apart cannot take lambda*; the 150-degree corners on long legs
  // around them make up the length.
  const double R = 1.0, d = M_PI / 180.0;
  const std::vector<double> legs{10, 2.6, 10, 10, 10};
  const std::vector<FilletCorner> corners = corners_of(legs, {90 * d, 90 * d, -150 * d, 150 * d}, R);
  const CornerFit fit = fit_corner_lambdas(corners, legs, 0.0);
  EXPECT_EQ(fit.report.solver, "exact") << fit.report.BriefReport();
  EXPECT_TRUE(fit.report.ok());
  EXPECT_NEAR(fit.length_error, 0.0, 1e-12 * 42.6);
  EXPECT_LE(fit.max_overrun, 0.0);
  // The crowded pair gives up length (below lambda*), some roomy corner adds it (above).
  EXPECT_LT(fit.lambda[0], corners[0].lambda_star());
  EXPECT_LT(fit.lambda[1], corners[1].lambda_star());
  EXPECT_TRUE(fit.lambda[2] > corners[2].lambda_star() || fit.lambda[3] > corners[3].lambda_star());
}

TEST(CornerFit, FromAGivenStartTheSolveReturnsToLambdaStar) {
  // Nothing crowded: lambda* meets the length; the bounded least-squares solve (Ceres), started
  // far from it, comes back.
  const double R = 4.0;
  const std::vector<double> legs{30, 25, 40, 30, 35};
  const std::vector<FilletCorner> corners = corners_of(legs, {1.2, -0.8, 2.0, -2.4}, R);
  std::vector<double> start;
  for (const FilletCorner& c : corners)
    start.push_back(0.5 * c.lambda_w() + (c.lambda_star() < 0.5 * c.lambda_w() ? 0.4 : -0.4) * c.lambda_w());
  const CornerFit fit = fit_corner_lambdas(corners, legs, 0.0, start);
  EXPECT_EQ(fit.report.solver, "ceres");
  EXPECT_TRUE(fit.report.ok()) << fit.report.BriefReport();
  for (size_t i = 0; i < corners.size(); ++i) EXPECT_NEAR(fit.lambda[i], corners[i].lambda_star(), 1e-6) << "corner " << i;
  EXPECT_NEAR(fit.length_error, 0.0, 1e-12 * 160.0);
  EXPECT_LE(fit.max_overrun, 0.0);
  // Without a start: lambda* itself, to rounding (the shares at t = 0).
  const CornerFit direct = fit_corner_lambdas(corners, legs, 0.0);
  EXPECT_EQ(direct.report.solver, "exact");
  for (size_t i = 0; i < corners.size(); ++i) EXPECT_NEAR(direct.lambda[i], corners[i].lambda_star(), 1e-12);
}

TEST(CornerFit, ARefusalNamesTheReachableRange) {
  // Two 90s 2.6 R apart with no other corner: nothing can make up what they lose.
  const double R = 1.0, d = M_PI / 180.0;
  const std::vector<double> legs{10, 2.6, 10};
  const CornerFit fit = fit_corner_lambdas(corners_of(legs, {90 * d, 90 * d}, R), legs, 0.0);
  EXPECT_EQ(fit.report.solver, "bound");
  EXPECT_EQ(fit.report.status, SolverStatus::Infeasible);
  EXPECT_NE(fit.report.message.find("range over"), std::string::npos) << fit.report.message;
  EXPECT_LT(fit.length_error, 0.0);
}

TEST(CornerFitCache, ReturnsWhatTheFitComputes) {
  const double R = 1.0, d = M_PI / 180.0;
  const std::vector<double> legs{10, 2.6, 10, 10, 10};
  const std::vector<FilletCorner> corners = corners_of(legs, {90 * d, 90 * d, -150 * d, 150 * d}, R);
  CornerFitCache cache;
  const CornerFit direct = fit_corner_lambdas(corners, legs, 0.0);
  const CornerFit first = cache.fit(corners, legs, 0.0), second = cache.fit(corners, legs, 0.0);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(first.lambda, direct.lambda);
  EXPECT_EQ(second.lambda, direct.lambda);
  // Another target is another fit.
  cache.fit(corners, legs, 0.01);
  EXPECT_EQ(cache.misses(), 2u);
}

}  // namespace
}  // namespace cti
