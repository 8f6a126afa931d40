// SPDX-License-Identifier: MIT
#pragma once
// A solve in a child process: for running several solves at once when the solver's linear
// algebra is not thread-safe, and for keeping one crashing solve from taking the others down.
//
//   auto results = collo::run_restarts(4, seed, 2, [&](int, std::uint64_t s) {
//     return collo::solve_isolated(make_problem(s), collo::IpoptOptions{});
//   });
//
// Ipopt's MUMPS (as Debian builds it) keeps global state: two Ipopt solves on two threads of
// one process abort inside MUMPS ("PB allocation in DMUMPS_LOAD_INIT", measured here). Each
// solve_isolated call forks; the child solves and sends back the solver's answer through a
// pipe; the parent rebuilds the Solution. A child that dies (a signal, an abort) gives a
// Solution with SolveStatus::error and a message that says how it died.
//
// WARNINGS
// 1. POSIX only (fork, pipe, waitpid); elsewhere this is an ordinary solve in this process.
// 2. The child is a copy of this process at the fork: it must not rely on other threads (only
//    the forking thread exists in it). collo's solve does not.

#include <cstring>
#include <string>
#include <vector>

#include "collo/solution.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <sys/wait.h>
#include <unistd.h>
#define COLLO_HAS_FORK 1
#endif

namespace collo {
namespace detail {

class PipeWriter {
 public:
  explicit PipeWriter(int fd) : fd_(fd) {}
  template <class T>
  void put(const T& v) {
    raw(&v, sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<long>(s.size()));
    raw(s.data(), s.size());
  }
  void put(const Eigen::VectorXd& v) {
    put(static_cast<long>(v.size()));
    raw(v.data(), sizeof(double) * v.size());
  }
  void raw(const void* data, std::size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w <= 0) return;  // the parent is gone; nothing to report to
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }

 private:
  int fd_;
};

class PipeReader {
 public:
  explicit PipeReader(int fd) : fd_(fd) {}
  template <class T>
  bool get(T& v) {
    return raw(&v, sizeof v);
  }
  bool get(std::string& s) {
    long n = 0;
    if (!get(n) || n < 0 || n > (1L << 30)) return false;
    s.resize(static_cast<std::size_t>(n));
    return raw(s.data(), s.size());
  }
  bool get(Eigen::VectorXd& v) {
    long n = 0;
    if (!get(n) || n < 0 || n > (1L << 30)) return false;
    v.resize(n);
    return raw(v.data(), sizeof(double) * static_cast<std::size_t>(n));
  }
  bool raw(void* data, std::size_t n) {
    char* p = static_cast<char*>(data);
    while (n > 0) {
      const ssize_t r = ::read(fd_, p, n);
      if (r <= 0) return false;
      p += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }

 private:
  int fd_;
};

}  // namespace detail

/// collo::solve(problem, options) in a child process (see the file comment).
template <class Problem, class Options>
Solution solve_isolated(const Problem& problem, const Options& options) {
#ifndef COLLO_HAS_FORK
  return solve(problem, options);
#else
  nlp::SparseNlp nlp = problem.transcribe();  // bad input is reported here, in the parent
  int fds[2];
  COLLO_CHECK(::pipe(fds) == 0,
              "cannot create a pipe for an isolated solve: " << std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    COLLO_CHECK(false, "cannot fork for an isolated solve: " << std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    detail::PipeWriter out(fds[1]);
    Solution s;
    try {
      s = solve(problem, options);
    } catch (const std::exception& e) {
      s.status = SolveStatus::error;
      s.solver_status = "Exception";
      s.message = e.what();
    } catch (...) {
      s.status = SolveStatus::error;
      s.solver_status = "Exception";
      s.message = "unknown exception";
    }
    out.put(static_cast<int>(s.status));
    out.put(s.solver);
    out.put(s.solver_status);
    out.put(s.message);
    out.put(s.iterations);
    out.put(s.objective);
    out.put(s.solve_seconds);
    out.put(s.evaluations);
    out.put(s.primal);
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  detail::PipeReader in(fds[0]);
  NlpResult r;
  nlp::EvaluationStats stats;
  int status = 0;
  const bool complete = in.get(status) && in.get(r.solver) && in.get(r.solver_status) &&
                        in.get(r.message) && in.get(r.iterations) && in.get(r.objective) &&
                        in.get(r.solve_seconds) && in.get(stats) && in.get(r.primal);
  ::close(fds[0]);
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  if (!complete) {
    Solution s;
    s.status = SolveStatus::error;
    s.solver_status = "Solver_Process_Died";
    s.message = WIFSIGNALED(wait_status)
                    ? "the solver process died of signal " + std::to_string(WTERMSIG(wait_status))
                    : "the solver process exited with code " +
                          std::to_string(WEXITSTATUS(wait_status)) + " before reporting";
    return s;
  }
  r.status = static_cast<SolveStatus>(status);
  Solution s = problem.make_solution(nlp, r);
  s.evaluations = stats;
  s.eval_seconds = stats.total_seconds();
  return s;
#endif
}

}  // namespace collo
