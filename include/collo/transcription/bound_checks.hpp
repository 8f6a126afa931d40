// SPDX-License-Identifier: MIT
#pragma once
// The checks a problem applies to what it is given: sizes known at compile time where they can
// be, bounds that some finite value satisfies, values that are finite. Each names the caller's
// line (error.hpp).

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <source_location>
#include <type_traits>

#include "collo/ad/vector.hpp"
#include "collo/error.hpp"

namespace collo {

namespace detail {
template <class Z>
using ScalarOf = typename std::decay_t<Z>::Scalar;

/// A vector type whose size is N, or known only at run time (then checked there).
template <class D, int N>
concept SizedFor = D::ColsAtCompileTime == 1 &&
                   (D::SizeAtCompileTime == Eigen::Dynamic || D::SizeAtCompileTime == N);

template <int M, class B>
Vector<double, M> as_rows(const B& b) {
  if constexpr (std::is_arithmetic_v<B>)
    return Vector<double, M>::Constant(static_cast<double>(b));
  else
    return b;
}

inline void check_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int size,
                         const char* what, const std::source_location& where) {
  COLLO_CHECK_SIZE_AT(where, lower.size(), size, what << " (lower)");
  COLLO_CHECK_SIZE_AT(where, upper.size(), size, what << " (upper)");
  for (int i = 0; i < size; ++i) {
    COLLO_CHECK_AT(where, !std::isnan(lower[i]) && !std::isnan(upper[i]),
                   what << ": component " << i << " is NaN (expected a number or +-infinity)");
    COLLO_CHECK_AT(where, lower[i] <= upper[i],
                   what << ": component " << i << " has lower bound " << lower[i]
                        << " above upper bound " << upper[i]);
    COLLO_CHECK_AT(where,
                   lower[i] < std::numeric_limits<double>::infinity() &&
                       upper[i] > -std::numeric_limits<double>::infinity(),
                   what << ": component " << i << " has bounds [" << lower[i] << ", " << upper[i]
                        << "] that no finite value satisfies");
  }
}

inline void check_finite(const Eigen::VectorXd& v, const char* what,
                         const std::source_location& where) {
  for (int i = 0; i < v.size(); ++i)
    COLLO_CHECK_AT(where, std::isfinite(v[i]),
                   what << ": entry " << i << " is " << v[i] << " (expected a finite value)");
}
}  // namespace detail

}  // namespace collo
