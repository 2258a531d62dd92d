#include <fmt/format.h>

#include "experiments/report/markdown_cells.hpp"
#include "experiments/report/sections.hpp"
#include "experiments/runner/metrics.hpp"

namespace cti::report {

namespace {

// "1 to 20" for a long run of consecutive seeds, else the list.
std::string seeds_text(const std::vector<int>& seeds) {
  std::string text;
  if (seeds.size() > 6 && seeds.back() - seeds.front() + 1 == static_cast<int>(seeds.size()))
    text = fmt::format("{} to {}", seeds.front(), seeds.back());
  else
    for (int s : seeds) text += (text.empty() ? "" : ", ") + std::to_string(s);
  return text;
}

std::string jobs_row(const RunSession& last) {
  if (last.ranks <= 1) return fmt::format("| jobs | {} |\n", last.jobs);
  std::string per_rank;
  for (size_t r = 0; r < last.processes.size(); ++r)
    per_rank += fmt::format("{}{} ({} job{}{})", r ? ", " : "", last.processes[r].cases, last.processes[r].jobs,
                            last.processes[r].jobs == 1 ? "" : "s", last.processes[r].lost ? ", lost" : "");
  return fmt::format("| jobs | {} per rank, {} MPI ranks{} |\n", last.jobs, last.ranks,
                     per_rank.empty() ? "" : "; cases run by rank 0, 1, ...: " + per_rank);
}

// Which numbers depend on the machine: the wall-time metrics, and with a measured latency the
// simulate cases' metrics too.
std::string reproducibility_note(const Experiment& e) {
  bool measured = false;
  for (const SweepAxis& a : e.sweep)
    for (size_t j = 0; j < a.keys.size(); ++j)
      for (const auto& p : a.points) measured |= a.keys[j] == "simulation.latency" && p[j].text.rfind("measured", 0) == 0;
  for (const FixedValue& f : e.fixed) measured |= f.key == "simulation.latency" && f.value.text.rfind("measured", 0) == 0;
  std::vector<std::string> wall_metrics;
  for (const std::string& m : e.metrics)
    if (const MetricInfo* info = find_metric(e.mode, m); info && info->wall_time) wall_metrics.push_back(m);
  if (wall_metrics.empty() && !measured) return "";
  std::string list;
  for (const std::string& m : wall_metrics) list += (list.empty() ? "" : ", ") + m;
  return fmt::format("\nReproducibility: the same file gives the same numbers{}{}.\n",
                     list.empty() ? "" : " except the measured metrics (" + list + "), wall time and memory, which depend on the machine and its load",
                     measured ? "; with `simulation.latency: measured` the latency is the planner's wall time, so those cases' "
                                "metrics depend on it too"
                              : "");
}

}  // namespace

std::string provenance_section(const ReportData& d, const ReportInput& in) {
  const Experiment& e = d.e;
  const RunOutcome& out = d.out;
  std::string md = fmt::format("# {}\n\n", e.name);
  if (!e.description.empty()) md += e.description + (e.description.back() == '\n' ? "\n" : "\n\n");
  if (!out.complete())
    md += fmt::format("**Incomplete:** {} of {} cases are recorded. Finish with `cti run {} --out {} --resume`.\n\n",
                      out.records.size(), out.total, e.file, in.out_dir.empty() ? "DIR" : in.out_dir);
  double wall_total = 0.0;
  for (const RunSession& s : in.sessions) wall_total += s.wall_s;
  const RunSession last = in.sessions.empty() ? RunSession{} : in.sessions.back();
  md += "| | |\n|---|---|\n";
  md += fmt::format("| experiment | `{}` (copy: [experiment.yaml](experiment.yaml)) |\n", e.file);
  md += fmt::format("| scenario | {} |\n", e.has_generator ? "random, from `generator:` (see the experiment file)"
                                                          : "`" + e.scenario_file + "`");
  md += fmt::format("| mode | {} |\n", to_string(e.mode));
  md += fmt::format("| cases | {} ({} recorded: {} ok, {} failed{}) |\n", out.total, out.records.size(),
                    out.records.size() - d.failed - d.not_run, d.failed,
                    d.not_run ? fmt::format(", {} not run", d.not_run) : std::string());
  md += fmt::format("| Monte Carlo seeds | {} ({}); each case's seed is a hash of the experiment name, its seed and its generator values |\n",
                    seeds_text(e.seeds), e.seeds.size());
  md += fmt::format("| cti | {} (commit {}) |\n", last.version, last.commit);
  md += fmt::format("| host | {} |\n", last.host);
  md += fmt::format("| date | {} (UTC){} |\n", last.finished,
                    in.sessions.size() > 1 ? fmt::format("; first session {}", in.sessions.front().started) : "");
  md += fmt::format("| command | `{}` |\n", last.command);
  md += jobs_row(last);
  md += fmt::format("| wall time | {}{} |\n", fmt_duration(last.wall_s),
                    in.sessions.size() > 1 ? fmt::format(" (all {} sessions: {})", in.sessions.size(), fmt_duration(wall_total)) : "");
  for (const RunSession& s : in.sessions)
    for (const std::string& n : s.notes) md += fmt::format("\nSession of {}: {}.\n", s.started, md_escape(n));
  md += "\nPer-case records: [runs.jsonl](runs.jsonl) (one JSON object per case) and [results.csv](results.csv).\n";
  if (out.orphans > 0)
    md += fmt::format("\n{} records in runs.jsonl belong to no case of the current experiment file (an earlier version of it); "
                      "they are kept but not tabulated.\n",
                      out.orphans);
  return md + reproducibility_note(e);
}

}  // namespace cti::report
