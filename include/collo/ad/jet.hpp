// SPDX-License-Identifier: MIT
#pragma once

// collo::Jet -- forward-mode automatic differentiation with dual numbers.
// ========================================================================
//
// What a Jet is
// -------------
// A Jet<T, N> is a number  a + v_0 e_0 + ... + v_{N-1} e_{N-1}  where the e_k are
// infinitesimals with e_j e_k = 0.  Arithmetic on such numbers carries the first-order
// Taylor expansion along:
//
//     f(a + v) = f(a) + f'(a) v          (v is the derivative part, a vector of length N)
//
// so if you seed the inputs x_k with v = e_k (the k-th unit vector), every intermediate
// quantity y carries its value in y.a and its gradient dy/dx in y.v.  N is the number of
// independent variables and is fixed at compile time (vector mode: all N directional
// derivatives are propagated in one sweep).
//
// Jets nest.  In Jet<Jet<double, N>, N> the value part and every derivative component are
// themselves Jets, so seeding both levels yields second derivatives: for the result y,
//     y.a.a       = f(x)
//     y.a.v[j]    = y.v[j].a    = df/dx_j
//     y.v[i].v[j]               = d2f/(dx_i dx_j)
// collo/ad/derivatives.hpp wraps this (collo::gradient / jacobian / hessian).
//
// Complete example
// ----------------
//     #include <collo/ad/jet.hpp>
//
//     template <class S>          // works for S = double, Jet<double, N>, Jet<Jet<...>>
//     S f(const S& x, const S& y) {
//       using std::sin;           // lets the same code compile for plain doubles
//       return x * sin(y) + 2.0 * x / 3;
//     }
//
//     using J = collo::Jet<double, 2>;
//     const J x(1.5, 0);          // value 1.5, seeded as variable #0 (v = e_0)
//     const J y(0.25, 1);         // value 0.25, seeded as variable #1 (v = e_1)
//     const J r = f(x, y);
//     // r.a    == f(1.5, 0.25)
//     // r.v[0] == df/dx = sin(0.25) + 2/3
//     // r.v[1] == df/dy = 1.5 * cos(0.25)
//
// Construction and mixing with plain numbers
// ------------------------------------------
//   Jet()                  value 0, derivative 0
//   Jet(const T& a)        a constant (derivative 0); implicit
//   Jet(S s)               any arithmetic S (int, float, double, ...); implicit
//   Jet(const T& a, int k) the k-th independent variable (v = e_k), 0 <= k < N
//   Jet(const T& a, v)     explicit value and derivative (any Eigen vector expression)
// Every operator accepts a Jet together with a Jet of the same type, with its T, with any
// scalar further down the nesting (e.g. Jet<double,N> for Jet<Jet<double,N>,N>), and with
// any arithmetic type -- on either side.  Such "lower" scalars are constants: their
// derivative with respect to this Jet's variables is zero.
//
// Math functions (sin, cos, tan, asin, acos, atan, atan2, sinh, cosh, tanh, sqrt, cbrt,
// square, exp, expm1, log, log10, log1p, pow, abs/fabs, hypot, isfinite, isnan, isinf) are
// free functions in namespace collo found by argument-dependent lookup: call them
// unqualified.  collo::value(x) returns the innermost double of x (x itself for a double).
//
// Edge cases (what the implementation does at non-differentiable points)
// ----------------------------------------------------------------------
//   E1. sqrt(x) at x == 0: value 0, derivative factor 1/(2*0) = +inf, i.e. derivative
//       components whose seed is positive (negative) are +inf (-inf); components that are
//       exactly 0 become NaN (0 * inf), as in Ceres.  x < 0: value and derivative NaN.
//   E2. cbrt(x) at x == 0: value 0, derivative factor +inf (same rule as E1).
//   E3. asin(x), acos(x) at x == +-1: value +-pi/2 (asin) or 0 / pi (acos), derivative factor
//       1/sqrt(1 - x^2) = +inf (asin) / -inf (acos), same 0 * inf = NaN rule as E1.
//       |x| > 1: NaN.
//   E4. abs(x) (alias fabs) at x == 0 (also -0.0): value +0, derivative exactly 0 (the
//       zero subgradient).  For x > 0 it returns x, for x < 0 it returns -x; a NaN value
//       gives NaN derivatives.
//   E5. hypot(x, y) at (0, 0): value 0, derivative exactly 0 (consistent with E4, since
//       hypot(x, 0) == abs(x)).  Elsewhere d hypot = (x dx + y dy) / hypot(x, y).
//   E6. atan2(y, x): the value is std::atan2 (correct in all four quadrants, range
//       [-pi, pi]); derivative (x dy - y dx) / (x^2 + y^2) everywhere except at (0, 0),
//       where it is NaN (0 / 0).
//   E7. log(x) at x == 0: value -inf, derivative factor 1/0 = +inf.  x < 0: NaN.
//   E8. pow(x, p) with a constant (non-Jet) exponent p: derivative p x^(p-1) dx.  At x == 0
//       and p == 0 the result is exactly 1 with derivative 0; at x == 0 and 0 < p < 1 the
//       derivative factor is +inf.  Negative x works for integer p.
//       pow(b, y) with a constant base b: derivative log(b) b^y dy; for b == 0 and y > 0 the
//       result is 0 with derivative 0.  For b < 0 the derivative is NaN.
//       pow(x, y) with both Jets: derivative y x^(y-1) dx + log(x) x^y dy.  At x == 0 the
//       dy factor is 0 for y > 0 (and -inf for y == 0, so there every component becomes
//       -inf or NaN by the 0 * inf rule of E1), and the dx factor is 0 for y == 0.  For
//       x < 0 the log(x) factor is NaN, so ALL derivative components are NaN even if
//       dy == 0: use pow(x, 2), square(x) or pow(x, T(...)) -- i.e. a non-Jet exponent --
//       for constant exponents.
//   E9. isfinite(x) / isnan(x) / isinf(x) look at the value AND all derivative components
//       (recursively): isfinite is true iff all parts are finite, isnan iff any part is NaN,
//       isinf iff any part is infinite (Ceres semantics).  So isfinite(sqrt(Jet(0, 0))) is
//       false although the value 0 is finite.
//
// WARNINGS (traps)
// ----------------
//   1. Comparisons (== != < <= > >=) compare VALUES ONLY.  Two Jets with equal values but
//      different derivatives compare equal.
//   2. Branching on values makes derivatives piecewise: `x < 0 ? -x : x` differentiates
//      the branch that was taken.  At a breakpoint you get that branch's one-sided
//      derivative, and a branch that is constant in x gives derivative 0 even if the
//      overall function is continuous.  std::min/std::max/clamp behave the same way.
//   3. Do not call std::sin(jet): std:: functions do not accept Jets.  Call math functions
//      unqualified.  In generic code that must also compile for double, write
//      `using std::sin;` first (the same idiom as std::swap).
//   4. collo::value(x) throws the derivatives away.  Anything computed from value(x) is a
//      constant to the differentiation -- a silently zero derivative.  There is
//      deliberately no implicit conversion from Jet to double.
//   5. A Jet constructed from a plain number is a constant.  Only Jets seeded with
//      Jet(a, k) (or a non-zero v) carry derivatives; forgetting to seed gives zero
//      gradients without any error.  Jet(a, k) takes an int index: Jet(1.0, 2.5) seeds
//      variable 2, it does not set a derivative of 2.5.
//   6. At non-differentiable points you get inf/NaN (see E1-E8).  A single NaN derivative
//      component poisons everything computed from it; check with isfinite(), which also
//      looks at the derivatives (E9).
//   7. C++ integer arithmetic still applies to the literals you write: `1 / 2 * x` is 0.
//      Write `0.5 * x` or `x / 2`.
//   8. With Eigen, do not store expressions in `auto` variables or return them from
//      lambdas with deduced return type if they refer to local matrices; evaluate them
//      (`.eval()` or an explicit Matrix type).  This is ordinary Eigen advice but bites
//      harder with the helpers in derivatives.hpp, which call your function once.

#include <cmath>
#include <concepts>
#include <limits>
#include <ostream>
#include <type_traits>

#include <Eigen/Core>

namespace collo {

template <class T, int N>
struct Jet;

// ---------------------------------------------------------------------------------------
// Traits
// ---------------------------------------------------------------------------------------

/// True iff T is a collo::Jet (of any nesting depth).
template <class T>
inline constexpr bool is_jet_v = false;
template <class T, int N>
inline constexpr bool is_jet_v<Jet<T, N>> = true;

/// Nesting depth: 0 for arithmetic types, 1 for Jet<double, N>, 2 for Jet<Jet<double, N>, N>.
template <class T>
inline constexpr int scalar_depth_v = 0;
template <class T, int N>
inline constexpr int scalar_depth_v<Jet<T, N>> = 1 + scalar_depth_v<T>;

/// The innermost (arithmetic) scalar type: double for double and for any Jet of (Jets of) double.
template <class T>
struct inner_scalar {
  using type = T;  ///< T itself, when T is arithmetic
};
/// The innermost scalar of a Jet: that of its value type T.
template <class T, int N>
struct inner_scalar<Jet<T, N>> {
  using type = typename inner_scalar<T>::type;  ///< inner_scalar of T
};
template <class T>
using inner_scalar_t = typename inner_scalar<T>::type;

namespace detail {

// is_lower_scalar_v<S, J>: S may be combined with J as a constant operand, i.e. S is an
// arithmetic type, or J's value type T, or (recursively) a lower scalar of T.  J itself is
// never a lower scalar of J, which keeps every mixed operator overload unambiguous.
template <class S, class J>
inline constexpr bool is_lower_scalar_v = std::is_arithmetic_v<S>;
template <class S, class T, int N>
inline constexpr bool is_lower_scalar_v<S, Jet<T, N>> =
    std::is_arithmetic_v<S> || std::is_same_v<S, T> || is_lower_scalar_v<S, T>;

template <class S, class J>
concept LowerScalarOf = is_lower_scalar_v<S, J>;

template <class S>
concept Arithmetic = std::is_arithmetic_v<S>;

// Arithmetic operands are converted to the innermost scalar type of T (so `x / 3` does not
// do integer division and float Jets stay float); Jet operands are passed through.
template <class T, class S>
constexpr decltype(auto) as_operand(const S& s) {
  if constexpr (std::is_arithmetic_v<S>) {
    return static_cast<inner_scalar_t<T>>(s);
  } else {
    return (s);
  }
}

}  // namespace detail

// ---------------------------------------------------------------------------------------
// The Jet
// ---------------------------------------------------------------------------------------

/// A forward-mode dual number: the value `a` and the derivatives `v` along N directions.
/// T is double or another Jet (nesting gives higher derivatives). Its arithmetic and the
/// functions of cmath it overloads apply the chain rule.
template <class T, int N>
struct Jet {
  static_assert(N >= 1, "collo::Jet<T, N>: the derivative width N must be at least 1");

  using Scalar = T;  ///< the type of the value and of each derivative
  using DerivativeVector = Eigen::Matrix<T, N, 1>;  ///< the derivative part, N entries of T
  static constexpr int kWidth = N;                  ///< the derivative width N

  /// Value 0, derivative 0.
  Jet() : a(T(0)) { v.setZero(); }

  /// A constant: value `value`, derivative 0.
  Jet(const T& value) : a(value) { v.setZero(); }  // NOLINT(google-explicit-constructor)

  /// A constant from any arithmetic type (int, float, double, ...): derivative 0.
  /// (detail::Arithmetic<S> is std::is_arithmetic_v<S>.)
  template <detail::Arithmetic S>
  Jet(S value) : a(static_cast<T>(value)) {  // NOLINT(google-explicit-constructor)
    v.setZero();
  }

  /// The k-th independent variable: value `value`, derivative e_k (0 <= k < N).
  Jet(const T& value, int k) : a(value) {
    v.setZero();
    v[k] = T(1);
  }

  /// Explicit value and derivative part.
  template <class Derived>
  Jet(const T& value, const Eigen::MatrixBase<Derived>& derivative) : a(value), v(derivative) {}

  ///@{
  /// Compound assignment, with the derivatives of the result (by the chain rule).
  Jet& operator+=(const Jet& g) {
    a += g.a;
    v += g.v;
    return *this;
  }
  Jet& operator-=(const Jet& g) {
    a -= g.a;
    v -= g.v;
    return *this;
  }
  Jet& operator*=(const Jet& g) { return *this = *this * g; }
  Jet& operator/=(const Jet& g) { return *this = *this / g; }

  template <detail::LowerScalarOf<Jet> S>
  Jet& operator+=(const S& s) {
    a += detail::as_operand<T>(s);
    return *this;
  }
  template <detail::LowerScalarOf<Jet> S>
  Jet& operator-=(const S& s) {
    a -= detail::as_operand<T>(s);
    return *this;
  }
  template <detail::LowerScalarOf<Jet> S>
  Jet& operator*=(const S& s) {
    return *this = *this * s;
  }
  template <detail::LowerScalarOf<Jet> S>
  Jet& operator/=(const S& s) {
    return *this = *this / s;
  }
  ///@}

  T a;                 ///< value
  DerivativeVector v;  ///< derivative part (gradient with respect to the N seeded variables)
};

// ---------------------------------------------------------------------------------------
// value(): innermost double
// ---------------------------------------------------------------------------------------

/// The value of a plain number is the number itself.
template <detail::Arithmetic S>
constexpr S value(S x) {
  return x;
}

/// The innermost value of a (possibly nested) Jet, e.g. value(Jet<Jet<double,N>,N>) -> double.
template <class T, int N>
constexpr inner_scalar_t<T> value(const Jet<T, N>& x) {
  return value(x.a);
}

// ---------------------------------------------------------------------------------------
// Arithmetic.  Notation: f = a + v, g = b + w (Jets), s a constant.
// ---------------------------------------------------------------------------------------

// +(a + v) = a + v
template <class T, int N>
inline Jet<T, N> operator+(const Jet<T, N>& f) {
  return f;
}

// -(a + v) = -a - v
template <class T, int N>
inline Jet<T, N> operator-(const Jet<T, N>& f) {
  return Jet<T, N>(-f.a, -f.v);
}

// (a + v) + (b + w) = (a + b) + (v + w)
template <class T, int N>
inline Jet<T, N> operator+(const Jet<T, N>& f, const Jet<T, N>& g) {
  return Jet<T, N>(f.a + g.a, f.v + g.v);
}

// (a + v) + s = (a + s) + v
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator+(const Jet<T, N>& f, const S& s) {
  return Jet<T, N>(f.a + detail::as_operand<T>(s), f.v);
}

// s + (a + v) = (s + a) + v
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator+(const S& s, const Jet<T, N>& f) {
  return Jet<T, N>(detail::as_operand<T>(s) + f.a, f.v);
}

// (a + v) - (b + w) = (a - b) + (v - w)
template <class T, int N>
inline Jet<T, N> operator-(const Jet<T, N>& f, const Jet<T, N>& g) {
  return Jet<T, N>(f.a - g.a, f.v - g.v);
}

// (a + v) - s = (a - s) + v
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator-(const Jet<T, N>& f, const S& s) {
  return Jet<T, N>(f.a - detail::as_operand<T>(s), f.v);
}

// s - (a + v) = (s - a) - v
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator-(const S& s, const Jet<T, N>& f) {
  return Jet<T, N>(detail::as_operand<T>(s) - f.a, -f.v);
}

// (a + v) (b + w) = ab + (a w + b v)
template <class T, int N>
inline Jet<T, N> operator*(const Jet<T, N>& f, const Jet<T, N>& g) {
  return Jet<T, N>(f.a * g.a, f.a * g.v + f.v * g.a);
}

// (a + v) s = a s + v s
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator*(const Jet<T, N>& f, const S& s) {
  const auto& c = detail::as_operand<T>(s);
  return Jet<T, N>(f.a * c, f.v * c);
}

// s (a + v) = s a + s v
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator*(const S& s, const Jet<T, N>& f) {
  const auto& c = detail::as_operand<T>(s);
  return Jet<T, N>(c * f.a, c * f.v);
}

// (a + v) / (b + w) = a/b + (v - (a/b) w) / b
template <class T, int N>
inline Jet<T, N> operator/(const Jet<T, N>& f, const Jet<T, N>& g) {
  const T g_inverse = 1 / g.a;
  const T quotient = f.a / g.a;
  return Jet<T, N>(quotient, (f.v - quotient * g.v) * g_inverse);
}

// (a + v) / s = a/s + v/s
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator/(const Jet<T, N>& f, const S& s) {
  const auto& c = detail::as_operand<T>(s);
  const auto c_inverse = 1 / c;
  return Jet<T, N>(f.a / c, f.v * c_inverse);
}

// s / (a + v) = s/a - (s/a^2) v
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> operator/(const S& s, const Jet<T, N>& g) {
  const auto& c = detail::as_operand<T>(s);
  const T quotient = c / g.a;
  const T minus_quotient_by_a = -quotient / g.a;
  return Jet<T, N>(quotient, g.v * minus_quotient_by_a);
}

// ---------------------------------------------------------------------------------------
// Comparisons: values only (WARNING 1).
// ---------------------------------------------------------------------------------------

#define COLLO_JET_DEFINE_COMPARISON(op)                             \
  template <class T, int N>                                         \
  inline bool operator op(const Jet<T, N>& f, const Jet<T, N>& g) { \
    return f.a op g.a;                                              \
  }                                                                 \
  template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>     \
  inline bool operator op(const Jet<T, N>& f, const S& s) {         \
    return f.a op s;                                                \
  }                                                                 \
  template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>     \
  inline bool operator op(const S& s, const Jet<T, N>& f) {         \
    return s op f.a;                                                \
  }

COLLO_JET_DEFINE_COMPARISON(==)
COLLO_JET_DEFINE_COMPARISON(!=)
COLLO_JET_DEFINE_COMPARISON(<)
COLLO_JET_DEFINE_COMPARISON(<=)
COLLO_JET_DEFINE_COMPARISON(>)
COLLO_JET_DEFINE_COMPARISON(>=)

#undef COLLO_JET_DEFINE_COMPARISON

// ---------------------------------------------------------------------------------------
// Math functions.  Each rule is the first-order Taylor expansion f(a + v) = f(a) + f'(a) v.
// The `using std::fn;` lines make the same code work for T = double (std::fn) and for
// nested Jets (collo::fn via ADL).
// ---------------------------------------------------------------------------------------

// sin(a + v) = sin(a) + cos(a) v
template <class T, int N>
inline Jet<T, N> sin(const Jet<T, N>& f) {
  using std::cos;
  using std::sin;
  return Jet<T, N>(sin(f.a), cos(f.a) * f.v);
}

// cos(a + v) = cos(a) - sin(a) v
template <class T, int N>
inline Jet<T, N> cos(const Jet<T, N>& f) {
  using std::cos;
  using std::sin;
  return Jet<T, N>(cos(f.a), -sin(f.a) * f.v);
}

// tan(a + v) = tan(a) + (1 + tan(a)^2) v
template <class T, int N>
inline Jet<T, N> tan(const Jet<T, N>& f) {
  using std::tan;
  const T t = tan(f.a);
  return Jet<T, N>(t, (1 + t * t) * f.v);
}

// asin(a + v) = asin(a) + v / sqrt(1 - a^2)      (E3: +inf factor at a = +-1)
template <class T, int N>
inline Jet<T, N> asin(const Jet<T, N>& f) {
  using std::asin;
  using std::sqrt;
  const T factor = 1 / sqrt((1 - f.a) * (1 + f.a));
  return Jet<T, N>(asin(f.a), factor * f.v);
}

// acos(a + v) = acos(a) - v / sqrt(1 - a^2)      (E3: -inf factor at a = +-1)
template <class T, int N>
inline Jet<T, N> acos(const Jet<T, N>& f) {
  using std::acos;
  using std::sqrt;
  const T factor = -1 / sqrt((1 - f.a) * (1 + f.a));
  return Jet<T, N>(acos(f.a), factor * f.v);
}

// atan(a + v) = atan(a) + v / (1 + a^2)
template <class T, int N>
inline Jet<T, N> atan(const Jet<T, N>& f) {
  using std::atan;
  const T factor = 1 / (1 + f.a * f.a);
  return Jet<T, N>(atan(f.a), factor * f.v);
}

// atan2(b + w, a + v) = atan2(b, a) + (a w - b v) / (a^2 + b^2)   (E6: NaN at (0, 0))
template <class T, int N>
inline Jet<T, N> atan2(const Jet<T, N>& y, const Jet<T, N>& x) {
  using std::atan2;
  const T inverse_radius_squared = 1 / (x.a * x.a + y.a * y.a);
  return Jet<T, N>(atan2(y.a, x.a),
                   (x.a * inverse_radius_squared) * y.v - (y.a * inverse_radius_squared) * x.v);
}

// atan2(b + w, s) = atan2(b, s) + s w / (s^2 + b^2)
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> atan2(const Jet<T, N>& y, const S& x) {
  return atan2(y, Jet<T, N>(T(detail::as_operand<T>(x))));
}

// atan2(s, a + v) = atan2(s, a) - s v / (a^2 + s^2)
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> atan2(const S& y, const Jet<T, N>& x) {
  return atan2(Jet<T, N>(T(detail::as_operand<T>(y))), x);
}

// sinh(a + v) = sinh(a) + cosh(a) v
template <class T, int N>
inline Jet<T, N> sinh(const Jet<T, N>& f) {
  using std::cosh;
  using std::sinh;
  return Jet<T, N>(sinh(f.a), cosh(f.a) * f.v);
}

// cosh(a + v) = cosh(a) + sinh(a) v
template <class T, int N>
inline Jet<T, N> cosh(const Jet<T, N>& f) {
  using std::cosh;
  using std::sinh;
  return Jet<T, N>(cosh(f.a), sinh(f.a) * f.v);
}

// tanh(a + v) = tanh(a) + (1 - tanh(a)^2) v
template <class T, int N>
inline Jet<T, N> tanh(const Jet<T, N>& f) {
  using std::tanh;
  const T t = tanh(f.a);
  return Jet<T, N>(t, (1 - t * t) * f.v);
}

// sqrt(a + v) = sqrt(a) + v / (2 sqrt(a))        (E1: +inf factor at a = 0)
template <class T, int N>
inline Jet<T, N> sqrt(const Jet<T, N>& f) {
  using std::sqrt;
  const T root = sqrt(f.a);
  const T factor = 0.5 / root;
  return Jet<T, N>(root, factor * f.v);
}

// cbrt(a + v) = cbrt(a) + v / (3 cbrt(a)^2)      (E2: +inf factor at a = 0)
template <class T, int N>
inline Jet<T, N> cbrt(const Jet<T, N>& f) {
  using std::cbrt;
  const T root = cbrt(f.a);
  const T factor = 1 / (3 * root * root);
  return Jet<T, N>(root, factor * f.v);
}

// square(a + v) = a^2 + 2 a v
template <class T, int N>
inline Jet<T, N> square(const Jet<T, N>& f) {
  return Jet<T, N>(f.a * f.a, (2 * f.a) * f.v);
}

/// square(x) = x * x for plain numbers, so generic code can call square() unqualified.
template <detail::Arithmetic S>
constexpr S square(S x) {
  return x * x;
}

// exp(a + v) = exp(a) + exp(a) v
template <class T, int N>
inline Jet<T, N> exp(const Jet<T, N>& f) {
  using std::exp;
  const T e = exp(f.a);
  return Jet<T, N>(e, e * f.v);
}

// expm1(a + v) = expm1(a) + exp(a) v
template <class T, int N>
inline Jet<T, N> expm1(const Jet<T, N>& f) {
  using std::exp;
  using std::expm1;
  return Jet<T, N>(expm1(f.a), exp(f.a) * f.v);
}

// log(a + v) = log(a) + v / a                    (E7)
template <class T, int N>
inline Jet<T, N> log(const Jet<T, N>& f) {
  using std::log;
  const T factor = 1 / f.a;
  return Jet<T, N>(log(f.a), factor * f.v);
}

// log10(a + v) = log10(a) + v / (a ln 10)
template <class T, int N>
inline Jet<T, N> log10(const Jet<T, N>& f) {
  using std::log10;
  const T factor = 1 / (f.a * 2.302585092994045684017991454684364);
  return Jet<T, N>(log10(f.a), factor * f.v);
}

// log1p(a + v) = log1p(a) + v / (1 + a)
template <class T, int N>
inline Jet<T, N> log1p(const Jet<T, N>& f) {
  using std::log1p;
  const T factor = 1 / (1 + f.a);
  return Jet<T, N>(log1p(f.a), factor * f.v);
}

// pow(a + v, p) = a^p + p a^(p-1) v              (E8: factor 0 at a = 0, p = 0)
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> pow(const Jet<T, N>& f, const S& p) {
  using std::pow;
  const auto& c = detail::as_operand<T>(p);
  const T factor = (f.a == 0 && c == 0) ? T(0) : T(c * pow(f.a, c - 1));
  return Jet<T, N>(pow(f.a, c), factor * f.v);
}

// pow(s, a + v) = s^a + log(s) s^a v             (E8: factor 0 at s = 0, a > 0)
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> pow(const S& s, const Jet<T, N>& g) {
  using std::log;
  using std::pow;
  const auto& c = detail::as_operand<T>(s);
  const T result = pow(c, g.a);
  const T factor = (c == 0 && g.a > 0) ? T(0) : T(log(c) * result);
  return Jet<T, N>(result, factor * g.v);
}

// pow(a + v, b + w) = a^b + b a^(b-1) v + log(a) a^b w   (E8)
template <class T, int N>
inline Jet<T, N> pow(const Jet<T, N>& f, const Jet<T, N>& g) {
  using std::log;
  using std::pow;
  const T result = pow(f.a, g.a);
  const T base_factor = (f.a == 0 && g.a == 0) ? T(0) : T(g.a * pow(f.a, g.a - 1));
  const T exponent_factor = (f.a == 0 && g.a > 0) ? T(0) : T(log(f.a) * result);
  return Jet<T, N>(result, base_factor * f.v + exponent_factor * g.v);
}

// abs(a + v) = |a| + sign(a) v, with sign(0) = 0  (E4)
template <class T, int N>
inline Jet<T, N> abs(const Jet<T, N>& f) {
  using std::abs;
  using Inner = inner_scalar_t<T>;
  const Inner sign = f.a > 0    ? Inner(1)
                     : f.a < 0  ? Inner(-1)
                     : f.a == 0 ? Inner(0)
                                : std::numeric_limits<Inner>::quiet_NaN();
  return Jet<T, N>(abs(f.a), f.v * sign);
}

// fabs(a + v) = abs(a + v)
template <class T, int N>
inline Jet<T, N> fabs(const Jet<T, N>& f) {
  return abs(f);
}

// hypot(a + v, b + w) = h + (a v + b w) / h with h = hypot(a, b); derivative 0 at h = 0 (E5)
template <class T, int N>
inline Jet<T, N> hypot(const Jet<T, N>& x, const Jet<T, N>& y) {
  using std::hypot;
  const T h = hypot(x.a, y.a);
  if (h == 0) {
    return Jet<T, N>(h);
  }
  return Jet<T, N>(h, (x.a / h) * x.v + (y.a / h) * y.v);
}

// hypot(a + v, s) = hypot(a, s) + a v / hypot(a, s)
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> hypot(const Jet<T, N>& x, const S& y) {
  return hypot(x, Jet<T, N>(T(detail::as_operand<T>(y))));
}

// hypot(s, b + w) = hypot(s, b) + b w / hypot(s, b)
template <class T, int N, detail::LowerScalarOf<Jet<T, N>> S>
inline Jet<T, N> hypot(const S& x, const Jet<T, N>& y) {
  return hypot(Jet<T, N>(T(detail::as_operand<T>(x))), y);
}

// ---------------------------------------------------------------------------------------
// Classification (E9): value and all derivative components, recursively.
// ---------------------------------------------------------------------------------------

/// True iff the value and every derivative component are finite.
template <class T, int N>
inline bool isfinite(const Jet<T, N>& f) {
  using std::isfinite;
  bool result = isfinite(f.a);
  for (int i = 0; i < N; ++i) {
    result = result && isfinite(f.v[i]);
  }
  return result;
}

/// True iff the value or any derivative component is NaN.
template <class T, int N>
inline bool isnan(const Jet<T, N>& f) {
  using std::isnan;
  bool result = isnan(f.a);
  for (int i = 0; i < N; ++i) {
    result = result || isnan(f.v[i]);
  }
  return result;
}

/// True iff the value or any derivative component is infinite.
template <class T, int N>
inline bool isinf(const Jet<T, N>& f) {
  using std::isinf;
  bool result = isinf(f.a);
  for (int i = 0; i < N; ++i) {
    result = result || isinf(f.v[i]);
  }
  return result;
}

/// Prints `[a ; v0, v1, ...]` (nested Jets print recursively).
template <class T, int N>
inline std::ostream& operator<<(std::ostream& os, const Jet<T, N>& f) {
  os << '[' << f.a << " ;";
  for (int i = 0; i < N; ++i) {
    os << (i == 0 ? " " : ", ") << f.v[i];
  }
  return os << ']';
}

}  // namespace collo

// std::numeric_limits for Jets: the limits of the value type, as constants (zero derivative).
// Without it the primary template would silently return Jet() == 0 for quiet_NaN(),
// infinity(), epsilon(), ...  The functions are not constexpr because Jet is not a literal type.
namespace std {
/// std::numeric_limits of a Jet: those of its value type T, as Jets with derivative 0 (a
/// Jet is not an integer, not exact and not an IEC 559 number).
template <class T, int N>
struct numeric_limits<collo::Jet<T, N>> {
 private:
  using Jet = collo::Jet<T, N>;
  using Limits = numeric_limits<T>;

 public:
  ///@{
  /// As in std::numeric_limits of T, except as noted.
  static constexpr bool is_specialized = Limits::is_specialized;
  static constexpr bool is_signed = Limits::is_signed;
  static constexpr bool is_integer = false;
  static constexpr bool is_exact = false;
  static constexpr bool has_infinity = Limits::has_infinity;
  static constexpr bool has_quiet_NaN = Limits::has_quiet_NaN;
  static constexpr bool has_signaling_NaN = Limits::has_signaling_NaN;
  static constexpr bool is_iec559 = false;  ///< a Jet is not an IEC 559 number
  static constexpr bool is_bounded = Limits::is_bounded;
  static constexpr bool is_modulo = false;
  static constexpr int digits = Limits::digits;
  static constexpr int digits10 = Limits::digits10;
  static constexpr int max_digits10 = Limits::max_digits10;
  static constexpr int radix = Limits::radix;
  static constexpr int min_exponent = Limits::min_exponent;
  static constexpr int min_exponent10 = Limits::min_exponent10;
  static constexpr int max_exponent = Limits::max_exponent;
  static constexpr int max_exponent10 = Limits::max_exponent10;
  static constexpr bool traps = Limits::traps;
  static constexpr bool tinyness_before = Limits::tinyness_before;
  static constexpr float_round_style round_style = Limits::round_style;

  static Jet min() { return Jet(Limits::min()); }
  static Jet max() { return Jet(Limits::max()); }
  static Jet lowest() { return Jet(Limits::lowest()); }
  static Jet epsilon() { return Jet(Limits::epsilon()); }
  static Jet round_error() { return Jet(Limits::round_error()); }
  static Jet infinity() { return Jet(Limits::infinity()); }
  static Jet quiet_NaN() { return Jet(Limits::quiet_NaN()); }
  static Jet signaling_NaN() { return Jet(Limits::signaling_NaN()); }
  static Jet denorm_min() { return Jet(Limits::denorm_min()); }
  ///@}
};
}  // namespace std

#include "collo/ad/eigen.hpp"  // IWYU pragma: export
