// SPDX-License-Identifier: MIT
#pragma once
// How a first-order policy's dynamics enter the NLP: two transcriptions of the same problem.
//
//   lifted        every collocation point holds xdot as a variable; the defects are linear in it,
//                 x[n,p] - x[n,0] - h_n sum_j A_pj xdot[n,j] = 0 (defects.hpp), and separate rows
//                 xdot - f(x, u) = 0 tie it to the dynamics at each point;
//   differential  no xdot variables; the defects call f directly (differential_defects.hpp),
//                 x[n,p] - x[n,0] - h_n sum_j A_pj f(x[n,j], u[n,j]) = 0.
//
// Both have the same optimum; the differential form has nx fewer variables and rows per
// collocation point and, on the cart-pole swing-up, needs fewer Ipopt iterations and less time
// (docs/architecture.md, "Two transcriptions of first-order dynamics"), so it is the default for
// first-order policies. In the differential form
// var::rate(i) names no variable: bounds and constraints on it are refused (use the lifted form),
// and Solution::stage reports xdot as f(x, u). Second-order policies are always lifted: their
// accelerations are variables of the implicit residual r(q, qd, qdd, u, f) = 0.

#include "collo/model/policy.hpp"

namespace collo {

/// How a first-order policy's dynamics enter the NLP (see the file comment).
enum class Formulation {
  lifted,       ///< xdot a variable at every collocation point, with rows xdot - f(x, u) = 0
  differential  ///< no xdot variables: the defects evaluate f(x, u) directly
};

/// The formulation a problem of this policy gets unless told otherwise: differential for a
/// first-order policy (fewer iterations and less time on the cart-pole), lifted for a second-order
/// one (its only form).
template <class Policy>
inline constexpr Formulation default_formulation =
    FirstOrderPolicy<Policy> ? Formulation::differential : Formulation::lifted;

/// "lifted" or "differential".
inline const char* to_string(Formulation f) {
  return f == Formulation::differential ? "differential" : "lifted";
}

}  // namespace collo
