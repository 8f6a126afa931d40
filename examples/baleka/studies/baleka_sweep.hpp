// SPDX-License-Identifier: MIT
#pragma once
// `baleka sweep`: a grid of independent study tasks (baleka_study.hpp), solved one task per
// isolated process, gathered into one table (docs/sweep.md). The grid (baleka_sweep_grid.hpp),
// its rows (baleka_sweep_rows.hpp) and its results file (baleka_sweep_journal.hpp) have their
// own headers; this one says what a task is as a process:
//
//   - task_spec: what a task's process gets (the task, the budgets, the robot, a test fault);
//   - execute_task: its work (run_study_task) and its reply;
//   - set_failure: a row's status and error from how its process ended, the same words in every
//     mode;
//   - run_local: the one-machine engine, collo::run_isolated over `parallel` cores;
//   - SpawnedTask: a task as `baleka sweep-task`, which MPI ranks fork and exec
//     (baleka_sweep_mpi.hpp).
//
// A task's row is the same in every mode: the same inputs reach run_study_task in a fresh
// process (forked, or exec'd), and the row's status and error text are built here from how that
// process ended, not from the engine's wording (only the *_seconds and worker columns differ).

#include <chrono>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <collo/isolation/process_pool.hpp>
#include <collo/isolation/spawned_process.hpp>

#include "baleka_study.hpp"
#include "baleka_sweep_grid.hpp"
#include "baleka_sweep_journal.hpp"
#include "baleka_sweep_rows.hpp"

namespace baleka::sweep {

/// True when a launcher (mpirun/mpiexec, srun with PMI/PMIx) started this process: only then
/// does `baleka sweep` call MPI_Init (a plain `baleka sweep` never touches MPI), and a
/// program built without MPI refuses to run as many independent sweeps on one --out.
inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

/// What a task's process needs: the task, the budgets, the model's rotor inertia, its index and
/// the fault it is to fail with, if any (SweepGrid::test_faults).
inline json task_spec(int index, const StudyTask& t, const SweepGrid& g) {
  json spec = {{"index", index},
               {"task", task_json(t)},
               {"budgets", budgets_json(g.budgets)},
               {"rotor_inertia", g.rotor_inertia}};
  if (const auto f = g.test_faults.find(index); f != g.test_faults.end()) spec["fault"] = f->second;
  return spec;
}

/// --test-faults "3:crash,5:throw,7:hang" (tests/sweep/sweep_runs.py): the process of task 3
/// aborts (SIGABRT), task 5's throws, task 7's sleeps until it is killed, before any solve.
inline std::map<int, std::string> parse_test_faults(const std::string& text) {
  std::map<int, std::string> faults;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    const auto colon = item.find(':');
    const std::string index = item.substr(0, colon),
                      what = colon == std::string::npos ? "" : item.substr(colon + 1);
    COLLO_CHECK(!index.empty() && index.find_first_not_of("0123456789") == std::string::npos &&
                    index.size() < 9 && (what == "crash" || what == "throw" || what == "hang"),
                "--test-faults has '" << item
                                      << "' (expected index:crash, index:throw or "
                                         "index:hang, comma-separated)");
    faults[std::stoi(index)] = what;
  }
  return faults;
}

/// Fails a task's process as its spec says (parse_test_faults).
inline void inject_fault(const json& spec) {
  if (!spec.contains("fault")) return;
  const std::string what = spec.at("fault").get<std::string>();
  if (what == "crash") std::abort();
  if (what == "throw")
    throw collo::Error("--test-faults: task " + std::to_string(spec.at("index").get<int>()) +
                       " throws");
  if (what == "hang")
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(60));
}

/// What a task's process sends back: the outcome and the process's CPU time.
struct TaskReply {
  StudyOutcome outcome;
  double cpu_seconds = 0;  ///< user + system time of the task's process (a fork starts at 0)
};

}  // namespace baleka::sweep

/// A task's reply through run_isolated's pipe.
template <>
struct collo::wire::Codec<baleka::sweep::TaskReply> {
  static void write(Writer& w, const baleka::sweep::TaskReply& r) {
    w.put(r.outcome);
    w.put(r.cpu_seconds);
  }
  static void read(Reader& in, baleka::sweep::TaskReply& r) {
    in.get(r.outcome);
    in.get(r.cpu_seconds);
  }
};

namespace baleka::sweep {

/// One task's work, in the task's own process (forked by run_local, or `baleka sweep-task`).
inline TaskReply execute_task(const json& spec) {
  inject_fault(spec);
  Parameters p;
  p.reflected_rotor_inertia = spec.at("rotor_inertia").get<std::string>() == "reflected";
  TaskReply r{run_study_task(task_of(spec.at("task")), budgets_of(spec.at("budgets")), p), 0};
  r.cpu_seconds = collo::process_cpu_seconds();
  return r;
}

/// The row's status and error from how the task's process ended: the same words in every mode.
inline void set_failure(SweepRow& row, collo::IsolatedStatus status, const std::string& exception,
                        int signal, int exit_code, double limit) {
  row.run_status = collo::to_string(status);
  switch (status) {
    case collo::IsolatedStatus::ok:
      row.error.clear();
      break;
    case collo::IsolatedStatus::exception:
      row.error = exception;
      break;
    case collo::IsolatedStatus::signaled:
      row.error = "the task's process was killed by signal " + std::to_string(signal) + " (" +
                  collo::signal_name(signal) + ")";
      break;
    case collo::IsolatedStatus::exited:
      row.error = "the task's process exited with code " + std::to_string(exit_code) +
                  " before sending its result";
      break;
    case collo::IsolatedStatus::timed_out:
      row.error =
          "the task ran past --task-timeout " + json(limit).dump() + " s and was killed (SIGKILL)";
      break;
    case collo::IsolatedStatus::incomplete:
      row.error = "the task's process ended without sending a whole result";
      break;
    case collo::IsolatedStatus::not_started:
      row.error = "the task's process could not be started";
      break;
  }
}

/// The per-task child's reply on its result descriptor: {"outcome": ...} or {"exception": ...}.
inline json child_reply(const json& spec) {
  // The same words as run_isolated's child (process_pool.hpp, run_child).
  try {
    const TaskReply r = execute_task(spec);
    return {{"outcome", outcome_json(r.outcome)}, {"cpu_seconds", r.cpu_seconds}};
  } catch (const std::exception& e) {
    const std::string what = e.what();
    return {{"exception", what.empty() ? "exception with an empty message" : what}};
  } catch (...) {
    return {{"exception", "unknown exception (not derived from std::exception)"}};
  }
}

// ------------------------------------------------------------------ the one-machine engine
/// Runs `pending` (task indices) on collo::run_isolated, `parallel` at once; `done(row)` as each
/// ends (in the order they end).
inline void run_local(const std::vector<int>& pending, const std::vector<StudyTask>& tasks,
                      const SweepGrid& grid, int parallel, double timeout,
                      const std::function<void(const SweepRow&)>& done) {
  collo::IsolationOptions iso;
  iso.parallel = parallel;
  iso.wall_seconds = timeout;
  collo::run_isolated(
      static_cast<int>(pending.size()), 0, iso,
      [&](int k, std::uint64_t) {
        const int index = pending[k];
        return execute_task(task_spec(index, tasks[index], grid));
      },
      [&](const collo::IsolatedResult<TaskReply>& r) {
        SweepRow row;
        row.index = pending[r.index];
        row.task = tasks[row.index];
        row.worker = "local";
        row.wall_seconds = r.wall_seconds;
        set_failure(row, r.status, r.error, r.signal, r.exit_code, timeout);
        if (r.ok()) {
          row.outcome = r.value->outcome;
          row.cpu_seconds = r.value->cpu_seconds;
        }
        done(row);
      });
}

#if defined(__unix__)
/// A task in a fresh program, `exe sweep-task --spec JSON --result-fd 3` (collo::SpawnedProcess:
/// fork + exec, safe beside the threads of an MPI library, where run_isolated rightly refuses
/// to fork). Its reply comes on the pipe; a crash, an exit or the wall-clock limit ends the row.
class SpawnedTask {
 public:
  SpawnedTask(const std::string& exe, const json& spec, double timeout, std::string worker)
      : timeout_(timeout),
        process_({exe, "sweep-task", "--spec", spec.dump(), "--result-fd", "3"}, timeout) {
    row_.index = spec.at("index").get<int>();
    row_.task = task_of(spec.at("task"));
    row_.worker = std::move(worker);
    if (process_.ended()) finish();  // not started
  }

  /// Waits up to `wait_ms` for the child; true once its row is final (row()).
  bool step(int wait_ms) {
    if (finished_) return true;
    if (process_.step(wait_ms)) finish();
    return finished_;
  }
  const SweepRow& row() const { return row_; }

 private:
  void finish() {
    finished_ = true;
    const collo::SpawnedResult& p = process_.result();
    using S = collo::IsolatedStatus;
    row_.wall_seconds = p.wall_seconds;
    if (p.status == S::not_started) {
      set_failure(row_, S::not_started, "", 0, 0, timeout_);
      row_.error += " (" + p.error + ")";
      row_.wall_seconds = 0;
    } else if (p.status != S::ok) {
      set_failure(row_, p.status, "", p.signal, p.exit_code, timeout_);
    } else {
      try {
        const json reply = json::parse(p.bytes);
        if (reply.contains("exception")) {
          set_failure(row_, S::exception, reply["exception"].get<std::string>(), 0, 0, timeout_);
        } else {
          row_.outcome = outcome_of(reply.at("outcome"));
          row_.cpu_seconds = reply.at("cpu_seconds").get<double>();
          set_failure(row_, S::ok, "", 0, 0, timeout_);
        }
      } catch (const json::exception&) {
        set_failure(row_, S::incomplete, "", 0, 0, timeout_);
      }
    }
  }

  double timeout_;
  collo::SpawnedProcess process_;
  SweepRow row_;
  bool finished_ = false;
};
#endif

}  // namespace baleka::sweep
