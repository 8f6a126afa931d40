// SPDX-License-Identifier: MIT
#pragma once
// One solve of a study (5.3.1's search, measured over seeds): a table-4 setup at a speed, from a
// seeded guess, through the three steps a contact order must pass before it is used:
//
//   1. the order stage: J_GP without a contact order (eqs. 23-26) with the setup's integrator,
//      N, TT and knee limit (Backward Euler, N = 100 in the dissertation);
//   2. the Radau-2 gait of algorithms 1-3's setup with that order transferred (J_T, eq. 30);
//   3. the acceleration from standby to that gait's first state (5.3.2).
//
// Setup 0 is algorithms 1-3's own order (no order stage). Each step runs only if the one before
// it solved. The result is a flat record: `baleka sweep` writes one row of it per task.
//
//   baleka::StudyTask task{.speed = 1.5, .setup = 2, .seed = 7};
//   baleka::StudyOutcome r = baleka::run_study_task(task, baleka::StudyBudgets{});

#include <cstdint>
#include <string>

#include <collo/isolation/wire.hpp>

#include "baleka_search.hpp"
#include "baleka_transitions.hpp"

namespace baleka {

struct StudyTask {
  double speed = 1.5;      ///< X_bDes [m/s]
  int setup = 1;           ///< table 4's setup 1..5 of the speed class; 0: algorithms 1-3's order
  std::uint64_t seed = 0;  ///< 0: the kinematic guess; else seeded stances (seeded_guess)
  std::string integrator = "bwe";  ///< of the order stage ("bwe" or "radauK")
  int nodes = 100;                 ///< N of the order stage
  Mpcc mpcc = Mpcc::homotopy;      ///< how the order stage solves the complementarity

  void check() const;
};

/// The deterministic work limits of a task: iterations, never seconds (docs/baleka.md).
struct StudyBudgets {
  int order_max_iterations = kSearchMaxIterations;  ///< the order stage's last (or only) solve
  Homotopy homotopy{};        ///< the order stage's homotopy steps and their budget
  int max_iterations = 1000;  ///< the gait and each acceleration stage
  int gait_nodes = 50;        ///< N of the Radau-2 gait
  double seed_jitter = 0.1;   ///< stance timing of a seeded guess (seeded_guess)
  bool acceleration = true;   ///< solve step 3
  /// The order stage's cost: J_GP (the dissertation's search) or J_GP + J_T.
  Cost order_cost = Cost::penalty;
};

/// One step's outcome: "not_run" when an earlier step failed.
struct StepOutcome {
  std::string status = "not_run";  ///< the solver's status name, or not_run / error
  int iterations = 0;
  double seconds = 0;  ///< wall time of the solver calls
  double objective = std::numeric_limits<double>::quiet_NaN();
  bool solved() const {
    return status == "Solve_Succeeded" || status == "Solved_To_Acceptable_Level";
  }
};

struct StudyOutcome {
  StepOutcome order, gait, acceleration;
  double torque_cost = std::numeric_limits<double>::quiet_NaN();  ///< J_T of the gait
  double final_time = std::numeric_limits<double>::quiet_NaN();   ///< t[N] of the gait [s]
  std::string order_a, order_b;  ///< the contact order used by the gait (fig. 28's strings)
  std::string message;           ///< the first failure's detail, if any
  bool ok() const {
    return gait.solved() && (acceleration.solved() || acceleration.status == "skipped");
  }
};

inline void StudyTask::check() const {
  check_speed(speed, "speed");
  const int setups = static_cast<int>(table4_setups(speed).size());
  COLLO_CHECK(setup >= 0 && setup <= setups, "setup is " << setup << " (expected 0 .. " << setups
                                                         << ": 0 is algorithms 1-3's order, 1.."
                                                         << setups << " table 4's)");
  (void)collo::integrator_from_name(integrator);  // throws on a bad name
  COLLO_CHECK(nodes >= 2 && nodes <= kMaxNodes,
              "nodes is " << nodes << " (expected 2 .. " << kMaxNodes << ")");
}

inline StepOutcome step_of(const collo::Solution& s) {
  return {s.solver_status, s.iterations, s.solve_seconds, s.objective};
}

/// The order stage's options for a task: table 4's setup with the task's integrator and N.
inline GaitOptions order_stage_options(const StudyTask& t, const StudyBudgets& b,
                                       const Parameters& parameters = {}) {
  GaitOptions o = order_stage_setup({.speed = t.speed,
                                     .nodes = t.nodes,
                                     .mpcc = t.mpcc,
                                     .homotopy = b.homotopy,
                                     .parameters = parameters},
                                    t.setup);
  o.problem.tableau = collo::integrator_from_name(t.integrator);
  return o;
}

/// Runs one task's steps (in this process: run it on collo::run_isolated to keep a crash or a
/// hang from taking others down).
inline StudyOutcome run_study_task(const StudyTask& t, const StudyBudgets& b,
                                   const Parameters& parameters = {}) {
  t.check();
  b.homotopy.check();
  StudyOutcome out;
  collo::IpoptOptions ipopt = ipopt_options(b.max_iterations);
  GaitOptions gait = gait_setup(t.speed, b.gait_nodes);
  gait.parameters = parameters;
  StagedResult g;
  if (t.setup == 0) {
    use_dissertation_order(gait, speed_class(t.speed));
    out.order.status = "skipped";
    g = solve_gait(gait, ipopt);
  } else {
    const GaitOptions o = order_stage_options(t, b, parameters);
    collo::IpoptOptions search = ipopt;
    search.max_iter = b.order_max_iterations;
    const collo::Solution guess = seeded_guess(o, t.seed, b.seed_jitter);
    OrderThenGait r = solve_order_then_gait(o, gait, search, ipopt, &guess, b.order_cost);
    out.order = step_of(r.result.penalty);
    if (!r.gait) {
      out.message = "order stage: " + r.result.penalty.message;
      return out;
    }
    gait = std::move(*r.gait);
    g.final = std::move(r.result.final);
  }
  out.order_a = schedule_string(*gait.problem.schedule_a);
  out.order_b = schedule_string(*gait.problem.schedule_b);
  out.gait = step_of(g.final);
  if (!g.final.success()) {
    out.message = "gait: " + g.final.message;
    return out;
  }
  const Metrics m = metrics_of(detail::gait_model(gait), g.final);
  out.torque_cost = m.torque_cost;
  out.final_time = m.final_time;
  if (!b.acceleration) {
    out.acceleration.status = "skipped";
    return out;
  }
  TransitionOptions acc = acceleration_setup(t.speed);
  acc.parameters = parameters;
  const StagedResult a =
      accelerate(g.final.x.row(0).transpose(),
                 gait_entry(*gait.problem.schedule_a, *gait.problem.schedule_b), acc, ipopt);
  out.acceleration = step_of(a.final);
  out.acceleration.iterations += a.penalty.iterations;
  out.acceleration.seconds += a.penalty.solve_seconds;
  if (!a.final.success()) out.message = "acceleration: " + a.final.message;
  return out;
}

}  // namespace baleka

/// A StudyOutcome through a child process's pipe (collo::run_isolated).
template <>
struct collo::wire::Codec<baleka::StepOutcome> {
  static void write(Writer& w, const baleka::StepOutcome& s) {
    w.put(s.status);
    w.put(s.iterations);
    w.put(s.seconds);
    w.put(s.objective);
  }
  static void read(Reader& in, baleka::StepOutcome& s) {
    in.get(s.status);
    in.get(s.iterations);
    in.get(s.seconds);
    in.get(s.objective);
  }
};

template <>
struct collo::wire::Codec<baleka::StudyOutcome> {
  static void write(Writer& w, const baleka::StudyOutcome& r) {
    w.put(r.order);
    w.put(r.gait);
    w.put(r.acceleration);
    w.put(r.torque_cost);
    w.put(r.final_time);
    w.put(r.order_a);
    w.put(r.order_b);
    w.put(r.message);
  }
  static void read(Reader& in, baleka::StudyOutcome& r) {
    in.get(r.order);
    in.get(r.gait);
    in.get(r.acceleration);
    in.get(r.torque_cost);
    in.get(r.final_time);
    in.get(r.order_a);
    in.get(r.order_b);
    in.get(r.message);
  }
};
