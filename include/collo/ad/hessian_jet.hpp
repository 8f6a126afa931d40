// SPDX-License-Identifier: MIT
#pragma once

// collo::HessianJet -- second-order forward-mode AD in one flat number.
// ====================================================================
//
// A HessianJet<N> carries a function's value, its gradient and its Hessian with respect to N
// seeded variables:
//
//     f(x0 + d) = a + g.d + d^T H d / 2 + O(|d|^3)
//
// with H stored once (its lower triangle, packed row by row: H(i, j), j <= i, at
// i (i + 1) / 2 + j). It computes what Jet<Jet<double, N>, N> computes, with two differences
// that matter for speed: H is kept once instead of twice (N (N + 1) / 2 entries, not N^2) and
// every part is a plain array, so an operation is a few tight loops instead of a tree of
// nested Eigen expressions and temporaries. collo uses it for Hessians of the Lagrangian.
//
//     using H = collo::HessianJet<2>;
//     const H x(1.5, 0), y(0.25, 1);
//     const H r = x * sin(y);
//     // r.a = 1.5 sin 0.25, r.g = (sin 0.25, 1.5 cos 0.25), r.hessian(1, 0) = cos 0.25
//
// Rules: a unary function f gives (f(a), f'(a) g, f'(a) H + f''(a) g g^T); a binary one adds
// the mixed terms. Comparisons look at values only and branches differentiate the branch taken,
// as for collo::Jet (see jet.hpp, WARNINGS 1-2); at the edge cases of jet.hpp (E1-E8) the
// first-order parts agree with Jet's, and the second-order parts follow the same formulas.
// A HessianJet nests inside a Jet (Jet<HessianJet<N>, 1> takes a directional derivative of a
// function whose Hessian is wanted), not the other way round.

#include <array>
#include <cmath>
#include <limits>
#include <ostream>
#include <type_traits>

#include "collo/ad/jet.hpp"

namespace collo {

/// A second-order dual number in N variables: the value `a`, the gradient `g` and the
/// lower triangle `h` of the Hessian, carried through every operation (collo's exact Hessians).
template <int N>
struct HessianJet {
  static_assert(N >= 1, "collo::HessianJet<N>: the number of variables N must be at least 1");
  static constexpr int kWidth = N;  ///< number of variables N
  /// entries of the Hessian's lower triangle, N (N + 1) / 2
  static constexpr int kPairs = N * (N + 1) / 2;

  /// Position of H(i, j), j <= i, in h.
  static constexpr int index(int i, int j) { return i * (i + 1) / 2 + j; }

  HessianJet() : a(0.0), g{}, h{} {}
  /// A constant.
  template <detail::Arithmetic S>
  HessianJet(S value) : a(static_cast<double>(value)), g{}, h{} {}  // NOLINT
  /// The k-th variable (0 <= k < N).
  HessianJet(double value, int k) : a(value), g{}, h{} { g[k] = 1.0; }

  /// H(i, j) for any i, j (the Hessian is symmetric).
  double hessian(int i, int j) const { return i >= j ? h[index(i, j)] : h[index(j, i)]; }

  ///@{
  /// Compound assignment, with the value, gradient and Hessian of the result (by the chain rule).
  HessianJet& operator+=(const HessianJet& o) {
    a += o.a;
    for (int i = 0; i < N; ++i) g[i] += o.g[i];
    for (int i = 0; i < kPairs; ++i) h[i] += o.h[i];
    return *this;
  }
  HessianJet& operator-=(const HessianJet& o) {
    a -= o.a;
    for (int i = 0; i < N; ++i) g[i] -= o.g[i];
    for (int i = 0; i < kPairs; ++i) h[i] -= o.h[i];
    return *this;
  }
  HessianJet& operator*=(const HessianJet& o) { return *this = *this * o; }
  HessianJet& operator/=(const HessianJet& o) { return *this = *this / o; }
  template <detail::Arithmetic S>
  HessianJet& operator+=(S s) {
    a += static_cast<double>(s);
    return *this;
  }
  template <detail::Arithmetic S>
  HessianJet& operator-=(S s) {
    a -= static_cast<double>(s);
    return *this;
  }
  template <detail::Arithmetic S>
  HessianJet& operator*=(S s) {
    const double c = static_cast<double>(s);
    a *= c;
    for (int i = 0; i < N; ++i) g[i] *= c;
    for (int i = 0; i < kPairs; ++i) h[i] *= c;
    return *this;
  }
  template <detail::Arithmetic S>
  HessianJet& operator/=(S s) {
    return *this *= 1.0 / static_cast<double>(s);
  }
  ///@}

  double a;                      ///< value
  std::array<double, N> g;       ///< gradient
  std::array<double, kPairs> h;  ///< Hessian, lower triangle packed by rows
};

template <class T>
inline constexpr bool is_hessian_jet_v = false;
template <int N>
inline constexpr bool is_hessian_jet_v<HessianJet<N>> = true;

/// The innermost scalar of a HessianJet: double.
template <int N>
struct inner_scalar<HessianJet<N>> {
  using type = double;  ///< double
};

template <int N>
constexpr double value(const HessianJet<N>& x) {
  return x.a;
}

namespace detail {

// f(x) for a unary f with f(a) = f0, f'(a) = f1, f''(a) = f2.
template <int N>
inline HessianJet<N> chain(const HessianJet<N>& x, double f0, double f1, double f2) {
  HessianJet<N> r;
  r.a = f0;
  for (int i = 0; i < N; ++i) r.g[i] = f1 * x.g[i];
  int k = 0;
  for (int i = 0; i < N; ++i) {
    const double gi = f2 * x.g[i];
    for (int j = 0; j <= i; ++j, ++k) r.h[k] = f1 * x.h[k] + gi * x.g[j];
  }
  return r;
}

// f(x, y) with value f0, first partials (fx, fy) and second partials (fxx, fxy, fyy).
template <int N>
inline HessianJet<N> chain(const HessianJet<N>& x, const HessianJet<N>& y, double f0, double fx,
                           double fy, double fxx, double fxy, double fyy) {
  HessianJet<N> r;
  r.a = f0;
  for (int i = 0; i < N; ++i) r.g[i] = fx * x.g[i] + fy * y.g[i];
  int k = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j, ++k)
      r.h[k] = fx * x.h[k] + fy * y.h[k] + fxx * x.g[i] * x.g[j] + fyy * y.g[i] * y.g[j] +
               fxy * (x.g[i] * y.g[j] + y.g[i] * x.g[j]);
  return r;
}

}  // namespace detail

// Arithmetic.
template <int N>
inline HessianJet<N> operator+(const HessianJet<N>& x) {
  return x;
}
template <int N>
inline HessianJet<N> operator-(const HessianJet<N>& x) {
  HessianJet<N> r = x;
  r *= -1.0;
  return r;
}
template <int N>
inline HessianJet<N> operator+(HessianJet<N> x, const HessianJet<N>& y) {
  return x += y;
}
template <int N>
inline HessianJet<N> operator-(HessianJet<N> x, const HessianJet<N>& y) {
  return x -= y;
}
template <int N>
inline HessianJet<N> operator*(const HessianJet<N>& x, const HessianJet<N>& y) {
  HessianJet<N> r;
  r.a = x.a * y.a;
  for (int i = 0; i < N; ++i) r.g[i] = x.a * y.g[i] + y.a * x.g[i];
  int k = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j, ++k)
      r.h[k] = x.a * y.h[k] + y.a * x.h[k] + x.g[i] * y.g[j] + y.g[i] * x.g[j];
  return r;
}
template <int N>
inline HessianJet<N> operator/(const HessianJet<N>& x, const HessianJet<N>& y) {
  const double inverse = 1.0 / y.a;
  return x * detail::chain(y, inverse, -inverse * inverse, 2.0 * inverse * inverse * inverse);
}

template <int N, detail::Arithmetic S>
inline HessianJet<N> operator+(HessianJet<N> x, S s) {
  return x += s;
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> operator+(S s, HessianJet<N> x) {
  return x += s;
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> operator-(HessianJet<N> x, S s) {
  return x -= s;
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> operator-(S s, const HessianJet<N>& x) {
  HessianJet<N> r = -x;
  return r += s;
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> operator*(HessianJet<N> x, S s) {
  return x *= s;
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> operator*(S s, HessianJet<N> x) {
  return x *= s;
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> operator/(HessianJet<N> x, S s) {
  return x /= s;
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> operator/(S s, const HessianJet<N>& x) {
  const double c = static_cast<double>(s), inverse = 1.0 / x.a;
  return detail::chain(x, c * inverse, -c * inverse * inverse,
                       2.0 * c * inverse * inverse * inverse);
}

// Comparisons: values only.
#define COLLO_HESSIAN_JET_COMPARISON(op)                                    \
  template <int N>                                                          \
  inline bool operator op(const HessianJet<N>& x, const HessianJet<N>& y) { \
    return x.a op y.a;                                                      \
  }                                                                         \
  template <int N, detail::Arithmetic S>                                    \
  inline bool operator op(const HessianJet<N>& x, S s) {                    \
    return x.a op s;                                                        \
  }                                                                         \
  template <int N, detail::Arithmetic S>                                    \
  inline bool operator op(S s, const HessianJet<N>& x) {                    \
    return s op x.a;                                                        \
  }
COLLO_HESSIAN_JET_COMPARISON(==)
COLLO_HESSIAN_JET_COMPARISON(!=)
COLLO_HESSIAN_JET_COMPARISON(<)
COLLO_HESSIAN_JET_COMPARISON(<=)
COLLO_HESSIAN_JET_COMPARISON(>)
COLLO_HESSIAN_JET_COMPARISON(>=)
#undef COLLO_HESSIAN_JET_COMPARISON

// Unary functions: (f, f', f'') at the value.
template <int N>
inline HessianJet<N> sin(const HessianJet<N>& x) {
  const double s = std::sin(x.a), c = std::cos(x.a);
  return detail::chain(x, s, c, -s);
}
template <int N>
inline HessianJet<N> cos(const HessianJet<N>& x) {
  const double s = std::sin(x.a), c = std::cos(x.a);
  return detail::chain(x, c, -s, -c);
}
template <int N>
inline HessianJet<N> tan(const HessianJet<N>& x) {
  const double t = std::tan(x.a), d = 1.0 + t * t;
  return detail::chain(x, t, d, 2.0 * t * d);
}
template <int N>
inline HessianJet<N> asin(const HessianJet<N>& x) {
  const double s = 1.0 / std::sqrt((1.0 - x.a) * (1.0 + x.a));
  return detail::chain(x, std::asin(x.a), s, x.a * s * s * s);
}
template <int N>
inline HessianJet<N> acos(const HessianJet<N>& x) {
  const double s = 1.0 / std::sqrt((1.0 - x.a) * (1.0 + x.a));
  return detail::chain(x, std::acos(x.a), -s, -x.a * s * s * s);
}
template <int N>
inline HessianJet<N> atan(const HessianJet<N>& x) {
  const double d = 1.0 / (1.0 + x.a * x.a);
  return detail::chain(x, std::atan(x.a), d, -2.0 * x.a * d * d);
}
template <int N>
inline HessianJet<N> sinh(const HessianJet<N>& x) {
  const double s = std::sinh(x.a), c = std::cosh(x.a);
  return detail::chain(x, s, c, s);
}
template <int N>
inline HessianJet<N> cosh(const HessianJet<N>& x) {
  const double s = std::sinh(x.a), c = std::cosh(x.a);
  return detail::chain(x, c, s, c);
}
template <int N>
inline HessianJet<N> tanh(const HessianJet<N>& x) {
  const double t = std::tanh(x.a), d = 1.0 - t * t;
  return detail::chain(x, t, d, -2.0 * t * d);
}
template <int N>
inline HessianJet<N> sqrt(const HessianJet<N>& x) {
  const double r = std::sqrt(x.a), d = 0.5 / r;
  return detail::chain(x, r, d, -0.5 * d / x.a);
}
template <int N>
inline HessianJet<N> cbrt(const HessianJet<N>& x) {
  const double r = std::cbrt(x.a), d = 1.0 / (3.0 * r * r);
  return detail::chain(x, r, d, -2.0 * d / (3.0 * x.a));
}
template <int N>
inline HessianJet<N> square(const HessianJet<N>& x) {
  return detail::chain(x, x.a * x.a, 2.0 * x.a, 2.0);
}
template <int N>
inline HessianJet<N> exp(const HessianJet<N>& x) {
  const double e = std::exp(x.a);
  return detail::chain(x, e, e, e);
}
template <int N>
inline HessianJet<N> expm1(const HessianJet<N>& x) {
  const double e = std::exp(x.a);
  return detail::chain(x, std::expm1(x.a), e, e);
}
template <int N>
inline HessianJet<N> log(const HessianJet<N>& x) {
  const double d = 1.0 / x.a;
  return detail::chain(x, std::log(x.a), d, -d * d);
}
template <int N>
inline HessianJet<N> log10(const HessianJet<N>& x) {
  const double d = 1.0 / (x.a * 2.302585092994045684017991454684364);
  return detail::chain(x, std::log10(x.a), d, -d / x.a);
}
template <int N>
inline HessianJet<N> log1p(const HessianJet<N>& x) {
  const double d = 1.0 / (1.0 + x.a);
  return detail::chain(x, std::log1p(x.a), d, -d * d);
}
// abs: sign(a) x, with sign(0) = 0 (jet.hpp E4); the second derivative is 0 away from 0.
template <int N>
inline HessianJet<N> abs(const HessianJet<N>& x) {
  const double sign = x.a > 0    ? 1.0
                      : x.a < 0  ? -1.0
                      : x.a == 0 ? 0.0
                                 : std::numeric_limits<double>::quiet_NaN();
  HessianJet<N> r = x * sign;
  r.a = std::abs(x.a);
  return r;
}
template <int N>
inline HessianJet<N> fabs(const HessianJet<N>& x) {
  return abs(x);
}
// pow(x, p) with a constant exponent (jet.hpp E8: 0^0 has derivative 0).
template <int N, detail::Arithmetic S>
inline HessianJet<N> pow(const HessianJet<N>& x, S exponent) {
  const double p = static_cast<double>(exponent);
  if (x.a == 0.0 && p == 0.0) return HessianJet<N>(1.0);
  const double d1 = p * std::pow(x.a, p - 1.0);
  const double d2 = p == 1.0 ? 0.0 : p * (p - 1.0) * std::pow(x.a, p - 2.0);
  return detail::chain(x, std::pow(x.a, p), d1, d2);
}
// pow(b, y) with a constant base.
template <int N, detail::Arithmetic S>
inline HessianJet<N> pow(S base, const HessianJet<N>& y) {
  const double b = static_cast<double>(base), r = std::pow(b, y.a);
  if (b == 0.0 && y.a > 0.0) return HessianJet<N>(r);
  const double l = std::log(b);
  return detail::chain(y, r, l * r, l * l * r);
}
template <int N>
inline HessianJet<N> pow(const HessianJet<N>& x, const HessianJet<N>& y) {
  // x^y = exp(y log x): the partials of a two-argument function.
  const double r = std::pow(x.a, y.a), l = std::log(x.a);
  const double fx = y.a * std::pow(x.a, y.a - 1.0), fy = l * r;
  const double fxx = y.a * (y.a - 1.0) * std::pow(x.a, y.a - 2.0);
  const double fxy = std::pow(x.a, y.a - 1.0) * (1.0 + y.a * l), fyy = l * l * r;
  return detail::chain(x, y, r, fx, fy, fxx, fxy, fyy);
}
template <int N>
inline HessianJet<N> atan2(const HessianJet<N>& y, const HessianJet<N>& x) {
  const double r2 = x.a * x.a + y.a * y.a, q = 1.0 / (r2 * r2);
  // d/dy = x / r2, d/dx = -y / r2.
  return detail::chain(y, x, std::atan2(y.a, x.a), x.a / r2, -y.a / r2, -2.0 * x.a * y.a * q,
                       (y.a * y.a - x.a * x.a) * q, 2.0 * x.a * y.a * q);
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> atan2(const HessianJet<N>& y, S x) {
  return atan2(y, HessianJet<N>(x));
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> atan2(S y, const HessianJet<N>& x) {
  return atan2(HessianJet<N>(y), x);
}
template <int N>
inline HessianJet<N> hypot(const HessianJet<N>& x, const HessianJet<N>& y) {
  const double r = std::hypot(x.a, y.a);
  if (r == 0.0) return HessianJet<N>(0.0);  // jet.hpp E5
  const double r3 = r * r * r;
  return detail::chain(x, y, r, x.a / r, y.a / r, y.a * y.a / r3, -x.a * y.a / r3, x.a * x.a / r3);
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> hypot(const HessianJet<N>& x, S y) {
  return hypot(x, HessianJet<N>(y));
}
template <int N, detail::Arithmetic S>
inline HessianJet<N> hypot(S x, const HessianJet<N>& y) {
  return hypot(HessianJet<N>(x), y);
}

template <int N>
inline bool isfinite(const HessianJet<N>& x) {
  bool finite = std::isfinite(x.a);
  for (double v : x.g) finite = finite && std::isfinite(v);
  for (double v : x.h) finite = finite && std::isfinite(v);
  return finite;
}
template <int N>
inline bool isnan(const HessianJet<N>& x) {
  bool nan = std::isnan(x.a);
  for (double v : x.g) nan = nan || std::isnan(v);
  for (double v : x.h) nan = nan || std::isnan(v);
  return nan;
}
template <int N>
inline bool isinf(const HessianJet<N>& x) {
  bool inf = std::isinf(x.a);
  for (double v : x.g) inf = inf || std::isinf(v);
  for (double v : x.h) inf = inf || std::isinf(v);
  return inf;
}

template <int N>
inline std::ostream& operator<<(std::ostream& os, const HessianJet<N>& x) {
  os << '[' << x.a << " ; g";
  for (double v : x.g) os << ' ' << v;
  os << " ; h";
  for (double v : x.h) os << ' ' << v;
  return os << ']';
}

}  // namespace collo

namespace std {
/// std::numeric_limits of a HessianJet: those of double, as constants (not IEC 559).
template <int N>
struct numeric_limits<collo::HessianJet<N>> : numeric_limits<double> {
  ///@{
  /// As in std::numeric_limits of double, as HessianJet constants, except as noted.
  static constexpr bool is_iec559 = false;
  static collo::HessianJet<N> min() { return {numeric_limits<double>::min()}; }
  static collo::HessianJet<N> max() { return {numeric_limits<double>::max()}; }
  static collo::HessianJet<N> lowest() { return {numeric_limits<double>::lowest()}; }
  static collo::HessianJet<N> epsilon() { return {numeric_limits<double>::epsilon()}; }
  static collo::HessianJet<N> infinity() { return {numeric_limits<double>::infinity()}; }
  static collo::HessianJet<N> quiet_NaN() { return {numeric_limits<double>::quiet_NaN()}; }
  ///@}
};
}  // namespace std

namespace Eigen {

/// Eigen's numeric traits of a HessianJet (Eigen needs them for matrices of HessianJet).
template <int N>
struct NumTraits<collo::HessianJet<N>> : NumTraits<double> {
  ///@{
  /// The real, non-integer, nested and literal types: HessianJet itself.
  using Real = collo::HessianJet<N>;
  using NonInteger = collo::HessianJet<N>;
  using Nested = collo::HessianJet<N>;
  using Literal = collo::HessianJet<N>;
  ///@}
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1 + N + N * (N + 1) / 2,
    AddCost = 1 + N + N * (N + 1) / 2,
    MulCost = 3 + 2 * N + 2 * N * (N + 1)
  };
  ///@{
  /// Eigen's constants, those of double as HessianJet constants.
  static Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static Real highest() { return Real(NumTraits<double>::highest()); }
  static Real lowest() { return Real(NumTraits<double>::lowest()); }
  static Real infinity() { return Real(NumTraits<double>::infinity()); }
  static Real quiet_NaN() { return Real(NumTraits<double>::quiet_NaN()); }
  ///@}
};

/// HessianJet op S -> HessianJet, for every arithmetic operand type S.
template <int N, class S, class BinaryOp>
requires std::is_arithmetic_v<S>
struct ScalarBinaryOpTraits<collo::HessianJet<N>, S, BinaryOp> {
  using ReturnType = collo::HessianJet<N>;  ///< HessianJet
};
/// S op HessianJet -> HessianJet.
template <int N, class S, class BinaryOp>
requires std::is_arithmetic_v<S>
struct ScalarBinaryOpTraits<S, collo::HessianJet<N>, BinaryOp> {
  using ReturnType = collo::HessianJet<N>;  ///< HessianJet
};

}  // namespace Eigen
