#pragma once
// A program run as a child process for the tests that run the `cti` binary as a user does:
// no shell, stdin closed, stdout and stderr captured separately, the exit code (128 + signal
// when killed). A child can be waited for with a timeout (a hang fails the test instead of
// stalling it), watched while it runs (a condition polled between reads of its output), or
// killed at a chosen moment.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

extern char** environ;

namespace cti::test {

struct Outcome {
  int rc = -1;  // the exit status; 128 + signal when killed (a timeout is SIGKILL: 137)
  std::string out, err;
  bool timed_out = false;
};

inline std::ostream& operator<<(std::ostream& os, const Outcome& r) {
  return os << "exit " << r.rc << (r.timed_out ? " (timed out)" : "") << "\n--- stdout:\n"
            << r.out << "--- stderr:\n" << r.err;
}

class Child {
 public:
  using Clock = std::chrono::steady_clock;

  // Starts `program` with `args`. The environment is this process's with `env` ("NAME=value")
  // added, replacing a variable of the same name.
  Child(const std::string& program, const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
    int out_pipe[2], err_pipe[2];
    if (::pipe2(out_pipe, O_CLOEXEC) != 0) {
      ADD_FAILURE() << "pipe: " << std::strerror(errno);
      return;
    }
    if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
      ADD_FAILURE() << "pipe: " << std::strerror(errno);
      ::close(out_pipe[0]), ::close(out_pipe[1]);
      return;
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, out_pipe[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&fa, err_pipe[1], STDERR_FILENO);
    std::vector<std::string> argv_s{program};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e) {
      const std::string var(*e);
      const std::string name = var.substr(0, var.find('='));
      if (std::none_of(env.begin(), env.end(), [&](const std::string& x) { return x.substr(0, x.find('=')) == name; }))
        env_s.push_back(var);
    }
    env_s.insert(env_s.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (std::string& s : env_s) envp.push_back(s.data());
    envp.push_back(nullptr);
    const int spawn_rc = ::posix_spawn(&pid_, program.c_str(), &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
    if (spawn_rc != 0) {
      pid_ = -1;
      ::close(out_pipe[0]);
      ::close(err_pipe[0]);
      ADD_FAILURE() << "cannot start " << program << ": " << std::strerror(spawn_rc);
      return;
    }
    fds_[0] = out_pipe[0];
    fds_[1] = err_pipe[0];
  }

  // A child still running is killed and reaped.
  ~Child() {
    if (pid_ > 0 && !reaped_) kill();
    close_pipes();
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  // It has closed its output: it has ended (or is ending).
  bool closed() const { return fds_[0] < 0 && fds_[1] < 0; }
  const std::string& out() const { return r_.out; }
  const std::string& err() const { return r_.err; }

  // Reads what the child writes until it has closed both pipes (it exited: true) or until
  // `deadline` (false).
  bool pump(Clock::time_point deadline) {
    pollfd p[2] = {{fds_[0], POLLIN, 0}, {fds_[1], POLLIN, 0}};
    std::string* sinks[2] = {&r_.out, &r_.err};
    while (fds_[0] >= 0 || fds_[1] >= 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left < 0) return false;
      for (int i = 0; i < 2; ++i) p[i].fd = fds_[i];  // poll skips negative descriptors
      const int n = ::poll(p, 2, static_cast<int>(left));
      if (n < 0 && errno != EINTR) {
        ADD_FAILURE() << "poll: " << std::strerror(errno);
        return false;
      }
      if (n <= 0) continue;
      for (int i = 0; i < 2; ++i) {
        if (p[i].fd < 0 || p[i].revents == 0) continue;
        char buf[4096];
        const ssize_t got = ::read(p[i].fd, buf, sizeof buf);
        if (got > 0) {
          sinks[i]->append(buf, static_cast<size_t>(got));
        } else if (got == 0 || errno != EINTR) {
          ::close(fds_[i]);
          fds_[i] = -1;
        }
      }
    }
    return true;
  }

  // Polls `condition` every `step_s` (reading the child's output in between) until it holds
  // (true), the child exits or `timeout_s` passes (false).
  bool wait_until(const std::function<bool()>& condition, double timeout_s, double step_s = 0.002) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    for (;;) {
      if (condition()) return true;
      const auto now = Clock::now();
      if (now >= deadline) return false;
      const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(step_s));
      if (pump(std::min(deadline, now + step))) return condition();
    }
  }

  // Waits for the child to exit; one still running after `timeout_s` is killed (timed_out).
  Outcome wait(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    if (!pump(deadline)) {
      r_.timed_out = true;
      return kill();
    }
    return reap();
  }

  // SIGKILL now (if it still runs), then what it wrote until then and its status.
  Outcome kill() {
    if (pid_ > 0 && !reaped_) ::kill(pid_, SIGKILL);
    pump(Clock::now() + std::chrono::seconds(10));  // the pipes close as it dies
    return reap();
  }

 private:
  Outcome reap() {
    close_pipes();
    if (pid_ > 0 && !reaped_) {
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      reaped_ = true;
      r_.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return r_;
  }
  void close_pipes() {
    for (int& fd : fds_)
      if (fd >= 0) ::close(fd), fd = -1;
  }

  pid_t pid_ = -1;
  bool reaped_ = false;
  int fds_[2] = {-1, -1};
  Outcome r_;
};

// Runs `program` to its end (killed after `timeout_s`, which fails the test).
inline Outcome run_program(const std::string& program, const std::vector<std::string>& args, double timeout_s = 30.0,
                           const std::vector<std::string>& env = {}) {
  Child c(program, args, env);
  if (!c.started()) return Outcome{};
  const Outcome r = c.wait(timeout_s);
  EXPECT_FALSE(r.timed_out) << program << " did not finish within " << timeout_s << " s";
  return r;
}

}  // namespace cti::test
