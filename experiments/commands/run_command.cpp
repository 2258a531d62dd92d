#include "experiments/commands/run_command.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <thread>

#include "core/model/input_error.hpp"
#include "core/model/input_limits.hpp"
#include "core/model/interrupt.hpp"
#include "core/model/version.hpp"
#include "experiments/commands/publication_figures.hpp"
#include "experiments/runner/experiment.hpp"
#include "experiments/runner/metrics.hpp"
#include "experiments/records/host_name.hpp"
#include "experiments/records/json_document.hpp"
#include "experiments/records/output_files.hpp"
#include "experiments/records/timestamp.hpp"
#include "experiments/cluster/cluster.hpp"
#include "experiments/report/report.hpp"
#include "experiments/runner/folder_lock.hpp"
#include "experiments/runner/runner.hpp"


namespace cti {

namespace {

// --time-budget as a fixed value of the experiment: part of every case's id (a different budget
// gives different cases, so --resume never mixes two), and read into each case's scenario
// like the file's own values.
void set_time_budget(Experiment& e, double budget) {
  constexpr const char* kKey = "planner.time_budget_s";
  for (const std::string& k : e.sweep_keys())
    if (k == kKey)
      throw InputError("--time-budget", 0, "",
                       fmt::format("{} sweeps {}: give the budgets there, not on the command line", e.file, kKey));
  if (!(budget >= 0.0 && budget <= limits::kMaxTimeBudget))
    throw InputError("--time-budget", 0, "",
                     fmt::format("must be in [0, {:g}] s (0: no budget), got {:g}", limits::kMaxTimeBudget, budget));
  const std::string text = fmt::format("{}", budget);
  FixedValue f{kKey, ParamValue{YAML::Node(text), text}, 0};
  for (FixedValue& g : e.fixed)
    if (g.key == kKey) {
      g = f;
      return;
    }
  e.fixed.push_back(f);
}

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{}:{:02}", t / 60, t % 60);
}

// ---- Ctrl-C or SIGTERM (a launcher's or a batch system's stop): the first one stops starting
// cases, the second one ends the process. Every case recorded stays recorded either way.
// Ctrl-C, a person waiting, also stops the running cases at once (interrupt.hpp; they run
// again on --resume); SIGTERM, which a batch system sends ahead of its time limit, lets them
// finish. Under MPI every rank lets its cases finish (a rank's cases come back to rank 0).
std::atomic<bool> g_stop{false};
std::atomic<int> g_interrupts{0};
std::atomic<bool> g_quiet{false};  // the other ranks of an MPI launch: rank 0 speaks for them
std::atomic<bool> g_interrupt_cases{false};  // Ctrl-C stops the running cases too

extern "C" void on_interrupt(int sig) {
  if (g_interrupts.fetch_add(1) == 0) {
    g_stop = true;
    if (sig == SIGINT && g_interrupt_cases) request_interrupt();
    if (g_quiet) return;
    const char msg_int[] =
        "\ninterrupt: stopping the running cases (--resume runs them); every case recorded so far is kept "
        "(Ctrl-C again to abort now)\n";
    const char msg_int_finish[] = "\ninterrupt: finishing the running cases, then stopping (Ctrl-C again to abort now)\n";
    const char msg_term[] =
        "\nterminated (SIGTERM): starting no further case; every case recorded so far is kept, and --resume "
        "finishes the run\n";
    const bool term = sig == SIGTERM, stop_cases = g_interrupt_cases;
    const char* msg = term ? msg_term : stop_cases ? msg_int : msg_int_finish;
    const size_t len = term ? sizeof msg_term - 1 : stop_cases ? sizeof msg_int - 1 : sizeof msg_int_finish - 1;
    const ssize_t ignored = ::write(STDERR_FILENO, msg, len);
    (void)ignored;
  } else {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

class InterruptGuard {
 public:
  InterruptGuard(bool active, bool interrupt_cases) : active_(active) {
    if (!active_) return;
    g_stop = false;
    g_interrupts = 0;
    g_interrupt_cases = interrupt_cases;
    clear_interrupt();
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    if (!active_) return;
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
    clear_interrupt();
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  bool active_;
  struct sigaction old_int_ {}, old_term_ {};
};

// Progress on stderr: a bar redrawn in place on a terminal, one line per case otherwise.
class Progress {
 public:
  Progress(std::ostream& err, bool bar) : err_(err), bar_(bar), t0_(std::chrono::steady_clock::now()) {}
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void start(size_t to_run, size_t done, size_t total) {
    std::lock_guard<std::mutex> g(mu_);
    to_run_ = to_run, done_ = done, total_ = total;
    if (done > 0) fmt::print(err_, "resuming: {} of {} cases recorded already, {} to run\n", done, total, to_run);
    if (bar_ && to_run > 0) {
      draw_locked();
      ticker_ = std::thread([this] {
        std::unique_lock<std::mutex> lk(mu_);
        while (!finished_) {
          cv_.wait_for(lk, std::chrono::milliseconds(500));
          if (!finished_) draw_locked();
        }
      });
    }
  }

  void case_done(const CaseProgress& p) {
    std::lock_guard<std::mutex> g(mu_);
    done_ = p.done, ran_ = p.ran, failed_ = p.failed, not_run_ = p.not_run;
    const CaseRecord& r = *p.record;
    const std::string what = fmt::format("{}{}, seed {}", r.formulation, params_text(r), r.mc_seed);
    if (bar_) {
      if (failed_case(r)) {
        fmt::print(err_, "\r\033[KFAILED {} ({}): {}\n", what, r.id, r.error);
      }
      draw_locked();
    } else {
      fmt::print(err_, "[{:>{}}/{}] {:<7} {:>7.2f} s  {}{}  (elapsed {}, ETA {})\n", done_, digits(), total_,
                 r.ok ? "ok" : r.not_run ? "not run" : "FAILED", r.wall_s, what, r.ok ? "" : ": " + r.error,
                 clock_text(elapsed()), clock_text(eta()));
    }
    err_.flush();
  }

  void finish() {
    {
      std::lock_guard<std::mutex> g(mu_);
      if (finished_) return;
      finished_ = true;
      if (bar_ && to_run_ > 0) {
        draw_locked();
        fmt::print(err_, "\n");
      }
    }
    cv_.notify_all();
    if (ticker_.joinable()) ticker_.join();
  }

 private:
  static std::string params_text(const CaseRecord& r) {
    std::string s;
    for (const auto& [k, v] : r.params) s += fmt::format(", {}={}", k, v);
    return s;
  }
  int digits() const { return static_cast<int>(std::to_string(total_).size()); }
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  double eta() const {
    if (ran_ == 0) return -1.0;
    return elapsed() / ran_ * (to_run_ - std::min(ran_, to_run_));
  }
  void draw_locked() {
    const int width = 30;
    const double frac = total_ ? static_cast<double>(done_) / total_ : 1.0;
    const int filled = static_cast<int>(std::floor(frac * width));
    fmt::print(err_, "\r\033[K[{}{}] {}/{} ({:.0f}%){}{}  elapsed {}  ETA {}", std::string(filled, '#'),
               std::string(width - filled, '.'), done_, total_, 100.0 * frac,
               failed_ ? fmt::format("  {} failed", failed_) : std::string(),
               not_run_ ? fmt::format("  {} not run", not_run_) : std::string(), clock_text(elapsed()), clock_text(eta()));
    err_.flush();
  }

  std::ostream& err_;
  bool bar_;
  std::chrono::steady_clock::time_point t0_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::thread ticker_;
  bool finished_ = false;
  size_t to_run_ = 0, done_ = 0, total_ = 0, ran_ = 0, failed_ = 0, not_run_ = 0;
};

std::vector<RunSession> earlier_sessions(const std::string& manifest_path) {
  std::vector<RunSession> out;
  std::ifstream in(manifest_path);
  if (!in) return out;
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.contains("sessions") || !j["sessions"].is_array()) return out;
  for (const auto& s : j["sessions"]) {
    if (!s.is_object()) continue;
    RunSession r;
    r.started = s.value("started", "");
    r.finished = s.value("finished", "");
    r.command = s.value("command", "");
    r.host = s.value("host", "");
    r.version = s.value("version", "");
    r.commit = s.value("commit", "");
    r.jobs = s.value("jobs", 1);
    r.ranks = s.value("ranks", 1);
    if (s.contains("processes") && s["processes"].is_array())
      for (const auto& p : s["processes"])
        if (p.is_object())
          r.processes.push_back({p.value("jobs", 1), p.value("cases", size_t{0}), p.value("lost", false)});
    if (s.contains("notes") && s["notes"].is_array())
      for (const auto& n : s["notes"])
        if (n.is_string()) r.notes.push_back(n.get<std::string>());
    r.wall_s = s.value("wall_s", 0.0);
    r.cases_run = s.value("cases_run", size_t{0});
    out.push_back(r);
  }
  return out;
}

nlohmann::json processes_json(const std::vector<RunnerStats>& ps) {
  nlohmann::json j = nlohmann::json::array();
  for (size_t r = 0; r < ps.size(); ++r)
    j.push_back({{"rank", r}, {"jobs", ps[r].jobs}, {"cases", ps[r].cases}, {"lost", ps[r].lost}});
  return j;
}

// The metric table of the mode (name, unit, label, description): what the folder's figures
// and readers call each column, from the one table cti records them by.
nlohmann::json metric_table_json(ExperimentMode mode) {
  nlohmann::json j = nlohmann::json::object();
  for (const MetricScope scope : {MetricScope::Team, MetricScope::Vehicle}) {
    nlohmann::json a = nlohmann::json::array();
    for (const MetricInfo& m : metrics(mode, scope))
      a.push_back({{"name", m.name}, {"unit", m.unit}, {"label", m.label}, {"description", m.description},
                   {"wall_time", m.wall_time}});
    j[scope == MetricScope::Team ? "team" : "vehicle"] = std::move(a);
  }
  return j;
}

std::string manifest_json(const Experiment& e, const RunOutcome& out, const std::vector<RunSession>& sessions) {
  nlohmann::json ss = nlohmann::json::array();
  for (const RunSession& s : sessions)
    ss.push_back({{"started", s.started},
                  {"finished", s.finished},
                  {"command", s.command},
                  {"host", s.host},
                  {"version", s.version},
                  {"commit", s.commit},
                  {"jobs", s.jobs},
                  {"ranks", s.ranks},
                  {"notes", s.notes},
                  {"processes", processes_json(s.processes)},
                  {"wall_s", s.wall_s},
                  {"cases_run", s.cases_run}});
  const nlohmann::json j = {{"experiment", e.name},
                            {"experiment_file", e.file},
                            {"scenario_file", e.scenario_file},
                            {"mode", to_string(e.mode)},
                            {"seeds", e.seeds},
                            {"cases", out.total},
                            {"recorded", out.records.size()},
                            {"failed", out.failed},
                            {"not_run", out.not_run},
                            {"complete", out.complete()},
                            {"orphan_records", out.orphans},
                            {"sessions", ss},
                            {"metrics", metric_table_json(e.mode)}};
  return json_document_text(j);
}

}  // namespace

namespace {

// The cases per process when the launch does not say: the machine's cores shared by its ranks.
int default_jobs(const Cluster* cluster) {
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  return cluster ? std::max(1, cores / std::max(1, cluster->ranks_on_host())) : 0;
}

// A rank other than 0: run the cases rank 0 hands out, quietly (rank 0 reports the run).
int run_as_worker(const RunArgs& a, const Experiment& e, const std::vector<ExperimentCase>& cases, Cluster& cluster) {
  g_quiet = true;
  const InterruptGuard guard(a.interactive, false);
  cluster.work(e, cases, a.jobs > 0 ? a.jobs : default_jobs(&cluster), a.rank_timeout_s);
  return kExitOk;
}

}  // namespace

int cmd_run(const RunArgs& a, CommandIo io) {
  if (a.out_dir.empty()) throw InputError("--out", 0, "", "an output folder is required");
  if (!(a.rank_timeout_s > 0.0 && std::isfinite(a.rank_timeout_s)))
    throw InputError("--rank-timeout", 0, "", fmt::format("must be a positive number of seconds, got {:g}", a.rank_timeout_s));
  // Started by an MPI launcher as several processes: one run over all of them.
  const int announced = announced_ranks();
  if (announced > 1 && !built_with_mpi())
    throw InputError("cti run", 0, "",
                     fmt::format("started as one of {} processes by an MPI launcher, but this cti was built without MPI "
                                 "(CTI_WITH_MPI=OFF), so each would run the experiment alone: rebuild cti with "
                                 "libopenmpi-dev installed, or start one process",
                                 announced));
  std::unique_ptr<Cluster> cluster;
  if (announced > 1) cluster = Cluster::join();
  if (cluster && cluster->size() == 1) cluster.reset();  // a launch of one: an ordinary run
  g_quiet = false;
  RunSession session;
  session.started = utc_now();
  session.host = host_name();
  session.version = cti_version();
  session.commit = cti_git_commit();

  // Everything is validated before anything is written; under MPI every rank loads the
  // experiment and the ranks agree on its cases before any is handed out.
  Experiment e;
  std::vector<ExperimentCase> cases;
  std::exception_ptr load_failure;
  std::string load_error;
  try {
    e = load_experiment(a.experiment);
    if (!cluster || cluster->rank() == 0)
      for (const InputWarning& w : e.scenario_warnings) fmt::print(io.err, "warning: {}\n", w.text());
    if (a.time_budget) set_time_budget(e, *a.time_budget);
    cases = expand_cases(e);
  } catch (const std::exception& ex) {
    if (!cluster) throw;
    load_failure = std::current_exception();
    load_error = ex.what();
  }
  if (cluster) {
    const std::string disagreement = cluster->agree(load_error, cases);
    // When the ranks disagree, rank 0 says why and exits 2; the others end quietly with 0, so
    // that the launcher does not stop rank 0 before it has said it.
    if (cluster->rank() != 0) return disagreement.empty() ? run_as_worker(a, e, cases, *cluster) : kExitOk;
    if (load_failure) std::rethrow_exception(load_failure);
    if (!disagreement.empty()) throw InputError(a.experiment, 0, "", disagreement);
    std::string hosts;
    for (const std::string& h : cluster->hosts()) hosts += (hosts.empty() ? "" : ", ") + h;
    session.host = hosts;
    session.ranks = cluster->size();
  }

  RunOptions o;
  o.out_dir = a.out_dir;
  o.jobs = a.jobs > 0 ? a.jobs : default_jobs(cluster.get());
  o.resume = a.resume;
  o.force = a.force;
  o.names = a.names;
  o.max_cases = a.max_cases;
  std::string why;
  if (!o.IsValid(&why)) throw InputError("cti run", 0, "", why);
  if (a.command_line.empty()) {
    session.command = fmt::format("cti run {} --out {}", a.experiment, a.out_dir);
    if (a.jobs) session.command += fmt::format(" --jobs {}", a.jobs);
    if (a.resume) session.command += " --resume";
    if (a.force) session.command += " --force";
    if (a.max_cases) session.command += fmt::format(" --max-cases {}", *a.max_cases);
  } else {
    session.command = a.command_line;
  }
  // One writer from the first record to the last figure: the lock is held until the manifest,
  // the report and the publication figures are written, not only while cases run.
  ensure_directory(a.out_dir);
  const OutputFolderLock lock(a.out_dir);
  o.lock = &lock;
  const InterruptGuard guard(a.interactive, !cluster);
  Progress progress(io.err, a.interactive && ::isatty(STDERR_FILENO) != 0);
  o.stop = a.interactive ? &g_stop : nullptr;
  // The header once the output folder is accepted: a refused run prints no results.
  o.on_start = [&](size_t to_run, size_t done, size_t total) {
    fmt::print(io.out, "{}: {} cases ({} mode, {} formulation{}, {} seed{}), results in {}{}\n", e.name, cases.size(),
               to_string(e.mode), e.formulations.size(), e.formulations.size() == 1 ? "" : "s", e.seeds.size(),
               e.seeds.size() == 1 ? "" : "s", a.out_dir,
               cluster ? fmt::format(", on {} MPI ranks ({} case{} at once each)", cluster->size(), o.jobs, o.jobs == 1 ? "" : "s")
                       : std::string());
    io.out.flush();
    progress.start(to_run, done, total);
  };
  o.on_case_done = [&](const CaseProgress& p) {
    progress.case_done(p);
    if (a.on_case_done) a.on_case_done(p);
  };
  std::unique_ptr<RemoteCaseRunners> remote = cluster ? cluster->runners(a.rank_timeout_s) : nullptr;
  o.remote = remote.get();
  o.on_note = [&](const std::string& note) {
    fmt::print(io.err, "\nnote: {}\n", note);
    io.err.flush();
  };
  const RunOutcome out = run_experiment(e, cases, o);
  progress.finish();

  session.finished = utc_now();
  session.jobs = out.jobs;
  session.wall_s = out.wall_s;
  session.cases_run = out.ran;
  session.notes = out.notes;
  session.processes = out.processes;
  std::vector<RunSession> sessions = a.resume ? earlier_sessions(a.out_dir + "/manifest.json") : std::vector<RunSession>{};
  sessions.push_back(session);
  write_file_atomic(a.out_dir + "/manifest.json", manifest_json(e, out, sessions));
  ReportInput in;
  in.experiment = &e;
  in.cases = &cases;
  in.outcome = &out;
  in.sessions = sessions;
  in.out_dir = a.out_dir;
  write_report(in, a.out_dir);
  // After the report: figures.py reads the finished result files and links its figures from
  // summary.md. Whatever happens to it, the results above are complete.
  if (a.publication_figures && out.interrupted) {
    fmt::print(io.err, "note: interrupted, so no publication figures; --resume finishes the run and draws them\n");
  } else if (a.publication_figures) {
    const FiguresOutcome fig = make_publication_figures(a.out_dir);
    switch (fig.status) {
      case FiguresOutcome::Status::Made:
        fmt::print(io.out, "figures: {}\n", fig.message);
        break;
      case FiguresOutcome::Status::Unavailable:
        fmt::print(io.err, "note: no publication figures (PDF, PNG): {}; the results are complete\n", fig.message);
        break;
      case FiguresOutcome::Status::Failed:
        fmt::print(io.err, "warning: the publication figures failed: {}; the results are complete (run again: {})\n",
                   fig.message, fig.command);
        break;
    }
  }

  if (cluster && e.max_jobs)
    fmt::print(io.out, "note: the experiment's max_jobs ({}) caps the cases at once on each of the {} ranks, not in all\n",
               *e.max_jobs, cluster->size());
  if (out.jobs_capped)
    fmt::print(io.out, "note: ran {} case{} at a time, the experiment's max_jobs (its wall times are measurements)\n",
               out.jobs, out.jobs == 1 ? "" : "s");
  if (out.dropped_partial_line) fmt::print(io.out, "note: dropped a partly written last line of runs.jsonl (an interrupted run)\n");
  if (out.experiment_changed)
    fmt::print(io.out, "note: the experiment file differs from the copy in {} (kept as experiment.previous.yaml); "
                       "cases whose definition changed were run again\n", a.out_dir);
  if (out.orphans) fmt::print(io.out, "note: {} records in runs.jsonl belong to no case of this experiment file\n", out.orphans);
  fmt::print(io.out, "{} of {} cases recorded ({} run now in {:.1f} s with {} jobs{}), {} failed{}; wrote {}/summary.md\n",
             out.records.size(), out.total, out.ran, out.wall_s, out.jobs,
             cluster ? fmt::format(" on each of {} ranks", cluster->size()) : std::string(), out.failed,
             out.not_run ? fmt::format(", {} not run (beyond a search limit)", out.not_run) : std::string(), a.out_dir);
  if (!out.complete())
    fmt::print(io.out, "incomplete: finish with {}\n",
               a.resume_hint.empty() ? fmt::format("`cti run {} --out {} --resume`", a.experiment, a.out_dir)
                                     : a.resume_hint);
  return (a.interactive && g_stop) || out.interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace cti
