// SPDX-License-Identifier: MIT
#pragma once
// collo's one derivative protocol: a local function.
//
// A local function reads W inputs and writes M outputs. It is a template over the scalar, so one
// definition runs on double (values), on Jet<double, W> (its Jacobian) and on HessianJet<W> or
// nested Jets (its Hessian):
//
//   f(z, p, out)                    z: Vector<S, W>, p: double, out: Vector<S, M>   (required)
//
// p is the instance's parameter: a constant the caller keeps per instance (a quadrature weight,
// say); a function that needs none ignores it. A function that knows its structure may add either
// or both analytic pieces, each with this one signature (z: std::array<double, W>):
//
//   f.jacobian(z, p, J)             J: std::array<double, M * W>, J[m * W + c] = d out_m / d z_c
//   f.weighted_hessian(z, p, w, H)  w: std::array<double, M>, H: std::array<double, W (W+1) / 2>:
//                                   the Hessian of sum_m w_m out_m, packed as HessianJet<W> packs
//                                   it (HessianJet<W>::index(i, j), i >= j)
//
// Its callers differentiate it through nlp/local_derivatives.hpp, which uses a piece when it is
// there and AD of f otherwise, so a piece must equal its AD counterpart: check every piece of a
// function with collo_test::check_local_function (tests/support/local_function_check.hpp).
//
// A function that takes its inputs as several vectors (the differential defects' rates take x
// and u) may also seed them in place for the AD fallback, saving a copy of the duals:
//
//   f.seeded<D>(z, p, out)          z: std::array<double, W>; seeds with collo::seed_variables
//                                   (ad/seeding.hpp), offsets included, and evaluates
//
// A function whose two pieces share work (a body's motion: pose, rate and acceleration with their
// q-derivatives) declares a default-constructible
//
//   using Cache = ...;
//
// and then both pieces take a Cache& as their last argument: f.jacobian(z, p, J, cache),
// f.weighted_hessian(z, p, w, H, cache). The caller keeps one Cache per instance in its own
// working data (not in const code: see nlp::Component); the function keeps there what it computed
// together with the inputs it was computed at, and reuses it only when the inputs are bitwise the
// same (nlp::InputMemo), so results never depend on the order of the calls.

#include <array>
#include <cstring>
#include <type_traits>
#include <utility>

#include "collo/ad/vector.hpp"

namespace collo::nlp {

/// f(z, p, out) on doubles (the Jet and HessianJet calls are instantiated by the derivatives that
/// need them only, so that a function with analytic pieces never compiles its wide duals).
template <class F, int W, int M>
concept LocalFunction = requires(const F& f, const Vector<double, W>& z, double p,
                                 Vector<double, M>& out) {
  f(z, p, out);
};

/// The Cache type of a local function that declares one.
template <class F>
concept HasCache = requires {
  typename F::Cache;
};

struct NoCache {};
namespace detail {
template <class F>
struct CacheTrait {
  using type = NoCache;
};
template <HasCache F>
struct CacheTrait<F> {
  using type = typename F::Cache;
};
}  // namespace detail
/// F::Cache, or an empty NoCache.
template <class F>
using CacheOf = typename detail::CacheTrait<F>::type;

/// f.jacobian(z, p, J[, cache]) as the protocol spells it.
template <class F, int W, int M>
concept HasJacobian = (HasCache<F> &&
                       requires(const F& f, const std::array<double, W>& z, double p,
                                std::array<double, M * W>& J,
                                CacheOf<F>& cache) { f.jacobian(z, p, J, cache); }) ||
                      (!HasCache<F> &&
                       requires(const F& f, const std::array<double, W>& z, double p,
                                std::array<double, M * W>& J) { f.jacobian(z, p, J); });

/// f.weighted_hessian(z, p, w, H[, cache]) as the protocol spells it.
template <class F, int W, int M>
concept HasWeightedHessian =
    (HasCache<F> && requires(const F& f, const std::array<double, W>& z, double p,
                             const std::array<double, M>& w, std::array<double, W*(W + 1) / 2>& H,
                             CacheOf<F>& cache) { f.weighted_hessian(z, p, w, H, cache); }) ||
    (!HasCache<F> &&
     requires(const F& f, const std::array<double, W>& z, double p, const std::array<double, M>& w,
              std::array<double, W*(W + 1) / 2>& H) { f.weighted_hessian(z, p, w, H); });

/// A value computed from W inputs, kept with them: at(z, compute) returns the kept value if z is
/// bitwise what it was computed at, else compute() (kept for the next call).
template <int W, class Value>
class InputMemo {
 public:
  /// The kept value if z is bitwise the kept inputs, else compute(), then kept.
  template <class Compute>
  const Value& at(const std::array<double, W>& z, Compute&& compute) {
    if (!valid_ || std::memcmp(inputs_.data(), z.data(), sizeof z) != 0) {
      value_ = std::forward<Compute>(compute)();
      inputs_ = z;
      valid_ = true;
    }
    return value_;
  }
  /// True once a value is kept.
  bool valid() const { return valid_; }

 private:
  std::array<double, W> inputs_{};
  Value value_{};
  bool valid_ = false;
};

}  // namespace collo::nlp
