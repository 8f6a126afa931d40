// SPDX-License-Identifier: MIT
#pragma once
// Finite-horizon, time-varying discrete LQR: for x_{k+1} = A_k x_k + B_k u_k, k = 0 .. N-1, the
// feedback u_k = -K_k x_k that minimises
//
//   x_N' Qf x_N + sum_k (x_k' Q_k x_k + u_k' R_k u_k),
//
// from the Riccati recursion run backwards from P_N = Qf:
//
//   K_k = (R_k + B_k' P_{k+1} B_k)^-1 B_k' P_{k+1} A_k,
//   P_k = Q_k + A_k' P_{k+1} (A_k - B_k K_k).
//
// Along a plan, x is the deviation from the planned state and u from the planned input, so the
// controller applies u = u_plan + K_k (x_plan - x) (control/discretization.hpp gives A_k, B_k at a
// fixed rate from the plan's linearisation). The minimal cost from x_0 is x_0' P_0 x_0.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <source_location>
#include <vector>

#include "collo/control/discretization.hpp"
#include "collo/error.hpp"

namespace collo::control {

/// The weights of the LQR cost: Q_k and R_k per step (one entry: the same at every step) and Qf.
struct LqrWeights {
  std::vector<Eigen::MatrixXd> Q;  ///< n x n, symmetric positive semi-definite
  std::vector<Eigen::MatrixXd> R;  ///< m x m, symmetric positive definite
  Eigen::MatrixXd Qf;              ///< n x n terminal weight, symmetric positive semi-definite
};

/// The gains and costs-to-go of a finite-horizon LQR.
struct LqrGains {
  std::vector<Eigen::MatrixXd> K;  ///< N gains, m x n: u_k = -K[k] x_k
  std::vector<Eigen::MatrixXd> P;  ///< N + 1 costs-to-go, n x n: P[N] = Qf
};

namespace detail {
inline bool symmetric(const Eigen::MatrixXd& M) {
  return (M - M.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, M.cwiseAbs().maxCoeff());
}
inline bool positive_semidefinite(const Eigen::MatrixXd& M) {
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(M);
  return ldlt.info() == Eigen::Success && (ldlt.vectorD().array() >= -1e-12).all();
}
}  // namespace detail

/// The time-varying LQR of the N = `systems.size()` steps. Throws collo::Error naming the step
/// and the matrix when the sizes disagree, a weight is not symmetric, Q or Qf is not positive
/// semi-definite, or R_k + B_k' P_{k+1} B_k is not positive definite.
inline LqrGains time_varying_lqr(const std::vector<DiscreteLinearSystem>& systems,
                                 const LqrWeights& w,
                                 std::source_location where = std::source_location::current()) {
  const int N = static_cast<int>(systems.size());
  COLLO_CHECK_AT(where, N >= 1, "no steps (expected at least one linear system)");
  const Eigen::Index n = systems[0].A.rows(), m = systems[0].B.cols();
  COLLO_CHECK_AT(where, w.Q.size() == 1 || static_cast<int>(w.Q.size()) == N,
                 "Q has " << w.Q.size() << " entries (expected 1 or " << N << ")");
  COLLO_CHECK_AT(where, w.R.size() == 1 || static_cast<int>(w.R.size()) == N,
                 "R has " << w.R.size() << " entries (expected 1 or " << N << ")");
  COLLO_CHECK_AT(
      where, w.Qf.rows() == n && w.Qf.cols() == n,
      "Qf is " << w.Qf.rows() << " x " << w.Qf.cols() << " (expected " << n << " x " << n << ")");
  COLLO_CHECK_AT(where, detail::symmetric(w.Qf) && detail::positive_semidefinite(w.Qf),
                 "Qf is not symmetric positive semi-definite");
  for (std::size_t k = 0; k < w.Q.size(); ++k) {
    COLLO_CHECK_AT(where, w.Q[k].rows() == n && w.Q[k].cols() == n,
                   "Q[" << k << "] is " << w.Q[k].rows() << " x " << w.Q[k].cols() << " (expected "
                        << n << " x " << n << ")");
    COLLO_CHECK_AT(where, detail::symmetric(w.Q[k]) && detail::positive_semidefinite(w.Q[k]),
                   "Q[" << k << "] is not symmetric positive semi-definite");
  }
  for (std::size_t k = 0; k < w.R.size(); ++k) {
    COLLO_CHECK_AT(where, w.R[k].rows() == m && w.R[k].cols() == m,
                   "R[" << k << "] is " << w.R[k].rows() << " x " << w.R[k].cols() << " (expected "
                        << m << " x " << m << ")");
    COLLO_CHECK_AT(where, detail::symmetric(w.R[k]), "R[" << k << "] is not symmetric");
  }
  for (int k = 0; k < N; ++k) {
    const DiscreteLinearSystem& s = systems[k];
    COLLO_CHECK_AT(where, s.A.rows() == n && s.A.cols() == n && s.B.rows() == n && s.B.cols() == m,
                   "step " << k << ": A is " << s.A.rows() << " x " << s.A.cols() << " and B "
                           << s.B.rows() << " x " << s.B.cols() << " (expected " << n << " x " << n
                           << " and " << n << " x " << m << ")");
    COLLO_CHECK_AT(where, s.A.allFinite() && s.B.allFinite(),
                   "step " << k << ": A or B has a non-finite entry");
  }
  LqrGains g;
  g.K.resize(N);
  g.P.resize(N + 1);
  g.P[N] = w.Qf;
  for (int k = N - 1; k >= 0; --k) {
    const DiscreteLinearSystem& s = systems[k];
    const Eigen::MatrixXd& P = g.P[k + 1];
    const Eigen::MatrixXd& Q = w.Q.size() == 1 ? w.Q[0] : w.Q[k];
    const Eigen::MatrixXd& R = w.R.size() == 1 ? w.R[0] : w.R[k];
    const Eigen::MatrixXd PB = P * s.B;
    const Eigen::LLT<Eigen::MatrixXd> S(R + s.B.transpose() * PB);
    COLLO_CHECK_AT(where, S.info() == Eigen::Success,
                   "step " << k << ": R + B' P B is not positive definite (is R?)");
    g.K[k] = S.solve(PB.transpose() * s.A);
    const Eigen::MatrixXd next = Q + s.A.transpose() * P * (s.A - s.B * g.K[k]);
    g.P[k] = 0.5 * (next + next.transpose());
  }
  return g;
}

}  // namespace collo::control
