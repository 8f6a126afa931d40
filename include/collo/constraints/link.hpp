// SPDX-License-Identifier: MIT
#pragma once
// Equalities between stage variables at different points:
//
//   collo::link(problem, u(T_A), 5, u(T_B), 12);   // T_A over node 5 = T_B over node 12
//   collo::piecewise_constant_controls(problem);   // u constant over each interval
//
// The dissertation's torque transition (eq. 36) is a list of links; a model that indexes its
// inputs by node only (Pyomo's) has piecewise-constant controls.

#include <source_location>

#include "collo/constraints/linear.hpp"
#include "collo/error.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

/// Stage variable `a` at every collocation point of node `node_a` equals stage variable `b` at
/// the same collocation point of node `node_b` (nodes 1..N).
template <class Problem>
void link(Problem& problem, Variable a, int node_a, Variable b, int node_b,
          std::source_location where = std::source_location::current()) {
  const Grid& grid = problem.grid();
  for (int node : {node_a, node_b})
    COLLO_CHECK_AT(
        where, node >= 1 && node <= grid.intervals(),
        "link: node " << node << " is out of range (expected 1.." << grid.intervals() << ")");
  for (const Variable& v : {a, b})
    COLLO_CHECK_AT(where, Problem::position(v, where) >= Problem::nx,
                   "link: " << v.describe() << " is a state (expected a stage variable)");
  for (int p = 1; p <= grid.stages(); ++p)
    add_linear_constraint(problem,
                          {problem.variable(a, grid.point(node_a - 1, p), where),
                           problem.variable(b, grid.point(node_b - 1, p), where)},
                          {1.0, -1.0}, 0.0, 0.0, 0.0, where);
}

/// Controls held constant over each interval (one value per node): u at every collocation point
/// equals u at the interval's end. A cost or constraint evaluated at node points then sees every
/// control value there is.
template <class Problem>
void piecewise_constant_controls(Problem& problem,
                                 std::source_location where = std::source_location::current()) {
  const Grid& grid = problem.grid();
  for (int n = 0; n < grid.intervals(); ++n)
    for (int p = 1; p < grid.stages(); ++p)
      for (int i = 0; i < Problem::nu; ++i)
        add_linear_constraint(problem,
                              {problem.variable(var::u(i), grid.point(n, p), where),
                               problem.variable(var::u(i), grid.point(n, grid.stages()), where)},
                              {1.0, -1.0}, 0.0, 0.0, 0.0, where);
}

}  // namespace collo
