// SPDX-License-Identifier: MIT
#pragma once

// Eigen integration for collo::Jet.
//
// Included automatically by collo/ad/jet.hpp (and including this file alone includes
// jet.hpp), so that fixed-size Eigen matrices of Jets work out of the box:
//
//     using J = collo::Jet<double, 3>;
//     Eigen::Matrix<J, 3, 1> x;                  // seed x(k) = J(value, k)
//     Eigen::Matrix3d A = ...;
//     Eigen::Matrix<J, 3, 1> y = A * x;          // mixed double * Jet product
//     J n = x.norm();                            // n.v == x / |x| (values)
//     Eigen::Matrix<J, 3, 1> z = A.cast<J>() * x;
//
// Provided here:
//   * Eigen::NumTraits<collo::Jet<T, N>>: a real, signed, non-integer scalar that requires
//     initialisation.  epsilon/dummy_precision/highest/lowest/infinity/quiet_NaN are
//     constants (zero derivative) built from NumTraits<T>.
//   * Eigen::ScalarBinaryOpTraits<Jet<T, N>, S> and <S, Jet<T, N>> for every "lower"
//     scalar S of the Jet (T itself, double/any arithmetic type, and recursively the scalars
//     below T), so expressions mixing Matrix<double> (or Matrix<T>) with Matrix<Jet> and
//     Jet * Matrix<double> etc. have Jet as their scalar type.  Mixed expressions are
//     intended for fixed-size (small) matrices; they evaluate coefficient-wise through the
//     Jet operators in jet.hpp.

#include <Eigen/Core>

#include "collo/ad/jet.hpp"

namespace Eigen {

/// Eigen's numeric traits of a Jet (Eigen needs them for matrices of Jets): those of T.
template <class T, int N>
struct NumTraits<collo::Jet<T, N>> {
  ///@{
  /// The real, non-integer, nested and literal types: the Jet itself.
  using Real = collo::Jet<T, N>;
  using NonInteger = collo::Jet<T, N>;
  using Nested = collo::Jet<T, N>;
  using Literal = collo::Jet<T, N>;
  ///@}

  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (N + 1) * NumTraits<T>::ReadCost,
    AddCost = (N + 1) * NumTraits<T>::AddCost,
    MulCost = (2 * N + 1) * NumTraits<T>::MulCost + N * NumTraits<T>::AddCost
  };

  ///@{
  /// Eigen's constants and precisions, those of T (as Jets with derivative 0).
  static Real epsilon() { return Real(NumTraits<T>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<T>::dummy_precision()); }
  static Real highest() { return Real(NumTraits<T>::highest()); }
  static Real lowest() { return Real(NumTraits<T>::lowest()); }
  static Real infinity() { return Real(NumTraits<T>::infinity()); }
  static Real quiet_NaN() { return Real(NumTraits<T>::quiet_NaN()); }
  static int digits10() { return NumTraits<T>::digits10(); }
  static int digits() { return NumTraits<T>::digits(); }
  static int min_exponent() { return NumTraits<T>::min_exponent(); }
  static int max_exponent() { return NumTraits<T>::max_exponent(); }
  ///@}
};

/// Jet op S -> Jet, for every constant operand type S of the Jet (see collo::detail).
template <class T, int N, class S, class BinaryOp>
requires collo::detail::is_lower_scalar_v<S, collo::Jet<T, N>>
struct ScalarBinaryOpTraits<collo::Jet<T, N>, S, BinaryOp> {
  using ReturnType = collo::Jet<T, N>;  ///< Jet
};

/// S op Jet -> Jet.
template <class T, int N, class S, class BinaryOp>
requires collo::detail::is_lower_scalar_v<S, collo::Jet<T, N>>
struct ScalarBinaryOpTraits<S, collo::Jet<T, N>, BinaryOp> {
  using ReturnType = collo::Jet<T, N>;  ///< Jet
};

}  // namespace Eigen
