// SPDX-License-Identifier: MIT
#pragma once
// Bounds on a whole part of a second-order policy's stage variables at once, entry by entry as
// problem.bound(var::qdd(i), ...) would set them:
//
//   collo::bound_forces(problem, f_min, f_max);              // every force, every point
//   collo::bound_accelerations(problem, -a_max, a_max, NodeRange::from(3));

#include <source_location>

#include "collo/error.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/problem.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {
namespace detail {
template <class Problem, class L, class U>
void bound_part(Problem& problem, Variable (*handle)(int), int size, const L& lower, const U& upper,
                NodeRange nodes, const char* what, const std::source_location& where) {
  check_bounds(lower, upper, size, what, where);
  for (int i = 0; i < size; ++i) problem.bound(handle(i), lower[i], upper[i], nodes, where);
}
}  // namespace detail

/// Bounds on the accelerations qdd (lifted formulation only: the differential one holds qdd as
/// the forward dynamics, not as variables).
template <class Problem, class L, class U>
requires Problem::Layout::second_order void bound_accelerations(
    Problem& problem, const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
    NodeRange nodes = NodeRange::all(),
    std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, problem.formulation() == Formulation::lifted,
                 "bound_accelerations: the differential formulation does not hold qdd as "
                 "variables (it is the forward dynamics M(q)^-1 (-r(q, qd, 0, u, f))); to bound "
                 "it, construct the problem with collo::Formulation::lifted");
  detail::bound_part(problem, var::qdd, Problem::Layout::nq, lower, upper, nodes,
                     "acceleration bounds", where);
}

/// Bounds on the force variables f.
template <class Problem, class L, class U>
requires Problem::Layout::second_order void bound_forces(
    Problem& problem, const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
    NodeRange nodes = NodeRange::all(),
    std::source_location where = std::source_location::current()) {
  detail::bound_part(problem, var::f, Problem::nf, lower, upper, nodes, "force bounds", where);
}

/// Bounds on the policy's auxiliary variables a.
template <class Problem, class L, class U>
requires Problem::Layout::second_order void bound_auxiliary(
    Problem& problem, const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
    NodeRange nodes = NodeRange::all(),
    std::source_location where = std::source_location::current()) {
  detail::bound_part(problem, var::a, Problem::Layout::policy_na, lower, upper, nodes,
                     "auxiliary bounds", where);
}

}  // namespace collo
