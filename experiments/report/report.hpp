#pragma once
// The report of an experiment: summary.md (provenance, one table per requested view, links to
// the figures, the failures) and the SVG charts of figures/. Built from the recorded cases only,
// so it can be regenerated from runs.jsonl at any time.
#include <string>
#include <vector>

#include "experiments/runner/experiment.hpp"
#include "experiments/runner/runner.hpp"

namespace cti {

// A group statistic: mean and standard deviation (lo/hi = mean -/+ std) or median and
// interquartile range (lo/hi = first/third quartile).
struct GroupStat {
  size_t n = 0;
  double center = 0.0, lo = 0.0, hi = 0.0, spread = 0.0;  // spread: std, or q3 - q1
  double min = 0.0, max = 0.0;
};
// Non-finite values are ignored; n = 0 when none is left.
GroupStat group_stat(const std::vector<double>& values, Statistic s);

// Least-squares slope of log(y) against log(x) over the points with x > 0 and y > 0; NaN with
// fewer than two distinct x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

// One session of a run (a resumed run has several).
struct RunSession {
  std::string started, finished;  // UTC, ISO 8601
  std::string command;
  std::string host;
  std::string version, commit;
  int jobs = 1;   // cases at once per process
  int ranks = 1;  // processes of an MPI launch (host: their machines)
  std::vector<std::string> notes;  // ranks lost during the session, and the like
  std::vector<RunnerStats> processes;  // under MPI, per rank: jobs, cases recorded, lost
  double wall_s = 0.0;
  size_t cases_run = 0;
};

struct ReportInput {
  const Experiment* experiment = nullptr;
  const std::vector<ExperimentCase>* cases = nullptr;
  const RunOutcome* outcome = nullptr;
  std::vector<RunSession> sessions;  // earliest first; the last is this one
  std::string out_dir;               // for the resume hint of an incomplete run
};

// The summary.md text and the charts (path relative to the output folder, SVG text).
struct Report {
  std::string summary_md;
  std::vector<std::pair<std::string, std::string>> charts;
};
Report build_report(const ReportInput& in);

// Writes summary.md and the charts into out_dir (atomically, file by file).
void write_report(const ReportInput& in, const std::string& out_dir);

}  // namespace cti
