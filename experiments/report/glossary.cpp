#include <set>

#include <fmt/format.h>

#include "experiments/report/sections.hpp"
#include "experiments/runner/metrics.hpp"

namespace cti::report {

std::string glossary_section(const ReportData& d) {
  const Experiment& e = d.e;
  std::string md = "\n## Metrics\n\n";
  std::set<std::string> listed;
  auto gloss = [&](const std::string& m, const std::vector<MetricInfo>& infos) {
    if (!listed.insert(m).second) return;
    for (const MetricInfo& info : infos)
      if (info.name == m) md += fmt::format("- `{}`: {}{}\n", m, info.gloss(), info.wall_time ? " (wall time)" : "");
  };
  for (const std::string& m : e.metrics) gloss(m, case_metrics(e.mode));
  if (e.versus) {
    for (const std::string& m : e.versus->ratio) gloss(m, case_metrics(e.mode));
    for (const std::string& m : e.versus->relative_difference) gloss(m, case_metrics(e.mode));
  }
  for (const GrowthSpec& g : e.growth)
    for (const std::string& m : g.metrics) gloss(m, case_metrics(e.mode));
  for (const ChartSpec& c : e.figures) gloss(c.y, case_metrics(e.mode));
  if (e.table_vehicles) {
    md += "\nPer vehicle:\n\n";
    listed.clear();
    for (const std::string& m : e.vehicle_metrics) gloss(m, vehicle_metrics(e.mode));
  }
  return md;
}

}  // namespace cti::report
