// SPDX-License-Identifier: MIT
#pragma once
// A family of identical local functions (nlp/local_function.hpp), differentiated by the one
// derivative engine (nlp/local_derivatives.hpp): the function's own pieces where it has them,
// forward-mode AD where it does not.
//
// Each instance reads W variables (some of which may be constants) and produces M outputs with
// f(z, parameter, out). Because W is the width of
// one instance (one collocation point), not of the whole NLP, the duals stay small; the global
// arrays are filled by scatter positions that are computed once in structure(). Only the entries
// that can be nonzero are registered: structure() finds them once per distinct parameter by
// running the function on structures (nlp/local_pattern.hpp). A function with a Cache gets one
// per instance, kept in the block set's data.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/vector.hpp"
#include "collo/nlp/component.hpp"
#include "collo/nlp/local_derivatives.hpp"
#include "collo/nlp/local_function.hpp"
#include "collo/nlp/local_pattern.hpp"

namespace collo::nlp {

/// Where one instance takes its inputs: a variable index per slot, or -1 and a constant.
template <int W>
struct BlockInputs {
  std::array<int, W> variable{};     ///< the NLP variable of each input slot, or -1 for a constant
  std::array<double, W> constant{};  ///< the value of each constant slot
  double parameter = 0.0;  ///< the instance's parameter p, passed to f(z, p, out) (e.g. the step)
};

/// A family of instances of one local function F (W inputs, M outputs), constraint rows or
/// cost terms, differentiated by nlp/local_derivatives.hpp (F's own pieces, else AD)
/// (nlp/local_function.hpp).
template <int W, int M, class F>
class AdBlockSet final : public Component {
 public:
  static_assert(W >= 1 && M >= 1, "collo: an AD block needs at least one input and one output");
  static_assert(LocalFunction<F, W, M>,
                "collo: an AD block's function is called as f(z, parameter, out) with "
                "z = collo::Vector<S, W>, out = collo::Vector<S, M> (see nlp/local_function.hpp)");

  /// A constraint family: every instance has the same row bounds.
  AdBlockSet(F function, const Vector<double, M>& lower, const Vector<double, M>& upper)
      : function_(std::move(function)), lower_(lower), upper_(upper), cost_(false) {}

  /// A cost family (M must be 1): the outputs are summed into the objective.
  static AdBlockSet cost(F function) {
    static_assert(M == 1, "collo: a cost block has exactly one output");
    AdBlockSet set(std::move(function), Vector<double, M>::Zero(), Vector<double, M>::Zero());
    set.cost_ = true;
    return set;
  }

  /// Adds one instance, with its inputs.
  void add(const BlockInputs<W>& inputs) { instances_.push_back({inputs, {}, 0, 0, 0, 0, 0, 0}); }
  /// The number of instances added.
  int instances() const { return static_cast<int>(instances_.size()); }

  std::unique_ptr<Component> clone() const override { return std::make_unique<AdBlockSet>(*this); }
  int rows() const override { return cost_ ? 0 : M * instances(); }
  bool is_cost() const override { return cost_; }

  void row_bounds(double* lower, double* upper) const override {
    if (cost_) return;
    for (int k = 0; k < instances(); ++k)
      for (int m = 0; m < M; ++m) {
        lower[k * M + m] = lower_[m];
        upper[k * M + m] = upper_[m];
      }
  }

  void structure(int first_row, JacobianPattern& jacobian, HessianPattern& hessian) override {
    first_row_ = first_row;
    hessian_positions_.clear();
    hessian_pairs_.clear();
    entries_.clear();
    patterns_.clear();
    if constexpr (HasCache<F>) caches_.assign(instances_.size(), CacheOf<F>{});
    for (int k = 0; k < instances(); ++k) {
      Instance& in = instances_[k];
      in.active = 0;
      for (int s = 0; s < W; ++s)
        if (in.inputs.variable[s] >= 0) in.active_slots[in.active++] = s;
      for (int a = 0; a < in.active; ++a)
        for (int b = a + 1; b < in.active; ++b)
          COLLO_CHECK(
              in.inputs.variable[in.active_slots[a]] != in.inputs.variable[in.active_slots[b]],
              "internal: a block reads variable " << in.inputs.variable[in.active_slots[a]]
                                                  << " twice");
      const LocalPattern<W, M>& pattern = pattern_of(in.inputs.parameter);
      in.entry_begin = static_cast<int>(entries_.size());
      in.jacobian_start = jacobian.size();
      for (int m = 0; m < M; ++m)
        for (int a = 0; a < in.active; ++a) {
          const int slot = in.active_slots[a];
          if (!pattern.jacobian[m][slot]) continue;
          if (!cost_) jacobian.add(first_row + k * M + m, in.inputs.variable[slot]);
          entries_.push_back(m * W + slot);
        }
      in.entry_end = static_cast<int>(entries_.size());
      in.hessian_start = static_cast<int>(hessian_positions_.size());
      for (int a = 0; a < in.active; ++a)
        for (int b = 0; b <= a; ++b) {
          // Active slots ascend, so slot a >= slot b: the packed lower triangle's order.
          const int pair = HessianJet<W>::index(in.active_slots[a], in.active_slots[b]);
          if (!pattern.hessian[pair]) continue;
          hessian_positions_.push_back(hessian.position(in.inputs.variable[in.active_slots[a]],
                                                        in.inputs.variable[in.active_slots[b]]));
          hessian_pairs_.push_back(pair);
        }
      in.hessian_end = static_cast<int>(hessian_positions_.size());
    }
  }

  /// Registered Jacobian (or gradient) entries and Hessian pairs, and how many of the declared
  /// ones the function's structure left out (for reports and tests).
  struct Sparsity {
    int jacobian = 0;          ///< entries registered
    int hessian = 0;           ///< pairs registered
    int jacobian_dropped = 0;  ///< declared entries that cannot be nonzero
    int hessian_dropped = 0;   ///< declared pairs that cannot be nonzero
  };
  /// What structure() registered (valid after it).
  Sparsity sparsity() const {
    Sparsity s;
    for (const Instance& in : instances_) {
      s.jacobian += in.entry_end - in.entry_begin;
      s.hessian += in.hessian_end - in.hessian_start;
      s.jacobian_dropped += M * in.active - (in.entry_end - in.entry_begin);
      s.hessian_dropped += in.active * (in.active + 1) / 2 - (in.hessian_end - in.hessian_start);
    }
    return s;
  }

  void values(const double* x, double* g) const override {
    for (int k = 0; k < instances(); ++k) {
      const Instance& in = instances_[k];
      const Vector<double, M> out =
          local_values<W, M>(function_, inputs_of(in, x), in.inputs.parameter);
      if (cost_)
        *g += out[0];
      else
        for (int m = 0; m < M; ++m) g[first_row_ + k * M + m] = out[m];
    }
  }

  void first_derivatives(const double* x, double* values) override {
    std::array<double, M * W> jacobian;
    for (int k = 0; k < instances(); ++k) {
      const Instance& in = instances_[k];
      local_jacobian<W, M>(function_, inputs_of(in, x), in.inputs.parameter, jacobian, cache(k));
      scatter(in, values, [&](int entry) { return jacobian[entry]; });
    }
  }

  void add_hessian(const double* x, double sigma, const double* lambda,
                   double* hessian_values) override {
    std::array<double, M> weight;
    std::array<double, kPairs> packed;
    for (int k = 0; k < instances(); ++k) {
      const Instance& in = instances_[k];
      if (!weights(k, sigma, lambda, weight)) continue;
      local_weighted_hessian<W, M>(function_, inputs_of(in, x), in.inputs.parameter, weight, packed,
                                   cache(k));
      for (int e = in.hessian_start; e < in.hessian_end; ++e)
        hessian_values[hessian_positions_[e]] += packed[hessian_pairs_[e]];
    }
  }

  /// The local function.
  const F& function() const { return function_; }

 private:
  struct Instance {
    BlockInputs<W> inputs;
    std::array<int, W> active_slots;
    int active;
    int jacobian_start;              // position of the first Jacobian entry (constraints)
    int entry_begin, entry_end;      // its entries m * W + slot in entries_
    int hessian_start, hessian_end;  // its pairs in hessian_positions_ and hessian_pairs_
  };

  // One pattern per distinct parameter (by its bits): a parameter may change the structure.
  const LocalPattern<W, M>& pattern_of(double parameter) {
    std::uint64_t key;
    std::memcpy(&key, &parameter, sizeof key);
    auto it = patterns_.find(key);
    if (it == patterns_.end())
      it = patterns_.emplace(key, local_pattern<W, M>(function_, parameter)).first;
    return it->second;
  }

  static constexpr int kPairs = W * (W + 1) / 2;

  std::array<double, W> inputs_of(const Instance& in, const double* x) const {
    std::array<double, W> z;
    for (int s = 0; s < W; ++s)
      z[s] = in.inputs.variable[s] >= 0 ? x[in.inputs.variable[s]] : in.inputs.constant[s];
    return z;
  }
  CacheOf<F>& cache(int k) {
    if constexpr (HasCache<F>)
      return caches_[k];
    else
      return caches_;
  }

  // A cost adds its gradient entries into grad[variable]; a constraint writes its Jacobian
  // entries at their consecutive positions from jacobian_start.
  template <class Entry>
  void scatter(const Instance& in, double* values, Entry&& entry) const {
    if (cost_) {
      for (int e = in.entry_begin; e < in.entry_end; ++e)
        values[in.inputs.variable[entries_[e] % W]] += entry(entries_[e]);
    } else {
      for (int e = in.entry_begin; e < in.entry_end; ++e)
        values[in.jacobian_start + (e - in.entry_begin)] = entry(entries_[e]);
    }
  }

  /// The instance's weights (sigma for a cost, else its rows' multipliers); false if all zero.
  bool weights(int k, double sigma, const double* lambda, std::array<double, M>& weight) const {
    bool any = false;
    for (int m = 0; m < M; ++m) {
      weight[m] = cost_ ? sigma : lambda[first_row_ + k * M + m];
      any = any || weight[m] != 0.0;
    }
    return any;
  }

  F function_;
  Vector<double, M> lower_, upper_;
  bool cost_;
  int first_row_ = 0;
  std::vector<Instance> instances_;
  std::vector<int> entries_;            // per instance: its Jacobian entries m * W + slot
  std::vector<int> hessian_positions_;  // per instance: where its pairs go in the Hessian
  std::vector<int> hessian_pairs_;      // and which packed pair each one is
  std::map<std::uint64_t, LocalPattern<W, M>> patterns_;
  // One cache per instance for a function that declares one (else an empty placeholder).
  std::conditional_t<HasCache<F>, std::vector<CacheOf<F>>, NoCache> caches_;
};

}  // namespace collo::nlp
