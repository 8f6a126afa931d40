// SPDX-License-Identifier: MIT
#pragma once
// The collocation (integration) defects of the lifted formulation (formulation.hpp), written once
// for every Radau IIA stage count:
//
//   x[n, p] - x[n, 0] - h_n * sum_j A_pj * d[n, j] = 0,   p = 1..K, every state component,
//
// where d[n, j] is the variable that holds the derivative of that component at point j
// (PointLayout::derivative_of_state) and h_n = scale_n * v_n (grid.hpp). Continuity between
// intervals is built into the layout (x[n, K] is x[n+1, 0]). The rows are bilinear in v_n and d, so
// their Jacobian and Hessian are written here exactly rather than taken from AD.

#include <vector>

#include "collo/integrators/butcher_tableau.hpp"
#include "collo/nlp/component.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/layout.hpp"

namespace collo::detail {

class CollocationDefects final : public nlp::Component {
 public:
  /// derivative_variable(point, i) gives the NLP index of d/dt x_i at a collocation point.
  template <class DerivativeIndex>
  CollocationDefects(const VariableLayout& layout, const Grid& grid,
                     DerivativeIndex derivative_variable)
      : stages_(layout.stages), A_(grid.tableau().A) {
    const int K = layout.stages, nx = layout.nx;
    rows_.reserve(static_cast<std::size_t>(layout.intervals) * K * nx);
    derivative_.reserve(rows_.capacity() * K);
    for (int n = 0; n < layout.intervals; ++n) {
      const Step h = grid.step(n);
      for (int p = 1; p <= K; ++p)
        for (int i = 0; i < nx; ++i) {
          rows_.push_back({layout.state(layout.point(n, p), i), layout.state(layout.point(n, 0), i),
                           h.variable, h.scale, p - 1});
          for (int j = 1; j <= K; ++j)
            derivative_.push_back(derivative_variable(layout.point(n, j), i));
        }
    }
  }

  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<CollocationDefects>(*this);
  }
  int rows() const override { return static_cast<int>(rows_.size()); }
  bool is_cost() const override { return false; }
  void row_bounds(double* lower, double* upper) const override {
    std::fill(lower, lower + rows(), 0.0);
    std::fill(upper, upper + rows(), 0.0);
  }

  void structure(int first_row, nlp::JacobianPattern& jacobian,
                 nlp::HessianPattern& hessian) override {
    first_row_ = first_row;
    jacobian_start_ = jacobian.size();
    hessian_positions_.clear();
    for (int r = 0; r < rows(); ++r) {
      const Row& row = rows_[r];
      jacobian.add(first_row + r, row.end);
      jacobian.add(first_row + r, row.start);
      for (int j = 0; j < stages_; ++j) jacobian.add(first_row + r, derivative_[r * stages_ + j]);
      if (row.time >= 0) {
        jacobian.add(first_row + r, row.time);
        for (int j = 0; j < stages_; ++j)
          hessian_positions_.push_back(hessian.position(row.time, derivative_[r * stages_ + j]));
      }
    }
  }

  void values(const double* x, double* g) const override {
    for (int r = 0; r < rows(); ++r) {
      const Row& row = rows_[r];
      g[first_row_ + r] = x[row.end] - x[row.start] - step(row, x) * quadrature(r, row, x);
    }
  }

  void first_derivatives(const double* x, double* values) override {
    double* dst = values + jacobian_start_;
    for (int r = 0; r < rows(); ++r) {
      const Row& row = rows_[r];
      const double h = step(row, x);
      *dst++ = 1.0;
      *dst++ = -1.0;
      for (int j = 0; j < stages_; ++j) *dst++ = -h * A_(row.stage, j);
      if (row.time >= 0) *dst++ = -row.scale * quadrature(r, row, x);
    }
  }

  void add_hessian(const double*, double, const double* lambda, double* hessian_values) override {
    const int* pos = hessian_positions_.data();
    for (int r = 0; r < rows(); ++r) {
      const Row& row = rows_[r];
      if (row.time < 0) continue;
      const double weight = -lambda[first_row_ + r] * row.scale;
      for (int j = 0; j < stages_; ++j) hessian_values[*pos++] += weight * A_(row.stage, j);
    }
  }

 private:
  struct Row {
    int end;    // x[n, p]_i
    int start;  // x[n, 0]_i
    int time;   // v_n, or -1 for a fixed step
    double scale;
    int stage;  // p - 1
  };

  double step(const Row& row, const double* x) const {
    return row.time >= 0 ? row.scale * x[row.time] : row.scale;
  }
  double quadrature(int r, const Row& row, const double* x) const {
    double sum = 0;
    for (int j = 0; j < stages_; ++j) sum += A_(row.stage, j) * x[derivative_[r * stages_ + j]];
    return sum;
  }

  int stages_;
  Eigen::MatrixXd A_;
  std::vector<Row> rows_;
  std::vector<int> derivative_;
  int first_row_ = 0;
  int jacobian_start_ = 0;
  std::vector<int> hessian_positions_;
};

}  // namespace collo::detail
