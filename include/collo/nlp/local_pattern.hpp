// SPDX-License-Identifier: MIT
#pragma once
// The exact sparsity of a local function (nlp/local_function.hpp), found once at set-up.
//
// A local function declares W inputs; its outputs rarely depend on all of them, and its Hessian
// pairs even fewer (a body's position is linear in the base's x and y, so no Hessian entry pairs
// them with anything). local_pattern() runs the function once on SparsityJet<W>
// (ad/sparsity_jet.hpp) and keeps the entries that can be nonzero at any point; the components that
// scatter a local function's derivatives (nlp::AdBlockSet, mechanics::StructuredDynamics) register
// only those with the NLP, so Ipopt and its linear solver see the true structure. A function that
// compares or reads a value (a branch) cannot be run on structures: it keeps its declared, dense
// pattern.

#include <array>
#include <bitset>
#include <utility>
#include <vector>

#include "collo/ad/sparsity_jet.hpp"
#include "collo/ad/vector.hpp"

namespace collo::nlp {

/// Which derivatives of a local function of W inputs and M outputs can be nonzero.
template <int W, int M>
struct LocalPattern {
  static constexpr int kPairs = W * (W + 1) / 2;  ///< entries of a packed Hessian
  /// jacobian[m][c]: d out_m / d z_c can be nonzero.
  std::array<std::bitset<W>, M> jacobian;
  /// hessian[HessianJet<W>::index(i, j)], i >= j: the Hessian of some weighted sum of the outputs
  /// can have a nonzero (i, j) entry.
  std::bitset<kPairs> hessian;
  /// True if found from the function's operations, false if the function needs values (the
  /// pattern is then dense).
  bool structural = false;

  /// The Jacobian entries m * W + c that can be nonzero, ascending.
  std::vector<int> jacobian_entries() const {
    std::vector<int> entries;
    for (int m = 0; m < M; ++m)
      for (int c = 0; c < W; ++c)
        if (jacobian[m][c]) entries.push_back(m * W + c);
    return entries;
  }
  /// The packed Hessian pairs that can be nonzero, ascending.
  std::vector<int> hessian_pairs() const {
    std::vector<int> pairs;
    for (int e = 0; e < kPairs; ++e)
      if (hessian[e]) pairs.push_back(e);
    return pairs;
  }
  /// (i, j), i >= j, of the packed pair index(i, j) = i (i + 1) / 2 + j.
  static std::pair<int, int> unpack(int pair) {
    int i = 0;
    while ((i + 1) * (i + 2) / 2 <= pair) ++i;
    return {i, pair - i * (i + 1) / 2};
  }

  /// Every entry (a function whose structure cannot be found).
  static LocalPattern dense() {
    LocalPattern p;
    for (auto& row : p.jacobian) row.set();
    p.hessian.set();
    return p;
  }
};

/// The pattern of f(z, parameter, out) over its W inputs (see the opening comment).
template <int W, int M, class F>
LocalPattern<W, M> local_pattern(const F& f, double parameter) {
  using S = SparsityJet<W>;
  try {
    Vector<S, W> z;
    for (int c = 0; c < W; ++c) z[c] = S::variable(c);
    Vector<S, M> out;
    for (int m = 0; m < M; ++m) out[m] = S();
    f(z, parameter, out);
    LocalPattern<W, M> p;
    for (int m = 0; m < M; ++m) {
      p.jacobian[m] = out[m].g;
      p.hessian |= out[m].h;
    }
    p.structural = true;
    return p;
  } catch (const StructureUnknown&) {
    return LocalPattern<W, M>::dense();
  }
}

}  // namespace collo::nlp
