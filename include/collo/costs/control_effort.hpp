// SPDX-License-Identifier: MIT
#pragma once
// ControlEffort: the integral of weighted squared controls, int sum_i w_i u_i^2 dt, by the
// integrator's own quadrature (the dissertation's torque cost, eq. 30, is this with w_i = 1).
//
//   problem.add_cost(collo::ControlEffort(1.0));            // the same weight on every control
//   problem.add_cost(collo::ControlEffort(Eigen::Vector2d(1.0, 0.1)));
// Tutorial: docs/tutorial.md, step 1.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <source_location>
#include <type_traits>

#include "collo/costs/integral.hpp"
#include "collo/error.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

/// The cost weight times the integral of u^T u (or of sum_i w_i u_i^2), by the integrator's
/// quadrature.
class ControlEffort {
 public:
  /// Every control with the same weight.
  explicit ControlEffort(double weight = 1.0,
                         std::source_location where = std::source_location::current())
      : uniform_(weight), where_(where) {
    COLLO_CHECK_AT(where, std::isfinite(weight) && weight >= 0,
                   "control effort weight is " << weight << " (expected finite and >= 0)");
  }
  /// Control i with weight weights[i] (one per control).
  explicit ControlEffort(Eigen::VectorXd weights,
                         std::source_location where = std::source_location::current())
      : weights_(std::move(weights)), where_(where) {
    for (int i = 0; i < weights_.size(); ++i)
      COLLO_CHECK_AT(
          where, std::isfinite(weights_[i]) && weights_[i] >= 0,
          "control effort weight " << i << " is " << weights_[i] << " (expected finite and >= 0)");
  }

  /// Adds the cost to `problem` (called by OptimalControlProblem::add_cost).
  template <class Problem>
  void attach(Problem& problem) const {
    constexpr int nu = Problem::nu;
    static_assert(nu >= 1, "collo: ControlEffort needs a policy with at least one control");
    Eigen::Matrix<double, nu, 1> w;
    if (weights_.size() == 0) {
      w.setConstant(uniform_);
    } else {
      // Reported at the line that made this ControlEffort: its weights are the wrong size.
      COLLO_CHECK_SIZE_AT(where_, weights_.size(), nu, "control effort weights");
      w = weights_;
    }
    std::array<Variable, nu> controls{};
    for (int i = 0; i < nu; ++i) controls[i] = var::u(i);
    problem.add_cost(IntegralCost(
        reads(controls),
        [w](const auto&... controls_at_point) {
          const std::array u{controls_at_point...};
          auto sum = w[0] * u[0] * u[0];
          for (int i = 1; i < nu; ++i) sum += w[i] * u[i] * u[i];
          return sum;
        },
        Quadrature::integrator, where_));
  }

 private:
  double uniform_ = 1.0;
  Eigen::VectorXd weights_;
  std::source_location where_;  ///< where this cost was made, for the check at attach()
};

}  // namespace collo
