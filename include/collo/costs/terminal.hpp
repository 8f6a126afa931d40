// SPDX-License-Identifier: MIT
#pragma once
// TerminalCost: a Mayer term phi(x_N) on the final state.
//
//   problem.add_cost(collo::TerminalCost([](const auto& x) { return x[0] * x[0]; }));

#include <utility>

namespace collo {

/// TerminalCost: phi(x_N); phi is generic over the scalar: `[](const auto& x) { return ...; }`.
template <class Phi>
class TerminalCost {
 public:
  explicit TerminalCost(Phi phi) : phi_(std::move(phi)) {}
  template <class Problem>
  void attach(Problem& problem) const {
    problem.add_terminal_cost(phi_);
  }

 private:
  Phi phi_;
};

}  // namespace collo
