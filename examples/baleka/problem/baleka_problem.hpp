// SPDX-License-Identifier: MIT
#pragma once
// The Baleka II optimal control problem: the model of baleka_model.hpp with the bounds and
// constraints of the dissertation's section 5.1 and the costs of 5.1.5.
//
//   bounds       knees 10-170 deg, |D| <= 0.01 m, |forces| <= 10 TM g (eq. 19), |T| <= 30 N m,
//                the boom's pitch inside its valid range (x_b is unbounded), h in [0.5, 1.2]
//   constraints  closed chains (eq. 27), foot below body (eq. 28), motor torque-speed line
//                (eqs. 20-22), through-contact complementarity (eqs. 23-26)
//   costs        J_GP = rho sum GP (eq. 29); J_T = sum hm h[n] |T|^2 / (g TM) (eq. 30), both at
//                node points; torques constant over each interval (one per node)

#include <collo/collo.hpp>
#include <collo/contact/complementarity.hpp>
#include <optional>

#include "baleka_model.hpp"

namespace baleka {

/// The feet's contact slacks are the contact model's own blocks, one per foot.
using SlacksA = collo::contact::Slacks<0>;
using SlacksB = collo::contact::Slacks<1>;
using Problem = collo::OptimalControlProblem<Policy, SlacksA, SlacksB>;

enum class Cost { penalty, penalty_and_torque };

/// Touchdown limits (docs/baleka.md, "Touchdown forces"): off (infinite) by default. Without
/// them a gait's foot lands at speed and the solver stops it with one node's impulse at the
/// eq. 19 force bound.
struct TouchdownLimits {
  /// Largest downward foot speed [m/s] at the points of the interval before each scheduled
  /// stance (needs a contact order).
  double max_foot_speed = std::numeric_limits<double>::infinity();
  /// Largest rate of change of GRF_y [N/s] between consecutive collocation points.
  double max_grf_rate = std::numeric_limits<double>::infinity();

  bool any() const { return std::isfinite(max_foot_speed) || std::isfinite(max_grf_rate); }
  /// Each limit the tighter of this one's and `other`'s.
  TouchdownLimits tightened(const TouchdownLimits& other) const {
    return {std::min(max_foot_speed, other.max_foot_speed),
            std::min(max_grf_rate, other.max_grf_rate)};
  }
  void check() const {
    COLLO_CHECK(max_foot_speed > 0 && max_grf_rate > 0,
                "touchdown limits: foot speed " << max_foot_speed << " m/s, GRF rate "
                                                << max_grf_rate << " N/s (expected > 0)");
  }
};

struct ProblemOptions {
  collo::ButcherTableau tableau = collo::radau_iia(2);
  int nodes = 50;
  double duration = 0.3;  ///< TT [s]
  double h_min = 0.5, h_max = 1.2;
  double h_guess = 1.0;      ///< the steps' initial value (also the guess's time scale)
  bool fixed_steps = false;  ///< true: h = 1 at every node
  Cost cost = Cost::penalty_and_torque;
  /// false when the initial point's closure already follows from other constraints (the gait's
  /// leg-swap periodicity maps it onto the final point's): a repeated equality makes the
  /// constraint Jacobian rank-deficient, which slows Ipopt badly.
  bool closure_at_start = true;
  /// A contact order per foot (entries 1..N): the smooth scheduled contact of
  /// collo::contact::add_scheduled_contact instead of the complementarity of eqs. 23-26.
  std::optional<collo::contact::Schedule> schedule_a{}, schedule_b{};
  /// GP_max of eq. 26, the bound on each complementarity product: the dissertation's 1e-6, or a
  /// larger one in the relaxation homotopy's early steps (baleka_solve.hpp, Homotopy).
  double complementarity_bound = 1e-6;
  TouchdownLimits touchdown{};
  /// lifted: qdd variables with the residual rows (the dissertation's); differential: the
  /// forward dynamics qdd = M(q)^-1 (-r(q, qd, 0, u, f)) in the defects (docs/benchmarks.md,
  /// issue 19).
  collo::Formulation formulation = collo::Formulation::lifted;
};

/// Contact points of the two feet, for collo::contact.
inline auto foot_a(const Model& m) {
  return m.foot_contact<0, kLegA.ur, kLegA.lr, kLegA.deflection>(GRF_A);
}
inline auto foot_b(const Model& m) {
  return m.foot_contact<1, kLegB.ur, kLegB.lr, kLegB.deflection>(GRF_B);
}

/// The problem with every bound, constraint and cost of section 5.1; boundary conditions are
/// the task's. Compiled once, in baleka_problem.cpp (library baleka_problem).
Problem make_problem(const Model& model, const ProblemOptions& o);

}  // namespace baleka

// The problem type is instantiated once, in baleka_instantiation.cpp: every other translation
// unit that includes this header (the program, its tests, bench_baleka) skips the model's
// derivatives, about 30 s of compile time each (docs/benchmarks.md, "Build and test time").
extern template class collo::OptimalControlProblem<baleka::Policy, baleka::SlacksA,
                                                   baleka::SlacksB>;
extern template class collo::Transcription<baleka::Problem>;
