// Exposure evaluation: one segment against a field of N threats, both rules.
#include <benchmark/benchmark.h>

#include <random>

#include "core/threats/exposure.hpp"

namespace cti {
namespace {

ThreatField random_field(int n) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  std::vector<Threat> t(n);
  for (Threat& x : t) x.position = Vec2(u(rng), u(rng));
  return ThreatField(t, 0.1);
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

}  // namespace
}  // namespace cti
