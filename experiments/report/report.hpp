#pragma once
// The report of an experiment: summary.md (provenance, one table per requested view, links to
// the figures, the failures). Built from the recorded cases only, so it can be regenerated from
// runs.jsonl at any time. The charts are the figures package's (experiments/python/cti/figures).
#include <string>
#include <vector>

#include "experiments/report/statistics.hpp"  // GroupStat, group_stat, loglog_slope
#include "experiments/runner/case_grid.hpp"
#include "experiments/runner/experiment.hpp"
#include "experiments/runner/experiment_run.hpp"

namespace cti {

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

struct Report {
  std::string summary_md;
};
Report build_report(const ReportInput& in);

// Writes summary.md into out_dir (atomically).
void write_report(const ReportInput& in, const std::string& out_dir);

}  // namespace cti
