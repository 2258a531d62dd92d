#pragma once
// Running an experiment: the grid of cases, their execution in parallel (oneTBB) and the
// result files that make an interrupted run resumable.
//
// Output folder:
//   runs.jsonl       one JSON object per finished case, appended (and flushed) as each finishes
//   results.csv      the same rows as a table, one record per case (RFC 4180: a field with a
//                    comma, quote or line break is quoted)
//   experiment.yaml  a copy of the experiment file
//   figures/         case figures (map, range, coordination) of each group's representative case
//                    (SVG); scripts/figures.py adds PDF and PNG figures here
//   cases/GROUP/     simulate mode, each representative case's flight: summary.json,
//                    trajectory.csv, events.csv and replay.html as `cti simulate --out`
//                    writes them
// One `cti run` at a time writes a folder (folder_lock.hpp); a run killed at any moment loses
// no recorded case, and `--resume` drops a cut last line of runs.jsonl and rebuilds
// results.csv from it.
// A case is identified by a stable hash of its definition (experiment name, mode, scenario or
// generator, fixed values, formulation, swept values and Monte Carlo seed), so a resumed run
// skips exactly the cases already recorded, and a case whose definition changed runs again.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/scenario.hpp"
#include "experiments/records/run_record.hpp"
#include "experiments/records/run_record_json.hpp"  // record_to_json_line, record_from_json
#include "experiments/runner/experiment.hpp"
#include "experiments/runner/folder_lock.hpp"
#include "experiments/runner/metrics.hpp"

namespace cti {

struct ExperimentCase {
  size_t index = 0;            // position in the grid
  std::string id;              // 16 hex digits
  std::string formulation;     // its entry's label
  size_t formulation_index = 0;  // its entry in Experiment::formulations
  std::vector<std::pair<std::string, ParamValue>> params;  // swept key path -> value, sweep order
  int mc_seed = 1;             // the Monte Carlo seed as listed in the file
  size_t mc_index = 0;         // its position in the list
  unsigned seed = 0;           // derived seed: generator and simulation noise
  std::shared_ptr<const Scenario> scenario;

  // The value text of "formulation" or of a swept key; "" if the key is neither.
  std::string value(const std::string& key) const;
  // "decoupled, simulation.speed_scale=3, seed 2", for messages and progress lines.
  std::string label() const;
};

// Every case of the grid with its scenario built and validated (in case order). The first
// invalid case is an InputError naming the experiment file, the line and key path of the value
// that makes it invalid, and the problem. Nothing is written.
std::vector<ExperimentCase> expand_cases(const Experiment& e);

bool matches(const CaseCondition& c, const ExperimentCase& k);
// The values of the experiment's group_by keys for a case.
std::vector<std::string> group_values(const Experiment& e, const ExperimentCase& c);
// Per group, the case whose figures are drawn: the first Monte Carlo seed of the group among
// the cases that satisfy case_figures.where. Empty without case_figures.
std::vector<size_t> representative_cases(const Experiment& e, const std::vector<ExperimentCase>& cases);
// A case's group as a file-name part: "latency-7.5", "speed_scale-3_latency-none", "all".
std::string case_slug(const Experiment& e, const ExperimentCase& c);
// Path of a case figure relative to the output folder: figures/case_<group>_<kind>.svg.
std::string case_figure_path(const Experiment& e, const ExperimentCase& c, const std::string& kind);
// Folder of a representative simulate case's flight data, relative to the output folder:
// cases/<group>.
std::string case_data_dir(const Experiment& e, const ExperimentCase& c);
// The files of a case's flight in that folder: simulation_data_files' and the replay page.
std::vector<std::string> case_flight_file_names();
// Its replay page: cases/<group>/replay.html.
std::string case_replay_path(const Experiment& e, const ExperimentCase& c);

std::string results_csv_header(const Experiment& e);
std::string record_to_csv_line(const Experiment& e, const CaseRecord& r);

// The records of a runs.jsonl file. A last line without its newline or that does not parse is
// the trace of an interrupted write: it is reported (partial_tail) and not returned; a bad line
// elsewhere is an InputError naming the file and line.
struct RunsFile {
  std::vector<CaseRecord> records;
  size_t valid_bytes = 0;  // length of the file up to the end of the last good line
  bool partial_tail = false;
};
RunsFile read_runs_file(const std::string& path);

// A case that neither succeeded nor was declined by its planner.
inline bool failed_case(const CaseRecord& r) { return !r.ok && !r.not_run; }

// Runs one case: builds its formulation, plans or simulates, and records metrics or the error.
// A CombinationLimitError (the planner declines a search beyond its limit) records the case as
// not run, with the metric `combinations` set to the size of the search declined.
// When `figures_out_dir` is not empty, writes the case figures `figure_kinds` there
// (atomically, before returning, so a recorded case always has its figures), and for a
// simulate case with any figure kind its flight data (case_data_dir).
// measure_memory (only meaningful when no other case runs at the same time) records the
// case's peak resident memory as the metric peak_mb.
CaseRecord run_case(const Experiment& e, const ExperimentCase& c, const std::string& figures_out_dir = "",
                    const std::vector<std::string>& figure_kinds = {}, bool measure_memory = false);

// A finished case and the files it drew, not yet written: what a process that runs cases for
// another one (an MPI rank) sends back.
struct CaseOutput {
  CaseRecord record;
  std::vector<std::pair<std::string, std::string>> files;  // path relative to the output folder, content
};
// run_case without writing: the figures of `figure_kinds` (none when empty) are returned.
CaseOutput run_case_output(const Experiment& e, const ExperimentCase& c, const std::vector<std::string>& figure_kinds,
                           bool measure_memory);
// Writes a case's files under out_dir, each atomically.
void write_case_files(const std::string& out_dir, const CaseOutput& output);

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
  const std::atomic<bool>* stop = nullptr;  // set: start no further case
  // out_dir's lock when the caller holds it, to keep it past the run while it writes the report
  // and figures; null: the run takes the lock itself for its duration.
  const OutputFolderLock* lock = nullptr;
  std::function<void(const CaseProgress&)> on_case_done;  // called one at a time
  std::function<void(size_t to_run, size_t done, size_t total)> on_start;
  // Other processes that run cases too; null: this process runs every case. Their records
  // come back here and are written by this process alone.
  RemoteCaseRunners* remote = nullptr;
  std::function<void(const std::string&)> on_note;  // a remote runner lost, and the like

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
  bool stopped = false;      // the stop flag ended the session early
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
