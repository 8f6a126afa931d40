// SPDX-License-Identifier: MIT
#pragma once
// Handles to places: where a handle (variables.hpp) lives in a point vector [x, w] of a problem
// with blocks Blocks..., and the same as data (PointMap) for a decoded solution.
//
//   using H = collo::detail::HandleMap<Layout, SlacksA, SlacksB>;
//   H::position(var::in<SlacksB>(2));  // nx + Layout::block_offset + SlacksA::width + 2
//
// The problem's position(), the solutions' point maps and trajectory_guess() all ask this one
// map, so a handle means the same place everywhere.

#include <array>
#include <cstddef>
#include <limits>
#include <source_location>
#include <type_traits>
#include <vector>

#include "collo/error.hpp"
#include "collo/nlp/ad_block_set.hpp"
#include "collo/solution.hpp"
#include "collo/transcription/layout.hpp"
#include "collo/transcription/variables.hpp"

namespace collo::detail {

template <class B, class... Blocks>
constexpr int block_offset_of() {
  int offset = 0;
  bool found = false;
  ((found = found || std::is_same_v<B, Blocks>, offset += found ? 0 : Blocks::width), ...);
  return found ? offset : -1;
}

/// Handles of a point layout with blocks Blocks... (in declaration order after the policy's
/// stage variables).
template <class Layout, class... Blocks>
struct HandleMap {
  static constexpr int nx = Layout::nx;

  /// The position of v in the point vector [x, w] (the blocks' entries after the policy's).
  static int position(const Variable& v, const std::source_location& where) {
    if (v.part != Part::block) {
      try {
        return Layout::position(v);
      } catch (const Error& e) {
        throw Error(e.reason(), where);
      }
    }
    int offset = -1, width = 0;
    ((v.block == &block_identity<Blocks>
          ? (offset = block_offset_of<Blocks, Blocks...>(), width = Blocks::width)
          : 0),
     ...);
    COLLO_CHECK_AT(where, offset >= 0,
                   v.describe() << " names a block this problem does not declare "
                                   "(declare it as OptimalControlProblem<Policy, Block>)");
    COLLO_CHECK_AT(where, v.index >= 0 && v.index < width,
                   v.describe() << " is out of range (expected 0.." << width - 1 << ")");
    return nx + Layout::block_offset + offset + v.index;
  }

  /// position(v), for a v the NLP vector holds when the first `derived_rates` stage entries are
  /// derived (the differential formulation): var::rate(i) of a first-order policy is f_i(x, u),
  /// and var::qdd(i) (or var::rate of a qd) of a second-order one is the forward dynamics.
  static int stored_position(const Variable& v, int derived_rates,
                             const std::source_location& where) {
    const int e = position(v, where);
    if constexpr (Layout::second_order)
      COLLO_CHECK_AT(where, e < nx || e - nx >= derived_rates,
                     v.describe() << " is the acceleration qdd_" << e - nx
                                  << ", which the differential formulation does not hold as a "
                                     "variable (it is the forward dynamics M(q)^-1 (-r(q, qd, 0, "
                                     "u, f))); to bound, fix or read it, construct the problem "
                                     "with collo::Formulation::lifted");
    COLLO_CHECK_AT(where, e < nx || e - nx >= derived_rates,
                   v.describe() << " is the derivative of state " << e - nx
                                << ", which the differential formulation does not hold as a "
                                   "variable (it is f(x, u)); to bound, fix or read it, "
                                   "construct the problem with collo::Formulation::lifted");
    return e;
  }

  /// The NLP layout of a problem of this point layout; `differential`: the formulation derives
  /// the leading stage entries (xdot of a first-order policy, qdd of a second-order one).
  static VariableLayout layout_of(int intervals, int time_variables, int stages,
                                  bool differential) {
    VariableLayout layout;
    layout.nx = nx;
    if constexpr (Layout::second_order)
      layout.derived_rates = differential ? Layout::nq : 0;
    else
      layout.derived_rates = differential ? nx : 0;
    layout.nw = Layout::nw - layout.derived_rates;
    layout.stages = stages;
    layout.intervals = intervals;
    layout.time_count = time_variables;
    return layout;
  }

  /// Every variable of point k as an AD block's inputs, in [x, w] order; an entry the NLP vector
  /// does not hold reads as NaN (a whole-point view never exposes it).
  static nlp::BlockInputs<Layout::nx + Layout::nw> point_inputs(const VariableLayout& layout,
                                                                int k) {
    nlp::BlockInputs<Layout::nx + Layout::nw> in;
    for (int i = 0; i < nx; ++i) in.variable[i] = layout.state(k, i);
    for (int i = 0; i < Layout::nw; ++i) {
      in.variable[nx + i] = layout.stage_entry(k, i);
      in.constant[nx + i] = std::numeric_limits<double>::quiet_NaN();
    }
    return in;
  }

  /// stored_position of every read, each read once.
  template <std::size_t N>
  static std::array<int, N> stored_positions(const Reads<N>& reads, int derived_rates,
                                             const char* what, const std::source_location& where) {
    std::array<int, N> at{};
    for (std::size_t i = 0; i < N; ++i) {
      at[i] = stored_position(reads.variables[i], derived_rates, where);
      for (std::size_t j = 0; j < i; ++j)
        COLLO_CHECK_AT(where, at[j] != at[i],
                       what << " reads " << reads.variables[i].describe() << " twice");
    }
    return at;
  }

  /// Where each handle is in a decoded solution's columns [x, stage] (every stage entry, those
  /// the differential formulation derives included).
  static PointMap point_map() {
    PointMap map;
    for (Part part :
         {Part::x, Part::rate, Part::q, Part::qd, Part::qdd, Part::u, Part::f, Part::a}) {
      std::vector<int> columns;
      for (int i = 0; i < Layout::nx + Layout::nw; ++i) {
        try {
          columns.push_back(Layout::position(Variable{part, i}));
        } catch (const Error&) {
          break;  // past the part's size, or a part this kind of policy does not have
        }
      }
      map.parts.push_back(std::move(columns));
    }
    (map.block_names.push_back(Blocks::name), ...);
    (
        [&] {
          std::vector<int> columns;
          for (int i = 0; i < Blocks::width; ++i)
            columns.push_back(position(var::in<Blocks>(i), std::source_location::current()));
          map.block_columns.push_back(std::move(columns));
        }(),
        ...);
    return map;
  }
};

}  // namespace collo::detail
