#include <algorithm>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "experiments/report/markdown_cells.hpp"
#include "experiments/report/sections.hpp"
#include "experiments/runner/case_run.hpp"  // failed_case

namespace cti::report {

namespace {

// A record's formulation and swept values: "decoupled, simulation.speed_scale=3".
std::string record_label(const CaseRecord& r) {
  std::string label = r.formulation;
  for (const auto& [k, v] : r.params) label += fmt::format(", {}={}", k, v);
  return label;
}

}  // namespace

std::string failures_section(const ReportData& d) {
  if (d.failed == 0) return "";
  const RunOutcome& out = d.out;
  std::string md = fmt::format("\n## Failures ({} of {} recorded cases)\n\n| error | cases | first case |\n|---|---:|---|\n",
                               d.failed, out.records.size());
  std::vector<std::string> order;
  std::map<std::string, std::pair<size_t, const CaseRecord*>> by_error;
  for (const CaseRecord& r : out.records) {
    if (!failed_case(r)) continue;
    if (!by_error.count(r.error)) order.push_back(r.error);
    auto& slot = by_error[r.error];
    if (slot.first++ == 0) slot.second = &r;
  }
  for (const std::string& err : order) {
    const auto& [count, first] = by_error[err];
    const std::string label = record_label(*first) + fmt::format(", seed {}", first->mc_seed);
    std::string shown = err.size() > 300 ? err.substr(0, 300) + "..." : err;
    md += fmt::format("| {} | {} | `{}` {} |\n", md_escape(shown), count, first->id, md_escape(label));
  }
  return md;
}

std::string not_run_section(const ReportData& d) {
  if (d.not_run == 0) return "";
  const RunOutcome& out = d.out;
  const auto first = std::find_if(out.records.begin(), out.records.end(), [](const CaseRecord& r) { return r.not_run; });
  return fmt::format("\n## Not run ({} of {} recorded cases)\n\nTheir planner declined them before searching: the search "
                     "they need is larger than the limit the experiment gave it. The group table's `not run` column gives "
                     "how large. The first, `{}` {}, seed {}: {}\n",
                     d.not_run, out.records.size(), first->id, md_escape(record_label(*first)), first->mc_seed,
                     md_escape(first->error));
}

}  // namespace cti::report
