// SPDX-License-Identifier: MIT
#pragma once
// Linear components: a linear (or constant) cost and one linear row, with constant derivatives.

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "collo/nlp/component.hpp"

namespace collo::nlp {

/// A constant cost (final time on a fixed mesh) or a linear one (final time otherwise).
class LinearCost final : public nlp::Component {
 public:
  /// constant + sum_i coefficients[i] * x[variables[i]].
  LinearCost(std::vector<int> variables, std::vector<double> coefficients, double constant)
      : variables_(std::move(variables)),
        coefficients_(std::move(coefficients)),
        constant_(constant) {}
  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<LinearCost>(*this);
  }
  int rows() const override { return 0; }
  bool is_cost() const override { return true; }
  void row_bounds(double*, double*) const override {}
  void structure(int, nlp::JacobianPattern&, nlp::HessianPattern&) override {}
  void values(const double* x, double* f) const override {
    double sum = constant_;
    for (std::size_t i = 0; i < variables_.size(); ++i) sum += coefficients_[i] * x[variables_[i]];
    *f += sum;
  }
  void first_derivatives(const double*, double* grad) override {
    for (std::size_t i = 0; i < variables_.size(); ++i) grad[variables_[i]] += coefficients_[i];
  }
  void add_hessian(const double*, double, const double*, double*) override {}

 private:
  std::vector<int> variables_;
  std::vector<double> coefficients_;
  double constant_;
};

/// One linear row lower <= sum_i c_i x_i <= upper.
class LinearConstraint final : public nlp::Component {
 public:
  /// lower <= sum_i coefficients[i] * x[variables[i]] <= upper.
  LinearConstraint(std::vector<int> variables, std::vector<double> coefficients, double lower,
                   double upper)
      : variables_(std::move(variables)),
        coefficients_(std::move(coefficients)),
        lower_(lower),
        upper_(upper) {}
  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<LinearConstraint>(*this);
  }
  int rows() const override { return 1; }
  bool is_cost() const override { return false; }
  void row_bounds(double* lower, double* upper) const override {
    *lower = lower_;
    *upper = upper_;
  }
  void structure(int first_row, nlp::JacobianPattern& jacobian, nlp::HessianPattern&) override {
    row_ = first_row;
    start_ = jacobian.size();
    for (int v : variables_) jacobian.add(first_row, v);
  }
  void values(const double* x, double* g) const override {
    double sum = 0;
    for (std::size_t i = 0; i < variables_.size(); ++i) sum += coefficients_[i] * x[variables_[i]];
    g[row_] = sum;
  }
  void first_derivatives(const double*, double* values) override {
    std::copy(coefficients_.begin(), coefficients_.end(), values + start_);
  }
  void add_hessian(const double*, double, const double*, double*) override {}

 private:
  std::vector<int> variables_;
  std::vector<double> coefficients_;
  double lower_, upper_;
  int row_ = 0, start_ = 0;
};

}  // namespace collo::nlp
