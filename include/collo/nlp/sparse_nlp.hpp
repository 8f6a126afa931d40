// SPDX-License-Identifier: MIT
#pragma once
// A sparse nonlinear program assembled from components:
//
//   minimise f(x)  subject to  g_l <= g(x) <= g_u,  x_l <= x <= x_u
//
// with a triplet Jacobian of g and a lower-triangle triplet Hessian of the Lagrangian
// sigma f + lambda^T g, both patterns fixed by finalize(). Solver adapters (collo/solvers/) only
// delegate to this class. It records the time spent in each kind of evaluation.
//
// The NLP owns its components and, through them, the working data of its derivatives: the
// gradient, Jacobian and Hessian are non-const (values are const). One SparseNlp is evaluated
// from one thread at a time; NLPs transcribed separately share nothing.

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "collo/nlp/component.hpp"

namespace collo::nlp {

/// Time spent in, and number of calls of, each evaluation callback.
struct EvaluationStats {
  ///@{
  /// Seconds spent in each callback.
  double objective_seconds = 0, gradient_seconds = 0, constraints_seconds = 0, jacobian_seconds = 0,
         hessian_seconds = 0;
  ///@}
  ///@{
  /// Calls of each callback.
  long objective_calls = 0, gradient_calls = 0, constraints_calls = 0, jacobian_calls = 0,
       hessian_calls = 0;
  ///@}
  /// The seconds of all callbacks.
  double total_seconds() const {
    return objective_seconds + gradient_seconds + constraints_seconds + jacobian_seconds +
           hessian_seconds;
  }
};

/// Multipliers at a starting point: the constraint rows' (lambda) and the variable bounds'
/// (z_L, z_U), each empty when unknown.
struct Duals {
  Eigen::VectorXd constraints;  ///< lambda, one per constraint row
  Eigen::VectorXd lower;        ///< z_L, one per variable (>= 0)
  Eigen::VectorXd upper;        ///< z_U, one per variable (>= 0)
  /// True when all three are known for an NLP of n variables and m rows.
  bool fit(int n, int m) const {
    return constraints.size() == m && lower.size() == n && upper.size() == n;
  }
};

/// The assembled NLP: variable bounds and guess, components (rows and cost terms) with their
/// bounds, the sparsity of the Jacobian and of the Hessian of the Lagrangian, and callbacks that
/// evaluate them (what a solver adapter calls), timed.
class SparseNlp {
 public:
  /// An NLP of `variables` unbounded variables, guess 0, no components.
  explicit SparseNlp(int variables)
      : lower_(Eigen::VectorXd::Constant(variables, -kInfinity)),
        upper_(Eigen::VectorXd::Constant(variables, kInfinity)),
        guess_(Eigen::VectorXd::Zero(variables)) {}

  static constexpr double kInfinity = 1e20;  ///< Ipopt's default "no bound" threshold

  /// The number of variables.
  int variables() const { return static_cast<int>(lower_.size()); }
  /// The number of constraint rows.
  int constraints() const { return static_cast<int>(g_lower_.size()); }
  ///@{
  /// The variable bounds and the initial guess, to set.
  Eigen::VectorXd& variable_lower() { return lower_; }
  Eigen::VectorXd& variable_upper() { return upper_; }
  Eigen::VectorXd& initial_guess() { return guess_; }
  Duals& initial_duals() { return duals_; }
  ///@}
  ///@{
  /// The variable bounds and the initial guess.
  const Eigen::VectorXd& variable_lower() const { return lower_; }
  const Eigen::VectorXd& variable_upper() const { return upper_; }
  const Eigen::VectorXd& initial_guess() const { return guess_; }
  /// The multipliers that go with the initial guess, if a warm start brought them.
  const Duals& initial_duals() const { return duals_; }
  ///@}
  ///@{
  /// The constraint rows' bounds (after finalize()).
  const Eigen::VectorXd& constraint_lower() const { return g_lower_; }
  const Eigen::VectorXd& constraint_upper() const { return g_upper_; }
  ///@}

  /// Adds a component; `label` names its rows in describe_row().
  void add(std::unique_ptr<Component> component, std::string label = "constraint") {
    COLLO_CHECK(!finalized_, "internal: component added after finalize()");
    components_.push_back(std::move(component));
    labels_.push_back(std::move(label));
  }

  /// "path constraint 2, row 5 of 40": which component a constraint row belongs to.
  std::string describe_row(int row) const {
    for (std::size_t i = 0; i < components_.size(); ++i)
      if (row >= first_rows_[i] && row < first_rows_[i] + components_[i]->rows())
        return labels_[i] + ", row " + std::to_string(row - first_rows_[i]) + " of " +
               std::to_string(components_[i]->rows());
    return "row " + std::to_string(row);
  }

  /// How describe_variable() names variable i (the transcription gives "q[3] at node 12, point
  /// 2"); without it, "variable i".
  void set_variable_names(std::function<std::string(int)> names) { names_ = std::move(names); }
  /// The name of variable i, for messages.
  std::string describe_variable(int i) const {
    return names_ ? names_(i) : "variable " + std::to_string(i);
  }

  /// Builds the row layout and the derivative patterns. Call once, after every add().
  void finalize() {
    COLLO_CHECK(!finalized_, "internal: finalize() called twice");
    int row = 0;
    for (auto& c : components_) {
      first_rows_.push_back(row);
      c->structure(row, jacobian_, hessian_);
      row += c->rows();
    }
    g_lower_.resize(row);
    g_upper_.resize(row);
    for (std::size_t i = 0; i < components_.size(); ++i)
      components_[i]->row_bounds(g_lower_.data() + first_rows_[i],
                                 g_upper_.data() + first_rows_[i]);
    finalized_ = true;
  }
  /// True once finalize() has run.
  bool finalized() const { return finalized_; }

  /// The Jacobian's entries (after finalize()).
  const JacobianPattern& jacobian_pattern() const { return jacobian_; }
  /// The Hessian's lower-triangle entries (after finalize()).
  const HessianPattern& hessian_pattern() const { return hessian_; }

  /// The objective at x (the sum of the cost components).
  double objective(const double* x) const {
    Timer t(stats_.objective_seconds, stats_.objective_calls);
    double f = 0;
    for (const auto& c : components_)
      if (c->is_cost()) c->values(x, &f);
    return f;
  }

  /// The objective's gradient at x, grad[0..variables).
  void gradient(const double* x, double* grad) {
    Timer t(stats_.gradient_seconds, stats_.gradient_calls);
    std::fill(grad, grad + variables(), 0.0);
    for (auto& c : components_)
      if (c->is_cost()) c->first_derivatives(x, grad);
  }

  /// The constraint rows at x, g[0..constraints).
  void constraint_values(const double* x, double* g) const {
    Timer t(stats_.constraints_seconds, stats_.constraints_calls);
    for (const auto& c : components_)
      if (!c->is_cost()) c->values(x, g);
  }

  /// The Jacobian's values at x, in the order of jacobian_pattern().
  void jacobian_values(const double* x, double* values) {
    Timer t(stats_.jacobian_seconds, stats_.jacobian_calls);
    for (auto& c : components_)
      if (!c->is_cost()) c->first_derivatives(x, values);
  }

  /// The values of the Hessian of sigma f + lambda^T g at x, in the order of hessian_pattern().
  void hessian_values(const double* x, double sigma, const double* lambda, double* values) {
    Timer t(stats_.hessian_seconds, stats_.hessian_calls);
    std::fill(values, values + hessian_.size(), 0.0);
    for (auto& c : components_) c->add_hessian(x, sigma, lambda, values);
  }

  /// Time and calls of each callback so far.
  const EvaluationStats& stats() const { return stats_; }
  /// Sets the time and call counts to zero.
  void reset_stats() const { stats_ = {}; }

 private:
  struct Timer {
    Timer(double& seconds, long& calls)
        : seconds_(seconds), start_(std::chrono::steady_clock::now()) {
      ++calls;
    }
    ~Timer() {
      seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    double& seconds_;
    std::chrono::steady_clock::time_point start_;
  };

  Eigen::VectorXd lower_, upper_, guess_, g_lower_, g_upper_;
  std::vector<std::unique_ptr<Component>> components_;
  std::vector<std::string> labels_;
  std::vector<int> first_rows_;
  JacobianPattern jacobian_;
  HessianPattern hessian_;
  bool finalized_ = false;
  std::function<std::string(int)> names_;
  Duals duals_;
  mutable EvaluationStats stats_;
};

}  // namespace collo::nlp
