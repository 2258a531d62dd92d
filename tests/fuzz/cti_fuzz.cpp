// cti_fuzz: plans and flies generated valid-but-hard scenarios, each in a forked child (crash
// isolation, wall-clock and memory limits), and counts the outcome classes (fuzz_case.hpp).
//
//   cti_fuzz --seed S --count N [--start I] [--jobs J] [--timeout-s T] [--out DIR] [--family F,...]
//   cti_fuzz --seed S --index I [--print-yaml]     replay one case, its message in full
//   cti_fuzz --scenario FILE                       one scenario file through the same checks
//
// Exits 0 when every case is ok, input_error, no_plan or budget; 1 when any case is
// internal_error, crash, sanitizer, timeout, oom, invariant_broken or bad_message; 64 on bad
// arguments. With --out, DIR/failures/ holds each failing case's YAML and message and
// DIR/counts.json the counts (written atomically, also every 100 cases).
#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_case.hpp"
#include "fuzz/scenario_generator.hpp"

// A sanitizer report ends the process with this status, apart from every exit code of ours.
constexpr int kSanitizerExit = 86;
extern "C" {
__attribute__((visibility("default"), used)) const char* __asan_default_options() {
  return "exitcode=86:abort_on_error=0:detect_leaks=0:allocator_may_return_null=0:max_allocation_size_mb=3072:"
         "handle_abort=0:print_summary=1";
}
__attribute__((visibility("default"), used)) const char* __ubsan_default_options() {
  return "exitcode=86:halt_on_error=1:print_stacktrace=1:print_summary=1";
}
}

namespace {

using namespace cti::fuzz;
using Clock = std::chrono::steady_clock;

struct Args {
  std::uint64_t seed = 1, start = 0, count = 100;
  bool replay = false, print_yaml = false, no_fork = false, quiet = false;
  int jobs = 1, threads = 1;
  double timeout_s = 60.0;
  long memory_mb = 2048;
  std::string out, scenario_file;
  GeneratorOptions gen;
  CaseOptions cases;
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "cti_fuzz: %s\n"
               "usage: cti_fuzz [--seed S] [--count N] [--start I] [--index I] [--jobs J] [--timeout-s T]\n"
               "                [--memory-mb M] [--out DIR] [--family F[,F...]] [--time-budget-s B]\n"
               "                [--max-ticks K] [--formulation NAME] [--threads N] [--no-simulate]\n"
               "                [--no-exposure-check] [--scenario FILE] [--print-yaml] [--no-fork] [--quiet]\n"
               "                [--inject FAULT] (a deliberate fault, to test the harness)\n"
               "                [--list-families]\n",
               problem.c_str());
  std::exit(64);
}

double number_arg(const std::string& name, const char* v) {
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (!*v || *end) usage("--" + name + " takes a number, got '" + v + "'");
  return x;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage(k + " needs a value");
      return argv[++i];
    };
    if (k == "--seed") a.seed = static_cast<std::uint64_t>(number_arg("seed", value()));
    else if (k == "--count") a.count = static_cast<std::uint64_t>(number_arg("count", value()));
    else if (k == "--start") a.start = static_cast<std::uint64_t>(number_arg("start", value()));
    else if (k == "--index") a.start = static_cast<std::uint64_t>(number_arg("index", value())), a.count = 1, a.replay = true;
    else if (k == "--jobs") a.jobs = std::max(1, static_cast<int>(number_arg("jobs", value())));
    else if (k == "--threads") a.threads = std::max(1, static_cast<int>(number_arg("threads", value())));
    else if (k == "--timeout-s") a.timeout_s = number_arg("timeout-s", value());
    else if (k == "--memory-mb") a.memory_mb = static_cast<long>(number_arg("memory-mb", value()));
    else if (k == "--max-ticks") a.cases.max_ticks = static_cast<long>(number_arg("max-ticks", value()));
    else if (k == "--time-budget-s") a.gen.time_budget_s = number_arg("time-budget-s", value());
    else if (k == "--formulation") a.cases.formulation = value();
    else if (k == "--inject") {
      a.cases.inject = value();
      const auto& known = injections();
      if (std::find(known.begin(), known.end(), a.cases.inject) == known.end())
        usage("no injection '" + a.cases.inject + "'");
    }
    else if (k == "--out") a.out = value();
    else if (k == "--scenario") a.scenario_file = value(), a.replay = true, a.count = 1;
    else if (k == "--family") {
      std::stringstream ss(value());
      for (std::string f; std::getline(ss, f, ',');) {
        if (!is_family(f)) usage("no family '" + f + "' (--list-families lists them)");
        a.gen.families.push_back(f);
      }
    } else if (k == "--no-simulate") a.cases.simulate = false;
    else if (k == "--no-exposure-check") a.cases.check_exposure = false;
    else if (k == "--print-yaml") a.print_yaml = true;
    else if (k == "--no-fork") a.no_fork = true;
    else if (k == "--quiet") a.quiet = true;
    else if (k == "--list-families") {
      for (const std::string& f : families()) std::printf("%s\n", f.c_str());
      std::exit(0);
    } else usage("unknown argument '" + k + "'");
  }
  return a;
}

struct Report {
  std::uint64_t index = 0;
  std::string family;
  Outcome outcome = Outcome::Ok;
  std::string message, notes, stderr_tail;
  double plan_ms = 0, simulate_ms = 0, wall_ms = 0;
};

// The child: one case, its class as the exit status and "class\nplan_ms sim_ms\nnotes\nmessage"
// on the pipe.
[[noreturn]] void child(const GeneratedScenario& g, const Args& a, int report_fd) {
#if !defined(__SANITIZE_ADDRESS__)
  // An allocation the input does not justify fails here as std::bad_alloc (internal_error);
  // under AddressSanitizer its own max_allocation_size_mb and the parent's watch do that.
  const rlim_t bytes = static_cast<rlim_t>(a.memory_mb + 1024) << 20;
  const struct rlimit lim = {bytes, bytes};
  setrlimit(RLIMIT_AS, &lim);
#endif
  CaseResult r;
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(a.threads));
    r = run_case(g, a.cases);
  }
  std::string text = std::string(to_string(r.outcome)) + "\n" + std::to_string(r.plan_ms) + " " +
                     std::to_string(r.simulate_ms) + "\n" + r.notes + "\n" + r.message.substr(0, 16000);
  for (size_t off = 0; off < text.size();) {
    const ssize_t n = write(report_fd, text.data() + off, text.size() - off);
    if (n <= 0) break;
    off += static_cast<size_t>(n);
  }
  close(report_fd);
  _exit(exit_code(r.outcome));
}

void parse_report(const std::string& text, Report& r) {
  std::istringstream in(text);
  std::string cls, times;
  std::getline(in, cls);
  std::getline(in, times);
  std::getline(in, r.notes);
  std::ostringstream rest;
  rest << in.rdbuf();
  r.message = rest.str();
  std::istringstream t(times);
  t >> r.plan_ms >> r.simulate_ms;
  if (!outcome_from_string(cls, &r.outcome)) {
    r.outcome = Outcome::InternalError;
    r.message = "no report from the case (exit status without a message)";
  }
}

// The first line of a sanitizer report in the child's stderr.
std::string sanitizer_line(const std::string& err) {
  for (const char* key : {"ERROR: AddressSanitizer", "runtime error:", "ERROR: LeakSanitizer", "SUMMARY:"}) {
    const size_t at = err.find(key);
    if (at == std::string::npos) continue;
    const size_t begin = err.rfind('\n', at);
    const size_t end = err.find('\n', at);
    return err.substr(begin == std::string::npos ? 0 : begin + 1, end == std::string::npos ? std::string::npos : end - (begin == std::string::npos ? 0 : begin + 1));
  }
  return "a sanitizer report (see stderr)";
}

struct Running {
  pid_t pid = -1;
  GeneratedScenario g;
  int report_fd = -1, err_fd = -1;
  std::string report, err;
  Clock::time_point started;
  bool killed_timeout = false, killed_memory = false;
  long peak_mb = 0;
};

long resident_mb(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/statm");
  long size = 0, resident = 0;
  if (!(f >> size >> resident)) return 0;
  return resident * (sysconf(_SC_PAGESIZE) / 1024) / 1024;
}

void append_capped(std::string& s, const char* data, size_t n, size_t cap) {
  s.append(data, n);
  if (s.size() > cap) s.erase(0, s.size() - cap);
}

Report finish(Running& c, int status) {
  Report r;
  r.index = c.g.index;
  r.family = c.g.family;
  r.stderr_tail = c.err;
  r.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - c.started).count();
  if (c.killed_timeout) {
    r.outcome = Outcome::Timeout;
    r.message = "no outcome within the wall-clock limit";
  } else if (c.killed_memory) {
    r.outcome = Outcome::Oom;
    r.message = "resident memory over the limit (" + std::to_string(c.peak_mb) + " MB)";
  } else if (WIFSIGNALED(status)) {
    r.outcome = Outcome::Crash;
    r.message = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == kSanitizerExit) {
    // AddressSanitizer catches SIGSEGV, SIGBUS and SIGFPE itself: a crash all the same.
    r.outcome = c.err.find("AddressSanitizer:DEADLYSIGNAL") != std::string::npos ? Outcome::Crash : Outcome::Sanitizer;
    r.message = sanitizer_line(c.err);
  } else {
    parse_report(c.report, r);
    if (WIFEXITED(status) && WEXITSTATUS(status) != exit_code(r.outcome)) {
      r.message = "exit status " + std::to_string(WEXITSTATUS(status)) + " for the class " + to_string(r.outcome) +
                  " (library code exited?): " + r.message;
      r.outcome = Outcome::InternalError;
    }
  }
  return r;
}

std::string replay_command(const Args& a, std::uint64_t index) {
  std::string cmd = "cti_fuzz --seed " + std::to_string(a.seed) + " --index " + std::to_string(index);
  if (a.gen.time_budget_s > 0) cmd += " --time-budget-s " + std::to_string(a.gen.time_budget_s);
  if (!a.gen.families.empty()) {
    cmd += " --family ";
    for (size_t i = 0; i < a.gen.families.size(); ++i) cmd += (i ? "," : "") + a.gen.families[i];
  }
  if (a.cases.formulation != "decoupled") cmd += " --formulation " + a.cases.formulation;
  return cmd;
}

void write_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
  }
  std::rename(tmp.c_str(), path.c_str());
}

struct Tally {
  std::map<std::string, std::array<long, kOutcomeCount>> by_family;
  std::array<long, kOutcomeCount> total{};
  long self_checks = 0, cut_short = 0, hits = 0, oracle_skips = 0;
  double slowest_ms = 0;
  std::uint64_t slowest_index = 0;
  std::uint64_t done = 0;

  void add(const Report& r) {
    auto& row = by_family[r.family];
    row[static_cast<int>(r.outcome)]++;
    total[static_cast<int>(r.outcome)]++;
    self_checks += r.notes.find("self-check") != std::string::npos;
    cut_short += r.notes.find("cut short") != std::string::npos;
    hits += r.notes.find("hits in the closed loop") != std::string::npos;
    oracle_skips += r.notes.find("exposure oracle over budget") != std::string::npos;
    if (r.wall_ms > slowest_ms) slowest_ms = r.wall_ms, slowest_index = r.index;
    ++done;
  }
  long failures() const {
    long n = 0;
    for (int i = 0; i < kOutcomeCount; ++i) n += is_failure(static_cast<Outcome>(i)) ? total[i] : 0;
    return n;
  }
  std::string json(const Args& a, double seconds) const {
    std::string j = "{\n  \"seed\": " + std::to_string(a.seed) + ",\n  \"start\": " + std::to_string(a.start) +
                    ",\n  \"count\": " + std::to_string(a.count) + ",\n  \"done\": " + std::to_string(done) +
                    ",\n  \"seconds\": " + std::to_string(seconds) + ",\n  \"counts\": {";
    for (int i = 0; i < kOutcomeCount; ++i)
      j += std::string(i ? ", " : "") + "\"" + to_string(static_cast<Outcome>(i)) + "\": " + std::to_string(total[i]);
    j += "},\n  \"failures\": " + std::to_string(failures()) + ",\n  \"self_check_refusals\": " + std::to_string(self_checks) +
         ",\n  \"simulations_cut_short\": " + std::to_string(cut_short) + ",\n  \"missions_with_hits\": " +
         std::to_string(hits) + ",\n  \"exposure_oracle_over_budget\": " + std::to_string(oracle_skips) + ",\n  \"by_family\": {";
    bool first = true;
    for (const auto& [f, row] : by_family) {
      j += std::string(first ? "\n" : ",\n") + "    \"" + f + "\": {";
      for (int i = 0; i < kOutcomeCount; ++i)
        j += std::string(i ? ", " : "") + "\"" + to_string(static_cast<Outcome>(i)) + "\": " + std::to_string(row[i]);
      j += "}";
      first = false;
    }
    j += "\n  }\n}\n";
    return j;
  }
  void print(double seconds) const {
    std::printf("\n%-15s", "family");
    for (int i = 0; i < kOutcomeCount; ++i) std::printf(" %*s", static_cast<int>(std::max<size_t>(5, std::strlen(to_string(static_cast<Outcome>(i))))), to_string(static_cast<Outcome>(i)));
    std::printf("\n");
    auto row_out = [](const std::string& name, const std::array<long, kOutcomeCount>& row) {
      std::printf("%-15s", name.c_str());
      for (int i = 0; i < kOutcomeCount; ++i)
        std::printf(" %*ld", static_cast<int>(std::max<size_t>(5, std::strlen(to_string(static_cast<Outcome>(i))))), row[i]);
      std::printf("\n");
    };
    for (const auto& [f, row] : by_family) row_out(f, row);
    row_out("total", total);
    std::printf("%llu cases in %.1f s; %ld failures; %ld exit-3 refusals by the planner's own plan check; "
                "%ld simulations cut short; %ld missions with hits; %ld plans whose exposure the oracle could not check;"
                " slowest case %llu (%.0f ms)\n",
                static_cast<unsigned long long>(done), seconds, failures(), self_checks, cut_short, hits, oracle_skips,
                static_cast<unsigned long long>(slowest_index), slowest_ms);
  }
};

void save_failure(const Args& a, const GeneratedScenario& g, const Report& r) {
  if (a.out.empty()) return;
  const std::string base = a.out + "/failures/" + std::to_string(a.seed) + "-" + std::to_string(g.index) + "-" + to_string(r.outcome);
  write_atomic(base + ".yaml", g.yaml);
  std::string txt = std::string("class: ") + to_string(r.outcome) + "\nfamily: " + g.family + "\nreplay: " +
                    replay_command(a, g.index) + "\nmessage: " + r.message + "\nnotes: " + r.notes + "\n";
  if (!r.stderr_tail.empty()) txt += "stderr (tail):\n" + r.stderr_tail + "\n";
  write_atomic(base + ".txt", txt);
}

GeneratedScenario scenario_from_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) usage("cannot read " + path);
  std::ostringstream text;
  text << f.rdbuf();
  GeneratedScenario g;
  g.family = "file";
  g.file = path;
  g.yaml = text.str();
  g.bound_simulation = g.yaml.find(kSimulationAsGiven) == std::string::npos;
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  if (!a.out.empty()) {
    mkdir(a.out.c_str(), 0755);
    const std::string failures = a.out + "/failures";
    mkdir(failures.c_str(), 0755);
    // Failures of an earlier run into the same folder would read as this one's.
    auto ours = [](const std::string& n) {  // SEED-INDEX-CLASS.yaml or .txt
      const size_t a = n.find('-'), b = a == std::string::npos ? a : n.find('-', a + 1);
      const bool ext = n.size() > 5 && (n.compare(n.size() - 5, 5, ".yaml") == 0 || n.compare(n.size() - 4, 4, ".txt") == 0);
      return b != std::string::npos && ext && a > 0 && n.find_first_not_of("0123456789") == a &&
             n.find_first_not_of("0123456789", a + 1) == b;
    };
    if (DIR* d = opendir(failures.c_str())) {
      while (const dirent* e = readdir(d))
        if (ours(e->d_name)) unlink((failures + "/" + e->d_name).c_str());
      closedir(d);
    }
  }
  auto make = [&](std::uint64_t index) {
    return a.scenario_file.empty() ? generate_scenario(a.seed, index, a.gen) : scenario_from_file(a.scenario_file);
  };
  if (a.print_yaml) {
    for (std::uint64_t i = a.start; i < a.start + a.count; ++i) std::printf("%s", make(i).yaml.c_str());
    return 0;
  }
  if (a.no_fork) {  // one process, for a debugger
    const GeneratedScenario g = make(a.start);
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(a.threads));
    const CaseResult r = run_case(g, a.cases);
    std::printf("%s %s: %s\n%s%s\n", g.file.c_str(), to_string(r.outcome), r.message.c_str(),
                r.notes.empty() ? "" : "notes: ", r.notes.c_str());
    return is_failure(r.outcome) ? 1 : 0;
  }
  signal(SIGPIPE, SIG_IGN);
  const auto t_start = Clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
  Tally tally;
  std::string outcomes = "index\tfamily\tclass\twall_ms\tplan_ms\tsimulate_ms\tmessage\tnotes\n";
  auto one_line = [](std::string t, size_t cap) {
    for (char& ch : t)
      if (ch == '\n' || ch == '\t') ch = ' ';
    return t.size() > cap ? t.substr(0, cap) + "..." : t;
  };
  std::vector<Running> running;
  std::uint64_t next = a.start;
  const std::uint64_t end = a.start + a.count;
  auto last_json = Clock::now();
  while (next < end || !running.empty()) {
    while (next < end && static_cast<int>(running.size()) < a.jobs) {
      Running c;
      c.g = make(next++);
      int rp[2], ep[2];
      if (pipe(rp) != 0 || pipe(ep) != 0) {
        std::perror("pipe");
        return 70;
      }
      std::fflush(stdout);
      std::fflush(stderr);
      const pid_t pid = fork();
      if (pid < 0) {
        std::perror("fork");
        return 70;
      }
      if (pid == 0) {
        close(rp[0]);
        close(ep[0]);
        for (const Running& o : running) close(o.report_fd), close(o.err_fd);
        dup2(ep[1], STDERR_FILENO);
        close(ep[1]);
        const int devnull = open("/dev/null", O_WRONLY);
        if (devnull >= 0) dup2(devnull, STDOUT_FILENO);
        child(c.g, a, rp[1]);
      }
      close(rp[1]);
      close(ep[1]);
      c.pid = pid;
      c.report_fd = rp[0];
      c.err_fd = ep[0];
      c.started = Clock::now();
      running.push_back(std::move(c));
    }
    std::vector<pollfd> fds;
    for (const Running& c : running) {
      if (c.report_fd >= 0) fds.push_back({c.report_fd, POLLIN, 0});
      if (c.err_fd >= 0) fds.push_back({c.err_fd, POLLIN, 0});
    }
    poll(fds.data(), fds.size(), 100);
    for (auto it = running.begin(); it != running.end();) {
      Running& c = *it;
      char buf[8192];
      for (int* fd : {&c.report_fd, &c.err_fd}) {
        if (*fd < 0) continue;
        pollfd p = {*fd, POLLIN, 0};
        while (poll(&p, 1, 0) > 0) {
          const ssize_t n = read(*fd, buf, sizeof buf);
          if (n <= 0) {
            close(*fd);
            *fd = -1;
            break;
          }
          append_capped(fd == &c.report_fd ? c.report : c.err, buf, static_cast<size_t>(n), 32768);
        }
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - c.started).count();
      if (!c.killed_timeout && !c.killed_memory) {
        if (elapsed > a.timeout_s) {
          c.killed_timeout = true;
          kill(c.pid, SIGKILL);
        } else {
          const long mb = resident_mb(c.pid);
          c.peak_mb = std::max(c.peak_mb, mb);
          if (mb > a.memory_mb) {
            c.killed_memory = true;
            kill(c.pid, SIGKILL);
          }
        }
      }
      int status = 0;
      if (c.report_fd < 0 && c.err_fd < 0 && waitpid(c.pid, &status, 0) == c.pid) {
        const Report r = finish(c, status);
        tally.add(r);
        outcomes += std::to_string(r.index) + "\t" + r.family + "\t" + to_string(r.outcome) + "\t" +
                    std::to_string(static_cast<long>(r.wall_ms)) + "\t" + std::to_string(static_cast<long>(r.plan_ms)) +
                    "\t" + std::to_string(static_cast<long>(r.simulate_ms)) + "\t" + one_line(r.message, 400) + "\t" +
                    one_line(r.notes, 200) + "\n";
        if (is_failure(r.outcome)) save_failure(a, c.g, r);
        if (a.replay || (!a.quiet && is_failure(r.outcome)))
          std::printf("%s %s [%s]: %s%s%s\n", c.g.file.c_str(), to_string(r.outcome), c.g.family.c_str(),
                      a.replay ? r.message.c_str() : r.message.substr(0, 300).c_str(),
                      r.notes.empty() ? "" : "\n  notes: ", r.notes.c_str());
        if (a.replay && !r.stderr_tail.empty()) std::printf("stderr:\n%s\n", r.stderr_tail.c_str());
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    if (!a.out.empty() && std::chrono::duration<double>(Clock::now() - last_json).count() > 10.0) {
      write_atomic(a.out + "/counts.json", tally.json(a, seconds()));
      write_atomic(a.out + "/outcomes.tsv", outcomes);
      last_json = Clock::now();
    }
  }
  if (!a.out.empty()) {
    write_atomic(a.out + "/counts.json", tally.json(a, seconds()));
    write_atomic(a.out + "/outcomes.tsv", outcomes);
  }
  if (!a.replay || !a.quiet) tally.print(seconds());
  return tally.failures() > 0 ? 1 : 0;
}
