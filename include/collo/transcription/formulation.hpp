// SPDX-License-Identifier: MIT
#pragma once
// How a policy's dynamics enter the NLP: two transcriptions of the same problem.
//
//   lifted        every collocation point holds the state's derivative as variables; the defects
//                 are linear in it, x[n,p] - x[n,0] - h_n sum_j A_pj xdot[n,j] = 0 (defects.hpp),
//                 and separate rows tie it to the dynamics at each point: xdot - f(x, u) = 0 for a
//                 first-order policy, the residual r(q, qd, qdd, u, f) = 0 for a second-order one
//                 (x = [q, qd], xdot = [qd, qdd], qdd variables; inverse dynamics);
//   differential  no derivative variables; the defects call the dynamics directly:
//                 x[n,p] - x[n,0] - h_n sum_j A_pj f(x[n,j], u[n,j]) = 0 (differential_defects.hpp)
//                 for a first-order policy, and for a second-order one the q defects stay linear in
//                 qd while the qd defects call the forward dynamics qdd = M(q)^{-1} (-r(q, qd, 0,
//                 u, f)) (forward_dynamics_defects.hpp; M and the bias from nq + 1 evaluations of
//                 the residual, solved by Cholesky).
//
// Both have the same optima (the NLPs are equivalent), though from one guess Ipopt can end in
// different local ones. For a first-order policy the differential form has nx fewer variables and
// rows per collocation point and, on the cart-pole swing-up, needs fewer Ipopt iterations and less
// time (docs/architecture.md, "Two transcriptions"), so it is its default. For a second-order
// policy the lifted form stays the default: the forward dynamics couple every input of a stage
// point through M^{-1} (2.5 times the Jacobian nonzeros on Baleka) and, from a poor guess,
// converge less reliably (the two-rod cart-pendulum fails from the linear guess); on the Baleka
// gaits they took fewer iterations at two of three speeds (docs/benchmarks.md, issue 19, item 5).
// In the differential form the derivative's handles name no variable: var::rate(i) of a
// first-order policy, var::qdd(i) (and var::rate of a qd) of a second-order one; bounds,
// constraints and costs on them are refused (use the lifted form), and Solution::stage reports
// them as f(x, u) or the forward dynamics.

#include "collo/model/policy.hpp"

namespace collo {

/// How a policy's dynamics enter the NLP (see the file comment).
enum class Formulation {
  lifted,       ///< xdot (qdd) variables at every collocation point, with rows for the dynamics
  differential  ///< no xdot (qdd) variables: the defects evaluate f(x, u) (the forward dynamics)
};

/// The formulation a problem of this policy gets unless told otherwise: differential for a
/// first-order policy (fewer iterations and less time on the cart-pole), lifted for a second-order
/// one (sparse residual rows; docs/benchmarks.md, issue 19).
template <class Policy>
inline constexpr Formulation default_formulation =
    FirstOrderPolicy<Policy> ? Formulation::differential : Formulation::lifted;

/// "lifted" or "differential".
inline const char* to_string(Formulation f) {
  return f == Formulation::differential ? "differential" : "lifted";
}

}  // namespace collo
