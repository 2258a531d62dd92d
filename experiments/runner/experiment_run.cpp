#include "experiments/runner/experiment_run.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include <fmt/format.h>

#include "core/model/interrupt.hpp"
#include "core/model/input_error.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/records/run_record_json.hpp"
#include "experiments/runner/case_run.hpp"

namespace cti {

namespace {

using Clock = std::chrono::steady_clock;
using Recorded = std::vector<std::optional<CaseRecord>>;  // per case of the grid

// The jobs of this process: as asked (0: the hardware concurrency), at most the experiment's
// max_jobs.
void set_jobs(const Experiment& e, const RunOptions& o, RunOutcome& out) {
  out.jobs = o.jobs > 0 ? o.jobs : std::max(1, tbb::info::default_concurrency());
  if (e.max_jobs && *e.max_jobs < out.jobs) {
    out.jobs = *e.max_jobs;
    out.jobs_capped = true;
  }
}

// One writer at a time: the caller's lock (held past the run, while it writes the report), or
// the run's own, returned.
std::optional<OutputFolderLock> lock_output_folder(const RunOptions& o) {
  if (!o.lock) return std::optional<OutputFolderLock>(std::in_place, o.out_dir);
  if (o.lock->dir() != o.out_dir)
    throw std::invalid_argument(fmt::format("run_experiment: the lock given is on {}, not on {}", o.lock->dir(), o.out_dir));
  return std::nullopt;
}

// Refuses, replaces or resumes the results of an earlier run, as the options say, and copies
// the experiment file into the folder. Returns the earlier records when resuming.
std::vector<CaseRecord> take_over_folder(const Experiment& e, const RunOptions& o, RunOutcome& out) {
  if (holds_run(o.out_dir) && !o.resume && !o.force)
    throw InputError(o.out_dir, 0, o.names.out_dir,
                     fmt::format("holds the results of an earlier run (runs.jsonl): add {} to finish it, or {} to "
                                 "replace it",
                                 o.names.resume, o.names.force));
  if (o.force) remove_run_results(o.out_dir);
  std::vector<CaseRecord> earlier;
  if (o.resume) {
    EarlierRun run = read_earlier_run(o.out_dir, e.text);
    out.dropped_partial_line = run.dropped_partial_line;
    out.experiment_changed = run.experiment_changed;
    earlier = std::move(run.records);
  }
  write_file_atomic(experiment_copy_path(o.out_dir), e.text);
  return earlier;
}

// What is recorded already: the first record of each case id; the records of no case of the
// grid are counted as orphans.
Recorded match_earlier_records(const std::vector<ExperimentCase>& cases, std::vector<CaseRecord> earlier,
                               RunOutcome& out) {
  std::unordered_map<std::string, size_t> case_of_id;
  for (const ExperimentCase& c : cases) case_of_id[c.id] = c.index;
  Recorded done(cases.size());
  std::set<std::string> seen;
  for (CaseRecord& r : earlier) {
    if (!seen.insert(r.id).second) continue;
    const auto it = case_of_id.find(r.id);
    if (it == case_of_id.end()) {
      ++out.orphans;
      continue;
    }
    done[it->second] = std::move(r);
    ++out.resumed;
  }
  return done;
}

// The cases this session runs, in case order: those not recorded, at most max_cases.
std::vector<size_t> pending_cases(const std::vector<ExperimentCase>& cases, const Recorded& done,
                                  const std::optional<size_t>& max_cases) {
  std::vector<size_t> pending;
  for (const ExperimentCase& c : cases)
    if (!done[c.index]) pending.push_back(c.index);
  if (max_cases && pending.size() > *max_cases) pending.resize(*max_cases);
  return pending;
}

// The figure kinds of each case: the experiment's for its group's representative case, none
// for the others.
std::vector<bool> representative_flags(const Experiment& e, const std::vector<ExperimentCase>& cases) {
  std::vector<bool> representative(cases.size(), false);
  for (size_t i : representative_cases(e, cases)) representative[i] = true;
  return representative;
}

// The session's recording of finished cases into the run store. One at a time (the caller
// serializes), files first, so a recorded case has its figures.
class SessionRecorder {
 public:
  SessionRecorder(const Experiment& e, const std::vector<ExperimentCase>& cases, const RunOptions& o, Recorded& done,
                  size_t to_run, Clock::time_point t_start, RunOutcome& out)
      : e_(e), cases_(cases), o_(o), done_(done), to_run_(to_run), t_start_(t_start), out_(out),
        runs_file_(runs_file_path(o.out_dir)), csv_file_(results_csv_path(o.out_dir)), recorded_(out.resumed) {
    for (const auto& r : done_)
      if (r) failed_ += failed_case(*r), not_run_ += r->not_run;
  }

  size_t recorded() const { return recorded_; }

  // False for a late copy of a case that was handed out again and is recorded already.
  bool record(CaseOutput&& output) {
    CaseRecord& r = output.record;
    const size_t index = r.index;
    // A record from another process: of this grid's case, with its swept values in sweep order
    // (the JSON it came as orders them by name).
    if (index >= cases_.size() || r.id != cases_[index].id)
      throw std::runtime_error(fmt::format("a record came back for case {} (id {}), which is not a case of this grid",
                                           index, r.id));
    r.params.clear();
    for (const auto& [k, v] : cases_[index].params) r.params.emplace_back(k, v.text);
    if (done_[index]) return false;
    write_case_files(o_.out_dir, output);
    runs_file_.append(record_to_json_line(r));
    csv_file_.append(record_to_csv_line(e_, r));
    ++recorded_;
    ++out_.ran;
    failed_ += failed_case(r);
    not_run_ += r.not_run;
    done_[index] = std::move(r);
    if (o_.on_case_done) o_.on_case_done(progress(*done_[index]));
    return true;
  }

 private:
  CaseProgress progress(const CaseRecord& just_done) const {
    CaseProgress p;
    p.done = recorded_;
    p.total = cases_.size();
    p.ran = out_.ran;
    p.to_run = to_run_;
    p.failed = failed_;
    p.not_run = not_run_;
    p.elapsed_s = std::chrono::duration<double>(Clock::now() - t_start_).count();
    p.record = &just_done;
    return p;
  }

  const Experiment& e_;
  const std::vector<ExperimentCase>& cases_;
  const RunOptions& o_;
  Recorded& done_;
  const size_t to_run_;
  const Clock::time_point t_start_;
  RunOutcome& out_;
  AppendFile runs_file_, csv_file_;
  size_t recorded_ = 0, failed_ = 0, not_run_ = 0;
};

// The first error of the session's jobs and remote runners; once raised, no further case starts.
class FirstError {
 public:
  void raise(std::exception_ptr ex) {
    std::lock_guard<std::mutex> g(mu_);
    if (!first_) first_ = ex;
    raised_ = true;
  }
  bool raised() const { return raised_.load(); }
  void rethrow() const {
    if (first_) std::rethrow_exception(first_);
  }

 private:
  std::mutex mu_;
  std::exception_ptr first_;
  std::atomic<bool> raised_{false};
};

// The queue of pending cases, shared by this process's jobs and the remote runners. A job
// finding it empty waits while the remote runners are served: a lost runner's cases come back.
class CaseQueue final : public CaseHandout {
 public:
  CaseQueue(const std::vector<size_t>& queue, std::function<bool()> stopping, std::function<bool(CaseOutput&&)> record,
            std::function<std::vector<std::string>(size_t)> kinds)
      : queue_(queue.rbegin(), queue.rend()), stopping_(std::move(stopping)), record_(std::move(record)),
        kinds_(std::move(kinds)) {}
  std::optional<size_t> take() override {
    std::lock_guard<std::mutex> g(mu_);
    return take_locked();
  }
  // For this process's own jobs: waits while the remote runners are served, as a lost
  // runner's cases come back.
  std::optional<size_t> take_local() {
    std::unique_lock<std::mutex> lk(mu_);
    for (;;) {
      if (std::optional<size_t> k = take_locked()) return k;
      if (stopping_() || !serving_) return std::nullopt;
      cv_.wait_for(lk, std::chrono::milliseconds(50));
    }
  }
  size_t remaining() const override {
    std::lock_guard<std::mutex> g(mu_);
    return stopping_() ? 0 : queue_.size();
  }
  void give_back(size_t index) override {
    {
      std::lock_guard<std::mutex> g(mu_);
      queue_.push_back(index);
    }
    cv_.notify_all();
  }
  bool record(CaseOutput&& output) override {
    std::lock_guard<std::mutex> g(mu_);
    return record_(std::move(output));
  }
  std::vector<std::string> figure_kinds(size_t index) const override { return kinds_(index); }
  void serving(bool on) {
    {
      std::lock_guard<std::mutex> g(mu_);
      serving_ = on;
    }
    cv_.notify_all();
  }

 private:
  std::optional<size_t> take_locked() {
    if (stopping_() || queue_.empty()) return std::nullopt;
    const size_t k = queue_.back();
    queue_.pop_back();
    return k;
  }
  std::vector<size_t> queue_;  // next case at the back
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::function<bool()> stopping_;
  std::function<bool(CaseOutput&&)> record_;
  std::function<std::vector<std::string>(size_t)> kinds_;
  bool serving_ = false;
};

// This process's jobs, each running cases from the queue until none is left or the run stops.
void run_local_jobs(const Experiment& e, const std::vector<ExperimentCase>& cases, int jobs, CaseQueue& queue,
                    FirstError& error) {
  auto worker = [&] {
    while (const std::optional<size_t> k = queue.take_local()) {
      const ExperimentCase& c = cases[*k];
      try {
        // Peak memory is the case's only when nothing else runs in this process (rank 0's
        // serving thread allocates only the records and files that come back).
        queue.record(run_case_output(e, c, queue.figure_kinds(c.index), jobs == 1));
      } catch (const Interrupted&) {
        return;  // Ctrl-C: this case stays pending (the queue hands out no further case)
      } catch (...) {
        error.raise(std::current_exception());
        return;
      }
    }
  };
  // More jobs than cores is allowed (e.g. for I/O-bound planners), so lift TBB's default cap.
  tbb::global_control cap(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(jobs));
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::task_group g;
    for (int w = 0; w < jobs; ++w) g.run(worker);
    g.wait();
  });
}

// This thread serves the remote runners while a thread of its own runs this process's jobs;
// then the processes' statistics: this one, then each remote runner.
void run_with_remote_runners(const Experiment& e, const std::vector<ExperimentCase>& cases, const RunOptions& o,
                             CaseQueue& queue, FirstError& error, RunOutcome& out) {
  queue.serving(true);
  std::thread local([&] { run_local_jobs(e, cases, out.jobs, queue, error); });
  try {
    o.remote->serve(queue, [&](const std::string& note) {
      out.notes.push_back(note);
      if (o.on_note) o.on_note(note);
    });
  } catch (...) {
    error.raise(std::current_exception());
  }
  queue.serving(false);
  local.join();
  size_t remote_cases = 0;
  std::vector<RunnerStats> remote = o.remote->stats();
  for (const RunnerStats& r : remote) remote_cases += r.cases;
  out.processes.push_back({out.jobs, out.ran - std::min(out.ran, remote_cases), false});
  out.processes.insert(out.processes.end(), remote.begin(), remote.end());
}

// The outcome's records (in case order) and counts once the session's cases are run.
void finish_outcome(Recorded& done, size_t to_run, Clock::time_point t_start, RunOutcome& out) {
  out.stopped = out.ran < to_run;
  out.interrupted = interrupt_requested();
  for (auto& r : done)
    if (r) out.records.push_back(std::move(*r));
  out.failed = out.not_run = 0;
  for (const CaseRecord& r : out.records) out.failed += failed_case(r), out.not_run += r.not_run;
  out.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
}

}  // namespace

bool RunOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (out_dir.empty()) return fail("an output folder is required");
  if (jobs < 0) return fail(fmt::format("jobs must be >= 1 (or 0 for the hardware concurrency), got {}", jobs));
  if (resume && force)
    return fail(fmt::format("{} finishes the run in the folder and {} replaces it: give one of them", names.resume,
                            names.force));
  if (max_cases && *max_cases == 0) return fail("max-cases must be >= 1");
  return true;
}

RunOutcome run_experiment(const Experiment& e, const std::vector<ExperimentCase>& cases, const RunOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("cti run", 0, "", why);
  const auto t_start = Clock::now();
  RunOutcome out;
  out.total = cases.size();
  set_jobs(e, o, out);

  ensure_directory(o.out_dir);
  const std::optional<OutputFolderLock> own_lock = lock_output_folder(o);
  // Under the lock no one else writes here: a temporary file is what a killed run left.
  remove_run_temporaries(o.out_dir);
  Recorded done = match_earlier_records(cases, take_over_folder(e, o, out), out);
  write_results_csv(o.out_dir, e, done);

  const std::vector<size_t> pending = pending_cases(cases, done, o.max_cases);
  const std::vector<bool> representative = representative_flags(e, cases);
  if (!e.case_figures.kinds.empty()) ensure_directory(o.out_dir + "/figures");

  SessionRecorder recorder(e, cases, o, done, pending.size(), t_start, out);
  if (o.on_start) o.on_start(pending.size(), recorder.recorded(), cases.size());

  FirstError error;
  CaseQueue queue(
      pending, [&] { return error.raised() || (o.stop && o.stop->load()) || interrupt_requested(); },
      [&](CaseOutput&& output) { return recorder.record(std::move(output)); },
      [&](size_t index) { return representative.at(index) ? e.case_figures.kinds : std::vector<std::string>{}; });
  if (!o.remote) {
    run_local_jobs(e, cases, out.jobs, queue, error);
  } else {
    run_with_remote_runners(e, cases, o, queue, error, out);
  }
  error.rethrow();

  finish_outcome(done, pending.size(), t_start, out);
  return out;
}

}  // namespace cti
