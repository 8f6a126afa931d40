// SPDX-License-Identifier: MIT
#pragma once

// Derivatives of generic callables via collo::Jet, written the way the maths reads:
//
//     const Eigen::Vector2d x(1.0, 2.0);
//     auto rosenbrock = [](const auto& p) {
//       return (1 - p(0)) * (1 - p(0)) + 100 * square(p(1) - p(0) * p(0));
//     };
//     const auto g = collo::gradient(rosenbrock, x);   // g.value, g.gradient
//     const auto h = collo::hessian(rosenbrock, x);    // h.value, h.gradient, h.hessian
//
//     auto polar = [](const auto& q) {
//       using S = typename std::decay_t<decltype(q)>::Scalar;
//       using std::cos;
//       using std::sin;
//       return Eigen::Matrix<S, 2, 1>(q(0) * cos(q(1)), q(0) * sin(q(1)));
//     };
//     const auto j = collo::jacobian(polar, Eigen::Vector2d(2.0, 0.3));  // j.value, j.jacobian
//
// The callable f must be generic over the scalar type (a lambda with an `auto` parameter or
// a function template): it is called exactly once, with an `Eigen::Matrix<S, N, 1>` lvalue,
// where S is Jet<double, N> (gradient, jacobian) or Jet<Jet<double, N>, N> (hessian).
//   * gradient/hessian: f returns a scalar S (or anything convertible to S, or a 1x1 Eigen
//     expression such as x.transpose() * A * x).
//   * jacobian: f returns an Eigen column vector of S (fixed size M, or Eigen::Dynamic).
// N is the compile-time size of x; x must be a fixed-size vector of an arithmetic type.
// Cost: gradient and jacobian are one forward sweep with N derivative components; hessian
// propagates N + N*N components (fine for the small N of trajectory-optimisation kernels).
// The Hessian is returned exactly symmetric: H = (H + H^T) / 2 of the forward result, which
// only removes rounding differences between the two evaluation orders.

#include <type_traits>

#include <Eigen/Core>

#include "collo/ad/jet.hpp"
#include "collo/ad/seeding.hpp"

namespace collo {

/// Result of collo::gradient: f(x) and its gradient.
template <int N>
struct GradientResult {
  double value = 0.0;                                                          ///< f(x)
  Eigen::Matrix<double, N, 1> gradient = Eigen::Matrix<double, N, 1>::Zero();  ///< d f / d x_j
};

/// Result of collo::jacobian: f(x) (M values) and its M x N Jacobian d f_i / d x_j.
template <int M, int N>
struct JacobianResult {
  Eigen::Matrix<double, M, 1> value;     ///< f(x), M values
  Eigen::Matrix<double, M, N> jacobian;  ///< d f_i / d x_j (M x N)
};

/// Result of collo::hessian: f(x), its gradient and its (symmetric) N x N Hessian.
template <int N>
struct HessianResult {
  double value = 0.0;                                                          ///< f(x)
  Eigen::Matrix<double, N, 1> gradient = Eigen::Matrix<double, N, 1>::Zero();  ///< d f / d x_j
  /// d^2 f / d x_i d x_j (symmetric)
  Eigen::Matrix<double, N, N> hessian = Eigen::Matrix<double, N, N>::Zero();
};

namespace detail {

template <class Derived>
inline constexpr bool is_fixed_size_arithmetic_vector_v =
    (Derived::SizeAtCompileTime != Eigen::Dynamic) &&
    bool(Derived::IsVectorAtCompileTime) && std::is_arithmetic_v<typename Derived::Scalar>;

// Converts the return value of a scalar-valued f to the Jet type S: S itself, anything
// convertible to S, or a 1x1 Eigen expression.
template <class S, class R>
S to_scalar(const R& r) {
  if constexpr (std::is_convertible_v<const R&, S>) {
    return S(r);
  } else {
    static_assert(std::is_base_of_v<Eigen::EigenBase<R>, R> && R::SizeAtCompileTime == 1,
                  "collo::gradient/hessian: f must return a scalar (or a 1x1 Eigen "
                  "expression); use collo::jacobian for vector-valued functions");
    if constexpr (std::is_base_of_v<Eigen::EigenBase<R>, R> && R::SizeAtCompileTime == 1) {
      const Eigen::Matrix<S, 1, 1> evaluated = r;
      return evaluated(0);
    } else {
      return S();
    }
  }
}

}  // namespace detail

/// Value and gradient of a scalar-valued f at x (one forward sweep with Jet<double, N>).
/// Returns GradientResult<N> with N = x's compile-time size.
template <class F, class Derived>
auto gradient(F&& f, const Eigen::MatrixBase<Derived>& x) {
  static_assert(Derived::SizeAtCompileTime != Eigen::Dynamic,
                "collo::gradient: x must be a FIXED-SIZE vector (e.g. Eigen::Vector3d), "
                "because the Jet width N is a compile-time constant taken from x's size");
  static_assert(Derived::IsVectorAtCompileTime, "collo::gradient: x must be a vector");
  static_assert(std::is_arithmetic_v<typename Derived::Scalar>,
                "collo::gradient: x must hold plain numbers (e.g. double)");
  if constexpr (detail::is_fixed_size_arithmetic_vector_v<Derived>) {
    constexpr int N = Derived::SizeAtCompileTime;
    using J = Jet<double, N>;
    const Eigen::Matrix<J, N, 1> seeded =
        seed_variables<J, N>([&](int k) { return static_cast<double>(x(k)); });
    const J fx = detail::to_scalar<J>(f(seeded));
    GradientResult<N> result;
    result.value = fx.a;
    result.gradient = fx.v;
    return result;
  }
}

/// Value and Jacobian (rows = outputs, columns = inputs) of a vector-valued f at x.
/// Returns JacobianResult<M, N>, M = f's output size (may be Eigen::Dynamic), N = x's size.
template <class F, class Derived>
auto jacobian(F&& f, const Eigen::MatrixBase<Derived>& x) {
  static_assert(Derived::SizeAtCompileTime != Eigen::Dynamic,
                "collo::jacobian: x must be a FIXED-SIZE vector (e.g. Eigen::Vector3d), "
                "because the Jet width N is a compile-time constant taken from x's size");
  static_assert(Derived::IsVectorAtCompileTime, "collo::jacobian: x must be a vector");
  static_assert(std::is_arithmetic_v<typename Derived::Scalar>,
                "collo::jacobian: x must hold plain numbers (e.g. double)");
  if constexpr (detail::is_fixed_size_arithmetic_vector_v<Derived>) {
    constexpr int N = Derived::SizeAtCompileTime;
    using J = Jet<double, N>;
    const Eigen::Matrix<J, N, 1> seeded =
        seed_variables<J, N>([&](int k) { return static_cast<double>(x(k)); });
    using R = std::decay_t<decltype(f(seeded))>;
    static_assert(std::is_base_of_v<Eigen::EigenBase<R>, R>,
                  "collo::jacobian: f must return an Eigen column vector; use "
                  "collo::gradient for scalar-valued functions");
    if constexpr (std::is_base_of_v<Eigen::EigenBase<R>, R>) {
      static_assert(R::ColsAtCompileTime == 1,
                    "collo::jacobian: f must return a column vector (M x 1)");
      constexpr int M = R::RowsAtCompileTime;
      const Eigen::Matrix<J, M, 1> fx = f(seeded);
      JacobianResult<M, N> result;
      result.value.resize(fx.size());
      result.jacobian.resize(fx.size(), N);
      for (Eigen::Index i = 0; i < fx.size(); ++i) {
        result.value(i) = fx(i).a;
        result.jacobian.row(i) = fx(i).v.transpose();
      }
      return result;
    }
  }
}

/// Value, gradient and Hessian of a scalar-valued f at x (nested Jet<Jet<double, N>, N>).
/// Returns HessianResult<N>; the Hessian is exactly symmetric.
template <class F, class Derived>
auto hessian(F&& f, const Eigen::MatrixBase<Derived>& x) {
  static_assert(Derived::SizeAtCompileTime != Eigen::Dynamic,
                "collo::hessian: x must be a FIXED-SIZE vector (e.g. Eigen::Vector3d), "
                "because the Jet width N is a compile-time constant taken from x's size");
  static_assert(Derived::IsVectorAtCompileTime, "collo::hessian: x must be a vector");
  static_assert(std::is_arithmetic_v<typename Derived::Scalar>,
                "collo::hessian: x must hold plain numbers (e.g. double)");
  if constexpr (detail::is_fixed_size_arithmetic_vector_v<Derived>) {
    constexpr int N = Derived::SizeAtCompileTime;
    using J2 = Jet<Jet<double, N>, N>;
    const Eigen::Matrix<J2, N, 1> seeded = seed_nested<N>(x);
    const J2 fx = detail::to_scalar<J2>(f(seeded));
    HessianResult<N> result;
    result.value = fx.a.a;
    result.gradient = fx.a.v;
    for (int i = 0; i < N; ++i) {
      result.hessian.row(i) = fx.v(i).v.transpose();
    }
    result.hessian = (0.5 * (result.hessian + result.hessian.transpose())).eval();
    return result;
  }
}

}  // namespace collo
