// SPDX-License-Identifier: MIT
#pragma once
// Constraints on the ends of the horizon:
//
//   collo::add_final_constraint(problem, collo::reads(q(XB), q(YB)),
//                               [](const auto& x, const auto& y) { return x * x + y * y;
//                               }, 1.0, 1.0);
//   collo::add_boundary_constraint<2>(problem, [](const auto& x0, const auto& xN, auto& out) {...},
//                                     lower, upper);

#include <array>
#include <cstddef>
#include <memory>
#include <source_location>
#include <utility>

#include "collo/error.hpp"
#include "collo/nlp/ad_block_set.hpp"
#include "collo/transcription/point_function.hpp"
#include "collo/transcription/problem.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

/// lower <= g(reads...) <= upper at the final point only, for a g of states only; g takes the
/// reads' values in order and returns a scalar (double bounds) or M rows (Vector<double, M>).
template <class Problem, std::size_t N, class G, class B>
requires detail::CallableWithReads<G, N>
void add_final_constraint(Problem& problem, const Reads<N>& reads, G g, const B& lower,
                          const B& upper,
                          std::source_location where = std::source_location::current()) {
  constexpr int M = detail::rows_of<B>();
  const Vector<double, M> lo = detail::as_rows<M>(lower), hi = detail::as_rows<M>(upper);
  detail::check_bounds(lo, hi, M, "final constraint bounds", where);
  for (std::size_t i = 0; i < N; ++i) {
    COLLO_CHECK_AT(
        where, Problem::position(reads.variables[i], where) < Problem::nx,
        "final constraint reads " << reads.variables[i].describe() << " (expected a state)");
    for (std::size_t j = 0; j < i; ++j)
      COLLO_CHECK_AT(where,
                     Problem::position(reads.variables[j], where) !=
                         Problem::position(reads.variables[i], where),
                     "final constraint reads " << reads.variables[i].describe() << " twice");
  }
  using F = detail::PointFunction<N, M, G>;
  auto set = std::make_shared<nlp::AdBlockSet<static_cast<int>(N), M, F>>(F{std::move(g)}, lo, hi);
  const std::array<int, N> at = problem.variable(reads, problem.grid().last_point(), where);
  nlp::BlockInputs<static_cast<int>(N)> in;
  for (std::size_t i = 0; i < N; ++i) in.variable[i] = at[i];
  set->add(in);
  problem.add_component(set, "final constraint", where);
}

namespace detail {
/// A boundary constraint as a local function of [x_0, x_N]: b(x_0, x_N, out).
template <int nx, class Bf>
struct BoundaryFunction {
  Bf b;  ///< the user's boundary function
  template <class Z, class Out>
  void operator()(const Z& z, double, Out& out) const {
    using T = ScalarOf<Z>;
    const Vector<T, nx> x0 = z.template head<nx>(), xN = z.template tail<nx>();
    b(x0, xN, out);
  }
};
}  // namespace detail

/// lower <= b(x_0, x_N) <= upper; b is called as b(const Vector<T, nx>& x0, xN, Vector<T, M>&).
template <int M, class Problem, class Bf>
void add_boundary_constraint(Problem& problem, Bf b, const Vector<double, M>& lower,
                             const Vector<double, M>& upper,
                             std::source_location where = std::source_location::current()) {
  constexpr int nx = Problem::nx;
  detail::check_bounds(lower, upper, M, "boundary constraint bounds", where);
  using F = detail::BoundaryFunction<nx, Bf>;
  auto set = std::make_shared<nlp::AdBlockSet<2 * nx, M, F>>(F{std::move(b)}, lower, upper);
  nlp::BlockInputs<2 * nx> in;
  const int last = problem.grid().last_point();
  for (int i = 0; i < nx; ++i) {
    in.variable[i] = problem.variable(var::x(i), 0, where);
    in.variable[nx + i] = problem.variable(var::x(i), last, where);
  }
  set->add(in);
  problem.add_component(set, "boundary constraint", where);
}

}  // namespace collo
