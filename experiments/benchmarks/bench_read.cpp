// Reading scenario files: the YAML tree alone, the whole reader (tree, fields, checks,
// warnings), and yaml-cpp's tree of the same text side by side (what cti parsed with before).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <random>
#include <string>

#include "core/model/scenario_io.hpp"
#include "core/model/yaml_document.hpp"

namespace cti {
namespace {

// A scenario file of n threats written as the Python reference's generator writes them: one
// flow mapping per threat, three vehicles (about 70 bytes per threat).
std::string scenario_text(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  const double side = 100.0 * std::sqrt(n / 100.0 + 1.0);
  std::string t = fmt::format(
      "name: read-{}\nfield: {{x_min: 0, y_min: 0, x_max: {}, y_max: {}}}\nweights: {{w_L: 0.5, w_T: 2.0}}\n"
      "planner: {{k: 4, m: 2}}\nvehicles:\n",
      n, side, side);
  for (int v = 0; v < 3; ++v)
    t += fmt::format("  - {{id: V{}, start: [0.5, {}], v_min: 1, v_max: 2, psi_dot_max: 0.2, target: [{}, {}]}}\n", v,
                     1.0 + v, side - 0.5, side - 1.0 - v);
  t += "threats:\n";
  for (int i = 0; i < n; ++i)
    t += fmt::format("  - {{id: T{}, position: [{:.4f}, {:.4f}], lethal_radius: 0.01}}\n", i, side * u(rng),
                     side * u(rng));
  return t;
}

void BM_ReadYamlTree(benchmark::State& state) {
  const std::string text = scenario_text(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(parse_yaml_text(text, "bench.yaml"));
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ReadYamlTree)->ArgName("threats")->Arg(2000)->Arg(280000)->Unit(benchmark::kMillisecond);

void BM_ReadYamlCppTree(benchmark::State& state) {
  const std::string text = scenario_text(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(YAML::Load(text));
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ReadYamlCppTree)->ArgName("threats")->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_ReadScenario(benchmark::State& state) {
  const std::string text = scenario_text(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(load_scenario_from_string(text, "bench.yaml"));
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ReadScenario)->ArgName("threats")->Arg(2000)->Arg(280000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cti
