// SPDX-License-Identifier: MIT
#pragma once
// Seeding helpers for derivatives of a function along a direction, with the q-derivatives of
// that directional derivative: the building block of the analytic Hessians of mechanics terms
// and contact rows (derivatives in q alone, width m, instead of the width of every input).

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/jet.hpp"
#include "collo/ad/vector.hpp"

namespace collo {

/// q_i = z_i as the variables of HessianJet<m>, each with a derivative d_i along a direction:
/// a function of these gives its value with q-gradient and q-Hessian (.a) and its derivative
/// along d with the same q-derivatives (.v[0]).
template <int m, class Z, class D>
Vector<Jet<HessianJet<m>, 1>, m> seeded_along(const Z& z, const D& d) {
  using H = HessianJet<m>;
  Vector<Jet<H, 1>, m> q;
  for (int i = 0; i < m; ++i) {
    q[i] = Jet<H, 1>(H(z[i], i));
    q[i].v[0] = H(d[i]);
  }
  return q;
}

}  // namespace collo
