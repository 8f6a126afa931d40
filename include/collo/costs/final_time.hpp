// SPDX-License-Identifier: MIT
#pragma once
// FinalTime: weight * t_N, for minimum-time problems on a variable or free-final-time mesh.
//
//   problem.add_cost(collo::FinalTime(1.0));

#include <cmath>

#include "collo/error.hpp"

namespace collo {

class FinalTime {
 public:
  explicit FinalTime(double weight = 1.0) : weight_(weight) {}
  template <class Problem>
  void attach(Problem& problem) const {
    problem.add_final_time_cost(weight_);
  }

 private:
  double weight_;
};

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

/// IntegralCost: int L(point) dt for a custom integrand L(const Point<T>&) -> T.
template <class L>
class IntegralCost {
 public:
  explicit IntegralCost(L integrand) : integrand_(std::move(integrand)) {}
  template <class Problem>
  void attach(Problem& problem) const {
    problem.add_integral_cost(integrand_);
  }

 private:
  L integrand_;
};

}  // namespace collo
