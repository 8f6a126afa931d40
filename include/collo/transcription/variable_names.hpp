// SPDX-License-Identifier: MIT
#pragma once
// The name of an NLP variable in the user's terms: the handle a user would write and where it
// sits, "q[3] at node 12, point 2", "the step variable h[4] (interval 4)", "the final time T".
// Every message about a variable after transcription uses it (the worst-violation report, the
// guess check, the coupling constraints' own checks), so no message shows a bare NLP index.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "collo/solution.hpp"
#include "collo/transcription/formulation.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/layout.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

namespace detail {

/// The names of a problem type's NLP variables on `layout` (see the opening comment).
template <class Problem>
std::function<std::string(int)> variable_names(const VariableLayout& layout, const Grid& grid) {
  constexpr int nx = Problem::nx, nw = Problem::nw;
  // One name per entry of a point vector [x, w]: the most specific handle that maps there.
  const PointMap map = Problem::Handles::point_map();
  std::vector<std::string> names(nx + nw);
  for (Part part : {Part::q, Part::qd, Part::qdd, Part::u, Part::f, Part::a, Part::x, Part::rate})
    for (std::size_t i = 0; i < map.parts[static_cast<int>(part)].size(); ++i) {
      std::string& name = names[map.parts[static_cast<int>(part)][i]];
      if (name.empty()) name = Variable{part, static_cast<int>(i)}.describe();
    }
  for (std::size_t b = 0; b < map.block_names.size(); ++b)
    for (std::size_t i = 0; i < map.block_columns[b].size(); ++i)
      names[map.block_columns[b][i]] = map.block_names[b] + "[" + std::to_string(i) + "]";
  const bool one_time_variable = grid.mesh().kind() == Mesh::Kind::free_final_time;
  return [names = std::move(names), layout, one_time_variable](int i) -> std::string {
    if (i < 0 || i >= layout.variables()) return "variable " + std::to_string(i);
    if (i >= layout.time(0))
      return one_time_variable ? std::string("the final time T")
                               : "the step variable h[" + std::to_string(i - layout.time(0)) +
                                     "] (interval " + std::to_string(i - layout.time(0)) + ")";
    if (i < layout.nx) return names[i] + " at node 0";
    const int r = i - layout.nx, per_point = layout.nx + layout.nw;
    const int k = r / per_point + 1, offset = r % per_point;
    const int entry = offset < layout.nx ? offset : offset + layout.derived_rates;
    return names[entry] + " at node " + std::to_string(layout.node_of(k)) + ", point " +
           std::to_string((k - 1) % layout.stages + 1);
  };
}

}  // namespace detail

/// The name of NLP variable `index` of `problem` ("q[3] at node 12, point 2"; "variable i" for
/// an index outside the NLP).
template <class Problem>
std::string describe_variable(const Problem& problem, int index) {
  const Grid& grid = problem.grid();
  const VariableLayout layout =
      Problem::Handles::layout_of(grid.intervals(), grid.mesh().time_variables(), grid.stages(),
                                  problem.formulation() == Formulation::differential);
  return detail::variable_names<Problem>(layout, grid)(index);
}

}  // namespace collo
