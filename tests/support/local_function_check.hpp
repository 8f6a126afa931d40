// SPDX-License-Identifier: MIT
#pragma once
// Checks a local function (collo/nlp/local_function.hpp) piece by piece, whatever it is: a
// mechanics term, a contact row, a test function of an AD block.
//
//   const auto r = collo_test::check_local_function<W, M>(f, z, p, w);
//
//   * the engine's AD Jacobian (nlp/local_derivatives.hpp) against central differences of f on
//     doubles;
//   * the engine's AD Hessian of sum_m w_m f_m against central differences of the AD gradient of
//     sum_m w_m f_m;
//   * f.jacobian, if f has one, against the AD Jacobian;
//   * f.weighted_hessian, if f has one, against the AD Hessian;
//   * the engine's local_jacobian, local_weighted_hessian and local_weighted_gradient_and_hessian
//     return those pieces;
//   * for a function with a Cache: each piece with a fresh cache equals, bitwise, the same piece
//     with a cache shared by calls at z, at another point and at z again, in either order.
//
// It returns the pieces (analytic if present, else AD) so a test can assert their structure.

#include <catch2/catch.hpp>
#include <collo/ad/hessian_jet.hpp>
#include <collo/ad/jet.hpp>
#include <collo/nlp/local_derivatives.hpp>
#include <collo/nlp/local_function.hpp>
#include <collo/nlp/local_pattern.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace collo_test {

template <int W, int M>
struct LocalPieces {
  std::array<double, M * W> jacobian;                // d f_m / d z_c at [m * W + c]
  std::array<double, W*(W + 1) / 2> hessian;         // of sum_m w_m f_m, HessianJet<W> packing
  double largest_jacobian = 0, largest_hessian = 0;  // so a test can assert they are not zero
};

namespace detail {

template <int W, int M, class F>
std::array<double, M * W> ad_jacobian(const F& f, const std::array<double, W>& z, double p) {
  std::array<double, M * W> d;
  collo::nlp::ad_jacobian<W, M>(f, z, p, d);
  return d;
}

template <int W, int M, class F>
std::array<double, W*(W + 1) / 2> ad_hessian(const F& f, const std::array<double, W>& z, double p,
                                             const std::array<double, M>& w) {
  std::array<double, W*(W + 1) / 2> h;
  collo::nlp::ad_weighted_hessian<W, M>(f, z, p, w, nullptr, h);
  return h;
}

template <int W, int M, class F>
collo::Vector<double, M> values(const F& f, const std::array<double, W>& z, double p) {
  collo::Vector<double, W> zd;
  for (int c = 0; c < W; ++c) zd[c] = z[c];
  collo::Vector<double, M> out;
  f(zd, p, out);
  return out;
}

inline double relative(double a, double b) { return std::abs(a - b) / (1.0 + std::abs(b)); }

}  // namespace detail

template <int W, int M, class F>
LocalPieces<W, M> check_local_function(const F& f, const std::array<double, W>& z, double p,
                                       const std::array<double, M>& w) {
  STATIC_REQUIRE(collo::nlp::LocalFunction<F, W, M>);
  using H = collo::HessianJet<W>;
  const auto jacobian = detail::ad_jacobian<W, M>(f, z, p);
  const auto hessian = detail::ad_hessian<W, M>(f, z, p, w);

  // AD against central differences.
  const double step = 1e-6;
  double worst_jacobian = 0, worst_hessian = 0;
  for (int c = 0; c < W; ++c) {
    std::array<double, W> zp = z, zm = z;
    zp[c] += step;
    zm[c] -= step;
    const collo::Vector<double, M> d =
        (detail::values<W, M>(f, zp, p) - detail::values<W, M>(f, zm, p)) / (2 * step);
    for (int m = 0; m < M; ++m)
      worst_jacobian = std::max(worst_jacobian, detail::relative(jacobian[m * W + c], d[m]));
    // Column c of the Hessian: the difference of the weighted gradient.
    const auto jp = detail::ad_jacobian<W, M>(f, zp, p), jm = detail::ad_jacobian<W, M>(f, zm, p);
    for (int r = 0; r < W; ++r) {
      double g = 0;
      for (int m = 0; m < M; ++m) g += w[m] * (jp[m * W + r] - jm[m * W + r]);
      const int packed = r >= c ? H::index(r, c) : H::index(c, r);
      worst_hessian = std::max(worst_hessian, detail::relative(hessian[packed], g / (2 * step)));
    }
  }
  CHECK(worst_jacobian < 1e-6);
  CHECK(worst_hessian < 1e-6);

  // The structure found once at set-up (nlp/local_pattern.hpp) holds every nonzero here.
  const auto pattern = collo::nlp::local_pattern<W, M>(f, p);
  int outside = 0;
  for (int m = 0; m < M; ++m)
    for (int c = 0; c < W; ++c)
      if (jacobian[m * W + c] != 0.0 && !pattern.jacobian[m][c]) ++outside;
  for (int e = 0; e < H::kPairs; ++e)
    if (hessian[e] != 0.0 && !pattern.hessian[e]) ++outside;
  CHECK(outside == 0);

  LocalPieces<W, M> pieces{jacobian, hessian};
  using Cache = collo::nlp::CacheOf<F>;
  if constexpr (collo::nlp::HasJacobian<F, W, M>) {
    Cache fresh{};
    collo::nlp::analytic_jacobian<W, M>(f, z, p, pieces.jacobian, fresh);
    double worst = 0;
    for (int e = 0; e < M * W; ++e)
      worst = std::max(worst, detail::relative(pieces.jacobian[e], jacobian[e]));
    CHECK(worst < 1e-12);
  }
  if constexpr (collo::nlp::HasWeightedHessian<F, W, M>) {
    Cache fresh{};
    collo::nlp::analytic_weighted_hessian<W, M>(f, z, p, w, pieces.hessian, fresh);
    double worst = 0;
    for (int e = 0; e < H::kPairs; ++e)
      worst = std::max(worst, detail::relative(pieces.hessian[e], hessian[e]));
    CHECK(worst < 1e-12);
  }
  if constexpr (collo::nlp::HasCache<F>) {
    // One cache across points: a stale entry would show as a difference from the fresh pieces.
    std::array<double, W> other = z;
    for (int c = 0; c < W; ++c) other[c] += 0.1 * (c % 3 + 1);
    Cache shared{};
    std::array<double, M * W> j;
    std::array<double, W*(W + 1) / 2> h;
    if constexpr (collo::nlp::HasJacobian<F, W, M>) {
      collo::nlp::analytic_jacobian<W, M>(f, z, p, j, shared);
      CHECK(j == pieces.jacobian);
    }
    if constexpr (collo::nlp::HasWeightedHessian<F, W, M>) {
      collo::nlp::analytic_weighted_hessian<W, M>(f, other, p, w, h, shared);
      Cache fresh{};
      std::array<double, W*(W + 1) / 2> at_other;
      collo::nlp::analytic_weighted_hessian<W, M>(f, other, p, w, at_other, fresh);
      CHECK(h == at_other);
      collo::nlp::analytic_weighted_hessian<W, M>(f, z, p, w, h, shared);
      CHECK(h == pieces.hessian);
    }
    if constexpr (collo::nlp::HasJacobian<F, W, M>) {
      collo::nlp::analytic_jacobian<W, M>(f, other, p, j, shared);
      Cache fresh{};
      std::array<double, M * W> at_other;
      collo::nlp::analytic_jacobian<W, M>(f, other, p, at_other, fresh);
      CHECK(j == at_other);
      collo::nlp::analytic_jacobian<W, M>(f, z, p, j, shared);
      CHECK(j == pieces.jacobian);
    }
  }
  // The engine's dispatch (nlp/local_derivatives.hpp) returns these pieces.
  {
    Cache fresh{};
    std::array<double, M * W> j;
    std::array<double, W*(W + 1) / 2> h;
    std::array<double, W> g;
    collo::nlp::local_jacobian<W, M>(f, z, p, j, fresh);
    CHECK(j == pieces.jacobian);
    collo::nlp::local_weighted_hessian<W, M>(f, z, p, w, h, fresh);
    CHECK(h == pieces.hessian);
    collo::nlp::local_weighted_gradient_and_hessian<W, M>(f, z, p, w, g, h, fresh);
    CHECK(h == pieces.hessian);
    double worst = 0;
    for (int c = 0; c < W; ++c) {
      double expected = 0;
      for (int m = 0; m < M; ++m) expected += w[m] * jacobian[m * W + c];
      worst = std::max(worst, detail::relative(g[c], expected));
    }
    CHECK(worst < 1e-12);
  }
  for (double v : pieces.jacobian)
    pieces.largest_jacobian = std::max(pieces.largest_jacobian, std::abs(v));
  for (double v : pieces.hessian)
    pieces.largest_hessian = std::max(pieces.largest_hessian, std::abs(v));
  return pieces;
}

}  // namespace collo_test
