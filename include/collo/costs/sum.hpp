// SPDX-License-Identifier: MIT
#pragma once
// SumCost: weight * the sum of L(reads...) over the collocation points (all, or the interval ends
// only), for a penalty that is a sum of variables rather than an integral (the Baleka
// dissertation's eq. 29).
//
//   problem.add_cost(collo::SumCost(collo::reads(var::in<Slacks>(0)), [](const auto& s) { return s;
//   }, 1e-3));

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <source_location>
#include <utility>

#include "collo/error.hpp"
#include "collo/nlp/ad_block_set.hpp"
#include "collo/transcription/point_function.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

namespace detail {
/// One point's share of a SumCost as a local function of its reads: p * term(reads...), p the
/// weight.
template <std::size_t N, class L>
struct SumCostTerm {
  L term;  ///< the user's term
  template <class Z, class Out>
  void operator()(const Z& z, double weight, Out& out) const {
    out[0] = weight * call_with_reads<N>(term, z);
  }
};
}  // namespace detail

/// weight * the sum over points of term(reads...) (see the opening comment).
template <std::size_t N, class L>
requires detail::CallableWithReads<L, N>
class SumCost {
 public:
  /// interval_ends_only: sum over the interval ends only, not every collocation point.
  SumCost(Reads<N> reads, L term, double weight, bool interval_ends_only = false,
          std::source_location where = std::source_location::current())
      : reads_(reads),
        term_(std::move(term)),
        weight_(weight),
        ends_only_(interval_ends_only),
        where_(where) {
    COLLO_CHECK_AT(where, std::isfinite(weight),
                   "sum cost weight is " << weight << " (expected finite)");
  }

  /// Adds the cost to `problem` (called by OptimalControlProblem::add_cost).
  template <class Problem>
  void attach(Problem& problem) const {
    constexpr int W = static_cast<int>(N);
    using Set = nlp::AdBlockSet<W, 1, detail::SumCostTerm<N, L>>;
    auto set = std::make_shared<Set>(Set::cost(detail::SumCostTerm<N, L>{term_}));
    const int K = problem.grid().stages();
    for (int k = 1; k < problem.grid().points(); ++k) {
      if (ends_only_ && (k - 1) % K != K - 1) continue;
      nlp::BlockInputs<W> in;
      const std::array<int, N> at = problem.variable(reads_, k, where_);
      for (std::size_t i = 0; i < N; ++i) in.variable[i] = at[i];
      in.parameter = weight_;
      set->add(in);
    }
    problem.add_component(set, "sum cost");
  }

 private:
  Reads<N> reads_;
  L term_;
  double weight_;
  bool ends_only_;
  std::source_location where_;  ///< where this cost was made, for the checks at attach()
};

}  // namespace collo
