// SPDX-License-Identifier: MIT
#pragma once
// Small policies whose answers are known from outside collo.

#include <collo/collo.hpp>

namespace collo_test {

/// x'' = u as a first-order system.
struct DoubleIntegrator {
  static constexpr int nx = 2, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, 2>& x, const collo::Vector<T, 1>& u,
                collo::Vector<T, 2>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

/// x'' = u as a second-order implicit residual.
struct DoubleIntegrator2 {
  static constexpr int nq = 1, nu = 1, nf = 0;
  template <class T>
  void residual(const collo::Vector<T, 1>&, const collo::Vector<T, 1>&,
                const collo::Vector<T, 1>& qdd, const collo::Vector<T, 1>& u,
                const collo::Vector<T, 0>&, collo::Vector<T, 1>& r) const {
    r[0] = qdd[0] - u[0];
  }
};

/// A nonlinear second-order system with a force variable, for derivative checks only: a planar
/// two-link arm whose tip is pulled by f along a configuration-dependent direction.
struct ForcedArm {
  static constexpr int nq = 2, nu = 1, nf = 1;
  template <class T>
  void residual(const collo::Vector<T, 2>& q, const collo::Vector<T, 2>& qd,
                const collo::Vector<T, 2>& qdd, const collo::Vector<T, 1>& u,
                const collo::Vector<T, 1>& f, collo::Vector<T, 2>& r) const {
    using std::cos;
    using std::sin;
    const T c = cos(q[1] - q[0]), s = sin(q[1] - q[0]);
    r[0] =
        2.0 * qdd[0] + c * qdd[1] - s * qd[1] * qd[1] + 9.81 * sin(q[0]) - u[0] - f[0] * cos(q[0]);
    r[1] = c * qdd[0] + qdd[1] + s * qd[0] * qd[0] + 4.0 * sin(q[1]) - f[0] * sin(q[1]) * q[0];
  }
};

}  // namespace collo_test
