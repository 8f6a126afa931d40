// SPDX-License-Identifier: MIT
#pragma once
// What a run prints and records: a two-stage result's progress line and JSON, the metrics' JSON
// (summary.json), and the CSV tables of a solution and of a trajectory (written by the one CSV
// writer of baleka_csv.hpp).

#include <collo/trajectory/trajectory.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "baleka_csv.hpp"
#include "baleka_metrics.hpp"
#include "baleka_solve.hpp"

namespace baleka {

/// One line: "Solve_Succeeded, 83 iterations, 10.2 s (..)" or "stage1/stage2, n+m iterations".
inline std::string stage_summary(const StagedResult& r) {
  char line[200];
  if (r.penalty.solver_status == "skipped")
    std::snprintf(line, sizeof line, "%s, %d iterations, %.1f s (%.1f s in collo)",
                  r.final.solver_status.c_str(), r.final.iterations, r.final.solve_seconds,
                  r.final.eval_seconds);
  else
    std::snprintf(line, sizeof line, "%s/%s, %d+%d iterations, %.1f s",
                  r.penalty.solver_status.c_str(), r.final.solver_status.c_str(),
                  r.penalty.iterations, r.final.iterations,
                  r.penalty.solve_seconds + r.final.solve_seconds);
  return line;
}

/// One stage's JSON (the task and gait commands' --json).
inline nlohmann::json stage_json(const collo::Solution& s) {
  return {{"status", s.solver_status},      {"iterations", s.iterations},
          {"objective", s.objective},       {"solve_seconds", s.solve_seconds},
          {"eval_seconds", s.eval_seconds}, {"constraint_violation", s.constraint_violation},
          {"final_time", s.final_time()}};
}

/// The task and gait commands' lines: one per stage, then the worst violation of each stage
/// that has one (worst_violations), and the evaluation counts and times (evaluation_lines).
inline std::string stage_lines(const StagedResult& r) {
  std::string out;
  char line[512];
  for (const auto& [label, stage] :
       {std::pair{"stage 1 (J_GP)", &r.penalty}, std::pair{"stage 2 (J_GP + J_T)", &r.final}}) {
    std::snprintf(line, sizeof line,
                  "%-22s %s, %d iterations, objective %.6g, %.2f s (%.2f s in collo)\n", label,
                  stage->solver_status.c_str(), stage->iterations, stage->objective,
                  stage->solve_seconds, stage->eval_seconds);
    out += line;
    if (stage->message.rfind("homotopy", 0) == 0 ||
        stage->message.rfind("the motors' friction", 0) == 0 ||
        stage->message.rfind("the touchdown limits'", 0) == 0)
      out += "  " + stage->message + "\n";
  }
  return out;
}
inline std::string worst_violations(const StagedResult& r) {
  std::string out;
  for (const collo::Solution* st : {&r.penalty, &r.final})
    if (!st->worst_violation.empty()) out += "worst violation: " + st->worst_violation + "\n";
  return out;
}
inline std::string evaluation_lines(const StagedResult& r) {
  std::string out;
  char line[512];
  for (const collo::Solution* st : {&r.penalty, &r.final}) {
    const auto& e = st->evaluations;
    std::snprintf(
        line, sizeof line,
        "evals: f %ld/%.3fs  grad %ld/%.3fs  g %ld/%.3fs  jac %ld/%.3fs  hess %ld/%.3fs\n",
        e.objective_calls, e.objective_seconds, e.gradient_calls, e.gradient_seconds,
        e.constraints_calls, e.constraints_seconds, e.jacobian_calls, e.jacobian_seconds,
        e.hessian_calls, e.hessian_seconds);
    out += line;
  }
  return out;
}

/// A drop's impact (the low drop's --json) and its line.
inline nlohmann::json impact_json(const Impact& im) {
  return {{"touchdown_time", im.touchdown_time},    {"peak_GRF_y", im.peak_grf_y},
          {"peak_GRF_y_10ms", im.peak_grf_y_10ms},  {"impulse", im.impulse},
          {"impact_seconds", im.impact_seconds},    {"body_speed_before", im.body_speed_before},
          {"body_speed_after", im.body_speed_after}};
}
inline std::string impact_line(const Impact& im) {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "impact                 touchdown at %.4f s, GRF_y peak %.1f N per foot (10 ms mean "
      "%.1f N), impulse %.3f N s (both feet), Y_b' %.3f -> %.3f m/s over %.1f ms\n",
      im.touchdown_time, im.peak_grf_y, im.peak_grf_y_10ms, im.impulse, im.body_speed_before,
      im.body_speed_after, 1e3 * im.impact_seconds);
  return line;
}

inline nlohmann::json metrics_json(const Metrics& m) {
  return {{"t_N", m.final_time},
          {"J_T", m.torque_cost},
          {"J_GP", m.penalty_cost},
          {"T_P", m.peak_torque},
          {"max_knee_deg", m.max_knee_deg},
          {"peak_GRF_y", m.peak_grf_y},
          {"peak_GRF_y_10ms", m.peak_grf_window},
          {"max_impulse", m.max_impulse},
          {"max_touchdown_speed", m.max_touchdown_speed},
          {"speed_min", m.min_speed},
          {"speed_max", m.max_speed},
          {"N", m.nodes},
          {"gait", m.flight ? "run" : "walk"}};
}

inline nlohmann::json stages_json(const StagedResult& r) {
  nlohmann::json j;
  for (const auto& [name, s] : {std::pair{"stage1", &r.penalty}, std::pair{"stage2", &r.final}})
    j[name] = {{"status", s->solver_status},      {"iterations", s->iterations},
               {"objective", s->objective},       {"solve_seconds", s->solve_seconds},
               {"eval_seconds", s->eval_seconds}, {"worst_violation", s->worst_violation}};
  return j;
}

/// Writes a Baleka solution on its collocation grid (time, q, qd, qdd, torques, forces, slip
/// speeds and penalties, foot positions), atomically.
inline void write_solution_csv(const std::string& path, const Model& model,
                               const collo::Solution& s) {
  static const char* forces[10] = {"lambda_Ax", "lambda_Ay", "lambda_Bx", "lambda_By", "GRF_yA",
                                   "GRF_x+A",   "GRF_x-A",   "GRF_yB",    "GRF_x+B",   "GRF_x-B"};
  static const char* aux[6] = {"V_x+", "V_x-", "GP_contact", "GP_friction", "GP_slip+", "GP_slip-"};
  std::vector<std::string> columns{"t", "node"};
  const std::vector<std::string> names = state_names();
  columns.insert(columns.end(), names.begin(), names.end());
  for (int i = 0; i < Model::nq; ++i)
    columns.push_back("d" + names[Problem::position(collo::var::qd(i))]);
  for (const std::string& c : torque_names()) columns.push_back(c);
  for (const char* c : forces) columns.emplace_back(c);
  for (const char* foot : {"A", "B"})
    for (const char* c : aux) columns.push_back(std::string(c) + foot);
  for (const char* c : {"PF_xA", "PF_yA", "PF_xB", "PF_yB"}) columns.emplace_back(c);
  const Eigen::MatrixXd feet = foot_positions(model, s);
  const Eigen::MatrixXd qdd = s.qdd(), f = s.forces(), a = s.auxiliary();
  constexpr double gp_max = 1e-6;  // penalties are stored as GP / GP_max
  write_csv(path, columns, s.t.size(), 12, [&](CsvRow& row, long k) {
    row << s.t[k] << s.node[k];
    for (int i = 0; i < 24; ++i) row << s.x(k, i);
    for (int i = 0; i < 12; ++i) row << qdd(k, i);
    for (int i = 0; i < 4; ++i) row << s.u(k, i);
    for (int i = 0; i < 10; ++i) row << f(k, i);
    for (int i = 0; i < 12; ++i) row << ((i % 6) >= 2 ? gp_max * a(k, i) : a(k, i));
    for (int i = 0; i < 4; ++i) row << feet(k, i);
  });
}

/// Writes a trajectory (the stitched run, the controller commands): t, phase (its name), the
/// states and the controls under the trajectory's own column names, at full precision.
inline void write_trajectory_csv(const collo::Trajectory& trajectory, const std::string& path) {
  collo::check_trajectory(trajectory);
  std::vector<std::string> columns{"t", "phase"};
  for (int i = 0; i < trajectory.states(); ++i) columns.push_back(trajectory.state_name(i));
  for (int i = 0; i < trajectory.controls(); ++i) columns.push_back(trajectory.control_name(i));
  write_csv(path, columns, trajectory.rows(), 17, [&](CsvRow& row, long k) {
    row << trajectory.t[k] << trajectory.phase_names[trajectory.phase_of_row[k]];
    for (int i = 0; i < trajectory.states(); ++i) row << trajectory.x(k, i);
    for (int i = 0; i < trajectory.controls(); ++i) row << trajectory.u(k, i);
  });
}

}  // namespace baleka
