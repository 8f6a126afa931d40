// SPDX-License-Identifier: MIT
#pragma once
// IntegralCost: int L(point) dt by the integrator's quadrature, for a custom integrand.
//
//   problem.add_cost(collo::IntegralCost([](const auto& p) { return p.x[0] * p.x[0]; }));

#include <utility>

namespace collo {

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
