// SPDX-License-Identifier: MIT
#pragma once
// The validation tasks of the dissertation's section 5.2 (high drop, low drop, leg rotation), set
// up and solved with the two-stage warm start of 5.1.5 (baleka_solve.hpp).
//
//   baleka::ProblemOptions o;  // the task family's options: integrator, N, fixed steps
//   baleka::StagedResult r = baleka::solve_task(model, baleka::Task::high_drop, o, ipopt);

#include <string>

#include "baleka_pose.hpp"
#include "baleka_solve.hpp"

namespace baleka {

enum class Task { high_drop, low_drop, leg_rotation };

/// Nodes of the low drop after the touchdown (feet on the ground).
inline constexpr int kImpactNodes = 2;

struct TaskSetup {
  const char* name;
  double body_height;  ///< y_b at release [m]
  double foot_x;       ///< PF_x of both feet [m]
  double foot_y;       ///< PF_y of both feet [m]
  double duration;     ///< TT [s]
  int nodes;           ///< N (Radau; the dissertation's value)
  bool torque_free;    ///< torques are decision variables (else fixed at zero)
};

inline TaskSetup setup_of(Task task) {
  switch (task) {
    case Task::high_drop:
      return {"high-drop", 0.95, 0.0, 0.7, 0.3, 50, false};
    case Task::low_drop:
      return {"low-drop", 0.5, 0.0, 0.3, 0.3, 20, false};
    case Task::leg_rotation:
      return {"leg-rotation", 0.95, 0.1, 0.7, 0.3, 30, true};
  }
  return {"", 0, 0, 0, 0, 0, false};
}

/// The initial state of a task: at rest, body at (0, y_b), both feet at (PF_x, PF_y).
inline Eigen::VectorXd initial_state(const Model& model, const TaskSetup& setup) {
  return rest_state(model.kinematics(), 0.0, setup.body_height, setup.foot_x, setup.foot_y);
}

/// A validation task as an optimal control problem with the given cost.
inline Problem make_task(const Model& model, Task task, ProblemOptions options) {
  const TaskSetup setup = setup_of(task);
  options.duration = setup.duration;
  if (task == Task::low_drop) {
    // Through touchdown into the impact: the feet fall freely, then stand on the ground (no slip,
    // forces in the friction cone) over the last kImpactNodes nodes; the free steps (eq. 13)
    // place the touchdown. With zero torque the motor joints are free and a five-bar leg carries
    // no static load, so after the impact the legs fold and the body falls on: a horizon pinned
    // to TT would end with the knees and sole springs past their limits. A few nodes after
    // touchdown it is feasible, and the impulse that stops the feet is the impact of 5.2.2
    // (docs/baleka.md, "Low drop"). Complementarity found the same touchdown with Backward Euler
    // but did not converge reliably through the impact (Radau-2, N = 20: iteration limit).
    options.schedule_a = collo::contact::Schedule(options.nodes + 1, false);
    for (int n = std::max(1, options.nodes - kImpactNodes + 1); n <= options.nodes; ++n)
      (*options.schedule_a)[n] = true;
    options.schedule_b = options.schedule_a;
  }
  Problem problem = make_problem(model, options);
  const Eigen::VectorXd x0 = initial_state(model, setup);
  problem.fix_initial_state(x0);
  problem.guess_linear(x0, x0);
  if (!setup.torque_free)
    problem.bound_controls(collo::Vector<double, Model::nu>::Zero(),
                           collo::Vector<double, Model::nu>::Zero());

  if (task == Task::leg_rotation) {
    // Terminal requirement of 5.2.3: PF_xA < -0.05 m and PF_xB > 0.05 m.
    const Kinematics k = model.kinematics();
    using namespace collo::var;
    const double inf = std::numeric_limits<double>::infinity();
    collo::add_final_constraint(
        problem,
        collo::reads(q(XB), q(YB), q(kLegA.ur), q(kLegA.lr), q(kLegA.deflection), q(kLegB.ur),
                     q(kLegB.lr), q(kLegB.deflection)),
        [k](const auto& xb, const auto& yb, const auto& ur_a, const auto& lr_a, const auto& d_a,
            const auto& ur_b, const auto& lr_b, const auto& d_b) {
          using S = std::decay_t<decltype(xb)>;
          return Kinematics::Vector2<S>(k.foot(xb, yb, ur_a, lr_a, d_a)[0],
                                        k.foot(xb, yb, ur_b, lr_b, d_b)[0]);
        },
        Eigen::Vector2d(-inf, 0.05), Eigen::Vector2d(-0.05, inf));
  }
  return problem;
}

/// A task's solve. Leg rotation and low drop have a known contact order, so J_GP = 0 and one
/// stage. Leg rotation: the feet stay in the air (from 0.7 m they fall about 0.44 m in TT = 0.3
/// s); with the complementarity rows kept (every product degenerate at zero force), Ipopt hit its
/// iteration limit once the torques were held per node (docs/baleka.md). Low drop: flight, then
/// the impact (make_task). The high drop finds its contact by complementarity: two stages.
inline StagedResult solve_task(const Model& model, Task task, ProblemOptions options,
                               const collo::IpoptOptions& ipopt) {
  if (task == Task::leg_rotation) {
    options.schedule_a = collo::contact::Schedule(options.nodes + 1, false);
    options.schedule_b = collo::contact::Schedule(options.nodes + 1, false);
  }
  return solve_two_stage(
      [&](Cost cost) {
        options.cost = cost;
        return make_task(model, task, options);
      },
      {.ipopt = ipopt,
       .barrier = Barrier::adaptive_filter,
       .penalty_stage = task == Task::high_drop});
}

}  // namespace baleka
