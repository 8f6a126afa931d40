// SPDX-License-Identifier: MIT
#pragma once
// How one collocation point of a policy is laid out as decision variables.
//
// Every point holds the state x; every collocation (stage) point also holds the stage variables
// w. The integration defects are written once against this layout (see defects.hpp):
//
//   kind          x            w                     dynamics residual at a stage point
//   first order   x (nx)       [xdot (nx), u (nu)]   xdot - f(x, u)                  (nx rows)
//   second order  [q, qd]      [qdd (nq), u, f, a]   r(q, qd, qdd, u, f)             (nq rows)
//
// `a` holds a second-order policy's auxiliary algebraic variables (`static constexpr int na`,
// 0 when absent): variables that path constraints use but the residual does not, such as the
// slack and penalty variables of a complementarity contact model.
//
// The derivative of each state component is one variable of the same point (first order: xdot_i;
// second order: qd_i for q_i and qdd_i for qd_i), so the defects are bilinear in the step and
// those variables, and their derivatives are exact and cheap.
//
// Path constraints and integrand costs receive a Point<T> view with named parts: `x`, `u`, and,
// for second-order policies, `q`, `qd`, `qdd`, `f`, `a`. PointIndex<Policy> names the position of
// each part's entries in the point vector [x, w], for constraints that declare which variables
// they read.

#include <Eigen/Core>
#include <limits>

#include "collo/model/policy.hpp"

namespace collo {

/// Which block of a point a variable lives in.
enum class PointBlock { state, stage };

/// A read-only view of one point's variables, by part. A part is indexed like a vector
/// (`p.q[3]`); entries a constraint did not declare read as NaN. Use `vector()` for Eigen maths.
template <class T>
class PointPart {
 public:
  PointPart() = default;
  PointPart(const T* values, const int* slots, int size)
      : values_(values), slots_(slots), size_(size) {}
  const T& operator[](int i) const {
    const int s = slots_[i];
    return s >= 0 ? values_[s] : undeclared();
  }
  int size() const { return size_; }
  template <int N>
  Vector<T, N> vector() const {
    Vector<T, N> v;
    for (int i = 0; i < N; ++i) v[i] = (*this)[i];
    return v;
  }

 private:
  static const T& undeclared() {
    static const T nan(std::numeric_limits<double>::quiet_NaN());
    return nan;
  }
  const T* values_ = nullptr;
  const int* slots_ = nullptr;
  int size_ = 0;
};

template <class Policy>
struct PointLayout;

namespace detail {
template <class P>
constexpr int auxiliary_count() {
  if constexpr (requires { P::na; })
    return P::na;
  else
    return 0;
}
}  // namespace detail

template <FirstOrderPolicy P>
struct PointLayout<P> {
  static constexpr bool second_order = false;
  static constexpr int nx = P::nx;
  static constexpr int nu = P::nu;
  static constexpr int nf = 0;
  static constexpr int na = 0;
  static constexpr int nw = P::nx + P::nu;
  static constexpr int nr = P::nx;
  static constexpr int u_offset = P::nx;  // in w
  static constexpr int f_offset = nw;     // in w (empty)
  static constexpr int a_offset = nw;     // in w (empty)

  struct Source {
    PointBlock block;
    int offset;
  };
  static constexpr Source derivative_of_state(int i) { return {PointBlock::stage, i}; }

  template <class T>
  struct Point {
    Vector<T, nx> x;
    Vector<T, nu> u;
  };

  template <class T, class Z>
  static Point<T> unpack(const Z& z) {
    Point<T> p;
    p.x = z.template head<nx>();
    p.u = z.template segment<nu>(nx + u_offset);
    return p;
  }

  template <class T>
  struct View {
    PointPart<T> x, u;
  };
  /// values[slots[e]] is point entry e of [x, w] (slots[e] < 0: not declared).
  template <class T>
  static View<T> view(const T* values, const int* slots) {
    return {{values, slots, nx}, {values, slots + nx + u_offset, nu}};
  }

  /// z = [x, w] (nx + nw); r (nr).
  /// poison: fill the policy's output with NaN first, so unwritten entries show (probe only).
  template <class T, class Z, class R>
  static void residual(const P& policy, const Z& z, R& r, bool poison = false) {
    Vector<T, nx> x = z.template head<nx>();
    Vector<T, nu> u = z.template segment<nu>(nx + u_offset);
    Vector<T, nx> xdot;
    if (poison) xdot.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
    policy.dynamics(x, u, xdot);
    r = z.template segment<nx>(nx) - xdot;
  }
};

template <SecondOrderPolicy P>
requires(!FirstOrderPolicy<P>) struct PointLayout<P> {
  static constexpr bool second_order = true;
  static constexpr int nq = P::nq;
  static constexpr int nx = 2 * P::nq;
  static constexpr int nu = P::nu;
  static constexpr int nf = P::nf;
  static constexpr int na = detail::auxiliary_count<P>();
  static_assert(na >= 0, "collo: a policy's na (auxiliary variables) must be >= 0");
  static constexpr int nw = P::nq + P::nu + P::nf + na;
  static constexpr int nr = P::nq;
  static constexpr int u_offset = P::nq;                  // in w
  static constexpr int f_offset = P::nq + P::nu;          // in w
  static constexpr int a_offset = P::nq + P::nu + P::nf;  // in w

  struct Source {
    PointBlock block;
    int offset;
  };
  static constexpr Source derivative_of_state(int i) {
    return i < nq ? Source{PointBlock::state, nq + i} : Source{PointBlock::stage, i - nq};
  }

  template <class T>
  struct Point {
    Vector<T, nx> x;
    Vector<T, nq> q, qd, qdd;
    Vector<T, nu> u;
    Vector<T, nf> f;
    Vector<T, na> a;
  };

  template <class T>
  struct View {
    PointPart<T> x, q, qd, qdd, u, f, a;
  };
  template <class T>
  static View<T> view(const T* values, const int* slots) {
    return {{values, slots, nx},
            {values, slots, nq},
            {values, slots + nq, nq},
            {values, slots + nx, nq},
            {values, slots + nx + u_offset, nu},
            {values, slots + nx + f_offset, nf},
            {values, slots + nx + a_offset, na}};
  }

  template <class T, class Z>
  static Point<T> unpack(const Z& z) {
    Point<T> p;
    p.x = z.template head<nx>();
    p.q = z.template head<nq>();
    p.qd = z.template segment<nq>(nq);
    p.qdd = z.template segment<nq>(nx);
    p.u = z.template segment<nu>(nx + u_offset);
    p.f = z.template segment<nf>(nx + f_offset);
    p.a = z.template segment<na>(nx + a_offset);
    return p;
  }

  template <class T, class Z, class R>
  static void residual(const P& policy, const Z& z, R& r, bool poison = false) {
    Vector<T, nq> q = z.template head<nq>();
    Vector<T, nq> qd = z.template segment<nq>(nq);
    Vector<T, nq> qdd = z.template segment<nq>(nx);
    Vector<T, nu> u = z.template segment<nu>(nx + u_offset);
    Vector<T, nf> f = z.template segment<nf>(nx + f_offset);
    Vector<T, nq> out;
    if (poison) out.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
    policy.residual(q, qd, qdd, u, f, out);
    r = out;
  }
};

/// Positions of a policy's variables in the point vector [x, w] (for PointSelection).
template <class Policy>
struct PointIndex {
  using L = PointLayout<Policy>;
  static constexpr int x(int i) { return i; }
  static constexpr int u(int i) { return L::nx + L::u_offset + i; }
  static constexpr int q(int i) requires L::second_order { return i; }
  static constexpr int qd(int i) requires L::second_order { return L::nq + i; }
  static constexpr int qdd(int i) requires L::second_order { return L::nx + i; }
  static constexpr int f(int i) requires L::second_order { return L::nx + L::f_offset + i; }
  static constexpr int a(int i) requires L::second_order { return L::nx + L::a_offset + i; }
};

}  // namespace collo
