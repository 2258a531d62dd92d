// Any scenario file of up to 20 MB is accepted or refused by `cti validate` within 200 MB of
// memory and a bounded CPU time: a large valid file, and inputs built to make a reader slow or
// large (deep nesting, millions of tiny values, one huge mapping, a huge string, an alias
// bomb). The goal is 1 s; on this shared 2-core host the slowest cases take 0.7-1.2 s from run
// to run, so the test holds 2 s (a quadratic walk or an expanded alias takes minutes) and the
// 1 s figure is measured by cti_bench (BM_ReadScenario/threats:280000). Run serially (ctest
// RUN_SERIAL) so that the CPU time is the reader's own; the bounds are not checked in
// sanitizer builds, which are several times slower and larger by design.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include "file_text.hpp"

extern char** environ;

namespace cti {
namespace {

namespace fs = std::filesystem;

const std::string kCti = CTI_BINARY_DIR "/experiments/cti";
constexpr size_t kFileBytes = 20'000'000;
constexpr double kMaxCpuSeconds = 2.0;
constexpr long kMaxResidentKb = 200 * 1024;

struct Measured {
  int rc = -1;
  double cpu_s = 0;  // user + system
  long max_rss_kb = 0;
  std::string err;
};

// Runs `cti validate file` and measures the child alone (wait4's resource usage). Linux
// carries the spawning process's peak memory into the child's ru_maxrss, so the test, which
// holds the 20 MB texts, starts itself afresh as a small launcher that starts cti (see main).
Measured spawn_validate(const fs::path& file) {
  const fs::path err_file = file.string() + ".stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string a0 = kCti, a1 = "validate", a2 = file.string();
  char* argv[] = {a0.data(), a1.data(), a2.data(), nullptr};
  pid_t pid = 0;
  Measured m;
  if (posix_spawn(&pid, kCti.c_str(), &fa, nullptr, argv, environ) != 0) {
    ADD_FAILURE() << "cannot start " << kCti;
    return m;
  }
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  m.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  m.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  m.max_rss_kb = ru.ru_maxrss;
  m.err = test::read_text(err_file);
  return m;
}

std::string self_path;

Measured validate(const fs::path& file) {
  const fs::path report = file.string() + ".measured";
  std::string a0 = self_path, a1 = "--measure", a2 = file.string(), a3 = report.string();
  char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), nullptr};
  pid_t pid = 0;
  Measured m;
  if (posix_spawn(&pid, self_path.c_str(), nullptr, nullptr, argv, environ) != 0) {
    ADD_FAILURE() << "cannot start " << self_path;
    return m;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  std::istringstream in(test::read_text(report));
  in >> m.rc >> m.cpu_s >> m.max_rss_kb;
  m.err = test::read_text(file.string() + ".stderr");
  return m;
}

const char* kHeader =
    "name: bounds\n"
    "field: {x_min: 0, y_min: 0, x_max: 100000, y_max: 100000}\n"
    "weights: {w_L: 0.5, w_T: 2.0, length_scale: 1000}\n"
    "planner: {k: 4, m: 2}\n"
    "vehicles:\n"
    "  - {id: A, start: [1, 1], v_min: 1, v_max: 2, psi_dot_max: 0.2, target: [99990, 99990]}\n";

// Text of `header` followed by `piece(i)` for i = 0, 1, ... up to kFileBytes, then `tail`.
template <class Piece>
std::string file_of(std::string text, Piece piece, const std::string& tail = "") {
  for (size_t i = 0;; ++i) {
    const std::string p = piece(i);
    if (text.size() + p.size() + tail.size() > kFileBytes) break;
    text += p;
  }
  return text + tail;
}

struct BoundsCase {
  std::string name;
  int rc;                 // the expected exit code
  std::string message;    // part of the error message (for rc 2)
  std::string (*text)();
};

void PrintTo(const BoundsCase& c, std::ostream* os) { *os << c.name; }

std::string many_threats() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return file_of(std::string(kHeader) + "threats:\n", [&](size_t i) {
    return "  - {id: T" + std::to_string(i) + ", position: [" + std::to_string(1000 + (i % 500) * 196.0 + u(rng)) +
           ", " + std::to_string(1000 + (i / 500) * 160.0 + u(rng)) + "], lethal_radius: 0.5}\n";
  });
}
std::string deep_nesting() { return std::string(kHeader) + "threats: " + std::string(kFileBytes - 400, '['); }
std::string tiny_values() {
  return file_of(std::string(kHeader) + "threats: [", [](size_t) { return std::string("1,"); }, "1]\n");
}
std::string huge_mapping() {
  return file_of(std::string(kHeader) + "planner_x: {", [](size_t i) { return "k" + std::to_string(i) + ": 1, "; },
                 "z: 1}\n");
}
std::string huge_string() {
  return std::string(kHeader) + "description: \"" + std::string(kFileBytes - 400, 'a') + "\"\n";
}
std::string many_empty_threats() {
  return file_of(std::string(kHeader) + "threats: [", [](size_t) { return std::string("{},"); }, "{}]\n");
}
std::string alias_bomb() { return test::read_text(CTI_SOURCE_DIR "/tests/data/alias_bomb.yaml"); }

class ReaderBounds : public testing::TestWithParam<BoundsCase> {};

TEST_P(ReaderBounds, AcceptsOrRefusesWithinBoundedTimeAnd200MB) {
  const BoundsCase& c = GetParam();
  const fs::path dir = fs::path(CTI_BINARY_DIR) / "test_reader_bounds_tmp";
  fs::create_directories(dir);
  const fs::path file = dir / (c.name + ".yaml");
  const std::string text = c.text();
  ASSERT_LE(text.size(), kFileBytes);
  test::write_text(file, text);
  const Measured m = validate(file);
  fs::remove(file);
  EXPECT_EQ(m.rc, c.rc) << m.err;
  if (c.rc == 2) EXPECT_NE(m.err.find(c.message), std::string::npos) << m.err;
#ifndef CTI_SANITIZED
  EXPECT_LE(m.cpu_s, kMaxCpuSeconds) << c.name << ": " << text.size() << " bytes";
  EXPECT_LE(m.max_rss_kb, kMaxResidentKb) << c.name << ": " << text.size() << " bytes";
#endif
  RecordProperty("cpu_s", std::to_string(m.cpu_s));
  RecordProperty("max_rss_kb", std::to_string(m.max_rss_kb));
  std::printf("%s: %zu bytes, exit %d, %.3f s CPU, %ld kB\n", c.name.c_str(), text.size(), m.rc, m.cpu_s,
              m.max_rss_kb);
}

INSTANTIATE_TEST_SUITE_P(
    TwentyMegabytes, ReaderBounds,
    testing::Values(BoundsCase{"many_threats", 0, "", many_threats},
                    BoundsCase{"deep_nesting", 2, "nested deeper than", deep_nesting},
                    BoundsCase{"tiny_values", 2, "more than 4000000 values", tiny_values},
                    BoundsCase{"huge_mapping", 2, "planner_x: unknown key", huge_mapping},
                    BoundsCase{"huge_string", 0, "", huge_string},
                    BoundsCase{"many_empty_threats", 2, "more than 4000000 values", many_empty_threats},
                    BoundsCase{"alias_bomb", 2, "aliases (*name) are not allowed", alias_bomb}),
    [](const testing::TestParamInfo<BoundsCase>& info) { return info.param.name; });

}  // namespace
}  // namespace cti

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--measure") {
    const cti::Measured m = cti::spawn_validate(argv[2]);
    cti::test::write_text(argv[3], std::to_string(m.rc) + " " + std::to_string(m.cpu_s) + " " +
                                       std::to_string(m.max_rss_kb) + "\n");
    return 0;
  }
  cti::self_path = argv[0];
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
