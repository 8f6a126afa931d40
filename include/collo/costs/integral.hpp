// SPDX-License-Identifier: MIT
#pragma once
// IntegralCost: the integral over the horizon of L(reads...), by a quadrature over the
// collocation points.
//
//   problem.add_cost(collo::IntegralCost(collo::reads(var::u(0)), [](const auto& u) { return u * u;
//   }));
//
// L takes the declared reads' values in order (as a path constraint does) and returns one scalar;
// it is differentiated with the width of its reads plus the interval's step.
// Tutorial: docs/tutorial.md, steps 3 and 5.

#include <array>
#include <cstddef>
#include <memory>
#include <source_location>
#include <utility>

#include "collo/nlp/ad_block_set.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/point_function.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

enum class Quadrature {
  integrator,   ///< sum_n h_n sum_j b_j L(n, j): the integrator's own quadrature
  node_points,  ///< sum_n h_n L(n, K): interval ends only (the dissertation's eqs. 29-30)
};

namespace detail {
/// One quadrature point's share of an IntegralCost as a local function of [reads..., v_n]:
/// p * v_n * L(reads...), p = scale_n * b_j (the step's scale times the quadrature weight).
template <std::size_t N, class L>
struct IntegralCostTerm {
  L integrand;  ///< the user's integrand
  template <class Z, class Out>
  void operator()(const Z& z, double weight, Out& out) const {
    out[0] = weight * z[N] * call_with_reads<N>(integrand, z);
  }
};
}  // namespace detail

/// The integral of L(reads...) over the horizon (see the opening comment).
template <std::size_t N, class L>
requires detail::CallableWithReads<L, N>
class IntegralCost {
 public:
  /// L is called with the reads' values in order and returns one scalar.
  IntegralCost(Reads<N> reads, L integrand, Quadrature quadrature = Quadrature::integrator,
               std::source_location where = std::source_location::current())
      : reads_(reads), integrand_(std::move(integrand)), quadrature_(quadrature), where_(where) {}

  /// Adds the cost to `problem` (called by OptimalControlProblem::add_cost).
  template <class Problem>
  void attach(Problem& problem) const {
    constexpr int W = static_cast<int>(N) + 1;  // the reads and the step variable
    using Set = nlp::AdBlockSet<W, 1, detail::IntegralCostTerm<N, L>>;
    auto set = std::make_shared<Set>(Set::cost(detail::IntegralCostTerm<N, L>{integrand_}));
    const Grid& grid = problem.grid();
    const Eigen::VectorXd& b = grid.tableau().b;
    const int K = grid.stages();
    for (int n = 0; n < grid.intervals(); ++n)
      for (int j = 1; j <= K; ++j) {
        if (quadrature_ == Quadrature::node_points && j != K) continue;
        nlp::BlockInputs<W> in;
        const std::array<int, N> at = problem.variable(reads_, grid.point(n, j), where_);
        for (std::size_t i = 0; i < N; ++i) in.variable[i] = at[i];
        const Step h = grid.step(n);
        in.variable[W - 1] = h.variable;
        in.constant[W - 1] = 1.0;
        in.parameter = h.scale * (quadrature_ == Quadrature::node_points ? 1.0 : b[j - 1]);
        set->add(in);
      }
    problem.add_component(set, "integral cost");
  }

 private:
  Reads<N> reads_;
  L integrand_;
  Quadrature quadrature_;
  std::source_location where_;  ///< where this cost was made, for the checks at attach()
};

}  // namespace collo
