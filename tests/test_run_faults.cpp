// The results store of `cti run` survives faults: a run killed with SIGKILL at any
// moment, also while it resumes, loses no finished case and records none twice, and `--resume`
// then ends with the numbers of an uninterrupted run; two runs on one folder cannot interleave
// (the folder lock, held from the first record to the last figure), and a killed holder leaves
// no lock behind.
//
// Each test runs the experiment below once uninterrupted (`--jobs 2 --no-figures`) as its
// reference. The kill test runs six seeded kill schedules (seeds 1 to 6); CTI_FAULT_SEED=N
// runs the one of seed N alone.
#include <sys/stat.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/runner/experiment.hpp"
#include "experiments/runner/metrics.hpp"
#include "experiments/runner/runner.hpp"
#include "tests/file_text.hpp"
#include "tests/subprocess.hpp"

namespace cti {
namespace {

namespace fs = std::filesystem;
using test::Child;
using test::Outcome;
using Clock = std::chrono::steady_clock;

const std::string kCti = CTI_BINARY_DIR "/experiments/cti";

#ifdef CTI_SANITIZED
constexpr int kSeeds = 8;  // everything runs about 3 times slower
#else
constexpr int kSeeds = 16;
#endif

// 2 formulations x kSeeds random missions; the exhaustive planner takes tens of milliseconds a
// case (Ipopt per combination), so a run lasts long enough to be killed in the middle. Every
// metric of the report is deterministic, so the report's tables can be compared too.
std::string experiment_text() {
  return fmt::format(R"(name: store_faults
description: small random missions, the decoupled planner against the exhaustive one
generator: {{field: [100, 100], threats: 12, vehicles: 3, speed: [1.0, 1.3], k: 3}}
mode: plan
formulations: [decoupled, centralized-enum]
seeds: {}
metrics: [team_cost, tot_s, communication_bytes, solver_calls]
figures:
  - {{name: cost, x: formulation, y: team_cost}}
case_figures: {{kinds: [map]}}
)",
                     kSeeds);
}

using test::contains;
using test::read_text;
using test::write_text;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The complete ('\n'-terminated) lines of a text; `cut` tells whether something follows the last.
std::vector<std::string> complete_lines(const std::string& text, bool* cut = nullptr) {
  std::vector<std::string> out;
  size_t pos = 0;
  for (size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) out.push_back(text.substr(pos, nl - pos));
  if (cut) *cut = pos < text.size();
  return out;
}

size_t count_complete_lines(const fs::path& p) { return complete_lines(read_text(p)).size(); }

// A record without what is measured on the machine: wall time, finish time, the wall-time metrics.
nlohmann::json reproducible(nlohmann::json j) {
  j.erase("wall_s");
  j.erase("finished");
  for (const MetricInfo& m : case_metrics(ExperimentMode::Plan))
    if (m.wall_time) j["metrics"].erase(m.name);
  return j;
}

// Files a killed write_file_atomic leaves: ".NAME.tmp.PID".
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.' && contains(name, ".tmp.")) out.push_back(name);
  }
  return out;
}

std::set<std::string> svg_files(const fs::path& dir) {
  std::set<std::string> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".svg") out.insert(e.path().filename().string());
  return out;
}

// The part of summary.md that depends only on the records: the tables, figures and glossary.
std::string summary_results(const std::string& summary) {
  const size_t at = summary.find("\n## Results by group");
  return at == std::string::npos ? std::string() : summary.substr(at);
}

std::string summary_cases_line(size_t n) { return fmt::format("| cases | {} ({} recorded: {} ok, 0 failed) |", n, n, n); }

// The uninterrupted run every test compares with.
struct Reference {
  std::map<std::string, nlohmann::json> records;  // by case id, reproducible part
  std::string csv_header;
  std::string summary_results;
  std::set<std::string> figures;
  double header_s = 0.0;  // until the header line (end of the start-up)
  double total_s = 0.0;   // until the end
};

class RunStore : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(CTI_BINARY_DIR) / "test_run_faults_tmp" / (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    exp_ = (dir_ / "exp.yaml").string();
    write_text(exp_, experiment_text());
    experiment_ = load_experiment(exp_);
    for (const ExperimentCase& c : expand_cases(experiment_)) ids_.insert(c.id);
    n_ = ids_.size();
    ASSERT_EQ(n_, 2u * kSeeds);

    const fs::path ref = dir_ / "reference";
    const auto t0 = Clock::now();
    Child c(kCti, {"run", exp_, "--out", ref.string(), "--jobs", "2", "--no-figures"});
    ASSERT_TRUE(c.started());
    ASSERT_TRUE(c.wait_until([&] { return contains(c.out(), "results in"); }, 120)) << c.wait(1);
    ref_.header_s = seconds_since(t0);
    const Outcome r = c.wait(120);
    ref_.total_s = seconds_since(t0);
    ASSERT_EQ(r.rc, 0) << r;
    const std::vector<std::string> lines = complete_lines(read_text(ref / "runs.jsonl"));
    ASSERT_EQ(lines.size(), n_);
    for (const std::string& l : lines) {
      const nlohmann::json j = nlohmann::json::parse(l);
      ASSERT_EQ(j["status"], "ok") << l;
      ref_.records[j["case"].get<std::string>()] = reproducible(j);
    }
    ASSERT_EQ(ref_.records.size(), n_);
    ref_.csv_header = complete_lines(read_text(ref / "results.csv")).at(0);
    const std::string summary = read_text(ref / "summary.md");
    ASSERT_TRUE(contains(summary, summary_cases_line(n_))) << summary;
    ref_.summary_results = summary_results(summary);
    ASSERT_FALSE(ref_.summary_results.empty()) << summary;
    ref_.figures = svg_files(ref / "figures");
    ASSERT_FALSE(ref_.figures.empty());
  }

  std::vector<std::string> run_args(const fs::path& out, const std::vector<std::string>& more) const {
    std::vector<std::string> a{"run", exp_, "--out", out.string()};
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }

  // A finished store: every case once, with the reference's values; results.csv its rows;
  // summary.md and manifest.json complete; no temporary file left.
  void expect_store_is_the_reference(const fs::path& out, const std::string& why = "") const {
    bool cut = false;
    const std::vector<std::string> lines = complete_lines(read_text(out / "runs.jsonl"), &cut);
    EXPECT_FALSE(cut) << why;
    EXPECT_EQ(lines.size(), n_) << why;
    std::map<std::string, nlohmann::json> got;
    std::vector<std::string> csv_rows;
    for (const std::string& l : lines) {
      const nlohmann::json j = nlohmann::json::parse(l, nullptr, false);
      ASSERT_FALSE(j.is_discarded()) << l << why;
      const std::string id = j.value("case", "");
      EXPECT_TRUE(got.emplace(id, reproducible(j)).second) << "case " << id << " recorded twice" << why;
      csv_rows.push_back(record_to_csv_line(experiment_, record_from_json(l)));
    }
    for (const auto& [id, j] : ref_.records) {
      const auto it = got.find(id);
      if (it == got.end()) {
        ADD_FAILURE() << "case " << id << " is missing" << why;
        continue;
      }
      EXPECT_EQ(it->second, j) << "case " << id << why;
    }
    for (const auto& [id, j] : got) EXPECT_EQ(ref_.records.count(id), 1u) << "case " << id << " is no case of the reference" << why;

    // results.csv: the same rows as runs.jsonl (in any order), under the same header.
    const std::string csv = read_text(out / "results.csv");
    std::vector<std::string> csv_lines = complete_lines(csv, &cut);
    EXPECT_FALSE(cut) << why;
    ASSERT_FALSE(csv_lines.empty()) << why;
    EXPECT_EQ(csv_lines.front(), ref_.csv_header) << why;
    csv_lines.erase(csv_lines.begin());
    for (std::string& r : csv_rows) r.pop_back();  // its '\n'
    std::sort(csv_lines.begin(), csv_lines.end());
    std::sort(csv_rows.begin(), csv_rows.end());
    EXPECT_EQ(csv_lines, csv_rows) << "results.csv is not the table of runs.jsonl" << why;

    const std::string summary = read_text(out / "summary.md");
    EXPECT_TRUE(contains(summary, summary_cases_line(n_))) << summary << why;
    EXPECT_FALSE(contains(summary, "Incomplete")) << summary << why;
    EXPECT_EQ(summary_results(summary), ref_.summary_results) << why;
    const nlohmann::json manifest = nlohmann::json::parse(read_text(out / "manifest.json"), nullptr, false);
    ASSERT_FALSE(manifest.is_discarded()) << read_text(out / "manifest.json") << why;
    EXPECT_EQ(manifest.value("complete", false), true) << manifest.dump() << why;
    EXPECT_EQ(manifest.value("cases", 0u), n_) << why;
    EXPECT_EQ(manifest.value("recorded", 0u), n_) << why;
    // Each listed session's cases are its own: together never more than the experiment's.
    size_t sessions_ran = 0;
    for (const auto& s : manifest["sessions"]) sessions_ran += s.value("cases_run", size_t{0});
    EXPECT_GE(manifest["sessions"].size(), 1u) << why;
    EXPECT_LE(sessions_ran, n_) << manifest.dump() << why;

    EXPECT_EQ(svg_files(out / "figures"), ref_.figures) << why;
    for (const fs::path& d : {out, out / "figures"})
      EXPECT_TRUE(temporaries(d).empty()) << "left in " << d << ": " << ::testing::PrintToString(temporaries(d)) << why;
  }

  // figures.py's stand-in (run as `/bin/sh SCRIPT OUT_DIR`): it creates figures-started next
  // to OUT_DIR, then ends after 0.2 s or, with `wait_for_release`, once the test creates
  // `release` there (at most 60 s).
  fs::path figures_stand_in(bool wait_for_release) const {
    const fs::path script = dir_ / (wait_for_release ? "figures_waiting.sh" : "figures_brief.sh");
    if (!fs::exists(script))
      write_text(script, std::string("touch \"$1/../figures-started\"\n") +
                             (wait_for_release ? "n=0\n"
                                                 "while [ ! -e \"$1/../release\" ] && [ \"$n\" -lt 6000 ]; do\n"
                                                 "  sleep 0.01; n=$((n + 1))\n"
                                                 "done\n"
                                               : "sleep 0.2\n") +
                             "echo \"stand-in figures done\"\n");
    return script;
  }

  void kill_until_complete(unsigned seed, const fs::path& out, std::string& schedule, std::map<std::string, int>& phases);

  fs::path dir_;
  std::string exp_;
  Experiment experiment_;
  std::set<std::string> ids_;
  size_t n_ = 0;
  Reference ref_;
};

// ---------------------------------------------------------------------------------------
// kill -9

// What holds in the folder after any kill, and what must not have changed since the last one:
// every complete line of runs.jsonl is a record of a case of the experiment, none twice; only
// the last line may be cut; the lines recorded before are still there, unchanged and first;
// results.csv lists no case that runs.jsonl does not; manifest.json, when there, parses.
class StoreWatch {
 public:
  StoreWatch(const fs::path& out, const std::set<std::string>& ids, const std::string& csv_header)
      : out_(out), ids_(ids), csv_header_(csv_header) {}

  void check(const std::string& why) {
    const std::string text = read_text(out_ / "runs.jsonl");
    EXPECT_EQ(text.compare(0, recorded_.size(), recorded_), 0)
        << "runs.jsonl lost or changed what it held:\n--- before:\n" << recorded_ << "\n--- now:\n" << text << why;
    bool cut = false;
    const std::vector<std::string> lines = complete_lines(text, &cut);
    std::set<std::string> seen;
    for (size_t i = 0; i < lines.size(); ++i) {
      try {
        const CaseRecord r = record_from_json(lines[i]);
        EXPECT_TRUE(ids_.count(r.id)) << "line " << i + 1 << ": case " << r.id << " is no case of the experiment" << why;
        EXPECT_TRUE(seen.insert(r.id).second) << "line " << i + 1 << ": case " << r.id << " recorded twice" << why;
      } catch (const std::exception& ex) {
        ADD_FAILURE() << "runs.jsonl line " << i + 1 << " is no record (" << ex.what() << "): " << lines[i] << why;
      }
    }
    cut_tail_ = cut;
    const size_t end = text.rfind('\n');
    recorded_ = end == std::string::npos ? std::string() : text.substr(0, end + 1);
    ids_recorded_ = seen;

    if (fs::exists(out_ / "results.csv")) {
      const std::vector<std::string> rows = complete_lines(read_text(out_ / "results.csv"));
      if (!rows.empty()) {
        EXPECT_EQ(rows.front(), csv_header_) << why;
      }
      std::set<std::string> csv_ids;
      for (size_t i = 1; i < rows.size(); ++i) {
        const std::string id = rows[i].substr(0, rows[i].find(','));
        EXPECT_TRUE(seen.count(id)) << "results.csv lists case " << id << ", runs.jsonl does not" << why;
        EXPECT_TRUE(csv_ids.insert(id).second) << "results.csv lists case " << id << " twice" << why;
      }
    }
    if (fs::exists(out_ / "manifest.json")) {
      EXPECT_FALSE(nlohmann::json::parse(read_text(out_ / "manifest.json"), nullptr, false).is_discarded()) << why;
    }
  }

  size_t recorded() const { return ids_recorded_.size(); }
  bool cut_tail() const { return cut_tail_; }

 private:
  fs::path out_;
  const std::set<std::string>& ids_;
  std::string csv_header_;
  std::string recorded_;  // runs.jsonl up to its last newline at the last check
  std::set<std::string> ids_recorded_;
  bool cut_tail_ = false;
};

enum class KillAt { Startup, Timed, AfterCase, AfterLastCase, Figures };

const char* kill_text(KillAt k) {
  switch (k) {
    case KillAt::Startup: return "during start-up";
    case KillAt::Timed: return "after a random delay";
    case KillAt::AfterCase: return "after case";
    case KillAt::AfterLastCase: return "after the last case";
    case KillAt::Figures: return "once the figures start";
  }
  return "?";
}

// The progress lines of this session (stderr is not a terminal: one "[ k/N] ..." line per case).
size_t progress_lines(const std::string& err) {
  size_t n = 0;
  for (const std::string& l : complete_lines(err)) n += !l.empty() && l[0] == '[';
  return n;
}

#ifdef CTI_SANITIZED
constexpr int kCampaigns = 3;
#else
constexpr int kCampaigns = 6;
#endif

// One folder from nothing to complete: `cti run`, then `cti run --resume` again and again, each
// killed by the schedule that `seed` draws, until one completes. The store is checked after
// every round and at the end; `schedule` gets a line per round, `phases` the kills per phase.
void RunStore::kill_until_complete(unsigned seed, const fs::path& out, std::string& schedule,
                                   std::map<std::string, int>& phases) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  StoreWatch watch(out, ids_, ref_.csv_header);
  schedule += fmt::format("seed {} (CTI_FAULT_SEED={} replays it), {}\n", seed, seed, out.filename().string());
  auto why = [&] { return "\n" + schedule; };
  constexpr int kMaxRounds = 60;
  bool completed = false;
  int round = 0;
  for (; round < kMaxRounds && !completed; ++round) {
    const size_t before = watch.recorded();
    const size_t remaining = n_ - before;
    // The first two kills: one among the case writes, one in the start-up (of the plain run for
    // an even seed, of --resume for an odd one).
    const KillAt first = seed % 2 ? KillAt::AfterCase : KillAt::Startup;
    const KillAt second = seed % 2 ? KillAt::Startup : KillAt::AfterCase;
    KillAt kind = round == 0 ? first : round == 1 ? second : KillAt::Timed;
    if (round >= 2) {
      const double u = uniform(0, 1);
      kind = u < 0.2    ? KillAt::Startup
             : u < 0.4  ? KillAt::Timed
             : u < 0.7  ? KillAt::AfterCase
             : u < 0.85 ? KillAt::AfterLastCase
                        : KillAt::Figures;
    }
    size_t after_cases = 0;
    double delay_s = 0.0;
    switch (kind) {
      case KillAt::Startup: delay_s = uniform(0, 1.1 * ref_.header_s); break;
      case KillAt::Timed: delay_s = uniform(0, 0.6 * ref_.total_s); break;
      case KillAt::AfterCase:
        after_cases = std::uniform_int_distribution<size_t>(1, std::max<size_t>(1, std::min(remaining, n_ / 4)))(rng);
        delay_s = uniform(0, 0.003);
        break;
      // The final writes (manifest, report) take about a millisecond.
      case KillAt::AfterLastCase: delay_s = uniform(0, 1) < 0.5 ? 0.0 : uniform(0, 0.001); break;
      // After manifest.json and summary.md: the publication figures (a stand-in here).
      case KillAt::Figures: delay_s = uniform(0, 0.002); break;
    }
    const bool resume = round > 0;
    std::string line = fmt::format("  round {:2} {:<9} {}", round, resume ? "--resume" : "(plain)", kill_text(kind));
    if (kind == KillAt::AfterCase) line += fmt::format(" {}", after_cases);
    line += fmt::format("{}{:.1f} ms", kind == KillAt::Startup || kind == KillAt::Timed ? " " : " + ", 1e3 * delay_s);

    std::vector<std::string> more{"--jobs", "2"};
    if (kind != KillAt::Figures) more.push_back("--no-figures");
    if (resume) more.push_back("--resume");
    const fs::path started = out.parent_path() / "figures-started";
    fs::remove(started);
    const auto t0 = Clock::now();
    Child c(kCti, run_args(out, more), {"CTI_PYTHON=/bin/sh", "CTI_FIGURES_SCRIPT=" + figures_stand_in(false).string()});
    ASSERT_TRUE(c.started());
    const std::string last_case = fmt::format("[{}/{}]", n_, n_);
    bool trigger = true;
    if (kind == KillAt::AfterCase) trigger = c.wait_until([&] { return progress_lines(c.err()) >= after_cases; }, 120);
    if (kind == KillAt::AfterLastCase) trigger = c.wait_until([&] { return contains(c.err(), last_case); }, 120);
    if (kind == KillAt::Figures) trigger = c.wait_until([&] { return fs::exists(started); }, 120);
    if (trigger) c.wait_until([] { return false; }, delay_s);
    const Outcome r = c.closed() ? c.wait(120) : c.kill();
    const double at_ms = 1e3 * seconds_since(t0);
    watch.check("\n" + line + why());

    std::string phase;
    if (r.rc == 0) {
      phase = "completed";
      completed = true;
    } else if (!contains(r.out, "results in")) {
      phase = resume ? "resume start-up" : "start-up";
    } else if (watch.recorded() < n_) {
      phase = "case writes";
    } else {
      phase = fs::exists(started) ? "figures" : "final writes";
    }
    ++phases[phase];
    schedule += line + fmt::format(": exit {} at {:.0f} ms, {}; recorded {} -> {}{}\n", r.rc, at_ms, phase, before,
                                   watch.recorded(), watch.cut_tail() ? " and a cut line" : "");
    ASSERT_TRUE(r.rc == 0 || r.rc == 128 + SIGKILL) << "neither finished nor killed: " << r << why();
    if (completed) {
      EXPECT_TRUE(contains(r.out, fmt::format("{} of {} cases recorded", n_, n_))) << r << why();
    }
  }
  ASSERT_TRUE(completed) << "no run completed in " << kMaxRounds << " rounds" << why();
  EXPECT_GE(round, 3) << "too few kills to test anything" << why();
  expect_store_is_the_reference(out, why());
}

TEST_F(RunStore, KillNineAtRandomMomentsLosesNoCaseAndRecordsNoneTwice) {
  const char* seed_env = std::getenv("CTI_FAULT_SEED");
  const unsigned first_seed = seed_env ? static_cast<unsigned>(std::strtoul(seed_env, nullptr, 10)) : 1u;
  std::string schedule = fmt::format("reference: start-up {:.0f} ms, run {:.0f} ms\n", 1e3 * ref_.header_s, 1e3 * ref_.total_s);
  std::map<std::string, int> phases;
  for (int k = 0; k < (seed_env ? 1 : kCampaigns) && !HasFatalFailure(); ++k)
    kill_until_complete(first_seed + k, dir_ / fmt::format("out{}", k), schedule, phases);
  std::string tally;
  for (const auto& [p, k] : phases) tally += fmt::format("{}{} {}", tally.empty() ? "" : ", ", p, k);
  std::cout << schedule << "rounds by phase: " << tally << "\n";
}

// A run killed between writing a result's temporary file and renaming it leaves the temporary
// behind; the next run on the folder removes such files (and nothing else).
TEST_F(RunStore, TemporaryFilesOfAKilledRunAreRemovedByTheNextOne) {
  const fs::path out = dir_ / "out";
  const Outcome part = test::run_program(kCti, run_args(out, {"--jobs", "2", "--no-figures", "--max-cases", "5"}), 120);
  ASSERT_EQ(part.rc, 0) << part;
  fs::create_directories(out / "figures");
  const std::vector<fs::path> stale = {out / ".summary.md.tmp.999999", out / ".results.csv.tmp.4242",
                                       out / "figures" / ".cost.svg.tmp.77"};
  const std::vector<fs::path> kept = {out / "notes.txt", out / ".hidden", out / "figures" / ".x.tmp.draft",
                                      out / "figures" / "mine.svg.tmp.1"};
  for (const fs::path& p : stale) write_text(p, "partial");
  for (const fs::path& p : kept) write_text(p, "the user's");
  const Outcome resumed = test::run_program(kCti, run_args(out, {"--jobs", "2", "--no-figures", "--resume"}), 120);
  ASSERT_EQ(resumed.rc, 0) << resumed;
  for (const fs::path& p : stale) EXPECT_FALSE(fs::exists(p)) << p;
  for (const fs::path& p : kept) EXPECT_EQ(read_text(p), "the user's") << p;
  for (const fs::path& p : kept) fs::remove(p);
  expect_store_is_the_reference(out);
}

// ---------------------------------------------------------------------------------------
// The folder lock

ino_t inode(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

// A run refused because another writes the folder: exit 1, the folder named and the reason
// given on stderr, nothing on stdout, runs.jsonl not touched (the same file, and what it held
// still first in it).
void expect_refused(const Outcome& r, const fs::path& out, const std::string& runs_before, ino_t runs_inode,
                    const std::string& what) {
  EXPECT_EQ(r.rc, 1) << what << ": " << r;
  EXPECT_TRUE(contains(r.err, "another `cti run` is writing " + out.string())) << what << ": " << r;
  EXPECT_TRUE(r.out.empty()) << what << ": " << r;
  const std::string now = read_text(out / "runs.jsonl");
  EXPECT_EQ(now.compare(0, runs_before.size(), runs_before), 0) << what << ": runs.jsonl changed";
  EXPECT_EQ(inode(out / "runs.jsonl"), runs_inode) << what << ": runs.jsonl was replaced";
}

// Creates a file when it goes out of scope.
struct TouchOnExit {
  fs::path path;
  ~TouchOnExit() { write_text(path, ""); }
};

TEST_F(RunStore, ASecondRunCannotWriteTheFolderUntilTheFirstHasWrittenItsLastFile) {
  // The first run's last step, after summary.md, waits for the test.
  const fs::path script = figures_stand_in(true);
  const TouchOnExit release{dir_ / "release"};
  const fs::path out = dir_ / "out";
  Child first(kCti, run_args(out, {"--jobs", "1"}), {"CTI_PYTHON=/bin/sh", "CTI_FIGURES_SCRIPT=" + script.string()});
  ASSERT_TRUE(first.started());
  ASSERT_TRUE(first.wait_until([&] { return count_complete_lines(out / "runs.jsonl") >= 1; }, 120)) << first.wait(1);

  // While it runs its cases.
  size_t recorded_at_end = 0;
  for (const std::vector<std::string>& more :
       {std::vector<std::string>{"--resume"}, std::vector<std::string>{}, std::vector<std::string>{"--force"}}) {
    const std::string before = read_text(out / "runs.jsonl");
    const ino_t ino = inode(out / "runs.jsonl");
    std::vector<std::string> args = more;
    args.push_back("--no-figures");
    const Outcome r = test::run_program(kCti, run_args(out, args), 60);
    expect_refused(r, out, before, ino, "cti run" + (more.empty() ? std::string() : " " + more[0]) + " during the cases");
    recorded_at_end = count_complete_lines(out / "runs.jsonl");
  }
  if (recorded_at_end >= n_) std::cout << "note: the first run had recorded every case before the last refusal\n";

  // While it writes its figures, after its records, results.csv, manifest.json and summary.md.
  ASSERT_TRUE(first.wait_until([&] { return fs::exists(dir_ / "figures-started"); }, 120)) << first.wait(1);
  std::map<std::string, std::string> files;
  for (const char* f : {"runs.jsonl", "results.csv", "manifest.json", "summary.md"}) files[f] = read_text(out / f);
  for (const char* more : {"--resume", "--force"}) {
    const Outcome r = test::run_program(kCti, run_args(out, {more, "--no-figures"}), 60);
    expect_refused(r, out, files["runs.jsonl"], inode(out / "runs.jsonl"), std::string("cti run ") + more + " during the figures");
    for (const auto& [f, text] : files) EXPECT_EQ(read_text(out / f), text) << f << " changed (cti run " << more << ")";
  }
  write_text(dir_ / "release", "");
  const Outcome r = first.wait(60);
  ASSERT_EQ(r.rc, 0) << r;
  EXPECT_TRUE(contains(r.out, "stand-in figures done")) << r;
  expect_store_is_the_reference(out);
}

TEST_F(RunStore, AKilledRunLeavesNoLockBehind) {
  const fs::path out = dir_ / "out";
  Child first(kCti, run_args(out, {"--jobs", "1", "--no-figures"}));
  ASSERT_TRUE(first.started());
  ASSERT_TRUE(first.wait_until([&] { return count_complete_lines(out / "runs.jsonl") >= 2; }, 120)) << first.wait(1);
  const Outcome refused = test::run_program(kCti, run_args(out, {"--resume", "--no-figures"}), 60);
  ASSERT_EQ(refused.rc, 1) << "the lock is held while the first run lives: " << refused;
  const Outcome killed = first.kill();
  ASSERT_EQ(killed.rc, 128 + SIGKILL) << killed;
  const size_t kept = count_complete_lines(out / "runs.jsonl");
  ASSERT_LT(kept, n_) << "the first run finished before it was killed: make the experiment longer";

  const Outcome resumed = test::run_program(kCti, run_args(out, {"--resume", "--jobs", "2", "--no-figures"}), 120);
  ASSERT_EQ(resumed.rc, 0) << resumed;
  EXPECT_TRUE(contains(resumed.err, fmt::format("resuming: {} of {} cases recorded already", kept, n_))) << resumed;
  expect_store_is_the_reference(out);
}

}  // namespace
}  // namespace cti
