// SPDX-License-Identifier: MIT
#pragma once
// A bound on how fast a stage variable (a control, force or auxiliary variable) may change
// between consecutive collocation points:
//
//   |w_k - w_{k-1}| <= max_rate (t_k - t_{k-1}),   k = 2 .. N K
//
// t_k - t_{k-1} = step_n (c_j - c_{j-1}) within interval n (c_0 = 0: the first point of an
// interval follows the previous interval's last one), with step_n = scale(n) * v and v the mesh's
// time variable, so each side is one linear row even on a variable mesh. Use it for an actuator's
// slew rate or a contact force's loading rate:
//
//   collo::add_rate_limit(problem, collo::var::f(GRF_Y), 4e4);
//
// Point 0 has no stage variables (Radau IIA has no collocation point at t = 0), so the first
// point's value is not limited against anything.

#include <algorithm>
#include <cmath>
#include <limits>
#include <source_location>

#include "collo/constraints/linear.hpp"
#include "collo/error.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

/// Adds the two rows of |w_k - w_{k-1}| <= max_rate (t_k - t_{k-1}) for the stage variable `w`
/// (a control, force or block entry: var::u(i), var::f(i), ...) at every pair of consecutive
/// collocation points whose later point lies in `nodes`.
template <class Problem>
void add_rate_limit(Problem& problem, Variable w, double max_rate,
                    NodeRange nodes = NodeRange::all(),
                    std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, std::isfinite(max_rate) && max_rate > 0,
                 "rate limit is " << max_rate << " (expected a finite value > 0)");
  COLLO_CHECK_AT(where, Problem::position(w, where) >= Problem::nx,
                 "rate limit: " << w.describe() << " is a state (expected a stage variable)");
  const Grid& grid = problem.grid();
  const int last = std::min(nodes.last, grid.intervals());
  for (int n = 0; n < grid.intervals(); ++n) {
    if (n + 1 < nodes.first || n + 1 > last) continue;
    for (int j = 1; j <= grid.stages(); ++j) {
      const int point = grid.point(n, j);
      if (point < 2) continue;
      const Step dt = grid.substep(n, j);
      const int now = problem.variable(w, point, where),
                before = problem.variable(w, point - 1, where);
      const double span = max_rate * dt.scale;  // times v, the time variable
      if (dt.variable < 0) {
        add_linear_constraint(problem, {now, before}, {1.0, -1.0}, -span, span, 0.0, where);
      } else {
        const double inf = std::numeric_limits<double>::infinity();
        add_linear_constraint(problem, {now, before, dt.variable}, {1.0, -1.0, -span}, -inf, 0.0,
                              0.0, where);
        add_linear_constraint(problem, {now, before, dt.variable}, {1.0, -1.0, span}, 0.0, inf, 0.0,
                              where);
      }
    }
  }
}

}  // namespace collo
