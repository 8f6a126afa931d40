// SPDX-License-Identifier: MIT
#pragma once
// Dynamics policies: how a user describes a system to collo.
//
// A policy is a plain struct with compile-time sizes and member templates over the scalar type, so
// the same code runs on double and on collo::Jet (as a Ceres cost functor does). Two kinds:
//
// First-order explicit, xdot = f(x, u):
//
//   struct DoubleIntegrator {
//     static constexpr int nx = 2, nu = 1;
//     template <class T>
//     void dynamics(const collo::Vector<T, 2>& x, const collo::Vector<T, 1>& u,
//                   collo::Vector<T, 2>& xdot) const {
//       xdot << x(1), u(0);
//     }
//   };
//
// Second-order implicit, r(q, qd, qdd, u, f) = M(q) qdd + C(q, qd) qd + G(q) - B u - A(q)^T f = 0,
// with qdd, u and f decision variables at every collocation point (dissertation eqs. 14-18):
//
//   struct Pendulum {
//     static constexpr int nq = 1, nu = 1, nf = 0;
//     template <class T>
//     void residual(const collo::Vector<T, 1>& q, const collo::Vector<T, 1>& qd,
//                   const collo::Vector<T, 1>& qdd, const collo::Vector<T, 1>& u,
//                   const collo::Vector<T, 0>& f, collo::Vector<T, 1>& r) const {
//       r(0) = qdd(0) + 9.81 * sin(q(0)) - u(0);
//     }
//   };
//
// WARNINGS
// 1. Write every component of the output: collo fills it with NaN before the call and reports
//    the components left unwritten.
// 2. Use unqualified math (`sin(x)`, not `std::sin(x)`) so it resolves to collo's Jet overloads by
//    argument-dependent lookup; add `using std::sin;` for the double case if needed.
// Tutorial: docs/tutorial.md, steps 1 and 4.

#include <Eigen/Core>
#include <concepts>

#include "collo/ad/jet.hpp"
#include "collo/ad/vector.hpp"

namespace collo {

namespace detail {
// The scalar a policy must accept besides double: a first-order dual, so a policy written only
// for double fails the concept with a readable message.
using ProbeJet = Jet<double, 2>;
}  // namespace detail

/// xdot = f(x, u): `nx > 0`, `nu >= 0`, `dynamics<T>(x, u, xdot)` for double and Jet.
template <class P>
concept FirstOrderPolicy = requires {
  { P::nx } -> std::convertible_to<int>;
  { P::nu } -> std::convertible_to<int>;
}
&&(P::nx > 0) && (P::nu >= 0) &&
    requires(const P& policy, const Vector<double, P::nx>& x, const Vector<double, P::nu>& u,
             Vector<double, P::nx>& xdot, const Vector<detail::ProbeJet, P::nx>& xj,
             const Vector<detail::ProbeJet, P::nu>& uj, Vector<detail::ProbeJet, P::nx>& xdotj) {
  policy.dynamics(x, u, xdot);
  policy.dynamics(xj, uj, xdotj);
};

/// r(q, qd, qdd, u, f) = 0: `nq > 0`, `nu >= 0`, `nf >= 0`, `residual<T>(q, qd, qdd, u, f, r)`.
template <class P>
concept SecondOrderPolicy = requires {
  { P::nq } -> std::convertible_to<int>;
  { P::nu } -> std::convertible_to<int>;
  { P::nf } -> std::convertible_to<int>;
}
&&(P::nq > 0) && (P::nu >= 0) && (P::nf >= 0) &&
    requires(const P& policy, const Vector<detail::ProbeJet, P::nq>& q,
             const Vector<detail::ProbeJet, P::nu>& u, const Vector<detail::ProbeJet, P::nf>& f,
             Vector<detail::ProbeJet, P::nq>& r, const Vector<double, P::nq>& qd,
             const Vector<double, P::nu>& ud, const Vector<double, P::nf>& fd,
             Vector<double, P::nq>& rd) {
  policy.residual(q, q, q, u, f, r);
  policy.residual(qd, qd, qd, ud, fd, rd);
};

/// Either kind of policy. Every collo entry point that takes a policy checks this.
template <class P>
concept DynamicsPolicy = FirstOrderPolicy<P> || SecondOrderPolicy<P>;

}  // namespace collo

/// The text of collo's static_assert on a type that is not a dynamics policy.
#define COLLO_POLICY_REQUIREMENTS                                                                 \
  "collo: this type is not a dynamics policy. Give it either (first order) `static constexpr "    \
  "int nx, nu;` and `template <class T> void dynamics(const collo::Vector<T, nx>& x, const "      \
  "collo::Vector<T, nu>& u, collo::Vector<T, nx>& xdot) const`, or (second order) `static "       \
  "constexpr int nq, nu, nf;` and `template <class T> void residual(q, qd, qdd, u, f, r) const` " \
  "with collo::Vector<T, n> arguments. The function must be a template over the scalar T."
