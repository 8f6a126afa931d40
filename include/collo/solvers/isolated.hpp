// SPDX-License-Identifier: MIT
#pragma once
// One solve in a child process: for keeping a solve that crashes or hangs from taking this
// process down, and (through collo::run_isolated, isolation/process_pool.hpp) for several solves
// at once when the solver's linear algebra is not thread-safe.
//
//   collo::Solution s = collo::solve_isolated(problem, collo::IpoptOptions{},
//                                             {.wall_seconds = 60});
//   // several at once, forked from this one thread:
//   auto results = collo::run_isolated(4, seed, {.parallel = 2}, [&](int, std::uint64_t s) {
//     return collo::solve(make_problem(s), collo::IpoptOptions{});
//   });
//
// Ipopt's MUMPS (as Debian builds it) keeps global state: two Ipopt solves on two threads of
// one process abort inside MUMPS ("PB allocation in DMUMPS_LOAD_INIT", measured here). The
// problem is transcribed here (bad input is reported in this process); the child solves and
// sends back the solver's answer; this process decodes the Solution (so values(handle) works).
// A child that dies (a signal, an abort), exits early or runs past the wall-clock limit gives a
// Solution that says so: SolveStatus::error (time_limit for the limit), solver_status
// "Solver_Process_Died" ("Wall_Clock_Limit_Exceeded", "Exception") and the cause in `message`.
//
// WARNINGS
// 1. Forks: the process must have a single thread, or solve_isolated throws collo::Error
//    (isolation/single_thread.hpp). Do not call it from run_restarts' threads; use run_isolated.
// 2. POSIX only (fork, pipe, waitpid); elsewhere this is an ordinary solve in this process.

#include <source_location>
#include <string>

#include "collo/isolation/process_pool.hpp"
#include "collo/isolation/wire.hpp"
#include "collo/solution.hpp"
#include "collo/solvers/solve.hpp"
#include "collo/transcription/transcription.hpp"

namespace collo {
namespace detail {

/// What the child of solve_isolated sends: the solver's answer and the child's evaluation counts.
struct IsolatedNlp {
  NlpResult result;
  nlp::EvaluationStats stats;
};

}  // namespace detail

template <>
struct wire::Codec<detail::IsolatedNlp> {
  static void write(Writer& w, const detail::IsolatedNlp& a) {
    w.put(a.result);
    w.put(a.stats);
  }
  static void read(Reader& r, detail::IsolatedNlp& a) {
    r.get(a.result);
    r.get(a.stats);
  }
};

/// collo::solve(problem, options) in a child process (see the file comment); `isolation`'s
/// wall_seconds bounds the child (its `parallel` is not used).
template <class Problem, class Options>
Solution solve_isolated(const Problem& problem, const Options& options,
                        const IsolationOptions& isolation = {},
                        std::source_location where = std::source_location::current()) {
#ifndef COLLO_HAS_FORK
  (void)isolation;
  (void)where;
  return solve(problem, options);
#else
  Transcription<Problem> transcription(problem);
  auto answers = run_isolated(
      1, 0, {.parallel = 1, .wall_seconds = isolation.wall_seconds},
      [&](int, std::uint64_t) {
        detail::IsolatedNlp a;
        a.result = solve_nlp(transcription.nlp(), options);
        a.stats = transcription.nlp().stats();
        return a;
      },
      where);
  const IsolatedResult<detail::IsolatedNlp>& answer = answers.front();
  if (!answer.ok()) {
    Solution s;
    s.status =
        answer.status == IsolatedStatus::timed_out ? SolveStatus::time_limit : SolveStatus::error;
    s.solver_status = answer.status == IsolatedStatus::timed_out   ? "Wall_Clock_Limit_Exceeded"
                      : answer.status == IsolatedStatus::exception ? "Exception"
                                                                   : "Solver_Process_Died";
    s.message = answer.error;
    s.solve_seconds = answer.wall_seconds;
    return s;
  }
  Solution s = transcription.decode(answer.value->result);
  s.evaluations = answer.value->stats;
  s.eval_seconds = answer.value->stats.total_seconds();
  return s;
#endif
}

}  // namespace collo
