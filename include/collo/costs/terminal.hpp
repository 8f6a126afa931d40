// SPDX-License-Identifier: MIT
#pragma once
// TerminalCost: phi(x_N), a function of the final state, called as phi(const Vector<T, nx>&)
// returning T.

#include <memory>
#include <utility>

#include "collo/nlp/ad_block_set.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

namespace detail {
/// A TerminalCost as a local function of the final state: phi(x_N).
template <class Phi>
struct TerminalCostTerm {
  Phi phi;  ///< the user's terminal cost
  template <class Z, class Out>
  void operator()(const Z& z, double, Out& out) const {
    out[0] = phi(z);
  }
};
}  // namespace detail

/// phi(x_N), a cost on the final state (see the opening comment).
template <class Phi>
class TerminalCost {
 public:
  /// phi(const Vector<T, nx>&) returns T.
  explicit TerminalCost(Phi phi) : phi_(std::move(phi)) {}

  /// Adds the cost to `problem` (called by OptimalControlProblem::add_cost).
  template <class Problem>
  void attach(Problem& problem) const {
    constexpr int nx = Problem::nx;
    using Set = nlp::AdBlockSet<nx, 1, detail::TerminalCostTerm<Phi>>;
    auto set = std::make_shared<Set>(Set::cost(detail::TerminalCostTerm<Phi>{phi_}));
    nlp::BlockInputs<nx> in;
    const int last = problem.grid().last_point();
    for (int i = 0; i < nx; ++i) in.variable[i] = problem.variable(var::x(i), last);
    set->add(in);
    problem.add_component(set, "terminal cost");
  }

 private:
  Phi phi_;
};

}  // namespace collo
