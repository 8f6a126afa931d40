// SPDX-License-Identifier: MIT
#pragma once
// Zero-order-hold discretisation of a linear(ised) system: with u held over each step of dt,
//
//   xdot = A x + B u   becomes   x_{k+1} = Ad x_k + Bd u_k,
//   Ad = exp(A dt),  Bd = integral_0^dt exp(A s) ds B,
//
// both read off one matrix exponential, exp([A B; 0 0] dt) = [Ad Bd; 0 I] (Van Loan 1978).
// Used to turn a plan's continuous linearisation into the gains of a controller that runs at a
// fixed rate (control/lqr.hpp).

#include <Eigen/Core>
#include <cmath>
#include <source_location>
#include <unsupported/Eigen/MatrixFunctions>

#include "collo/error.hpp"

namespace collo::control {

/// A discrete-time linear system x_{k+1} = A x_k + B u_k.
struct DiscreteLinearSystem {
  Eigen::MatrixXd A;  ///< n x n state transition
  Eigen::MatrixXd B;  ///< n x m input matrix
};

/// The zero-order-hold discretisation of xdot = A x + B u over a step dt > 0. Throws collo::Error
/// when A is not square, B has another row count, dt is not positive and finite, or an entry is
/// not finite.
inline DiscreteLinearSystem zero_order_hold(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt,
    std::source_location where = std::source_location::current()) {
  const Eigen::Index n = A.rows(), m = B.cols();
  COLLO_CHECK_AT(where, A.cols() == n && n > 0,
                 "A is " << A.rows() << " x " << A.cols() << " (expected square, n >= 1)");
  COLLO_CHECK_AT(where, B.rows() == n, "B has " << B.rows() << " rows (expected A's " << n << ")");
  COLLO_CHECK_AT(where, std::isfinite(dt) && dt > 0, "dt is " << dt << " (expected > 0)");
  COLLO_CHECK_AT(where, A.allFinite() && B.allFinite(), "A or B has a non-finite entry");
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * dt;
  augmented.topRightCorner(n, m) = B * dt;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

}  // namespace collo::control
