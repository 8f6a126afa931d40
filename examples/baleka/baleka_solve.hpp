// SPDX-License-Identifier: MIT
#pragma once
// Solving a Baleka II task with the dissertation's two-stage warm start (5.1.5): penalty only,
// then penalty and torque from the first solution.

#include <collo/solvers/ipopt.hpp>

#include "baleka_tasks.hpp"

namespace baleka {

struct StagedResult {
  collo::Solution penalty;  ///< stage 1: J_GP only
  collo::Solution final;    ///< stage 2: J_GP + J_T, warm-started from stage 1
};

/// Ipopt settings for Baleka: the dissertation's 1e-6 tolerance. The barrier strategy is chosen
/// per problem by with_barrier() unless the caller sets "mu_strategy" here.
inline collo::IpoptOptions ipopt_options(int max_iterations = 1000, int print_level = 0) {
  collo::IpoptOptions o;
  o.tol = 1e-6;
  o.max_iter = max_iterations;
  o.print_level = print_level;
  return o;
}

/// Ipopt's barrier-parameter update, chosen per problem by measurement (docs/benchmarks.md):
/// with complementarity (contact order unknown) the monotone default stalls; a gait with a known
/// contact order (smooth constraints) converges with monotone (1.5 m/s: 83 iterations, 10 s)
/// where the adaptive update wanders (399-518 iterations, 76 s); the acceleration is the other
/// way round (adaptive 47 iterations; monotone Infeasible_Problem_Detected after 514).
enum class Barrier { monotone, adaptive };

/// `o` with that barrier update, unless the caller set "mu_strategy" already.
inline collo::IpoptOptions with_barrier(collo::IpoptOptions o, Barrier barrier) {
  o.string_options.try_emplace("mu_strategy",
                               barrier == Barrier::monotone ? "monotone" : "adaptive");
  return o;
}

inline StagedResult solve_task(const Model& model, Task task, ProblemOptions options,
                               const collo::IpoptOptions& ipopt) {
  StagedResult r;
  if (task == Task::leg_rotation || task == Task::low_drop) {
    // The contact order is known, so J_GP = 0 and one stage. Leg rotation: the feet stay in the
    // air (from 0.7 m they fall about 0.44 m in TT = 0.3 s); with the complementarity rows kept
    // (every product degenerate at zero force), Ipopt hit its iteration limit once the torques
    // were held per node (docs/baleka.md). Low drop: flight, then the impact (make_task).
    if (task == Task::leg_rotation) {
      options.schedule_a = collo::contact::Schedule(options.nodes + 1, false);
      options.schedule_b = collo::contact::Schedule(options.nodes + 1, false);
    }
    options.cost = Cost::penalty_and_torque;
    r.penalty.status = collo::SolveStatus::success;
    r.penalty.solver_status = "skipped";
    r.final = collo::solve(make_task(model, task, options), with_barrier(ipopt, Barrier::adaptive));
    return r;
  }
  options.cost = Cost::penalty;
  const collo::IpoptOptions complementarity = with_barrier(ipopt, Barrier::adaptive);
  r.penalty = collo::solve(make_task(model, task, options), complementarity);
  options.cost = Cost::penalty_and_torque;
  Problem second = make_task(model, task, options);
  if (r.penalty.primal.size() > 0) second.set_guess(r.penalty);
  r.final = collo::solve(second, complementarity);
  return r;
}

/// Foot positions (PF_x, PF_y) of legs A and B at every point of a solution.
inline Eigen::MatrixXd foot_positions(const Model& model, const collo::Solution& s) {
  const Kinematics& k = model.kinematics();
  Eigen::MatrixXd feet(s.x.rows(), 4);
  for (int i = 0; i < s.x.rows(); ++i) {
    const Eigen::VectorXd q = s.x.row(i).head(12).transpose();
    feet.block<1, 2>(i, 0) =
        k.foot(q[XB], q[YB], q[kLegA.ur], q[kLegA.lr], q[kLegA.deflection]).transpose();
    feet.block<1, 2>(i, 2) =
        k.foot(q[XB], q[YB], q[kLegB.ur], q[kLegB.lr], q[kLegB.deflection]).transpose();
  }
  return feet;
}

}  // namespace baleka
