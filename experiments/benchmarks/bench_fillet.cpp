// Length-matched fillets: the per-corner root (the common case, every corner fits), the joint
// fit of a crowded path, and whole flown paths built from waypoints.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/trajectory/fillet_corner.hpp"
#include "core/trajectory/corner_fit.hpp"
#include "core/trajectory/flown_path.hpp"

namespace cti {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<Vec2> polyline_from_turns(const std::vector<double>& lengths,
                                      const std::vector<double>& turns) {
  std::vector<Vec2> pts{Vec2(0.0, 0.0)};
  double heading = 0.0;
  for (size_t i = 0; i < lengths.size(); ++i) {
    if (i > 0) heading += turns[i - 1];
    pts.push_back(pts.back() + lengths[i] * Vec2(std::cos(heading), std::sin(heading)));
  }
  return pts;
}

// Ten corners, six of them on legs too short for lambda* (R = 1); the sharp roomy corners
// make up the length.
std::vector<Vec2> crowded_ten_corner_path() {
  return polyline_from_turns({10, 1.8, 1.8, 1.8, 10, 10, 10, 2.6, 10, 10, 10},
                             {60 * kDeg, -60 * kDeg, 60 * kDeg, -60 * kDeg, 150 * kDeg, -150 * kDeg,
                              90 * kDeg, 90 * kDeg, -150 * kDeg, 150 * kDeg});
}

void BM_FilletAnalyticRoot(benchmark::State& state) {
  std::vector<double> betas;
  for (int i = 1; i < 1000; ++i) betas.push_back(M_PI * i / 1000.0);
  for (auto _ : state)
    for (double beta : betas) benchmark::DoNotOptimize(length_matching_lambda(beta));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(betas.size()));  // corners
}
BENCHMARK(BM_FilletAnalyticRoot);

void BM_FilletJointFit(benchmark::State& state) {
  const std::vector<Vec2> w = crowded_ten_corner_path();
  std::vector<FilletCorner> corners;
  std::vector<double> lengths;
  for (size_t i = 1; i + 1 < w.size(); ++i)
    corners.emplace_back(w[i], w[i] - w[i - 1], w[i + 1] - w[i], 1.0);
  for (size_t i = 0; i + 1 < w.size(); ++i) lengths.push_back((w[i + 1] - w[i]).norm());
  int iterations = 0;
  for (auto _ : state) {
    const CornerFit fit = fit_corner_lambdas(corners, lengths, 0.0);
    iterations = fit.report.iterations;
    benchmark::DoNotOptimize(fit.lambda.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(corners.size()));  // corners
  state.counters["solver_iterations"] = iterations;
}
BENCHMARK(BM_FilletJointFit)->Unit(benchmark::kMicrosecond);

// Whole flown path, crowded (joint fit) and roomy (lambda* only), with a start turn, no threats.
void BM_FilletFlownPath(benchmark::State& state) {
  const bool crowded = state.range(0) != 0;
  std::vector<Vec2> w = crowded_ten_corner_path();
  if (!crowded)
    for (Vec2& p : w) p *= 10.0;  // same turns, legs ten times longer: every corner fits
  const int64_t corners = static_cast<int64_t>(w.size()) - 2;
  FlownPathOptions o;
  o.radius = 1.0;
  const Rect field{-1e4, -1e4, 1e4, 1e4};
  bool matched = false;
  for (auto _ : state) {
    const FlownPath f = build_flown_path(w, M_PI / 2, {}, field, o);
    matched = f.length_matched;
    benchmark::DoNotOptimize(f.length);
  }
  state.SetItemsProcessed(state.iterations() * corners);
  state.SetLabel(std::string(crowded ? "crowded" : "roomy") + (matched ? ", length-matched" : ", not length-matched"));
}
BENCHMARK(BM_FilletFlownPath)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cti
