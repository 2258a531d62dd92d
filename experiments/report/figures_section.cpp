#include <fmt/format.h>

#include "experiments/report/markdown_cells.hpp"
#include "experiments/report/sections.hpp"
#include "experiments/runner/case_paths.hpp"

namespace cti::report {

std::string figures_section(const ReportData& d) {
  const Experiment& e = d.e;
  std::string md;
  if (!e.figures.empty() || !e.case_figures.kinds.empty()) md += "\n## Figures\n\n";
  // The charts have one implementation, the figures package's (its statistics: the mean with a
  // 95 % t-interval, the median with a bootstrap one); it links them below once drawn.
  if (!e.figures.empty()) {
    std::string names;
    for (const ChartSpec& spec : e.figures) names += (names.empty() ? "`" : ", `") + spec.name + "`";
    md += fmt::format(
        "Charts {} (the experiment's `figures:`) are drawn by the figures package as PDF and PNG into figures/: "
        "`cti run` draws them where Python has matplotlib, and `python3 -m cti.figures FOLDER` draws them "
        "again at any time.\n\n",
        names);
  }
  if (e.case_figures.kinds.empty()) return md;
  const std::vector<size_t> reps = representative_cases(e, d.cases);
  md += e.mode == ExperimentMode::Simulate
            ? "Case figures and mission replays (the first seed of each group; a replay is one HTML file that plays the flight in any browser):\n\n"
            : "Case figures (the first seed of each group):\n\n";
  const bool embed = reps.size() * e.case_figures.kinds.size() <= 12;
  for (size_t ci : reps) {
    const ExperimentCase& c = d.cases[ci];
    const CaseRecord* r = d.by_case[ci];
    std::string line = fmt::format("- {}:", md_escape(c.label()));
    if (!r) line += " not run yet";
    else if (!r->ok) line += " failed: " + md_escape(r->error);
    else {
      for (const std::string& kind : e.case_figures.kinds) line += fmt::format(" [{}]({})", kind, case_figure_path(e, c, kind));
      if (e.mode == ExperimentMode::Simulate) line += fmt::format(" [replay]({})", case_replay_path(e, c));
    }
    md += line + "\n";
    if (embed && r && r->ok) {
      md += "\n";
      for (const std::string& kind : e.case_figures.kinds) md += fmt::format("  ![{} {}]({})\n", md_escape(c.label()), kind, case_figure_path(e, c, kind));
      md += "\n";
    }
  }
  return md;
}

}  // namespace cti::report
