// SPDX-License-Identifier: MIT
#pragma once
// A program run as a child process with a result pipe: fork + exec from any thread (between the
// two the child calls only async-signal-safe functions), for callers that run_isolated's fork
// of the calling process rules out (an MPI rank, whose library runs threads beside main). Its
// end is classified with run_isolated's words (IsolatedStatus: a signal, an exit code, the
// wall-clock limit), from the same reaping.
//
//   collo::SpawnedProcess p({exe, "task", "--result-fd", "3"}, /*wall_seconds=*/60);
//   while (!p.step(1000)) {}
//   if (p.result().status == collo::IsolatedStatus::ok) parse(p.result().bytes);
//
// The child's stdout goes to /dev/null (a solver's banner stays off the caller's); on Linux it
// dies with its parent. POSIX only.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "collo/isolation/process_pool.hpp"

#if defined(__unix__)
#include <sys/resource.h>
#endif

#if defined(__unix__)

namespace collo {

/// How a spawned program ended.
struct SpawnedResult {
  /// ok: it exited with code 0 (`bytes` is all it wrote on the result descriptor); signaled,
  /// exited, timed_out or not_started otherwise.
  IsolatedStatus status = IsolatedStatus::ok;
  int signal = 0;     ///< signaled: the signal; timed_out: SIGKILL
  int exit_code = 0;  ///< exited: its code
  std::string bytes;  ///< what it wrote on the result descriptor
  std::string error;  ///< not_started: why (strerror)
  double wall_seconds = 0;
};

class SpawnedProcess {
 public:
  /// Starts `args` (args[0] the program's path) with the write end of a pipe as descriptor
  /// `result_fd`; `wall_seconds` (infinite: none) from now, then it is killed.
  SpawnedProcess(std::vector<std::string> args, double wall_seconds, int result_fd = 3)
      : args_(std::move(args)), limit_(wall_seconds) {
    std::vector<char*> argv;
    for (std::string& a : args_) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    start_ = std::chrono::steady_clock::now();
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      fail_start();
      return;
    }
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      fail_start();
      return;
    }
    if (pid == 0) {
#if defined(__linux__)
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // dies with the caller
      if (::getppid() != parent) ::_exit(127);
#else
      (void)parent;
#endif
      ::dup2(fds[1], result_fd);  // dup2 clears FD_CLOEXEC on it
      const int devnull = ::open("/dev/null", O_WRONLY);
      if (devnull >= 0) ::dup2(devnull, 1);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    pid_ = pid;
    fd_ = fds[0];
  }
  ~SpawnedProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      detail::reap(pid_, &status, true);
    }
    if (fd_ >= 0) ::close(fd_);
  }
  SpawnedProcess(const SpawnedProcess&) = delete;
  SpawnedProcess& operator=(const SpawnedProcess&) = delete;

  /// Waits up to `wait_ms` for the child; true once it has ended (result()).
  bool step(int wait_ms) {
    if (finished_) return true;
    const double elapsed = seconds();
    if (elapsed >= limit_) return finish(true);
    int wait = wait_ms;
    if (std::isfinite(limit_))
      wait = std::min<double>(wait, std::ceil((limit_ - elapsed) * 1000.0) + 1);
    pollfd p{fd_, POLLIN, 0};
    const int n = ::poll(&p, 1, std::max(0, wait));
    if (n > 0) {
      char buf[65536];
      const ssize_t got = ::read(fd_, buf, sizeof buf);
      if (got > 0) {
        result_.bytes.append(buf, static_cast<std::size_t>(got));
        return false;
      }
      if (got == 0) return finish(false);
      if (errno != EINTR && errno != EAGAIN) return finish(false);
    }
    if (seconds() >= limit_) return finish(true);
    return false;
  }
  /// True once the child has ended, or could not be started.
  bool ended() const { return finished_; }
  const SpawnedResult& result() const { return result_; }

 private:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void fail_start() {
    finished_ = true;
    result_.status = IsolatedStatus::not_started;
    result_.error = std::strerror(errno);
  }
  bool finish(bool timed_out) {
    finished_ = true;
    if (timed_out) ::kill(pid_, SIGKILL);
    int status = 0;
    detail::reap(pid_, &status, true);
    pid_ = -1;
    ::close(fd_);
    fd_ = -1;
    result_.wall_seconds = seconds();
    if (timed_out) {
      result_.status = IsolatedStatus::timed_out;
      result_.signal = SIGKILL;
    } else if (WIFSIGNALED(status)) {
      result_.status = IsolatedStatus::signaled;
      result_.signal = WTERMSIG(status);
    } else if (WEXITSTATUS(status) != 0) {
      result_.status = IsolatedStatus::exited;
      result_.exit_code = WEXITSTATUS(status);
    } else {
      result_.status = IsolatedStatus::ok;
    }
    return true;
  }

  std::vector<std::string> args_;
  double limit_;
  std::chrono::steady_clock::time_point start_;
  pid_t pid_ = -1;
  int fd_ = -1;
  SpawnedResult result_;
  bool finished_ = false;
};

}  // namespace collo

#endif  // __unix__

namespace collo {

/// This program's own path (to spawn itself): /proc/self/exe, else `argv0`.
inline std::string own_executable(const char* argv0) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

/// The CPU time of this process so far (user + system) [s]: a forked child's starts at 0.
inline double process_cpu_seconds() {
#if defined(__unix__)
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
#else
  return std::numeric_limits<double>::quiet_NaN();
#endif
}

}  // namespace collo
