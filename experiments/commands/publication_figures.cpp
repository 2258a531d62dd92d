#include "experiments/commands/publication_figures.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

extern char** environ;

namespace cti {

namespace {

namespace fs = std::filesystem;

// The exit code cti.figures gives when Python lacks a package it needs (matplotlib, ...).
constexpr int kScriptMissingPackage = 3;

bool executable(const std::string& path) { return !path.empty() && ::access(path.c_str(), X_OK) == 0; }

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::string find_python(std::string* why) {
  if (const std::string p = env("CTI_PYTHON"); !p.empty()) {
    if (executable(p)) return p;
    *why = fmt::format("CTI_PYTHON={} is not an executable file", p);
    return "";
  }
  if (executable("/usr/bin/python3")) return "/usr/bin/python3";
  std::stringstream path(env("PATH"));
  for (std::string dir; std::getline(path, dir, ':');)
    if (!dir.empty() && executable(dir + "/python3")) return dir + "/python3";
  *why = "no python3 found (set CTI_PYTHON to an interpreter with matplotlib)";
  return "";
}

// What runs the figures: a script given by $CTI_FIGURES_SCRIPT (`PYTHON SCRIPT DIR`), or the
// package cti.figures (`PYTHON -m cti.figures DIR`) from the folder that holds it.
struct FiguresRunner {
  std::string script;          // when given
  std::string package_parent;  // else: put first on PYTHONPATH
};

// The folder holding cti/figures for this program: share/cti/python of the installation it
// belongs to, the site-packages of the wheel it came in (cti/bin/cti), or the source tree it
// was built from.
bool find_runner(FiguresRunner& r, std::string* why) {
  if (const std::string s = env("CTI_FIGURES_SCRIPT"); !s.empty()) {
    if (fs::is_regular_file(s)) return r.script = s, true;
    *why = fmt::format("CTI_FIGURES_SCRIPT={} is not a file", s);
    return false;
  }
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / CTI_INSTALL_DATADIR / "cti" / "python");
    candidates.push_back(exe.parent_path() / ".." / "..");
  }
  candidates.push_back(fs::path(CTI_SOURCE_DIR) / "experiments" / "python");
  for (const fs::path& p : candidates)
    if (fs::is_regular_file(p / "cti" / "figures" / "__init__.py", ec))
      return r.package_parent = fs::weakly_canonical(p, ec).string(), true;
  *why = "the figures package cti.figures is not found (installed in share/cti/python, in the wheel, or in the "
         "source tree; set CTI_FIGURES_SCRIPT to a script that draws them)";
  return false;
}

// The last non-empty line of a text.
std::string last_line(const std::string& text) {
  size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return "";
  const size_t start = text.find_last_of('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

}  // namespace

FiguresOutcome make_publication_figures(const std::string& results_dir) {
  FiguresOutcome out;
  std::string why;
  const std::string python = find_python(&why);
  FiguresRunner runner;
  if (python.empty() || !find_runner(runner, &why)) {
    out.status = FiguresOutcome::Status::Unavailable;
    out.message = why;
    return out;
  }
  std::vector<std::string> args{python};
  if (!runner.script.empty()) {
    args.push_back(runner.script);
    out.command = fmt::format("{} {} {}", python, runner.script, results_dir);
  } else {
    args.insert(args.end(), {"-m", "cti.figures"});
    out.command = fmt::format("PYTHONPATH={} {} -m cti.figures {}", runner.package_parent, python, results_dir);
  }
  args.push_back(results_dir);

  std::vector<std::string> env_strings;
  bool has_backend = false;
  std::string pythonpath;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    if (entry.rfind("PYTHONPATH=", 0) == 0) {
      pythonpath = entry.substr(11);
      continue;
    }
    env_strings.push_back(entry);
    has_backend |= entry.rfind("MPLBACKEND=", 0) == 0;
  }
  if (!has_backend) env_strings.emplace_back("MPLBACKEND=Agg");
  if (!runner.package_parent.empty()) {
    // The package found comes first; no __pycache__ is written beside it (a source tree).
    env_strings.push_back("PYTHONPATH=" + runner.package_parent + (pythonpath.empty() ? "" : ":" + pythonpath));
    env_strings.emplace_back("PYTHONDONTWRITEBYTECODE=1");
  } else if (!pythonpath.empty()) {
    env_strings.push_back("PYTHONPATH=" + pythonpath);
  }
  std::vector<char*> envp;
  for (std::string& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) {
    out.status = FiguresOutcome::Status::Failed;
    out.message = fmt::format("cannot make a pipe: {}", std::strerror(errno));
    return out;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    out.status = FiguresOutcome::Status::Unavailable;
    out.message = fmt::format("cannot run {}: {}", python, std::strerror(rc));
    return out;
  }
  std::string text;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fd[0], buf, sizeof buf);
    if (n > 0) {
      text.append(buf, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  out.message = last_line(text);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    out.status = FiguresOutcome::Status::Made;
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == kScriptMissingPackage) {
    out.status = FiguresOutcome::Status::Unavailable;
  } else {
    out.status = FiguresOutcome::Status::Failed;
    if (out.message.empty())
      out.message = WIFSIGNALED(status) ? fmt::format("killed by signal {}", WTERMSIG(status))
                                        : fmt::format("exit code {}", WEXITSTATUS(status));
  }
  return out;
}

}  // namespace cti
