// SPDX-License-Identifier: MIT
#pragma once
// Seeding: how the inputs of a function become dual numbers. Every derivative collo takes by AD
// starts here, so the conventions are written once:
//
//   seed_variables<D, W>(value[, first])
//                                     D(value(i), first + i): W independent variables of the dual
//                                     D (Jet<double, W> for a Jacobian, HessianJet<W> for a
//                                     Hessian)
//   seed_nested<N>(x)                 Jet<Jet<double, N>, N>: both levels seeded (collo::hessian)
//   seed_along<T, m>(q, d)            q_i + t d_i as Jet<T, 1>: a function of these gives its
//                                     value (.a) and its derivative along d (.v[0])
//   seed_along_twice<T, m>(q, d, a)   q_i + t d_i + t^2 a_i / 2 as Jet<Jet<T, 1>, 1>: .v[0].v[0] is
//                                     the second derivative along the motion (an acceleration)
//   seed_variables_along_twice<D, m>(q, d, a)
//                                     the same with q_i the variable D(q(i), i), in place
//   seed_hessian_along<m>(z, d)       q_i = z_i as the variables of HessianJet<m>, each moving
//                                     along d_i: the value with its q-gradient and q-Hessian (.a)
//                                     and the derivative along d with the same q-derivatives
//                                     (.v[0]); the building block of the analytic Hessians of
//                                     mechanics terms and contact rows
//
// value, q, d and a are callables int -> number (or indexable containers, for the last one), so a
// caller seeds from NLP variables, an array or a coordinate map alike.

#include <type_traits>
#include <utility>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/jet.hpp"
#include "collo/ad/vector.hpp"

namespace collo {

/// W independent variables of the dual D: entry i is D(value(i), first + i) (first > 0 seeds a
/// later part of a function's inputs, for a function that takes them as several vectors).
template <class D, int W, class Value>
Vector<D, W> seed_variables(Value&& value, int first = 0) {
  Vector<D, W> seeded;
  for (int i = 0; i < W; ++i) seeded[i] = D(value(i), first + i);
  return seeded;
}

/// x with both nesting levels seeded: x_k -> Jet(Jet(x_k, k), k) (second derivatives of a
/// function of N inputs).
template <int N, class Derived>
Vector<Jet<Jet<double, N>, N>, N> seed_nested(const Eigen::MatrixBase<Derived>& x) {
  using J = Jet<double, N>;
  return seed_variables<Jet<J, N>, N>([&](int k) { return J(static_cast<double>(x(k)), k); });
}

/// q_i + t d_i at t = 0 as Jet<T, 1>: the value of a function of these is .a, its derivative
/// along d is .v[0].
template <class T, int m, class Q, class D>
Vector<Jet<T, 1>, m> seed_along(Q&& q, D&& d) {
  Vector<Jet<T, 1>, m> seeded;
  for (int i = 0; i < m; ++i) {
    seeded[i] = Jet<T, 1>(T(q(i)));
    seeded[i].v[0] = T(d(i));
  }
  return seeded;
}

/// q_i + t d_i + t^2 a_i / 2 at t = 0 as Jet<Jet<T, 1>, 1>: .v[0].a (= .a.v[0]) of a function of
/// these is its rate along d, .v[0].v[0] its second derivative along the motion.
template <class T, int m, class Q, class D, class A>
Vector<Jet<Jet<T, 1>, 1>, m> seed_along_twice(Q&& q, D&& d, A&& a) {
  using J1 = Jet<T, 1>;
  Vector<Jet<J1, 1>, m> seeded;
  for (int i = 0; i < m; ++i) {
    J1 inner(T(q(i)));
    inner.v[0] = T(d(i));
    Jet<J1, 1> outer(inner);
    outer.v[0] = J1(T(d(i)));
    outer.v[0].v[0] = T(a(i));
    seeded[i] = outer;
  }
  return seeded;
}

/// The same motion with each q_i the variable D(q(i), i), built in place: a function of these
/// gives its pose, rate and acceleration with their q-derivatives.
template <class D, int m, class Q, class Dq, class A>
Vector<Jet<Jet<D, 1>, 1>, m> seed_variables_along_twice(Q&& q, Dq&& d, A&& a) {
  return seed_along_twice<D, m>([&](int i) { return D(q(i), i); }, d, a);
}

/// q_i = z_i as the variables of HessianJet<m>, each with a derivative d_i along a direction:
/// a function of these gives its value with q-gradient and q-Hessian (.a) and its derivative
/// along d with the same q-derivatives (.v[0]).
template <int m, class Z, class D>
Vector<Jet<HessianJet<m>, 1>, m> seed_hessian_along(const Z& z, const D& d) {
  using H = HessianJet<m>;
  Vector<Jet<H, 1>, m> q;
  for (int i = 0; i < m; ++i) {
    q[i] = Jet<H, 1>(H(z[i], i));
    q[i].v[0] = H(d[i]);
  }
  return q;
}

}  // namespace collo
