// Exposure evaluation: one segment against a field of N threats, both rules.
#include <benchmark/benchmark.h>

#include "core/model/random_scenario.hpp"
#include "core/threats/exposure.hpp"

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

}  // namespace
}  // namespace cti
