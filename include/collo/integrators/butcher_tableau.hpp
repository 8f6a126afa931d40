// SPDX-License-Identifier: MIT
#pragma once

// collo::ButcherTableau: the coefficients (c, A, b) of a Runge-Kutta / collocation scheme.
//
// A tableau with K stages describes, for one interval [t0, t0 + h] with start state x0,
//
//     x_i = x0 + h * sum_j A(i, j) * xdot_j,   xdot_j = f(t0 + c(j) * h, x_j),   i, j = 0..K-1
//     x(t0 + h) = x0 + h * sum_j b(j) * xdot_j
//
// Indices are zero-based (Eigen), while papers usually number stages 1..K.
// The integrator headers (e.g. collo/integrators/radau_iia.hpp) build these; collo's collocation
// code reads them and never assumes a particular family.

#include <Eigen/Core>

#include <string>

namespace collo {

/// A Runge-Kutta scheme: the stage count, its order and the coefficients A, b, c.
struct ButcherTableau {
  /// Number of stages K (>= 1); c, b have size K and A is K x K.
  int stages = 0;
  /// Classical order of accuracy at the interval end (Radau IIA: 2K - 1).
  int order = 0;
  /// Short identifier, as accepted by collo::integrator_from_name ("bwe", "radau2", ...).
  std::string name;
  /// Stage times as fractions of the interval: stage i sits at t0 + c(i) * h.
  Eigen::VectorXd c;
  /// Stage coefficients: A(i, j) is the weight of the derivative at stage j in the state at stage i
  /// (row i = stage i, column j = derivative used).
  Eigen::MatrixXd A;
  /// Weights of the stage derivatives in the interval-end state.
  Eigen::VectorXd b;
};

}  // namespace collo
