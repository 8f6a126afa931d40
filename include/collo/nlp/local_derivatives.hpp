// SPDX-License-Identifier: MIT
#pragma once
// collo's one derivative engine: the derivatives of a local function (nlp/local_function.hpp) at
// one instance's inputs, from the function's own pieces where it has them and by forward-mode AD
// where it does not. Every component that differentiates local functions (nlp::AdBlockSet, the
// structured dynamics of mechanics, the differential defects) calls these, so the dispatch, the
// AD fallback and the packing are written once:
//
//   local_jacobian<W, M>(f, z, p, J, cache)          J[m * W + c] = d out_m / d z_c
//   local_weighted_hessian<W, M>(f, z, p, w, H, cache)
//                                                    H: the Hessian of sum_m w_m out_m, packed
//                                                    as HessianJet<W> packs it
//   local_weighted_gradient_and_hessian<W, M>(f, z, p, w, G, H, cache)
//                                                    and G = sum_m w_m grad out_m with it
//
// The AD fallback seeds every input (ad/seeding.hpp) and runs f once on Jet<double, W> or
// HessianJet<W>. Each is instantiated only for a function without the matching piece, so a
// function that brings its pieces never compiles its wide duals. Which of these entries can be
// nonzero is found once, at set-up, by nlp::local_pattern (nlp/local_pattern.hpp).

#include <array>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/jet.hpp"
#include "collo/ad/seeding.hpp"
#include "collo/ad/vector.hpp"
#include "collo/nlp/local_function.hpp"

namespace collo::nlp {

/// Calls f's own Jacobian, with the instance's cache if f has one.
template <int W, int M, class F>
void analytic_jacobian(const F& f, const std::array<double, W>& z, double p,
                       std::array<double, M * W>& J, CacheOf<F>& cache) {
  if constexpr (HasCache<F>)
    f.jacobian(z, p, J, cache);
  else
    f.jacobian(z, p, J);
}

/// Calls f's own weighted Hessian, with the instance's cache if f has one.
template <int W, int M, class F>
void analytic_weighted_hessian(const F& f, const std::array<double, W>& z, double p,
                               const std::array<double, M>& w, std::array<double, W*(W + 1) / 2>& H,
                               CacheOf<F>& cache) {
  if constexpr (HasCache<F>)
    f.weighted_hessian(z, p, w, H, cache);
  else
    f.weighted_hessian(z, p, w, H);
}

/// f on its inputs z, every one a variable of the dual D. A function that takes its inputs as
/// several vectors may seed them itself, in place, with f.seeded<D>(z, p, out) (collo's
/// FirstOrderRates does: it saves copying the duals into the policy's x and u); else z is
/// seeded as one vector.
template <class D, int W, int M, class F>
void evaluate_seeded(const F& f, const std::array<double, W>& z, double p, Vector<D, M>& out) {
  if constexpr (requires { f.template seeded<D>(z, p, out); })
    f.template seeded<D>(z, p, out);
  else
    f(seed_variables<D, W>([&](int c) { return z[c]; }), p, out);
}

/// The Jacobian of f by AD: every input a variable of Jet<double, W>.
template <int W, int M, class F>
void ad_jacobian(const F& f, const std::array<double, W>& z, double p,
                 std::array<double, M * W>& J) {
  using D = Jet<double, W>;
  Vector<D, M> out;
  evaluate_seeded<D, W, M>(f, z, p, out);
  for (int m = 0; m < M; ++m)
    for (int c = 0; c < W; ++c) J[m * W + c] = out[m].v[c];
}

/// The weighted gradient and Hessian of f by AD: every input a variable of HessianJet<W>.
/// gradient may be null.
template <int W, int M, class F>
void ad_weighted_hessian(const F& f, const std::array<double, W>& z, double p,
                         const std::array<double, M>& w, std::array<double, W>* gradient,
                         std::array<double, W*(W + 1) / 2>& H) {
  using D = HessianJet<W>;
  Vector<D, M> out;
  evaluate_seeded<D, W, M>(f, z, p, out);
  for (int e = 0; e < D::kPairs; ++e) {
    double h = 0.0;
    for (int m = 0; m < M; ++m) h += w[m] * out[m].h[e];
    H[e] = h;
  }
  if (gradient)
    for (int c = 0; c < W; ++c) {
      double g = 0.0;
      for (int m = 0; m < M; ++m) g += w[m] * out[m].g[c];
      (*gradient)[c] = g;
    }
}

/// d out / d z at z: f.jacobian if f has one, else AD.
template <int W, int M, class F>
void local_jacobian(const F& f, const std::array<double, W>& z, double p,
                    std::array<double, M * W>& J, CacheOf<F>& cache) {
  if constexpr (HasJacobian<F, W, M>)
    analytic_jacobian<W, M>(f, z, p, J, cache);
  else
    ad_jacobian<W, M>(f, z, p, J);
}

/// The Hessian of sum_m w_m out_m at z: f.weighted_hessian if f has one, else AD.
template <int W, int M, class F>
void local_weighted_hessian(const F& f, const std::array<double, W>& z, double p,
                            const std::array<double, M>& w, std::array<double, W*(W + 1) / 2>& H,
                            CacheOf<F>& cache) {
  if constexpr (HasWeightedHessian<F, W, M>)
    analytic_weighted_hessian<W, M>(f, z, p, w, H, cache);
  else
    ad_weighted_hessian<W, M>(f, z, p, w, nullptr, H);
}

/// The gradient and the Hessian of sum_m w_m out_m at z (one AD sweep gives both; a function
/// with its own pieces uses both of them).
template <int W, int M, class F>
void local_weighted_gradient_and_hessian(const F& f, const std::array<double, W>& z, double p,
                                         const std::array<double, M>& w,
                                         std::array<double, W>& gradient,
                                         std::array<double, W*(W + 1) / 2>& H, CacheOf<F>& cache) {
  if constexpr (HasWeightedHessian<F, W, M>) {
    analytic_weighted_hessian<W, M>(f, z, p, w, H, cache);
    std::array<double, M * W> J;
    local_jacobian<W, M>(f, z, p, J, cache);
    gradient.fill(0.0);
    for (int m = 0; m < M; ++m)
      for (int c = 0; c < W; ++c) gradient[c] += w[m] * J[m * W + c];
  } else {
    ad_weighted_hessian<W, M>(f, z, p, w, &gradient, H);
  }
}

/// The outputs of f at z, on doubles.
template <int W, int M, class F>
Vector<double, M> local_values(const F& f, const std::array<double, W>& z, double p) {
  Vector<double, W> in;
  for (int c = 0; c < W; ++c) in[c] = z[c];
  Vector<double, M> out = Vector<double, M>::Zero();
  f(in, p, out);
  return out;
}

}  // namespace collo::nlp
