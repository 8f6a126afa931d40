// SPDX-License-Identifier: MIT
#pragma once
// Forward dynamics of a second-order policy: qdd = M(q)^{-1} (-r(q, qd, 0, u, f)).
//
// A second-order policy gives only its residual r(q, qd, qdd, u, f) = M(q) qdd + C qd + G - Q,
// which is linear in qdd, so M and the bias come from the residual alone: r0 = r(q, qd, 0, u, f)
// and column c of M is r(q, qd, e_c, u, f) - r0, nq + 1 evaluations in the caller's scalar T.
// M qdd = -r0 is solved by an unpivoted Cholesky factorisation M = L L^T (M is symmetric positive
// definite for a well-posed mechanical model; only its lower triangle is read), which never
// compares values, so it runs on every collo scalar: double, Jet, HessianJet and SparsityJet.
//
// WARNINGS
// 1. A matrix that is not positive definite gives a NaN (the square root of a negative pivot),
//    not an exception: inside a solve Ipopt treats it as a failed evaluation and steps back.

#include <Eigen/Core>
#include <cmath>

#include "collo/ad/vector.hpp"
#include "collo/model/policy.hpp"

namespace collo {

/// Solves M x = b in place (b becomes x) for a symmetric positive definite M, by an unpivoted
/// Cholesky factorisation of M's lower triangle (M is overwritten by L). No comparisons: any
/// scalar with +, -, *, / and sqrt.
template <class T, int N>
void cholesky_solve(Eigen::Matrix<T, N, N>& M, Vector<T, N>& b) {
  using std::sqrt;
  for (int j = 0; j < N; ++j) {
    T d = M(j, j);
    for (int k = 0; k < j; ++k) d -= M(j, k) * M(j, k);
    M(j, j) = sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      T s = M(i, j);
      for (int k = 0; k < j; ++k) s -= M(i, k) * M(j, k);
      M(i, j) = s / M(j, j);
    }
  }
  for (int i = 0; i < N; ++i) {  // L y = b
    for (int k = 0; k < i; ++k) b[i] -= M(i, k) * b[k];
    b[i] /= M(i, i);
  }
  for (int i = N - 1; i >= 0; --i) {  // L^T x = y
    for (int k = i + 1; k < N; ++k) b[i] -= M(k, i) * b[k];
    b[i] /= M(i, i);
  }
}

/// qdd with r(q, qd, qdd, u, f) = 0, from nq + 1 evaluations of the policy's residual (see the
/// file comment), in the scalar T of the arguments.
template <class T, SecondOrderPolicy P>
void forward_dynamics(const P& policy, const Vector<T, P::nq>& q, const Vector<T, P::nq>& qd,
                      const Vector<T, P::nu>& u, const Vector<T, P::nf>& f, Vector<T, P::nq>& qdd) {
  constexpr int nq = P::nq;
  Vector<T, nq> zero;
  for (int i = 0; i < nq; ++i) zero[i] = T(0.0);
  Vector<T, nq> r0;
  policy.residual(q, qd, zero, u, f, r0);
  Eigen::Matrix<T, nq, nq> M;
  for (int c = 0; c < nq; ++c) {
    Vector<T, nq> e = zero;
    e[c] = T(1.0);
    Vector<T, nq> rc;
    policy.residual(q, qd, e, u, f, rc);
    for (int i = c; i < nq; ++i) M(i, c) = rc[i] - r0[i];  // the lower triangle only
  }
  for (int i = 0; i < nq; ++i) qdd[i] = -r0[i];
  cholesky_solve<T, nq>(M, qdd);
}

}  // namespace collo
