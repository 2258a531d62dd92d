#pragma once
// The files of a run in its output folder, which make an interrupted run resumable:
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
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/records/run_record.hpp"
#include "experiments/runner/experiment.hpp"

namespace cti {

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

// A finished case and the files it drew, not yet written: what a process that runs cases for
// another one (an MPI rank) sends back.
struct CaseOutput {
  CaseRecord record;
  std::vector<std::pair<std::string, std::string>> files;  // path relative to the output folder, content
};
// Writes a case's files under out_dir, each atomically.
void write_case_files(const std::string& out_dir, const CaseOutput& output);

// The paths of the run's files in out_dir.
std::string runs_file_path(const std::string& out_dir);
std::string results_csv_path(const std::string& out_dir);
std::string experiment_copy_path(const std::string& out_dir);

// Removes the temporary files a killed run left in out_dir, figures/ and each cases/ folder.
// Only under the folder's lock, when no one else writes there.
void remove_run_temporaries(const std::string& out_dir);
// Does out_dir hold recorded cases (a runs.jsonl that is not empty)?
bool holds_run(const std::string& out_dir);
// Removes the results of an earlier run from out_dir: its record files, report, experiment
// copies, figures and the cases' flight files (other files are left).
void remove_run_results(const std::string& out_dir);

// What an earlier session left in out_dir, for resuming it.
struct EarlierRun {
  std::vector<CaseRecord> records;  // runs.jsonl, in file order
  bool dropped_partial_line = false;  // its cut last line was removed from the file
  bool experiment_changed = false;    // the copy differed from `experiment_text`: kept as
                                      // experiment.previous.yaml
};
// Reads the earlier session's records (none without runs.jsonl), cutting a partial last line
// from runs.jsonl so that appending starts on a fresh line.
EarlierRun read_earlier_run(const std::string& out_dir, const std::string& experiment_text);

// Writes results.csv from the recorded cases (in case order; an empty entry is a case not
// recorded): it mirrors runs.jsonl, so a line cut in either file is repaired.
void write_results_csv(const std::string& out_dir, const Experiment& e, const std::vector<std::optional<CaseRecord>>& done);

// A file that lines are appended to, each with one write(2) and no buffering, so an
// interruption can only ever cut the last line.
class AppendFile {
 public:
  explicit AppendFile(const std::string& path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void append(const std::string& line);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace cti
