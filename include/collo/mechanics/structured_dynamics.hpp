// SPDX-License-Identifier: MIT
#pragma once
// The dynamics rows of a policy made of local terms (mechanics::LagrangianSystem), differentiated
// term by term with the width of each term's own variables.
//
// A term that reads W variables costs Jet<double, W> for its Jacobian and HessianJet<W> for its
// share of the Hessian; the whole point (for Baleka II about 50 variables) is never the
// width. The residual of a point is the sum of its terms' contributions, so the Jacobian and the
// Hessian are sums too, scattered into positions fixed once in structure().
//
// A term with a Motion (mechanics::Body: its pose, rate and acceleration with their
// q-derivatives) shares it between the Jacobian and the Hessian: Ipopt evaluates both at each
// iterate, and the Motion computed by the first is kept per point, with the inputs it was
// computed at, for the second. A cached Motion is used only when those inputs are bitwise the
// same, so the derivatives never depend on the order of the calls. The cache makes evaluating
// one NLP from two threads at once unsafe (Ipopt does not).

#include <cstring>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/jet.hpp"
#include "collo/mechanics/lagrangian_system.hpp"
#include "collo/nlp/component.hpp"
#include "collo/transcription/layout.hpp"

namespace collo::detail {

template <class Policy>
concept TermwisePolicy = requires(const Policy& p) {
  p.terms();
  Policy::nz;
};

template <class Term>
concept HasMotion = requires {
  typename Term::Motion;
};

/// A term's Motion per point, and the inputs it was computed at.
template <class Term>
struct MotionCache {
  std::vector<std::array<double, Term::inputs>> inputs;
  std::vector<typename Term::Motion> motion;
  std::vector<unsigned char> valid;
};
struct NoMotionCache {};
template <class Term>
using MotionCacheOf = std::conditional_t<HasMotion<Term>, MotionCache<Term>, NoMotionCache>;

template <class Terms>
struct MotionCaches;
template <class... Term>
struct MotionCaches<std::tuple<Term...>> {
  using type = std::tuple<MotionCacheOf<Term>...>;
};

template <TermwisePolicy Policy>
class StructuredDynamics final : public nlp::Component {
  static constexpr int nq = Policy::nq;
  static constexpr int nu = Policy::nu;
  static constexpr int nz = Policy::nz;

 public:
  StructuredDynamics(Policy policy, const VariableLayout& layout)
      : policy_(std::move(policy)), terms_(policy_.terms()), layout_(layout) {}

  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<StructuredDynamics>(*this);
  }
  int rows() const override { return (layout_.points() - 1) * nq; }
  bool is_cost() const override { return false; }
  void row_bounds(double* lower, double* upper) const override {
    std::fill(lower, lower + rows(), 0.0);
    std::fill(upper, upper + rows(), 0.0);
  }

  void structure(int first_row, nlp::JacobianPattern& jacobian,
                 nlp::HessianPattern& hessian) override {
    first_row_ = first_row;
    jacobian_begin_ = jacobian.size();
    jacobian_positions_.clear();
    hessian_positions_.clear();
    for_each_term_and_cache([&](const auto&, auto& cache) {
      if constexpr (requires { cache.valid; }) {
        cache.inputs.resize(layout_.points());
        cache.motion.resize(layout_.points());
        cache.valid.assign(layout_.points(), 0);
      }
    });
    for (int k = 1; k < layout_.points(); ++k) {
      std::map<std::pair<int, int>, int> local;
      for_each_term_and_cache([&](const auto& term, auto&) {
        using Term = std::decay_t<decltype(term)>;
        constexpr auto inputs = Term::input_map();
        constexpr auto coords = Term::coordinates();
        for (int r = 0; r < Term::rows; ++r)
          for (int c = 0; c < Term::inputs; ++c) {
            const int row = row_of(k, coords[r]);
            const int col = variable(k, mechanics::point_index<nq, nu>(inputs[c]));
            auto [it, inserted] = local.try_emplace({row, col}, 0);
            if (inserted) it->second = jacobian.add(row, col);
            jacobian_positions_.push_back(it->second);
          }
        for (int a = 0; a < Term::inputs; ++a)
          for (int b = 0; b <= a; ++b)
            hessian_positions_.push_back(
                hessian.position(variable(k, mechanics::point_index<nq, nu>(inputs[a])),
                                 variable(k, mechanics::point_index<nq, nu>(inputs[b]))));
      });
    }
    jacobian_end_ = jacobian.size();
  }

  void values(const double* x, double* g) const override {
    for (int k = 1; k < layout_.points(); ++k) {
      Vector<double, nz> z;
      for (int e = 0; e < nz; ++e) z[e] = x[variable(k, e)];
      Vector<double, nq> r;
      policy_.residual_of_point(z, r);
      for (int i = 0; i < nq; ++i) g[row_of(k, i)] = r[i];
    }
  }

  void first_derivatives(const double* x, double* values) const override {
    std::fill(values + jacobian_begin_, values + jacobian_end_, 0.0);
    const int* pos = jacobian_positions_.data();
    for (int k = 1; k < layout_.points(); ++k)
      for_each_term_and_cache([&](const auto& term, auto& cache) {
        using Term = std::decay_t<decltype(term)>;
        using J = Jet<double, Term::inputs>;
        constexpr auto inputs = Term::input_map();
        if constexpr (requires(std::array<double, Term::rows * Term::inputs> & out) {
                        term.jacobian(x, out);
                      }) {
          std::array<double, Term::inputs> z;
          for (int c = 0; c < Term::inputs; ++c)
            z[c] = x[variable(k, mechanics::point_index<nq, nu>(inputs[c]))];
          std::array<double, Term::rows * Term::inputs> d;
          if constexpr (HasMotion<Term>)
            term.jacobian_from(motion_at(term, cache, k, z), d);
          else
            term.jacobian(z, d);
          for (int e = 0; e < Term::rows * Term::inputs; ++e) values[*pos++] += d[e];
        } else {
          // In an else branch, so that a term with its own jacobian() never instantiates this.
          Vector<J, Term::inputs> z;
          for (int c = 0; c < Term::inputs; ++c)
            z[c] = J(x[variable(k, mechanics::point_index<nq, nu>(inputs[c]))], c);
          Vector<J, Term::rows> out;
          term.template evaluate<J>(z, out);
          for (int r = 0; r < Term::rows; ++r)
            for (int c = 0; c < Term::inputs; ++c) values[*pos++] += out[r].v[c];
        }
      });
  }

  void add_hessian(const double* x, double, const double* lambda,
                   double* hessian_values) const override {
    const int* pos = hessian_positions_.data();
    for (int k = 1; k < layout_.points(); ++k)
      for_each_term_and_cache([&](const auto& term, auto& cache) {
        using Term = std::decay_t<decltype(term)>;
        constexpr int W = Term::inputs;
        constexpr auto inputs = Term::input_map();
        constexpr auto coords = Term::coordinates();
        constexpr int pairs = W * (W + 1) / 2;
        std::array<double, Term::rows> weight;
        bool any = false;
        for (int r = 0; r < Term::rows; ++r) {
          weight[r] = lambda[row_of(k, coords[r])];
          any = any || weight[r] != 0.0;
        }
        if (!any || !Term::nonlinear) {
          pos += pairs;
          return;
        }
        if constexpr (requires(std::array<double, pairs> & out) {
                        term.contracted_hessian(x, weight, out);
                      }) {
          std::array<double, W> z;
          for (int c = 0; c < W; ++c)
            z[c] = x[variable(k, mechanics::point_index<nq, nu>(inputs[c]))];
          std::array<double, pairs> h;
          if constexpr (HasMotion<Term>)
            term.contracted_hessian_from(z, motion_at(term, cache, k, z), weight, h);
          else
            term.contracted_hessian(z, weight, h);
          for (int i = 0; i < pairs; ++i) hessian_values[*pos++] += h[i];
        } else {
          // The full-width fallback, in an else branch so that it is not instantiated for a term
          // with its own contracted_hessian() (for Baleka II, a fifth of its compile time).
          using H = HessianJet<W>;
          Vector<H, W> z;
          for (int c = 0; c < W; ++c)
            z[c] = H(x[variable(k, mechanics::point_index<nq, nu>(inputs[c]))], c);
          if constexpr (requires { term.template contracted<H>(z, weight); }) {
            const H phi = term.template contracted<H>(z, weight);
            for (int i = 0; i < H::kPairs; ++i) hessian_values[*pos++] += phi.h[i];
          } else {
            Vector<H, Term::rows> out;
            term.template evaluate<H>(z, out);
            for (int i = 0; i < H::kPairs; ++i) {
              double h = 0;
              for (int r = 0; r < Term::rows; ++r) h += weight[r] * out[r].h[i];
              hessian_values[*pos++] += h;
            }
          }
        }
      });
  }

 private:
  int row_of(int point, int coordinate) const { return first_row_ + (point - 1) * nq + coordinate; }
  // z = [q, qd, qdd, u, f] is the prefix [x, w] of the point's variables.
  int variable(int point, int e) const {
    return e < 2 * nq ? layout_.state(point, e) : layout_.stage(point, e - 2 * nq);
  }
  template <class F>
  void for_each_term_and_cache(F&& f) const {
    [&]<std::size_t... i>(std::index_sequence<i...>) {
      (f(std::get<i>(terms_), std::get<i>(motion_caches_)), ...);
    }
    (std::make_index_sequence<std::tuple_size_v<Terms>>{});
  }

  /// The term's Motion at point k for inputs z: the cached one if z is bitwise what it was
  /// computed at, else computed and cached.
  template <class Term>
  const typename Term::Motion& motion_at(const Term& term, MotionCache<Term>& cache, int k,
                                         const std::array<double, Term::inputs>& z) const {
    if (!cache.valid[k] || std::memcmp(cache.inputs[k].data(), z.data(), sizeof z) != 0) {
      cache.motion[k] = term.motion(z);
      cache.inputs[k] = z;
      cache.valid[k] = 1;
    }
    return cache.motion[k];
  }

  using Terms = std::decay_t<decltype(std::declval<const Policy&>().terms())>;
  Policy policy_;
  // Built once: terms() returns fresh copies of every term (and what they capture).
  Terms terms_;
  mutable typename MotionCaches<Terms>::type motion_caches_;
  VariableLayout layout_;
  int first_row_ = 0;
  int jacobian_begin_ = 0, jacobian_end_ = 0;
  std::vector<int> jacobian_positions_;
  std::vector<int> hessian_positions_;
};

}  // namespace collo::detail
