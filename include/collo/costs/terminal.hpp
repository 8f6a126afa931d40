// SPDX-License-Identifier: MIT
#pragma once
// TerminalCost: phi(x_N), a function of the final state, called as phi(const Vector<T, nx>&)
// returning T.

#include <memory>
#include <utility>

#include "collo/nlp/ad_block_set.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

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
    auto local = [phi = phi_](const auto& z, double, auto& out) { out[0] = phi(z); };
    using Set = nlp::AdBlockSet<nx, 1, decltype(local)>;
    auto set = std::make_shared<Set>(Set::cost(local));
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
