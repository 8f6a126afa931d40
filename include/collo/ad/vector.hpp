// SPDX-License-Identifier: MIT
#pragma once
// collo::Vector<T, N>: the fixed-size column vector every policy function, local function and
// AD helper works with (a double, a Jet or a nested Jet as T).
// Tutorial: docs/tutorial.md, step 1.

#include <Eigen/Core>

namespace collo {

/// A fixed-size column vector of scalar T, the type every policy function receives.
template <class T, int N>
using Vector = Eigen::Matrix<T, N, 1>;

}  // namespace collo
