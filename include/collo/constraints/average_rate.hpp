// SPDX-License-Identifier: MIT
#pragma once
// The average rate of a state over the horizon, (x_N[i] - x_0[i]) / t_N = rate, held as the
// linear row x_N[i] - x_0[i] - rate t_N = 0 (the dissertation's eq. 34 for the body's average
// speed; t_N > 0 on every mesh, so the two are the same).
//
//   collo::add_average_rate(problem, q(XB), 1.5);

#include <cmath>
#include <source_location>

#include "collo/constraints/linear.hpp"
#include "collo/error.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

/// (x_N[state] - x_0[state]) / t_N = rate.
template <class Problem>
void add_average_rate(Problem& problem, Variable state, double rate,
                      std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, Problem::position(state, where) < Problem::nx,
                 "average rate: " << state.describe() << " is not a state");
  COLLO_CHECK_AT(where, std::isfinite(rate), "average rate is " << rate << " (expected finite)");
  add_linear_constraint(problem,
                        {problem.variable(state, problem.grid().last_point(), where),
                         problem.variable(state, 0, where)},
                        {1.0, -1.0}, 0.0, 0.0, -rate, where);
}

}  // namespace collo
