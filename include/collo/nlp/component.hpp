// SPDX-License-Identifier: MIT
#pragma once
// One family of constraint rows or cost terms of a sparse NLP.
//
// A component knows which variables each of its pieces reads, fills only its own Jacobian and
// Hessian entries, and is told once, at structure time, where in the global value arrays those
// entries live (ifopt's design, without string lookups). Calling contract:
//   1. structure() exactly once, before any evaluation;
//   2. then any of the evaluation functions, in any order, from one thread per component copy.
// Evaluations never allocate. The derivatives are non-const: a component keeps its working data
// (the motion a term's Jacobian and Hessian share at a point) in its own members, and each NLP
// owns its copies (SparseNlp::add takes them; collo::transcribe(problem) clones), so two
// NLPs transcribed from one problem can be evaluated from two threads at once. Nothing in a const
// evaluation is mutable.

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "collo/error.hpp"

namespace collo::nlp {

/// Coordinate (triplet) structure of the constraint Jacobian.
struct JacobianPattern {
  ///@{
  /// The row and column of each entry, in order.
  std::vector<int> rows, cols;
  ///@}
  /// Appends entry (row, col) and returns its position in the value array.
  int add(int row, int col) {
    rows.push_back(row);
    cols.push_back(col);
    return static_cast<int>(rows.size()) - 1;
  }
  /// The number of entries.
  int size() const { return static_cast<int>(rows.size()); }
};

/// Lower-triangle coordinate structure of the Hessian of the Lagrangian; entries are unique and
/// every component adds its contribution into the shared position of a pair.
struct HessianPattern {
  ///@{
  /// The row and column (row >= column) of each entry, in order.
  std::vector<int> rows, cols;
  ///@}
  /// The position of pair (i, j) (either order), added on its first use.
  int position(int i, int j) {
    if (i < j) std::swap(i, j);
    const std::int64_t key = (static_cast<std::int64_t>(i) << 32) | static_cast<std::uint32_t>(j);
    auto [it, inserted] = index_.try_emplace(key, static_cast<int>(rows.size()));
    if (inserted) {
      rows.push_back(i);
      cols.push_back(j);
    }
    return it->second;
  }
  /// The number of entries.
  int size() const { return static_cast<int>(rows.size()); }

 private:
  std::unordered_map<std::int64_t, int> index_;
};

/// One family of constraint rows or cost terms of an NLP, with its derivatives and their
/// sparsity (the interface every piece of a transcribed problem implements).
class Component {
 public:
  virtual ~Component() = default;
  /// A fresh copy (no structure yet) for another NLP built from the same description.
  virtual std::unique_ptr<Component> clone() const = 0;

  /// Constraint rows this component owns (0 for a cost).
  virtual int rows() const = 0;
  /// True if this component adds to the objective instead of owning rows.
  virtual bool is_cost() const { return rows() == 0; }
  /// Bounds of its rows: lower[0..rows), upper[0..rows).
  virtual void row_bounds(double* lower, double* upper) const = 0;
  /// Registers the Jacobian entries of rows first_row.. and the Hessian pairs it touches.
  virtual void structure(int first_row, JacobianPattern& jacobian, HessianPattern& hessian) = 0;

  /// Constraints: writes g[first_row + k]. Costs: adds the value to *g.
  virtual void values(const double* x, double* g) const = 0;
  /// Constraints: writes its Jacobian values. Costs: adds its gradient into grad[0..n).
  virtual void first_derivatives(const double* x, double* out) = 0;
  /// Adds sigma * Hessian (costs) or sum_k lambda[first_row + k] * Hessian_k (constraints).
  virtual void add_hessian(const double* x, double sigma, const double* lambda,
                           double* hessian_values) = 0;
};

}  // namespace collo::nlp
