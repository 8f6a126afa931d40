// SPDX-License-Identifier: MIT
#pragma once
// A `baleka sweep`'s rows (docs/sweep.md): one task, how its process ended and its StudyOutcome;
// as JSON (results.jsonl and sweep.json, exact) and as the table's CSV fields, and the progress
// line printed as each task ends.

#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <collo/atomic_file.hpp>

#include "../../common/csv_table.hpp"
#include "baleka_sweep_grid.hpp"

namespace baleka::sweep {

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

using examples::csv_number;
using examples::csv_text;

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
  std::vector<std::vector<std::string>> fields;
  for (const SweepRow& r : rows) fields.push_back(table_fields(r));
  examples::write_csv_table(dir + "/sweep.csv", table_columns(), fields);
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
