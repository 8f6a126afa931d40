// SPDX-License-Identifier: MIT
#pragma once
// `baleka sweep`: a grid of independent study tasks (baleka_study.hpp), speeds x setups x seeds x
// integrators x N x MPCC, solved one task per isolated process, gathered into one table
// (docs/sweep.md). This header holds everything but MPI (baleka_sweep_mpi.hpp):
//
//   - SweepGrid: the grid's axes and budgets, from options or a JSON task file; tasks() expands
//     it in a fixed order (the row index is the task's place in that order);
//   - SweepRow: one row of the table (the task, how its process ended, its StudyOutcome);
//   - ResultsLog: OUT/results.jsonl, the grid on its first line and one row per line appended as
//     each task ends (flushed and fsynced): what a killed sweep resumes from;
//   - write_table: OUT/sweep.csv and OUT/sweep.json, written atomically when every task has a row;
//   - run_local: the one-machine engine, collo::run_isolated over `parallel` cores;
//   - execute_task / the per-task child (`baleka sweep-task`), which MPI ranks fork and exec.
//
// A task's row is the same in every mode: the same inputs reach run_study_task in a fresh
// process (forked, or exec'd), and the row's status and error text are built here from how that
// process ended, not from the engine's wording (only the *_seconds and worker columns differ).

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/file_checks.hpp"
#include "../common/strict_number.hpp"

#include <collo/atomic_file.hpp>
#include <collo/directory_lock.hpp>
#include <collo/isolation/process_pool.hpp>

#include "baleka_study.hpp"

#if defined(__unix__)
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#endif
#if defined(__linux__)
#include <sys/prctl.h>
#endif

namespace baleka::sweep {

using nlohmann::json;

inline const char* mpcc_name(Mpcc m) { return m == Mpcc::penalty ? "penalty" : "homotopy"; }
inline Mpcc mpcc_of(const std::string& name, const std::string& where) {
  if (name == "homotopy") return Mpcc::homotopy;
  if (name == "penalty") return Mpcc::penalty;
  COLLO_CHECK(false, where << ": '" << name << "' (expected homotopy or penalty)");
  return Mpcc::homotopy;
}

/// True when a launcher (mpirun/mpiexec, srun with PMI/PMIx) started this process: only then
/// does `baleka sweep` call MPI_Init (a plain `baleka sweep` never touches MPI), and a
/// program built without MPI refuses to run as many independent sweeps on one --out.
inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// ------------------------------------------------------------------ the grid
/// The sweep's axes and the budgets every task shares.
struct SweepGrid {
  std::vector<double> speeds{1.5};
  std::vector<int> setups;  ///< empty: 1 .. every setup of table 4 for each speed
  std::vector<std::uint64_t> seeds{0};
  std::vector<std::string> integrators{"bwe"};
  std::vector<int> nodes{100};
  std::vector<std::string> mpcc{"homotopy"};
  StudyBudgets budgets{};
  std::string rotor_inertia = "reflected";

  /// Every check of the axes, naming the option (or task-file key) at fault.
  void check() const {
    COLLO_CHECK(!speeds.empty(), "--speeds is empty (expected at least one speed)");
    COLLO_CHECK(!seeds.empty(), "--seeds is empty (expected at least one seed)");
    COLLO_CHECK(!integrators.empty(), "--integrators is empty (expected bwe or radauK)");
    COLLO_CHECK(!nodes.empty(), "--nodes is empty (expected at least one N)");
    COLLO_CHECK(!mpcc.empty(), "--mpcc is empty (expected homotopy and/or penalty)");
    examples::check_no_repeats(speeds, "--speeds", "speed");
    examples::check_no_repeats(setups, "--setups", "setup");
    examples::check_no_repeats(seeds, "--seeds", "seed");
    examples::check_no_repeats(integrators, "--integrators", "integrator");
    examples::check_no_repeats(nodes, "--nodes", "N");
    examples::check_no_repeats(mpcc, "--mpcc", "method");
    for (double v : speeds) check_speed(v, "--speeds");
    for (double v : speeds) {
      const int n = static_cast<int>(table4_setups(v).size());
      for (int s : setups)
        COLLO_CHECK(s >= 0 && s <= n, "--setups has " << s << " at " << v << " m/s (expected 0 .. "
                                                      << n << ": 0 is algorithms 1-3's order, 1.."
                                                      << n << " table 4's)");
    }
    for (const std::string& i : integrators) {
      try {
        (void)collo::integrator_from_name(i);
      } catch (const collo::Error& e) {
        COLLO_CHECK(false, "--integrators: " << e.what());
      }
    }
    for (int n : nodes)
      COLLO_CHECK(n >= 2 && n <= kMaxNodes,
                  "--nodes has " << n << " (expected 2 .. " << kMaxNodes << ")");
    for (const std::string& m : mpcc) mpcc_of(m, "--mpcc");
    COLLO_CHECK(budgets.order_max_iterations >= 1,
                "--order-max-iter is " << budgets.order_max_iterations << " (expected >= 1)");
    COLLO_CHECK(budgets.max_iterations >= 1,
                "--max-iter is " << budgets.max_iterations << " (expected >= 1)");
    COLLO_CHECK(budgets.gait_nodes >= 2 && budgets.gait_nodes <= kMaxNodes,
                "--gait-nodes is " << budgets.gait_nodes << " (expected 2 .. " << kMaxNodes << ")");
    COLLO_CHECK(std::isfinite(budgets.seed_jitter) && budgets.seed_jitter > 0,
                "--seed-jitter is " << budgets.seed_jitter << " (expected a number > 0)");
    COLLO_CHECK(rotor_inertia == "reflected" || rotor_inertia == "printed",
                "--rotor-inertia is '" << rotor_inertia << "' (expected reflected or printed)");
    try {
      budgets.homotopy.check();
    } catch (const collo::Error& e) {
      COLLO_CHECK(false, "--homotopy / --homotopy-step-iter: " << e.what());
    }
  }

  /// The tasks in the table's order: speeds, then setups, seeds, integrators, N, MPCC. Setup 0
  /// (algorithms 1-3's order) has no order stage, so seeds, integrators, N and MPCC do not change
  /// it: it is one task per speed (with the axes' first values in its row).
  std::vector<StudyTask> tasks() const {
    std::vector<StudyTask> out;
    for (double v : speeds) {
      std::vector<int> ss = setups;
      if (ss.empty())
        for (int s = 1; s <= static_cast<int>(table4_setups(v).size()); ++s) ss.push_back(s);
      for (int s : ss) {
        if (s == 0) {
          out.push_back({v, 0, seeds.front(), integrators.front(), nodes.front(),
                         mpcc_of(mpcc.front(), "--mpcc")});
          continue;
        }
        for (std::uint64_t seed : seeds)
          for (const std::string& i : integrators)
            for (int n : nodes)
              for (const std::string& m : mpcc)
                out.push_back({v, s, seed, i, n, mpcc_of(m, "--mpcc")});
      }
    }
    return out;
  }
};

inline const char* cost_name(Cost c) {
  return c == Cost::penalty ? "penalty" : "penalty_and_torque";
}
inline Cost cost_of(const std::string& name, const std::string& where) {
  if (name == "penalty") return Cost::penalty;
  if (name == "penalty_and_torque") return Cost::penalty_and_torque;
  COLLO_CHECK(false, where << ": '" << name << "' (expected penalty or penalty_and_torque)");
  return Cost::penalty;
}

inline json budgets_json(const StudyBudgets& b) {
  return {{"order_cost", cost_name(b.order_cost)},
          {"order_max_iter", b.order_max_iterations},
          {"homotopy", b.homotopy.bounds},
          {"homotopy_step_iter", b.homotopy.step_max_iterations},
          {"max_iter", b.max_iterations},
          {"gait_nodes", b.gait_nodes},
          {"seed_jitter", b.seed_jitter},
          {"acceleration", b.acceleration}};
}

inline StudyBudgets budgets_of(const json& j) {
  StudyBudgets b;
  b.order_max_iterations = examples::json_number<int>(j.at("order_max_iter"), "'order_max_iter'");
  b.homotopy.bounds = j.at("homotopy").get<std::vector<double>>();
  b.homotopy.step_max_iterations =
      examples::json_number<int>(j.at("homotopy_step_iter"), "'homotopy_step_iter'");
  b.max_iterations = examples::json_number<int>(j.at("max_iter"), "'max_iter'");
  b.gait_nodes = examples::json_number<int>(j.at("gait_nodes"), "'gait_nodes'");
  b.seed_jitter = j.at("seed_jitter").get<double>();
  b.acceleration = j.at("acceleration").get<bool>();
  b.order_cost = cost_of(j.at("order_cost").get<std::string>(), "order_cost");
  return b;
}

inline json task_json(const StudyTask& t) {
  return {{"speed", t.speed},           {"setup", t.setup}, {"seed", t.seed},
          {"integrator", t.integrator}, {"nodes", t.nodes}, {"mpcc", mpcc_name(t.mpcc)}};
}

inline StudyTask task_of(const json& j) {
  StudyTask t;
  // Numbers as strictly as the command line's (strict_number.hpp): 2.7 is no setup.
  t.speed = examples::json_number<double>(j.at("speed"), "'speed'");
  t.setup = examples::json_number<int>(j.at("setup"), "'setup'");
  t.seed = examples::json_number<std::uint64_t>(j.at("seed"), "'seed'");
  t.integrator = j.at("integrator").get<std::string>();
  t.nodes = examples::json_number<int>(j.at("nodes"), "'nodes'");
  t.mpcc = mpcc_of(j.at("mpcc").get<std::string>(), "mpcc");
  return t;
}

/// What identifies a sweep: its tasks in order, the budgets and the model's rotor inertia. A
/// results file resumes only the sweep with this very value.
inline json grid_identity(const SweepGrid& g) {
  json tasks = json::array();
  for (const StudyTask& t : g.tasks()) tasks.push_back(task_json(t));
  return {
      {"tasks", tasks}, {"budgets", budgets_json(g.budgets)}, {"rotor_inertia", g.rotor_inertia}};
}

/// A task file's text (`in`; `path` names it in messages) into `g`: read_task_file below, and
/// the fuzz target fuzz/sweep_tasks.fuzz.cpp.
inline void read_task_json(std::istream& in, const std::string& path, SweepGrid& g) {
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    COLLO_CHECK(false, "--tasks: '" << path << "' is not JSON (" << e.what() << ")");
  }
  COLLO_CHECK(j.is_object(),
              "--tasks: '" << path << "' holds a " << j.type_name() << " (expected a JSON object)");
  static const std::set<std::string> axes{"speeds", "setups", "seeds",   "integrators",
                                          "nodes",  "mpcc",   "budgets", "rotor_inertia"};
  static const std::set<std::string> budget_keys{
      "order_max_iter", "homotopy",    "homotopy_step_iter", "max_iter",
      "gait_nodes",     "seed_jitter", "acceleration",       "order_cost"};
  const auto list = [](const std::set<std::string>& s) {
    std::string out;
    for (const std::string& k : s) out += (out.empty() ? "" : ", ") + k;
    return out;
  };
  for (const auto& [key, value] : j.items())
    COLLO_CHECK(axes.count(key), "--tasks: '" << path << "' has the key '" << key << "' (expected "
                                              << list(axes) << ")");
  // Numbers as the command line reads them (strict_number.hpp): 2.7 is not an int, true not a
  // number, -1 not a seed; never truncated or wrapped.
  const auto get = [&](const json& obj, const std::string& key, auto& into) {
    if (!obj.contains(key)) return;
    using T = std::decay_t<decltype(into)>;
    const json& v = obj.at(key);
    const std::string what = "--tasks '" + path + "': '" + key + "'";
    if constexpr (std::is_same_v<T, bool>) {
      COLLO_CHECK(v.is_boolean(), what << " is " << v.dump() << " (expected true or false)");
      into = v.get<bool>();
    } else if constexpr (std::is_arithmetic_v<T>) {
      into = examples::json_number<T>(v, what);
    } else if constexpr (std::is_arithmetic_v<typename T::value_type>) {
      COLLO_CHECK(v.is_array(), what << " is " << v.dump() << " (expected a list of numbers)");
      T out;
      for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(examples::json_number<typename T::value_type>(
            v[i], what + "[" + std::to_string(i) + "]"));
      into = std::move(out);
    } else {
      try {
        v.get_to(into);
      } catch (const json::exception&) {
        COLLO_CHECK(false, what << " is " << v.dump() << " (expected a list of names)");
      }
    }
  };
  get(j, "speeds", g.speeds);
  get(j, "setups", g.setups);
  get(j, "seeds", g.seeds);
  get(j, "integrators", g.integrators);
  get(j, "nodes", g.nodes);
  get(j, "mpcc", g.mpcc);
  if (j.contains("rotor_inertia")) {
    COLLO_CHECK(j["rotor_inertia"].is_string(),
                "--tasks: '" << path << "': 'rotor_inertia' is " << j["rotor_inertia"].dump()
                             << " (expected \"reflected\" or \"printed\")");
    g.rotor_inertia = j["rotor_inertia"].get<std::string>();
  }
  if (j.contains("budgets")) {
    const json& b = j["budgets"];
    COLLO_CHECK(b.is_object(),
                "--tasks: '" << path << "': 'budgets' is " << b.dump() << " (expected an object)");
    for (const auto& [key, value] : b.items())
      COLLO_CHECK(budget_keys.count(key), "--tasks: '" << path << "' has the budget '" << key
                                                       << "' (expected " << list(budget_keys)
                                                       << ")");
    get(b, "order_max_iter", g.budgets.order_max_iterations);
    get(b, "homotopy", g.budgets.homotopy.bounds);
    get(b, "homotopy_step_iter", g.budgets.homotopy.step_max_iterations);
    get(b, "max_iter", g.budgets.max_iterations);
    get(b, "gait_nodes", g.budgets.gait_nodes);
    get(b, "seed_jitter", g.budgets.seed_jitter);
    get(b, "acceleration", g.budgets.acceleration);
    if (b.contains("order_cost")) {
      COLLO_CHECK(b["order_cost"].is_string(), "--tasks: '" << path << "': 'order_cost' is "
                                                            << b["order_cost"].dump()
                                                            << " (expected \"penalty\" or "
                                                               "\"penalty_and_torque\")");
      g.budgets.order_cost = cost_of(b["order_cost"].get<std::string>(), "--tasks: order_cost");
    }
  }
}

/// Reads a JSON task file into `g` (its keys replace the defaults; the command line's options,
/// applied after, replace its keys). Unknown keys and wrong types are refused by name.
inline void read_task_file(const std::string& path, SweepGrid& g) {
  // A readable regular file: a FIFO would block the read forever, a device feed it garbage.
  examples::check_input_file("--tasks", path);
  std::ifstream in(path);
  COLLO_CHECK(in.good(), "--tasks: cannot read '" << path << "' (expected a JSON task file)");
  read_task_json(in, path, g);
}

// ------------------------------------------------------------------ one row
/// How a task's process ended (collo::IsolatedStatus's names).
struct SweepRow {
  int index = 0;
  StudyTask task;
  std::string run_status =
      "ok";           ///< ok, exception, signaled, exited, timed_out, incomplete, not_started
  std::string error;  ///< why, when run_status is not ok
  std::optional<StudyOutcome> outcome;  ///< when run_status is ok
  double wall_seconds = 0;              ///< the task's process, start to end
  double cpu_seconds = std::numeric_limits<double>::quiet_NaN();  ///< its CPU time (user + sys)
  std::string worker;                                             ///< "local", or "rank R" (MPI)

  bool ok() const { return outcome && outcome->ok(); }
};

inline json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
inline double number_of(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

inline json step_json(const StepOutcome& s) {
  return {{"status", s.status},
          {"iterations", s.iterations},
          {"seconds", s.seconds},
          {"objective", number(s.objective)}};
}
inline StepOutcome step_of_json(const json& j) {
  return {j.at("status").get<std::string>(),
          examples::json_number<int>(j.at("iterations"), "'iterations'"),
          j.at("seconds").get<double>(), number_of(j.at("objective"))};
}

inline json outcome_json(const StudyOutcome& o) {
  return {{"order", step_json(o.order)},
          {"gait", step_json(o.gait)},
          {"acceleration", step_json(o.acceleration)},
          {"torque_cost", number(o.torque_cost)},
          {"final_time", number(o.final_time)},
          {"order_a", o.order_a},
          {"order_b", o.order_b},
          {"message", o.message}};
}
inline StudyOutcome outcome_of(const json& j) {
  StudyOutcome o;
  o.order = step_of_json(j.at("order"));
  o.gait = step_of_json(j.at("gait"));
  o.acceleration = step_of_json(j.at("acceleration"));
  o.torque_cost = number_of(j.at("torque_cost"));
  o.final_time = number_of(j.at("final_time"));
  o.order_a = j.at("order_a").get<std::string>();
  o.order_b = j.at("order_b").get<std::string>();
  o.message = j.at("message").get<std::string>();
  return o;
}

/// A row as results.jsonl and sweep.json hold it: nested, exact (numbers round-trip).
inline json row_json(const SweepRow& r) {
  return {{"index", r.index},
          {"task", task_json(r.task)},
          {"run_status", r.run_status},
          {"error", r.error},
          {"outcome", r.outcome ? outcome_json(*r.outcome) : json(nullptr)},
          {"ok", r.ok()},
          {"wall_seconds", r.wall_seconds},
          {"cpu_seconds", number(r.cpu_seconds)},
          {"worker", r.worker}};
}
inline SweepRow row_of(const json& j) {
  SweepRow r;
  r.index = examples::json_number<int>(j.at("index"), "'index'");
  r.task = task_of(j.at("task"));
  r.run_status = j.at("run_status").get<std::string>();
  r.error = j.at("error").get<std::string>();
  if (!j.at("outcome").is_null()) r.outcome = outcome_of(j.at("outcome"));
  r.wall_seconds = j.at("wall_seconds").get<double>();
  r.cpu_seconds = number_of(j.at("cpu_seconds"));
  r.worker = j.at("worker").get<std::string>();
  return r;
}

/// The table's columns (sweep.csv), in order; docs/sweep.md says what each holds.
inline std::vector<std::string> table_columns() {
  std::vector<std::string> c{"index", "speed", "setup",      "seed", "integrator",
                             "nodes", "mpcc",  "run_status", "ok"};
  for (const char* step : {"order", "gait", "acceleration"})
    for (const char* f : {"status", "iterations", "objective", "seconds"})
      c.push_back(std::string(step) + "_" + f);
  for (const char* f : {"torque_cost", "final_time", "order_a", "order_b", "wall_seconds",
                        "cpu_seconds", "worker", "error", "message"})
    c.push_back(f);
  return c;
}

/// One CSV field: numbers as JSON writes them (shortest exact form; empty for NaN), text quoted
/// when it holds a comma, a quote or a line break.
inline std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
inline std::string csv_number(double v) { return std::isfinite(v) ? json(v).dump() : ""; }

inline std::vector<std::string> table_fields(const SweepRow& r) {
  const StudyTask& t = r.task;
  std::vector<std::string> f{std::to_string(r.index), json(t.speed).dump(), std::to_string(t.setup),
                             std::to_string(t.seed),  t.integrator,         std::to_string(t.nodes),
                             mpcc_name(t.mpcc),       r.run_status,         r.ok() ? "1" : "0"};
  const StudyOutcome o = r.outcome.value_or(StudyOutcome{});
  for (const StepOutcome* s : {&o.order, &o.gait, &o.acceleration}) {
    f.push_back(r.outcome ? s->status : "");
    f.push_back(r.outcome ? std::to_string(s->iterations) : "");
    f.push_back(csv_number(s->objective));
    f.push_back(r.outcome ? csv_number(s->seconds) : "");
  }
  f.push_back(csv_number(o.torque_cost));
  f.push_back(csv_number(o.final_time));
  f.push_back(csv_text(o.order_a));
  f.push_back(csv_text(o.order_b));
  f.push_back(csv_number(r.wall_seconds));
  f.push_back(csv_number(r.cpu_seconds));
  f.push_back(csv_text(r.worker));
  f.push_back(csv_text(r.error));
  f.push_back(csv_text(o.message));
  return f;
}

/// OUT/sweep.csv and OUT/sweep.json (the grid and every row), each written atomically.
inline void write_table(const std::string& dir, const json& identity,
                        const std::vector<SweepRow>& rows) {
  collo::write_atomically(dir + "/sweep.csv", [&](std::ostream& out) {
    const std::vector<std::string> columns = table_columns();
    for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
    out << '\n';
    for (const SweepRow& r : rows) {
      const std::vector<std::string> f = table_fields(r);
      for (std::size_t i = 0; i < f.size(); ++i) out << (i ? "," : "") << f[i];
      out << '\n';
    }
  });
  json j = {{"grid", identity}, {"rows", json::array()}};
  int ok = 0;
  for (const SweepRow& r : rows) {
    j["rows"].push_back(row_json(r));
    ok += r.ok();
  }
  j["tasks"] = rows.size();
  j["ok"] = ok;
  collo::write_atomically(dir + "/sweep.json",
                          [&](std::ostream& out) { out << j.dump(1) << '\n'; });
}

// ------------------------------------------------------------------ the results file
/// What a results file holds: the rows of its grid, the lines they came from (in the file's
/// order, a repeated index's first row only), and whether its last line was torn (no newline
/// after it: a kill during a write; dropped).
struct Journal {
  std::map<int, SweepRow> rows;
  std::vector<std::string> kept;
  bool torn = false;
};

/// Reads a results file (`in`; `path` names it in messages) written for `identity`: its first
/// line must be {"sweep": identity}; a torn last line is dropped (the header's too, when it is
/// whole but lacks its newline); any other line that is not a row of this grid is refused with
/// its line number. ResultsLog, and the fuzz target fuzz/sweep_journal.fuzz.cpp.
inline Journal read_journal(std::istream& in, const json& identity, const std::string& path) {
  const int count = static_cast<int>(identity.at("tasks").size());
  Journal journal;
  std::string line;
  std::getline(in, line);
  // A header without its newline: whole (it parses) or not, nothing may be appended after it.
  journal.torn = in.eof();
  json head;
  try {
    head = json::parse(line);
  } catch (const json::exception&) {
  }
  COLLO_CHECK(head.is_object() && head.contains("sweep") && head["sweep"].is_object() &&
                  head["sweep"].contains("tasks") && head["sweep"]["tasks"].is_array(),
              "'" << path
                  << "' does not start with a sweep's grid (expected the first line "
                     "{\"sweep\": ...} written by baleka sweep; --overwrite to start again)");
  COLLO_CHECK(head["sweep"] == identity,
              "'" << path << "' belongs to a different grid (its " << head["sweep"]["tasks"].size()
                  << " tasks, budgets " << head["sweep"].value("budgets", json()).dump()
                  << "; this sweep's " << count << " tasks, budgets " << identity["budgets"].dump()
                  << "): expected the same options or task file to resume, or --overwrite to "
                     "start again");
  int line_number = 1;
  while (!journal.torn && std::getline(in, line)) {
    ++line_number;
    if (in.eof()) {  // no newline after it: torn by a kill
      journal.torn = true;
      break;
    }
    // A whole line (with its newline) that is no row of this grid is not a kill's doing:
    // refused with its number, the file left as it is (before, it and every row after it were
    // dropped from the file).
    const auto corrupt = [&](const std::string& why) {
      throw collo::Error("'" + path + "' line " + std::to_string(line_number) +
                         " is not a row of this sweep (" + examples::printable(why) +
                         "): expected a row written by baleka sweep; repair or delete the line "
                         "to resume the other rows, or --overwrite to start again");
    };
    try {
      SweepRow r = row_of(json::parse(line));
      COLLO_CHECK(
          r.index >= 0 && r.index < count && task_json(r.task) == identity["tasks"][r.index],
          "'" << path << "' has a row for task " << r.index
              << " that is not this grid's (expected a file written by this sweep)");
      if (!journal.rows.count(r.index)) {
        journal.rows.emplace(r.index, std::move(r));
        journal.kept.push_back(line);
      }
    } catch (const json::exception& e) {
      corrupt(e.what());
    } catch (const collo::Error& e) {
      corrupt(e.what());
    }
  }
  return journal;
}

/// OUT/results.jsonl: line 1 {"sweep": identity}, then one row_json per line in the order the
/// tasks ended. Each append is written, flushed and fsynced before the next task's row, so a
/// kill loses at most the rows of the tasks running then (they run again on resume).
class ResultsLog {
 public:
  /// Opens (or creates) the log in `dir`, first locking it for the sweep's lifetime (`dir.lock`,
  /// collo::PathLock: a second sweep on the same --out is refused at once): the rows already
  /// there are read, a torn last line (a kill during a write) is dropped, and a file of another
  /// grid is refused.
  ResultsLog(const std::string& dir, const json& identity, bool overwrite)
      : lock_(dir, "--out"), path_(dir + "/results.jsonl") {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec)) {
      COLLO_CHECK(fs::is_directory(dir, ec),
                  "--out '" << dir << "' is a file (expected a directory for the sweep)");
      // --overwrite deletes only what a sweep wrote, and only once the directory is known to be
      // a sweep's (its results.jsonl, or nothing but a sweep's files): before, it deleted the
      // files and then refused the directory, the rows lost.
      if (overwrite) {
        bool only_sweep_files = true;
        for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
          const std::string name = e.path().filename().string();
          only_sweep_files =
              only_sweep_files &&
              (name == "results.jsonl" || name == "sweep.csv" || name == "sweep.json" ||
               (name.size() > 4 && name.substr(name.size() - 4) == ".tmp"));
        }
        COLLO_CHECK(fs::exists(path_, ec) || only_sweep_files,
                    "--out '" << dir
                              << "' holds no results.jsonl and files a sweep does not write "
                                 "(expected a sweep's directory for --overwrite); nothing "
                                 "deleted");
        for (const char* f : {"results.jsonl", "sweep.csv", "sweep.json"})
          fs::remove(dir + "/" + f, ec);
      }
      const bool has_log = fs::exists(path_, ec);
      // A FIFO or a device would block the read below or feed it garbage.
      const fs::file_type log_type = fs::status(path_, ec).type();
      COLLO_CHECK(!has_log || log_type == fs::file_type::regular,
                  "--out: '" << path_ << "' is " << examples::file_kind(log_type)
                             << " (expected the regular file results.jsonl that baleka sweep "
                                "writes, or none)");
      const bool empty = fs::directory_iterator(dir, ec) == fs::directory_iterator();
      COLLO_CHECK(has_log || empty, "--out '"
                                        << dir
                                        << "' exists and holds no results.jsonl (expected a new or "
                                           "empty directory, or a sweep's directory to resume)");
    } else {
      fs::create_directories(dir, ec);
      COLLO_CHECK(!ec,
                  "--out: cannot create output directory '" << dir << "' (" << ec.message() << ")");
    }
    Journal journal;
    if (fs::exists(path_, ec)) {
      std::ifstream in(path_);
      journal = read_journal(in, identity, path_);
      resumed_ = journal.rows.size();
    }
    done_ = std::move(journal.rows);
    const std::vector<std::string>& kept = journal.kept;
    const bool torn = journal.torn;
    // A torn tail is cut off before anything is appended (the file is rewritten whole, without
    // it): an append after it would land on the same line and make it a corrupt line.
    if (torn || !fs::exists(path_, ec)) {
      collo::write_atomically(path_, [&](std::ostream& out) {
        out << json{{"sweep", identity}}.dump() << '\n';
        for (const std::string& l : kept) out << l << '\n';
      });
    }
#if defined(__unix__)
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    COLLO_CHECK(fd_ >= 0,
                "cannot open '" << path_ << "' to append (" << std::strerror(errno) << ")");
#endif
  }
  ~ResultsLog() {
#if defined(__unix__)
    if (fd_ >= 0) ::close(fd_);
#endif
  }
  ResultsLog(const ResultsLog&) = delete;
  ResultsLog& operator=(const ResultsLog&) = delete;

  bool has(int index) const { return done_.count(index) > 0; }
  std::size_t resumed() const { return resumed_; }
  const std::map<int, SweepRow>& rows() const { return done_; }

  /// Appends a row, durably (write, fsync) before returning.
  void append(const SweepRow& r) {
    const std::string line = row_json(r).dump() + "\n";
#if defined(__unix__)
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) continue;
      COLLO_CHECK(n > 0, "cannot append to '" << path_ << "' (" << std::strerror(errno) << ")");
      done += static_cast<std::size_t>(n);
    }
    ::fsync(fd_);
#else
    std::ofstream(path_, std::ios::app) << line << std::flush;
#endif
    done_.emplace(r.index, r);
  }

  const std::string& path() const { return path_; }

 private:
  collo::PathLock lock_;  ///< first: taken before the directory is read or changed
  std::string path_;
  std::map<int, SweepRow> done_;
  std::size_t resumed_ = 0;
  int fd_ = -1;
};

// ------------------------------------------------------------------ one task, in its process
/// What a task's process needs: the task, the budgets, the model's rotor inertia and its index
/// (the index only for the test hook below).
inline json task_spec(int index, const StudyTask& t, const SweepGrid& g) {
  return {{"index", index},
          {"task", task_json(t)},
          {"budgets", budgets_json(g.budgets)},
          {"rotor_inertia", g.rotor_inertia}};
}

/// TEST HOOK (tests/sweep/sweep_runs.py): BALEKA_SWEEP_TEST_FAULT="3:crash,5:throw,7:hang" makes
/// the process of task 3 abort (SIGABRT), task 5 throw, task 7 sleep until it is killed, before
/// any solve. Read only inside a task's process; unset, it does nothing.
inline void test_fault(int index) {
  const char* env = std::getenv("BALEKA_SWEEP_TEST_FAULT");
  if (!env) return;
  std::stringstream s(env);
  std::string item;
  while (std::getline(s, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos || std::atoi(item.substr(0, colon).c_str()) != index ||
        item.substr(0, colon).empty())
      continue;
    const std::string what = item.substr(colon + 1);
    if (what == "crash") std::abort();
    if (what == "throw")
      throw collo::Error("BALEKA_SWEEP_TEST_FAULT: task " + std::to_string(index) + " throws");
    if (what == "hang")
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(60));
  }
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

/// One task's work, in the task's own process (forked by run_local, or `baleka sweep-task`).
inline TaskReply execute_task(const json& spec) {
  test_fault(spec.at("index").get<int>());
  Parameters p;
  p.reflected_rotor_inertia = spec.at("rotor_inertia").get<std::string>() == "reflected";
  TaskReply r{run_study_task(task_of(spec.at("task")), budgets_of(spec.at("budgets")), p), 0};
  r.cpu_seconds = process_cpu_seconds();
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

// ------------------------------------------------------------------ a task as a spawned program
#if defined(__unix__)
/// A task in a fresh program, `exe sweep-task --spec JSON --result-fd 3`, forked and exec'd from
/// any thread (between fork and exec the child calls only async-signal-safe functions), for MPI
/// ranks, whose MPI library runs threads beside main (run_isolated rightly refuses to fork
/// there). Its reply comes on a pipe; a crash, an exit or the wall-clock limit ends the row.
class SpawnedTask {
 public:
  SpawnedTask(const std::string& exe, int index, const StudyTask& task, const SweepGrid& grid,
              double timeout, std::string worker)
      : timeout_(timeout) {
    row_.index = index;
    row_.task = task;
    row_.worker = std::move(worker);
    args_ = {exe, "sweep-task", "--spec", task_spec(index, task, grid).dump(), "--result-fd", "3"};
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
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // dies with the rank
      if (::getppid() != parent) ::_exit(127);
#else
      (void)parent;
#endif
      ::dup2(fds[1], 3);  // dup2 clears FD_CLOEXEC on 3
      const int devnull = ::open("/dev/null", O_WRONLY);
      if (devnull >= 0) ::dup2(devnull, 1);  // Ipopt's banner stays off the rank's stdout
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    pid_ = pid;
    fd_ = fds[0];
  }
  ~SpawnedTask() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    if (fd_ >= 0) ::close(fd_);
  }
  SpawnedTask(const SpawnedTask&) = delete;
  SpawnedTask& operator=(const SpawnedTask&) = delete;

  /// Waits up to `wait_ms` for the child; true once its row is final (row()).
  bool step(int wait_ms) {
    if (finished_) return true;
    const double elapsed = seconds();
    if (elapsed >= timeout_) return finish(true);
    int wait = wait_ms;
    if (std::isfinite(timeout_))
      wait = std::min<double>(wait, std::ceil((timeout_ - elapsed) * 1000.0) + 1);
    pollfd p{fd_, POLLIN, 0};
    const int n = ::poll(&p, 1, std::max(0, wait));
    if (n > 0) {
      char buf[65536];
      const ssize_t got = ::read(fd_, buf, sizeof buf);
      if (got > 0) {
        bytes_.append(buf, static_cast<std::size_t>(got));
        return false;
      }
      if (got == 0) return finish(false);
      if (errno != EINTR && errno != EAGAIN) return finish(false);
    }
    if (seconds() >= timeout_) return finish(true);
    return false;
  }
  const SweepRow& row() const { return row_; }

 private:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void fail_start() {
    finished_ = true;
    set_failure(row_, collo::IsolatedStatus::not_started, "", 0, 0, timeout_);
    row_.error += std::string(" (") + std::strerror(errno) + ")";
  }
  bool finish(bool timed_out) {
    finished_ = true;
    if (timed_out) ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    ::close(fd_);
    fd_ = -1;
    row_.wall_seconds = seconds();
    using S = collo::IsolatedStatus;
    if (timed_out) {
      set_failure(row_, S::timed_out, "", SIGKILL, 0, timeout_);
    } else if (WIFSIGNALED(status)) {
      set_failure(row_, S::signaled, "", WTERMSIG(status), 0, timeout_);
    } else if (WEXITSTATUS(status) != 0) {
      set_failure(row_, S::exited, "", 0, WEXITSTATUS(status), timeout_);
    } else {
      try {
        const json reply = json::parse(bytes_);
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
    return true;
  }

  double timeout_;
  SweepRow row_;
  std::vector<std::string> args_;
  std::chrono::steady_clock::time_point start_;
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string bytes_;
  bool finished_ = false;
};

/// This program's own path (to exec `sweep-task`).
inline std::string self_executable(const char* argv0) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}
#endif

/// "[3/12] 1.5 m/s setup 2 seed 1 bwe N=100 homotopy: ok, gait Solve_Succeeded (83 it), 12.1 s"
inline std::string progress_line(const SweepRow& r, std::size_t done, std::size_t total) {
  std::ostringstream s;
  s << '[' << done << '/' << total << "] task " << r.index << ": " << r.task.speed << " m/s setup "
    << r.task.setup;
  if (r.task.setup != 0)
    s << " seed " << r.task.seed << ' ' << r.task.integrator << " N=" << r.task.nodes << ' '
      << mpcc_name(r.task.mpcc);
  s << ": " << r.run_status;
  if (r.outcome)
    s << ", order " << r.outcome->order.status << " (" << r.outcome->order.iterations
      << " it), gait " << r.outcome->gait.status << " (" << r.outcome->gait.iterations
      << " it), acceleration " << r.outcome->acceleration.status;
  else
    s << " (" << r.error << ")";
  s << ", " << std::fixed << std::setprecision(1) << r.wall_seconds << " s";
  if (r.worker != "local") s << " [" << r.worker << "]";
  return s.str();
}

}  // namespace baleka::sweep
