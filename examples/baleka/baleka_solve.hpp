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

/// Ipopt settings for Baleka: the adaptive barrier update (Ipopt's monotone default stalls on the
/// complementarity constraints; measured in docs/baleka.md) and the dissertation's 1e-6 tolerance.
inline collo::IpoptOptions ipopt_options(int max_iterations = 1000, int print_level = 0) {
  collo::IpoptOptions o;
  o.tol = 1e-6;
  o.max_iter = max_iterations;
  o.print_level = print_level;
  o.string_options["mu_strategy"] = "adaptive";
  return o;
}

inline StagedResult solve_task(const Model& model, Task task, ProblemOptions options,
                               const collo::IpoptOptions& ipopt) {
  StagedResult r;
  if (task == Task::leg_rotation) {
    // The feet stay in the air (from 0.7 m they fall about 0.44 m in TT = 0.3 s), so the contact
    // order is known: flight at every node, J_GP = 0, and one stage. With the complementarity
    // rows kept (every product degenerate at zero force), Ipopt hit its iteration limit once
    // the torques were held per node (docs/baleka.md).
    options.schedule_a = collo::contact::Schedule(options.nodes + 1, false);
    options.schedule_b = collo::contact::Schedule(options.nodes + 1, false);
    options.cost = Cost::penalty_and_torque;
    r.penalty.status = collo::SolveStatus::success;
    r.penalty.solver_status = "skipped";
    r.final = collo::solve(make_task(model, task, options), ipopt);
    return r;
  }
  options.cost = Cost::penalty;
  r.penalty = collo::solve(make_task(model, task, options), ipopt);
  options.cost = Cost::penalty_and_torque;
  Problem second = make_task(model, task, options);
  if (r.penalty.primal.size() > 0) second.set_guess(r.penalty);
  r.final = collo::solve(second, ipopt);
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
