// SPDX-License-Identifier: MIT
#pragma once
// `baleka sweep` on MPI (docs/sweep.md, "MPI"): one task at a time per rank, assigned
// dynamically. Rank 0 holds the grid and the results file; it runs tasks too, and between polls
// of its own task it answers the workers: a worker sends a request (with the row of the task it
// has just finished, if any) and gets the next task's spec, or the stop. So a slow task holds up
// only its own rank. Every task runs as its own program (SpawnedTask: fork + exec of
// `baleka sweep-task`), because Open MPI's threads rule out run_isolated's fork.
//
// Compiled only when CMake found MPI (BALEKA_HAS_MPI); the library stays header-only and
// MPI-free.

#define OMPI_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdlib>
#include <deque>
#include <functional>
#include <iostream>
#include <memory>

#include "../../common/example_cli.hpp"
#include "baleka_sweep.hpp"

namespace baleka::sweep {

namespace mpi_detail {
constexpr int kTagRequest = 1;  ///< worker -> 0: "" (first request) or a finished row's JSON
constexpr int kTagTask = 2;     ///< 0 -> worker: a task's index and spec as JSON
constexpr int kTagStop = 3;     ///< 0 -> worker: no more tasks

inline void send_text(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}
inline std::string receive_text(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return s;
}
}  // namespace mpi_detail

/// Rank 0: runs `pending` over every rank (itself included), `done(row)` as each row arrives.
inline void coordinate(int ranks, const std::string& exe, const std::vector<int>& pending,
                       const std::vector<StudyTask>& tasks, const SweepGrid& grid, double timeout,
                       const std::function<void(const SweepRow&)>& done) {
  using namespace mpi_detail;
  std::deque<int> queue(pending.begin(), pending.end());
  std::unique_ptr<SpawnedTask> mine;
  int stopped = 0;
  while (stopped < ranks - 1 || mine || !queue.empty()) {
    if (!mine && !queue.empty()) {
      const int index = queue.front();
      queue.pop_front();
      mine = std::make_unique<SpawnedTask>(exe, task_spec(index, tasks[index], grid), timeout,
                                           "rank 0");
    }
    if (mine && mine->step(ranks > 1 ? 20 : 1000)) {
      done(mine->row());
      mine.reset();
    }
    int flag = 1;
    while (flag) {
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      const std::string text = receive_text(st);
      if (!text.empty()) done(row_of(json::parse(text)));
      if (queue.empty()) {
        send_text("", st.MPI_SOURCE, kTagStop);
        ++stopped;
      } else {
        const int index = queue.front();
        queue.pop_front();
        send_text(task_spec(index, tasks[index], grid).dump(), st.MPI_SOURCE, kTagTask);
      }
    }
    if (!mine && queue.empty() && stopped < ranks - 1)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // only the workers' rows left
  }
}

/// Ranks 1..: ask, run, answer, until stopped.
inline void work(int rank, const std::string& exe, double timeout) {
  using namespace mpi_detail;
  std::string reply;  // the row of the task just finished ("" the first time)
  const std::string worker = "rank " + std::to_string(rank);
  for (;;) {
    send_text(reply, 0, kTagRequest);
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    const std::string text = receive_text(st);
    if (st.MPI_TAG == kTagStop) return;
    SpawnedTask task(exe, json::parse(text), timeout, worker);
    while (!task.step(1000)) {
    }
    reply = row_json(task.row()).dump();
  }
}

/// `baleka sweep` under a launcher, from MPI_Init to MPI_Finalize: rank 0 opens the results log
/// (`open_log`; a collo::Error there is bad input on every rank) and runs `coordinate` on it with
/// the rank count (its exit code is the sweep's), the other ranks work until stopped. An
/// exception on any rank aborts them all.
inline int run_on_mpi(const std::function<std::unique_ptr<ResultsLog>()>& open_log,
                      const std::function<int(ResultsLog& log, int ranks)>& coordinate,
                      const std::string& exe, double timeout) {
  using examples::kExitBadInput;
  using examples::kExitSolved;
  using examples::kExitSolverFailed;
  MPI_Init(nullptr, nullptr);
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {  // examples/baleka/CMakeLists.txt: libmpi must come before MUMPS
    std::cerr << "error: MPI_Init did not initialise Open MPI (another library's MPI_Init, "
                 "e.g. sequential MUMPS's dummy, was bound first; expected libmpi linked "
                 "before Ipopt)\n";
    return kExitSolverFailed;
  }
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = kExitSolved;
  std::unique_ptr<ResultsLog> log;
  if (rank == 0) {
    try {
      log = open_log();
    } catch (const collo::Error& e) {
      std::cerr << "error: " << e.what() << '\n';
      code = kExitBadInput;
    }
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (code == kExitSolved) {
    try {
      if (rank == 0)
        code = coordinate(*log, ranks);
      else
        work(rank, exe, timeout);
    } catch (const std::exception& e) {
      std::cerr << "error: rank " << rank << ": " << e.what() << '\n';
      MPI_Abort(MPI_COMM_WORLD, kExitSolverFailed);
    }
  }
  MPI_Finalize();
  return code;
}

}  // namespace baleka::sweep
