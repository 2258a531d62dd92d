#pragma once
// Running an experiment: the cases of its grid not yet recorded in the output folder, run in
// parallel (oneTBB) by this process's jobs and, optionally, by other processes, each recorded in
// the run store (run_store.hpp) as it finishes.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiments/records/run_record.hpp"
#include "experiments/runner/case_grid.hpp"
#include "experiments/runner/folder_lock.hpp"
#include "experiments/runner/run_argument_names.hpp"
#include "experiments/runner/run_store.hpp"

namespace cti {

// The cases of a session as the run hands them out: to this process's own jobs and, through
// RemoteCaseRunners::serve, to other processes. Thread-safe.
class CaseHandout {
 public:
  virtual ~CaseHandout() = default;
  // The next case to run (its grid index), or nothing when none is left to hand out now (or
  // the run is stopping).
  virtual std::optional<size_t> take() = 0;
  // How many cases are left to hand out now.
  virtual size_t remaining() const = 0;
  // A case taken whose runner was lost before it reported: it is handed out again.
  virtual void give_back(size_t index) = 0;
  // A case run elsewhere: its files are written, then it is recorded, unless it is recorded
  // already (false: a late duplicate of a case that was given back and run again).
  virtual bool record(CaseOutput&& output) = 0;
  // The figure kinds a case draws: its group's representative case draws the experiment's.
  virtual std::vector<std::string> figure_kinds(size_t index) const = 0;
};

// What one process of a run did: its jobs and the cases it recorded this session.
struct RunnerStats {
  int jobs = 1;
  size_t cases = 0;
  bool lost = false;  // taken as lost (its cases were handed out again)
};

// Other processes that run cases of this run (the other ranks of an MPI launch).
class RemoteCaseRunners {
 public:
  virtual ~RemoteCaseRunners() = default;
  // Hands out cases until none is left, each case handed out is recorded or given back, and
  // each runner has been told to stop; called on the thread that called run_experiment while
  // this process's jobs run cases of their own. A runner lost is reported through `note`.
  virtual void serve(CaseHandout& handout, const std::function<void(const std::string&)>& note) = 0;
  // Per remote runner, in order (rank 1, 2, ...): after serve.
  virtual std::vector<RunnerStats> stats() const = 0;
};

struct CaseProgress {
  size_t done = 0;      // cases of the experiment now recorded (earlier sessions included)
  size_t total = 0;     // cases of the experiment
  size_t ran = 0;       // cases finished in this session
  size_t to_run = 0;    // cases this session set out to run
  size_t failed = 0;    // failed cases among those recorded
  size_t not_run = 0;   // cases the planner declined (CaseRecord::not_run) among those recorded
  double elapsed_s = 0.0;  // this session
  const CaseRecord* record = nullptr;  // the case just finished
};

struct RunOptions {
  std::string out_dir;
  int jobs = 0;                      // 0: the hardware concurrency
  bool resume = false;               // finish the run recorded in out_dir
  bool force = false;                // replace the results in out_dir
  std::optional<size_t> max_cases;   // run at most this many cases now
  // Set: start no further case. An interrupt (core/model/interrupt.hpp, Ctrl-C) also stops
  // the cases running: they are not recorded, and a resumed run runs them.
  const std::atomic<bool>* stop = nullptr;
  // out_dir's lock when the caller holds it, to keep it past the run while it writes the report
  // and figures; null: the run takes the lock itself for its duration.
  const OutputFolderLock* lock = nullptr;
  std::function<void(const CaseProgress&)> on_case_done;  // called one at a time
  std::function<void(size_t to_run, size_t done, size_t total)> on_start;
  // Other processes that run cases too; null: this process runs every case. Their records
  // come back here and are written by this process alone.
  RemoteCaseRunners* remote = nullptr;
  std::function<void(const std::string&)> on_note;  // a remote runner lost, and the like
  RunArgumentNames names;  // what messages call out_dir, resume and force

  bool IsValid(std::string* why) const;
};

struct RunOutcome {
  std::vector<CaseRecord> records;  // the recorded cases of the experiment, in case order
  size_t total = 0;          // cases of the experiment
  size_t resumed = 0;        // found recorded at the start
  size_t ran = 0;            // run in this session
  size_t failed = 0;         // failed among `records` (not counting those not run)
  size_t not_run = 0;        // declined by the planner among `records` (CaseRecord::not_run)
  size_t orphans = 0;        // records in runs.jsonl that match no case of the experiment
  bool dropped_partial_line = false;
  bool experiment_changed = false;  // the copy in out_dir differed from the experiment file
  bool stopped = false;      // the stop flag or an interrupt ended the session early
  bool interrupted = false;  // an interrupt did (the cases it stopped are not recorded)
  std::vector<std::string> notes;  // what the remote runners reported (a rank lost), in order
  std::vector<RunnerStats> processes;  // with remote runners: this process, then each of them
  double wall_s = 0.0;
  int jobs = 1;
  bool jobs_capped = false;  // fewer jobs than asked: the experiment's max_jobs
  bool complete() const { return records.size() == total; }
};

// Prepares out_dir (locked for one writer; refusing to replace earlier results without force or
// resume; the temporary files of a killed run removed), then runs every case not yet recorded,
// appending each to runs.jsonl and results.csv as it finishes.
// A case that fails is recorded with its error; only I/O failures stop the run (thrown).
RunOutcome run_experiment(const Experiment& e, const std::vector<ExperimentCase>& cases, const RunOptions& o);

}  // namespace cti
