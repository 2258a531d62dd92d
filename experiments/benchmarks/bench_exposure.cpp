// Exposure evaluation: one segment against a field of N threats, both rules.
#include <benchmark/benchmark.h>

#include "core/model/random_scenario.hpp"
#include "core/threats/exposure.hpp"
#include "core/threats/far_field.hpp"
#include "core/threats/line_exposure.hpp"
#include "core/threats/threat_grid.hpp"

#include <random>

namespace cti {
namespace {

// n threats of the random mission generator in a 100 m x 100 m field.
ThreatField random_field(int n) {
  RandomScenarioParams p;
  p.threats = n;
  p.vehicles = 1;
  p.lethal_radius = 0.0;
  return ThreatField(random_scenario(p, 42u, "exposure").threats, 0.1);
}

void BM_ExposureThreePoint(benchmark::State& state) {
  const ThreatField f = random_field(static_cast<int>(state.range(0)));
  const Vec2 a(10, 10), b(90, 80);
  for (auto _ : state) benchmark::DoNotOptimize(segment_exposure_three_point(f, a, b));
  state.SetItemsProcessed(state.iterations() * state.range(0) * 3);  // threat evaluations
}
BENCHMARK(BM_ExposureThreePoint)->RangeMultiplier(10)->Range(10, 10000);

void BM_ExposureGaussLegendre(benchmark::State& state) {
  const ThreatField f = random_field(static_cast<int>(state.range(0)));
  const Vec2 a(10, 10), b(90, 80);
  for (auto _ : state) benchmark::DoNotOptimize(segment_exposure_gauss_legendre(f, a, b, 1e-8));
}
BENCHMARK(BM_ExposureGaussLegendre)->RangeMultiplier(10)->Range(10, 10000);

// Point intensity on uniform fields of n threats, one per 100 m^2 (the scaling experiment's
// density, scaled): the nearest-first ring walk to 1e-4 against the far-field expansion, and
// what building the expansion costs. Queries at random points inside the field.
struct UniformField {
  std::vector<Threat> threats;
  std::vector<Vec2> queries;
  explicit UniformField(int n) {
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double side = 10.0 * std::sqrt(static_cast<double>(n));
    for (int j = 0; j < n; ++j) {
      Threat t;
      t.position = Vec2(side * u(rng), side * u(rng));
      threats.push_back(t);
    }
    for (int q = 0; q < 1024; ++q) queries.emplace_back(side * u(rng), side * u(rng));
  }
};

void BM_IntensityNearestFirst(benchmark::State& state) {
  const UniformField f(static_cast<int>(state.range(0)));
  const ThreatGrid grid(f.threats);
  const double floor2 = 0.01;
  size_t q = 0;
  for (auto _ : state) {
    const Vec2 p = f.queries[q++ & 1023];
    const auto share = [&](const Vec2& t, double s) {
      const double d2 = std::max((t - p).squaredNorm(), floor2);
      return s / (d2 * d2);
    };
    const auto per_strength = [&](double r) {
      const double m = std::max(r, 0.1);
      return 1.0 / (m * m * m * m);
    };
    benchmark::DoNotOptimize(grid.sum_nearest_first(p, p, 1e-4, share, per_strength).value);
  }
}
BENCHMARK(BM_IntensityNearestFirst)->RangeMultiplier(10)->Range(1000, 100000);

void BM_IntensityFarField(benchmark::State& state) {
  const UniformField f(static_cast<int>(state.range(0)));
  const FarField far(f.threats, 0.1);
  size_t q = 0, certified = 0, n = 0;
  for (auto _ : state) {
    FarField::Value v;
    far.intensity(f.queries[q++ & 1023], v);
    certified += v.gap <= 1e-4 * v.value;
    ++n;
    benchmark::DoNotOptimize(v.value);
  }
  state.counters["certified"] = static_cast<double>(certified) / static_cast<double>(std::max<size_t>(n, 1));
}
BENCHMARK(BM_IntensityFarField)->RangeMultiplier(10)->Range(1000, 100000);

// Segments one threat spacing long (10 m here; road-graph edges and path lines are about that),
// nearest-first against the far field; the counter is the share the far field certifies at 1e-4.
void BM_LineNearestFirst(benchmark::State& state) {
  const UniformField f(static_cast<int>(state.range(0)));
  const ThreatGrid grid(f.threats);
  size_t q = 0;
  for (auto _ : state) {
    const Vec2& a = f.queries[q++ & 1023];
    benchmark::DoNotOptimize(line_exposure(grid, a, a + Vec2(8.0, 6.0), 0.1, 1e-4));
  }
}
BENCHMARK(BM_LineNearestFirst)->RangeMultiplier(10)->Range(1000, 100000);

void BM_LineFarField(benchmark::State& state) {
  const UniformField f(static_cast<int>(state.range(0)));
  const FarField far(f.threats, 0.1);
  size_t q = 0, certified = 0, n = 0;
  for (auto _ : state) {
    const Vec2& a = f.queries[q++ & 1023];
    FarField::Value v;
    far.segment(a, a + Vec2(8.0, 6.0), v);
    certified += v.gap <= 1e-4 * v.value;
    ++n;
    benchmark::DoNotOptimize(v.value);
  }
  state.counters["certified"] = static_cast<double>(certified) / static_cast<double>(std::max<size_t>(n, 1));
}
BENCHMARK(BM_LineFarField)->RangeMultiplier(10)->Range(1000, 100000);

void BM_FarFieldBuild(benchmark::State& state) {
  const UniformField f(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(FarField(f.threats, 0.1).usable());
}
BENCHMARK(BM_FarFieldBuild)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cti
