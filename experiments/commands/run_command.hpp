#pragma once
// `cti run EXPERIMENT --out DIR [--jobs N] [--resume | --force] [--max-cases N] [--no-figures]`:
// runs every case of an experiment file in parallel, records each as it finishes, writes the
// report and, unless --no-figures, the publication figures.
// See experiment.hpp for the file format and run_store.hpp for the output folder.
#include <functional>
#include <optional>
#include <string>

#include "experiments/commands/commands.hpp"
#include "experiments/runner/experiment_run.hpp"  // CaseProgress
#include "experiments/runner/run_argument_names.hpp"

namespace cti {

// Exit code of a run stopped by Ctrl-C (128 + SIGINT, as shells report it).
constexpr int kExitInterrupted = 130;

struct RunArgs {
  std::string experiment;
  std::string out_dir;
  int jobs = 0;                     // 0: the hardware concurrency
  bool resume = false;
  bool force = false;
  std::optional<size_t> max_cases;  // run at most this many cases now (resume later)
  // --time-budget: planner.time_budget_s of every case, as if the experiment set it (so it is
  // part of the cases' ids); a case past it is recorded as failed.
  std::optional<double> time_budget;
  std::string command_line;         // recorded in the results; empty: rebuilt from the arguments
  std::string resume_hint;          // how to finish an incomplete run; empty: the cti run command
  // After each case is recorded, after the progress line (one call at a time).
  std::function<void(const CaseProgress&)> on_case_done;
  // Run from the command line: a progress bar redrawn in place when stderr is a terminal (one
  // line per case otherwise); Ctrl-C stops the running cases (not recorded; --resume runs them)
  // and SIGTERM lets them finish, and either starts no further case (a second one aborts).
  // Not interactive (Python): the caller's own handler requests the interrupt (interrupt.hpp),
  // which stops the run as Ctrl-C does; the exit code is kExitInterrupted either way.
  bool interactive = false;
  // What messages call out_dir, resume and force (the flags; Python gives its keywords).
  RunArgumentNames names;
  // Then make the publication figures (PDF, PNG) with scripts/figures.py when Python and
  // matplotlib are there (publication_figures.hpp); a failure is a warning, never the run's.
  bool publication_figures = false;
  // Under an MPI launch (experiments/cluster): how long a rank may stay silent before it is
  // taken as lost and its cases are handed out again.
  double rank_timeout_s = 30.0;
};
int cmd_run(const RunArgs& a, CommandIo io);

}  // namespace cti
