// SPDX-License-Identifier: MIT
#pragma once
// Periodicity with a coordinate map: x_0[first] = x_N[last] for every pair. A symmetric gait
// solved over half a cycle maps each leg's states to the other leg's (the dissertation's eq. 35);
// the identity pair (i, i) is plain periodicity.
//
//   collo::add_periodicity(problem, {{q(LEG_L), q(LEG_R)}, {q(LEG_R), q(LEG_L)}});

#include <source_location>
#include <utility>
#include <vector>

#include "collo/constraints/linear.hpp"
#include "collo/error.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

/// x_0[first] = x_N[last] for every (first, last) pair of states.
template <class Problem>
void add_periodicity(Problem& problem, const std::vector<std::pair<Variable, Variable>>& first_last,
                     std::source_location where = std::source_location::current()) {
  const int last_point = problem.grid().last_point();
  for (const auto& [first, last] : first_last) {
    for (const Variable& v : {first, last})
      COLLO_CHECK_AT(where, Problem::position(v, where) < Problem::nx,
                     "periodicity: " << v.describe() << " is not a state");
    add_linear_constraint(
        problem, {problem.variable(first, 0, where), problem.variable(last, last_point, where)},
        {1.0, -1.0}, 0.0, 0.0, 0.0, where);
  }
}

}  // namespace collo
