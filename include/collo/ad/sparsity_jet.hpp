// SPDX-License-Identifier: MIT
#pragma once

// collo::SparsityJet -- which derivatives of a function can be nonzero, found by running it.
// ========================================================================================
//
// A SparsityJet<N> stands where a HessianJet<N> would (see hessian_jet.hpp) and carries, instead
// of numbers, the *structure* of the value, gradient and Hessian with respect to N variables:
//
//   a        false only if the value is identically zero (a literal 0, or a product with one)
//   g[i]     the value may depend on variable i
//   h[(i,j)] the Hessian entry (i, j) may be nonzero
//
// Each operation applies the rule of its calculus to sets (Walther, "Computing sparse Hessians
// with automatic differentiation", ACM TOMS 34, 2008): a sum unites its operands' sets, a product
// x y adds the pairs g_x x g_y to them, a nonlinear function of x adds g_x x g_x. A function that
// is run once on these gives a pattern that contains every entry the same code can make nonzero
// at any point: the rules never drop a dependence, and an entry is left out only when no path of
// operations links the two variables nonlinearly (for a body, `x_b + l sin(th)`: x_b enters the
// position linearly, so no Hessian entry pairs it with anything).
//
// What the rules cannot know is a value. A comparison (a branch, a max, abs) or value() on a
// SparsityJet throws collo::StructureUnknown, and the caller (nlp::local_pattern) then keeps the
// dense pattern that the function's declared inputs give. So a pattern found here is safe by
// construction, not by sampling: the only way to lose an entry would be an operation whose set
// rule is wrong, and each rule is tested against HessianJet (tests/ad/sparsity_jet.test.cpp).
// Constants multiply by their value: a mass of 0 (a rotor) removes its body's share.

#include <Eigen/Core>
#include <bitset>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "collo/ad/jet.hpp"

namespace collo {

/// Thrown by a SparsityJet asked for a value (a comparison, a branch, value()): the structure of
/// the function then depends on where it is evaluated, and its declared pattern is kept.
class StructureUnknown : public std::logic_error {
 public:
  StructureUnknown()
      : std::logic_error(
            "collo: a SparsityJet has no value (the function compares or reads one, so its "
            "structure depends on the point)") {}
};

/// The structure of a value, its gradient and its Hessian in N variables (see the opening
/// comment): which of them may be nonzero.
template <int N>
struct SparsityJet {
  static_assert(N >= 1, "collo::SparsityJet<N>: the number of variables N must be at least 1");
  static constexpr int kWidth = N;                ///< number of variables N
  static constexpr int kPairs = N * (N + 1) / 2;  ///< entries of the Hessian's lower triangle
  /// Position of H(i, j), j <= i, packed as HessianJet<N> packs it.
  static constexpr int index(int i, int j) { return i * (i + 1) / 2 + j; }

  SparsityJet() = default;
  /// A constant: nonzero unless it is 0.
  template <detail::Arithmetic S>
  SparsityJet(S value) : a(value != S(0)) {}  // NOLINT
  /// The k-th variable (0 <= k < N).
  static SparsityJet variable(int k) {
    SparsityJet x;
    x.a = true;
    x.g.set(k);
    return x;
  }

  /// H(i, j) may be nonzero (either order).
  bool hessian(int i, int j) const { return i >= j ? h[index(i, j)] : h[index(j, i)]; }

  ///@{
  /// Compound assignment: the structure of the result.
  SparsityJet& operator+=(const SparsityJet& o) {
    a = a || o.a;
    g |= o.g;
    h |= o.h;
    return *this;
  }
  SparsityJet& operator-=(const SparsityJet& o) { return *this += o; }
  SparsityJet& operator*=(const SparsityJet& o);
  SparsityJet& operator/=(const SparsityJet& o);
  template <detail::Arithmetic S>
  SparsityJet& operator+=(S s) {
    a = a || s != S(0);
    return *this;
  }
  template <detail::Arithmetic S>
  SparsityJet& operator-=(S s) {
    return *this += s;
  }
  template <detail::Arithmetic S>
  SparsityJet& operator*=(S s) {
    if (s == S(0)) *this = SparsityJet();
    return *this;
  }
  template <detail::Arithmetic S>
  SparsityJet& operator/=(S) {
    return *this;
  }
  ///@}

  bool a = false;         ///< the value may be nonzero
  std::bitset<N> g;       ///< the gradient's entries that may be nonzero
  std::bitset<kPairs> h;  ///< the Hessian's (lower triangle, packed) that may be nonzero
};

namespace detail {

template <int N>
void add_pairs(std::bitset<SparsityJet<N>::kPairs>& h, const std::bitset<N>& x,
               const std::bitset<N>& y) {
  for (int i = 0; i < N; ++i) {
    if (!x[i] && !y[i]) continue;
    for (int j = 0; j <= i; ++j)
      if ((x[i] && y[j]) || (y[i] && x[j])) h.set(SparsityJet<N>::index(i, j));
  }
}

// f(x) for a nonlinear f that is zero at zero or not (f(0) != 0: cos, exp, ...).
template <int N>
SparsityJet<N> nonlinear(const SparsityJet<N>& x, bool zero_at_zero) {
  SparsityJet<N> r = x;
  r.a = x.a || !zero_at_zero;
  add_pairs<N>(r.h, x.g, x.g);
  return r;
}

// f(x, y) for a nonlinear f of both.
template <int N>
SparsityJet<N> nonlinear(const SparsityJet<N>& x, const SparsityJet<N>& y) {
  SparsityJet<N> r;
  r.a = true;
  r.g = x.g | y.g;
  r.h = x.h | y.h;
  add_pairs<N>(r.h, r.g, r.g);
  return r;
}

}  // namespace detail

/// No value: comparisons and value() throw StructureUnknown.
template <int N>
double value(const SparsityJet<N>&) {
  throw StructureUnknown();
}

/// The innermost scalar of a SparsityJet: double (what its constants are).
template <int N>
struct inner_scalar<SparsityJet<N>> {
  using type = double;  ///< double
};

///@{
/// Arithmetic on structures (the rules of the opening comment).
template <int N>
inline SparsityJet<N> operator+(const SparsityJet<N>& x) {
  return x;
}
template <int N>
inline SparsityJet<N> operator-(const SparsityJet<N>& x) {
  return x;
}
template <int N>
inline SparsityJet<N> operator+(SparsityJet<N> x, const SparsityJet<N>& y) {
  return x += y;
}
template <int N>
inline SparsityJet<N> operator-(SparsityJet<N> x, const SparsityJet<N>& y) {
  return x += y;
}
template <int N>
inline SparsityJet<N> operator*(const SparsityJet<N>& x, const SparsityJet<N>& y) {
  // d(xy) = y dx + x dy; d2(xy) = y d2x + x d2y + dx dy^T + dy dx^T. A factor that is identically
  // zero has no gradient or Hessian either, so the product is then zero.
  SparsityJet<N> r;
  if (!x.a || !y.a) return r;
  r.a = true;
  r.g = x.g | y.g;
  r.h = x.h | y.h;
  detail::add_pairs<N>(r.h, x.g, y.g);
  return r;
}
template <int N>
inline SparsityJet<N> operator/(const SparsityJet<N>& x, const SparsityJet<N>& y) {
  // x * (1 / y): 1 / y is nonlinear in y and never zero.
  return x * detail::nonlinear(y, false);
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator+(SparsityJet<N> x, S s) {
  return x += s;
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator+(S s, SparsityJet<N> x) {
  return x += s;
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator-(SparsityJet<N> x, S s) {
  return x += s;
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator-(S s, SparsityJet<N> x) {
  return x += s;
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator*(SparsityJet<N> x, S s) {
  return x *= s;
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator*(S s, SparsityJet<N> x) {
  return x *= s;
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator/(SparsityJet<N> x, S) {
  return x;
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> operator/(S s, const SparsityJet<N>& x) {
  return s == S(0) ? SparsityJet<N>() : detail::nonlinear(x, false);
}
///@}

template <int N>
SparsityJet<N>& SparsityJet<N>::operator*=(const SparsityJet<N>& o) {
  return *this = *this * o;
}
template <int N>
SparsityJet<N>& SparsityJet<N>::operator/=(const SparsityJet<N>& o) {
  return *this = *this / o;
}

// Comparisons need values: they throw, and the caller keeps the declared (dense) pattern.
#define COLLO_SPARSITY_JET_COMPARISON(op)                                 \
  template <int N>                                                        \
  inline bool operator op(const SparsityJet<N>&, const SparsityJet<N>&) { \
    throw StructureUnknown();                                             \
  }                                                                       \
  template <int N, detail::Arithmetic S>                                  \
  inline bool operator op(const SparsityJet<N>&, S) {                     \
    throw StructureUnknown();                                             \
  }                                                                       \
  template <int N, detail::Arithmetic S>                                  \
  inline bool operator op(S, const SparsityJet<N>&) {                     \
    throw StructureUnknown();                                             \
  }
COLLO_SPARSITY_JET_COMPARISON(==)
COLLO_SPARSITY_JET_COMPARISON(!=)
COLLO_SPARSITY_JET_COMPARISON(<)
COLLO_SPARSITY_JET_COMPARISON(<=)
COLLO_SPARSITY_JET_COMPARISON(>)
COLLO_SPARSITY_JET_COMPARISON(>=)
#undef COLLO_SPARSITY_JET_COMPARISON

///@{
/// Nonlinear functions: f(0) = 0 keeps an identically zero argument zero.
#define COLLO_SPARSITY_JET_UNARY(fn, zero_at_zero)    \
  template <int N>                                    \
  inline SparsityJet<N> fn(const SparsityJet<N>& x) { \
    return detail::nonlinear(x, zero_at_zero);        \
  }
COLLO_SPARSITY_JET_UNARY(sin, true)
COLLO_SPARSITY_JET_UNARY(cos, false)
COLLO_SPARSITY_JET_UNARY(tan, true)
COLLO_SPARSITY_JET_UNARY(asin, true)
COLLO_SPARSITY_JET_UNARY(acos, false)
COLLO_SPARSITY_JET_UNARY(atan, true)
COLLO_SPARSITY_JET_UNARY(sinh, true)
COLLO_SPARSITY_JET_UNARY(cosh, false)
COLLO_SPARSITY_JET_UNARY(tanh, true)
COLLO_SPARSITY_JET_UNARY(sqrt, true)
COLLO_SPARSITY_JET_UNARY(cbrt, true)
COLLO_SPARSITY_JET_UNARY(square, true)
COLLO_SPARSITY_JET_UNARY(exp, false)
COLLO_SPARSITY_JET_UNARY(expm1, true)
COLLO_SPARSITY_JET_UNARY(log, false)
COLLO_SPARSITY_JET_UNARY(log10, false)
COLLO_SPARSITY_JET_UNARY(log1p, true)
#undef COLLO_SPARSITY_JET_UNARY
// |x| is linear on either side of 0, but which side is a value: its Hessian is kept as a
// nonlinear function's would be (a superset is safe).
template <int N>
inline SparsityJet<N> abs(const SparsityJet<N>& x) {
  return detail::nonlinear(x, true);
}
template <int N>
inline SparsityJet<N> fabs(const SparsityJet<N>& x) {
  return detail::nonlinear(x, true);
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> pow(const SparsityJet<N>& x, S exponent) {
  if (exponent == S(0)) return SparsityJet<N>(1.0);
  if (exponent == S(1)) return x;
  return detail::nonlinear(x, exponent > S(0));
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> pow(S base, const SparsityJet<N>& y) {
  return base == S(0) ? SparsityJet<N>() : detail::nonlinear(y, false);
}
template <int N>
inline SparsityJet<N> pow(const SparsityJet<N>& x, const SparsityJet<N>& y) {
  return detail::nonlinear(x, y);
}
template <int N>
inline SparsityJet<N> atan2(const SparsityJet<N>& y, const SparsityJet<N>& x) {
  return detail::nonlinear(y, x);
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> atan2(const SparsityJet<N>& y, S x) {
  return detail::nonlinear(y, SparsityJet<N>(x));
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> atan2(S y, const SparsityJet<N>& x) {
  return detail::nonlinear(SparsityJet<N>(y), x);
}
template <int N>
inline SparsityJet<N> hypot(const SparsityJet<N>& x, const SparsityJet<N>& y) {
  return detail::nonlinear(x, y);
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> hypot(const SparsityJet<N>& x, S y) {
  return detail::nonlinear(x, SparsityJet<N>(y));
}
template <int N, detail::Arithmetic S>
inline SparsityJet<N> hypot(S x, const SparsityJet<N>& y) {
  return detail::nonlinear(SparsityJet<N>(x), y);
}
/// Finiteness is a value: it throws, as comparisons do.
template <int N>
inline bool isfinite(const SparsityJet<N>&) {
  throw StructureUnknown();
}
template <int N>
inline bool isnan(const SparsityJet<N>&) {
  throw StructureUnknown();
}
template <int N>
inline bool isinf(const SparsityJet<N>&) {
  throw StructureUnknown();
}
///@}

}  // namespace collo

namespace std {
/// The limits of double, as structures (nonzero constants), so that generic code compiles.
template <int N>
struct numeric_limits<collo::SparsityJet<N>> : numeric_limits<double> {};
}  // namespace std

namespace Eigen {

/// Eigen's numeric traits of a SparsityJet: those of double, for matrices of structures.
template <int N>
struct NumTraits<collo::SparsityJet<N>> : NumTraits<double> {
  ///@{
  /// The real, non-integer, nested and literal types: the SparsityJet itself.
  using Real = collo::SparsityJet<N>;
  using NonInteger = collo::SparsityJet<N>;
  using Nested = collo::SparsityJet<N>;
  using Literal = collo::SparsityJet<N>;
  ///@}
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  ///@{
  /// Eigen's constants, as nonzero constants.
  static Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static Real highest() { return Real(NumTraits<double>::highest()); }
  static Real lowest() { return Real(NumTraits<double>::lowest()); }
  static Real infinity() { return Real(NumTraits<double>::infinity()); }
  static Real quiet_NaN() { return Real(NumTraits<double>::quiet_NaN()); }
  ///@}
};

/// SparsityJet op arithmetic -> SparsityJet.
template <int N, class S, class BinaryOp>
requires std::is_arithmetic_v<S>
struct ScalarBinaryOpTraits<collo::SparsityJet<N>, S, BinaryOp> {
  using ReturnType = collo::SparsityJet<N>;  ///< SparsityJet
};
/// Arithmetic op SparsityJet -> SparsityJet.
template <int N, class S, class BinaryOp>
requires std::is_arithmetic_v<S>
struct ScalarBinaryOpTraits<S, collo::SparsityJet<N>, BinaryOp> {
  using ReturnType = collo::SparsityJet<N>;  ///< SparsityJet
};

}  // namespace Eigen
