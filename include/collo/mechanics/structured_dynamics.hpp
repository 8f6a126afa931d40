// SPDX-License-Identifier: MIT
#pragma once
// The dynamics rows of a policy made of local terms (mechanics::LagrangianSystem), differentiated
// term by term with the width of each term's own variables. mechanics::dynamics_rows() hands it to
// the transcription (transcription/dynamics_rows.hpp), which knows nothing of terms.
//
// Every term is a local function (nlp/local_function.hpp), differentiated by the one derivative
// engine (nlp/local_derivatives.hpp): a term that reads W variables costs Jet<double, W> for its
// Jacobian and HessianJet<W> for its share of the Hessian unless it brings its own jacobian() and
// weighted_hessian(); the whole point (for Baleka II about 50 variables) is never the width. The
// residual of a point is the sum of its terms' contributions, so the Jacobian and the Hessian are
// sums too, scattered into positions fixed once in structure().
//
// A term with a Cache (mechanics::Body: its motion, the pose, rate and acceleration with their
// q-derivatives) shares it between the Jacobian and the Hessian: Ipopt evaluates both at each
// iterate. The caches, one per term and point, are this component's data (each NLP owns its
// copy), and a cached motion is used only when its inputs are bitwise the same, so the derivatives
// never depend on the order of the calls.
//
// Only the entries a term can make nonzero are registered (nlp/local_pattern.hpp: each term is
// run once on structures): a body's rows do not depend on the base's x and y, and are linear in
// qdd, which leaves most of the pairs its 3m inputs declare out of the Hessian.

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/vector.hpp"
#include "collo/mechanics/terms.hpp"
#include "collo/nlp/component.hpp"
#include "collo/nlp/local_derivatives.hpp"
#include "collo/nlp/local_function.hpp"
#include "collo/nlp/local_pattern.hpp"
#include "collo/transcription/layout.hpp"

namespace collo::mechanics {

template <class Policy>
concept TermwisePolicy = requires(const Policy& p) {
  p.terms();
  Policy::nz;
};

namespace detail {
/// A term's caches, one per point, or nothing for a term without one.
template <class Term>
using CachesOf =
    std::conditional_t<nlp::HasCache<Term>, std::vector<nlp::CacheOf<Term>>, nlp::NoCache>;
template <class Terms>
struct TermCaches;
template <class... Term>
struct TermCaches<std::tuple<Term...>> {
  using type = std::tuple<CachesOf<Term>...>;
};
}  // namespace detail

/// The dynamics rows of a term-wise policy, differentiated term by term over each term's own
/// inputs (see the opening comment).
template <TermwisePolicy Policy>
class StructuredDynamics final : public nlp::Component {
  static constexpr int nq = Policy::nq;
  static constexpr int nu = Policy::nu;
  static constexpr int nz = Policy::nz;

 public:
  /// The rows of `policy` at every collocation point of `layout`.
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
    jacobian_entries_.clear();
    hessian_pairs_.clear();
    for_each_term_and_cache([&](const auto& term, auto& cache) {
      using Term = std::decay_t<decltype(term)>;
      constexpr int W = Term::inputs, M = Term::rows;
      if constexpr (nlp::HasCache<Term>) cache.assign(layout_.points(), nlp::CacheOf<Term>{});
      // The same at every point: a term's structure does not depend on where it is.
      const auto pattern = nlp::local_pattern<W, M>(term, 0.0);
      jacobian_entries_.push_back(pattern.jacobian_entries());
      hessian_pairs_.push_back(Term::nonlinear ? pattern.hessian_pairs() : std::vector<int>{});
    });
    for (int k = 1; k < layout_.points(); ++k) {
      std::map<std::pair<int, int>, int> local;
      int t = 0;
      for_each_term_and_cache([&](const auto& term, auto&) {
        using Term = std::decay_t<decltype(term)>;
        constexpr int W = Term::inputs;
        constexpr auto inputs = Term::input_map();
        constexpr auto coords = Term::coordinates();
        (void)term;
        for (int e : jacobian_entries_[t]) {
          const int row = row_of(k, coords[e / W]);
          const int col = variable(k, point_index<nq, nu>(inputs[e % W]));
          auto [it, inserted] = local.try_emplace({row, col}, 0);
          if (inserted) it->second = jacobian.add(row, col);
          jacobian_positions_.push_back(it->second);
        }
        for (int pair : hessian_pairs_[t]) {
          const auto [a, b] = nlp::LocalPattern<W, Term::rows>::unpack(pair);
          hessian_positions_.push_back(
              hessian.position(variable(k, point_index<nq, nu>(inputs[a])),
                               variable(k, point_index<nq, nu>(inputs[b]))));
        }
        ++t;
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

  void first_derivatives(const double* x, double* values) override {
    std::fill(values + jacobian_begin_, values + jacobian_end_, 0.0);
    const int* pos = jacobian_positions_.data();
    for (int k = 1; k < layout_.points(); ++k) {
      int t = 0;
      for_each_term_and_cache([&](const auto& term, auto& cache) {
        const std::vector<int>& entries = jacobian_entries_[t++];
        using Term = std::decay_t<decltype(term)>;
        constexpr int W = Term::inputs, M = Term::rows;
        constexpr auto inputs = Term::input_map();
        std::array<double, M * W> d;
        nlp::local_jacobian<W, M>(term, inputs_at(x, k, inputs), 0.0, d, cache_at(cache, k));
        for (int e : entries) values[*pos++] += d[e];
      });
    }
  }

  void add_hessian(const double* x, double, const double* lambda, double* hessian_values) override {
    const int* pos = hessian_positions_.data();
    for (int k = 1; k < layout_.points(); ++k) {
      int t = 0;
      for_each_term_and_cache([&](const auto& term, auto& cache) {
        const std::vector<int>& pairs = hessian_pairs_[t++];
        using Term = std::decay_t<decltype(term)>;
        constexpr int W = Term::inputs, M = Term::rows;
        constexpr auto inputs = Term::input_map();
        constexpr auto coords = Term::coordinates();
        constexpr int kPairs = W * (W + 1) / 2;
        std::array<double, M> weight;
        bool any = false;
        for (int r = 0; r < M; ++r) {
          weight[r] = lambda[row_of(k, coords[r])];
          any = any || weight[r] != 0.0;
        }
        if (!any || !Term::nonlinear) {
          pos += pairs.size();
          return;
        }
        std::array<double, kPairs> h;
        nlp::local_weighted_hessian<W, M>(term, inputs_at(x, k, inputs), 0.0, weight, h,
                                          cache_at(cache, k));
        for (int i : pairs) hessian_values[*pos++] += h[i];
      });
    }
  }

 private:
  // A term's inputs at point k, from its input map.
  template <class Input, std::size_t W>
  std::array<double, W> inputs_at(const double* x, int k,
                                  const std::array<Input, W>& inputs) const {
    std::array<double, W> z;
    for (std::size_t c = 0; c < W; ++c) z[c] = x[variable(k, point_index<nq, nu>(inputs[c]))];
    return z;
  }
  int row_of(int point, int coordinate) const { return first_row_ + (point - 1) * nq + coordinate; }
  // z = [q, qd, qdd, u, f] is the prefix [x, w] of the point's variables.
  int variable(int point, int e) const {
    return e < 2 * nq ? layout_.state(point, e) : layout_.stage(point, e - 2 * nq);
  }
  template <class F>
  void for_each_term_and_cache(F&& f) {
    [&]<std::size_t... i>(std::index_sequence<i...>) {
      (f(std::get<i>(terms_), std::get<i>(caches_)), ...);
    }
    (std::make_index_sequence<std::tuple_size_v<Terms>>{});
  }
  /// A term's cache at point k (or the empty placeholder of a term without one).
  template <class Caches>
  static auto& cache_at(Caches& caches, int k) {
    if constexpr (std::is_same_v<Caches, nlp::NoCache>)
      return caches;
    else
      return caches[k];
  }

  using Terms = std::decay_t<decltype(std::declval<const Policy&>().terms())>;
  Policy policy_;
  // Built once: terms() returns fresh copies of every term (and what they capture).
  Terms terms_;
  // The working data of the derivatives: one cache per term (that has one) and point.
  typename detail::TermCaches<Terms>::type caches_;
  VariableLayout layout_;
  int first_row_ = 0;
  int jacobian_begin_ = 0, jacobian_end_ = 0;
  std::vector<int> jacobian_positions_;
  std::vector<int> hessian_positions_;
  // Per term, in order: its Jacobian entries r * inputs + c and packed Hessian pairs that can be
  // nonzero (the same at every point).
  std::vector<std::vector<int>> jacobian_entries_;
  std::vector<std::vector<int>> hessian_pairs_;
};

}  // namespace collo::mechanics
