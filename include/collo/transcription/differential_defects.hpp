// SPDX-License-Identifier: MIT
#pragma once
// The collocation defects of the differential formulation (formulation.hpp), for a first-order
// policy xdot = f(x, u), with no xdot variables:
//
//   x[n, p] - x[n, 0] - h_n * sum_j A_pj * f(x[n, j], u[n, j]) = 0,   p = 1..K, every state,
//
// with h_n = scale_n * v_n (grid.hpp). Write z_j = (x[n, j], u[n, j]) for stage point j. The
// Jacobian of row (p, i) is 1 on x[n, p]_i, -1 on x[n, 0]_i, -h_n A_pj df_i/dz_j on z_j, and
// -scale_n sum_j A_pj f_i(z_j) on v_n. The Hessian of sum_{p,i} lambda_{p,i} * defect_{p,i} is,
// with mu_{j,i} = sum_p lambda_{p,i} A_pj,
//
//   on (z_j, z_j):  -h_n sum_i mu_{j,i} Hess f_i(z_j)      (one small block per stage point)
//   on (v_n, z_j):  -scale_n sum_i mu_{j,i} grad f_i(z_j)   (free steps only)
//
// so f, its Jacobian and its Hessian are taken once per stage point, never once per row, by the
// one derivative engine (nlp/local_derivatives.hpp): f as a local function of z_j
// (FirstOrderRates), differentiated by AD. Only the entries f can make
// nonzero are registered (nlp::local_pattern, found once on SparsityJet): df_i/dz_c where f_i
// depends on z_c, the Hessian pairs of some f_i, and (v_n, z_c) where some f_i depends on z_c.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "collo/ad/vector.hpp"
#include "collo/integrators/butcher_tableau.hpp"
#include "collo/model/policy.hpp"
#include "collo/nlp/component.hpp"
#include "collo/nlp/local_derivatives.hpp"
#include "collo/nlp/local_pattern.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/layout.hpp"

namespace collo::detail {

/// A first-order policy's rates as a local function (nlp/local_function.hpp) of one stage point's
/// z = [x, u]: out = f(x, u).
template <FirstOrderPolicy P>
struct FirstOrderRates {
  static constexpr int nx = P::nx, nu = P::nu;
  P policy;
  template <class Z, class Out>
  void operator()(const Z& z, double, Out& out) const {
    using S = typename Z::Scalar;
    const Vector<S, nx> state = z.template head<nx>();
    const Vector<S, nu> control = z.template tail<nu>();
    policy.dynamics(state, control, out);
  }
  /// The same on inputs seeded in place as variables of D (nlp::evaluate_seeded).
  template <class D, class Out>
  void seeded(const std::array<double, nx + nu>& z, double, Out& out) const {
    const Vector<D, nx> state = seed_variables<D, nx>([&](int i) { return z[i]; });
    const Vector<D, nu> control = seed_variables<D, nu>([&](int i) { return z[nx + i]; }, nx);
    policy.dynamics(state, control, out);
  }
};

template <FirstOrderPolicy P>
class DifferentialDefects final : public nlp::Component {
  static constexpr int nx = P::nx, nu = P::nu;
  static constexpr int nz = nx + nu;  // inputs of f at one stage point
  static constexpr int kPairs = nz * (nz + 1) / 2;

 public:
  /// control_variable(point, i) gives the NLP index of u_i at a collocation point.
  template <class ControlIndex>
  DifferentialDefects(P policy, const VariableLayout& layout, const Grid& grid,
                      ControlIndex control_variable)
      : rates_{std::move(policy)}, stages_(layout.stages), A_(grid.tableau().A) {
    const int K = layout.stages;
    intervals_.reserve(layout.intervals);
    stage_inputs_.reserve(static_cast<std::size_t>(layout.intervals) * K);
    for (int n = 0; n < layout.intervals; ++n) {
      const Step h = grid.step(n);
      Interval interval;
      interval.time = h.variable;
      interval.scale = h.scale;
      for (int i = 0; i < nx; ++i) interval.start[i] = layout.state(layout.point(n, 0), i);
      intervals_.push_back(interval);
      for (int j = 1; j <= K; ++j) {
        const int point = layout.point(n, j);
        std::array<int, nz> z;
        for (int i = 0; i < nx; ++i) z[i] = layout.state(point, i);
        for (int i = 0; i < nu; ++i) z[nx + i] = control_variable(point, i);
        stage_inputs_.push_back(z);
      }
    }
    value_.resize(K);
    jacobian_.resize(K);
    find_structure();
  }

  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<DifferentialDefects>(*this);
  }
  int rows() const override { return static_cast<int>(intervals_.size()) * stages_ * nx; }
  bool is_cost() const override { return false; }
  void row_bounds(double* lower, double* upper) const override {
    std::fill(lower, lower + rows(), 0.0);
    std::fill(upper, upper + rows(), 0.0);
  }

  // Row (n, p, i) has, in order: x[n, 0]_i, then z_j for j = 1..K, then v_n if the step is free.
  void structure(int first_row, nlp::JacobianPattern& jacobian,
                 nlp::HessianPattern& hessian) override {
    first_row_ = first_row;
    jacobian_start_ = jacobian.size();
    hessian_positions_.clear();
    for (int n = 0; n < static_cast<int>(intervals_.size()); ++n) {
      const Interval& interval = intervals_[n];
      for (int p = 1; p <= stages_; ++p)
        for (int i = 0; i < nx; ++i) {
          const int row = row_of(n, p, i);
          jacobian.add(row, interval.start[i]);
          for (int j = 1; j <= stages_; ++j)
            for (int c : columns(i, j == p)) jacobian.add(row, inputs(n, j)[c]);
          if (interval.time >= 0) jacobian.add(row, interval.time);
        }
      for (int j = 1; j <= stages_; ++j) {
        const std::array<int, nz>& z = inputs(n, j);
        for (int pair : hessian_pairs_) {
          const auto [a, b] = nlp::LocalPattern<nz, nx>::unpack(pair);
          hessian_positions_.push_back(hessian.position(z[a], z[b]));
        }
        if (interval.time >= 0)
          for (int a : gradient_support_)
            hessian_positions_.push_back(hessian.position(interval.time, z[a]));
      }
    }
  }

  void values(const double* x, double* g) const override {
    for (int n = 0; n < static_cast<int>(intervals_.size()); ++n) {
      const Interval& interval = intervals_[n];
      const double h = step(interval, x);
      for (int p = 1; p <= stages_; ++p)
        for (int i = 0; i < nx; ++i) g[row_of(n, p, i)] = x[inputs(n, p)[i]] - x[interval.start[i]];
      for (int j = 1; j <= stages_; ++j) {
        const Vector<double, nx> f =
            nlp::local_values<nz, nx>(rates_, stage_values(inputs(n, j), x), 0.0);
        for (int p = 1; p <= stages_; ++p)
          for (int i = 0; i < nx; ++i) g[row_of(n, p, i)] -= h * A_(p - 1, j - 1) * f[i];
      }
    }
  }

  void first_derivatives(const double* x, double* values) override {
    double* dst = values + jacobian_start_;
    for (int n = 0; n < static_cast<int>(intervals_.size()); ++n) {
      const Interval& interval = intervals_[n];
      const double h = step(interval, x);
      for (int j = 1; j <= stages_; ++j) {
        const std::array<double, nz> z = stage_values(inputs(n, j), x);
        nlp::local_jacobian<nz, nx>(rates_, z, 0.0, jacobian_[j - 1], no_cache_);
        if (interval.time >= 0) value_[j - 1] = nlp::local_values<nz, nx>(rates_, z, 0.0);
      }
      for (int p = 1; p <= stages_; ++p)
        for (int i = 0; i < nx; ++i) {
          *dst++ = -1.0;
          for (int j = 1; j <= stages_; ++j) {
            const double weight = -h * A_(p - 1, j - 1);
            for (int c : columns(i, j == p))
              *dst++ = weight * jacobian_[j - 1][i * nz + c] + (j == p && c == i ? 1.0 : 0.0);
          }
          if (interval.time >= 0) {
            double quadrature = 0;
            for (int j = 1; j <= stages_; ++j) quadrature += A_(p - 1, j - 1) * value_[j - 1][i];
            *dst++ = -interval.scale * quadrature;
          }
        }
    }
  }

  void add_hessian(const double* x, double, const double* lambda, double* hessian_values) override {
    const int* pos = hessian_positions_.data();
    std::array<double, kPairs> block;
    std::array<double, nz> gradient;
    for (int n = 0; n < static_cast<int>(intervals_.size()); ++n) {
      const Interval& interval = intervals_[n];
      const double h = step(interval, x);
      for (int j = 1; j <= stages_; ++j) {
        std::array<double, nx> mu{};
        for (int p = 1; p <= stages_; ++p)
          for (int i = 0; i < nx; ++i) mu[i] += lambda[row_of(n, p, i)] * A_(p - 1, j - 1);
        const int entries = static_cast<int>(hessian_pairs_.size()) +
                            (interval.time >= 0 ? static_cast<int>(gradient_support_.size()) : 0);
        if (std::all_of(mu.begin(), mu.end(), [](double m) { return m == 0.0; })) {
          pos += entries;
          continue;
        }
        const std::array<double, nz> z = stage_values(inputs(n, j), x);
        if (interval.time >= 0)
          nlp::local_weighted_gradient_and_hessian<nz, nx>(rates_, z, 0.0, mu, gradient, block,
                                                           no_cache_);
        else
          nlp::local_weighted_hessian<nz, nx>(rates_, z, 0.0, mu, block, no_cache_);
        for (int pair : hessian_pairs_) hessian_values[*pos++] += -h * block[pair];
        if (interval.time >= 0)
          for (int a : gradient_support_) hessian_values[*pos++] += -interval.scale * gradient[a];
      }
    }
  }

 private:
  struct Interval {
    std::array<int, nx> start;  // x[n, 0]
    int time;                   // v_n, or -1 for a fixed step
    double scale;
  };

  // The entries f can make nonzero (see the opening comment); every entry if f needs values.
  void find_structure() {
    const nlp::LocalPattern<nz, nx> pattern = nlp::local_pattern<nz, nx>(rates_, 0.0);
    for (int i = 0; i < nx; ++i)
      for (int self = 0; self < 2; ++self) {
        // Row (p, i) of stage point j = p also holds x[n, p]_i itself (the defect's identity).
        std::vector<int>& cols = columns_[i][self];
        cols.clear();
        for (int c = 0; c < nz; ++c)
          if (pattern.jacobian[i][c] || (self == 1 && c == i)) cols.push_back(c);
      }
    hessian_pairs_ = pattern.hessian_pairs();
    gradient_support_.clear();
    for (int c = 0; c < nz; ++c)
      for (int i = 0; i < nx; ++i)
        if (pattern.jacobian[i][c]) {
          gradient_support_.push_back(c);
          break;
        }
  }
  const std::vector<int>& columns(int i, bool own_stage) const { return columns_[i][own_stage]; }

  int row_of(int n, int p, int i) const { return first_row_ + (n * stages_ + p - 1) * nx + i; }
  const std::array<int, nz>& inputs(int n, int j) const {
    return stage_inputs_[static_cast<std::size_t>(n) * stages_ + j - 1];
  }
  static double step(const Interval& interval, const double* x) {
    return interval.time >= 0 ? interval.scale * x[interval.time] : interval.scale;
  }

  // The values of a stage point's inputs.
  static std::array<double, nz> stage_values(const std::array<int, nz>& z, const double* x) {
    std::array<double, nz> values;
    for (int c = 0; c < nz; ++c) values[c] = x[z[c]];
    return values;
  }

  FirstOrderRates<P> rates_;
  nlp::NoCache no_cache_;
  int stages_;
  Eigen::MatrixXd A_;
  std::vector<Interval> intervals_;
  std::vector<std::array<int, nz>> stage_inputs_;
  int first_row_ = 0;
  int jacobian_start_ = 0;
  std::vector<int> hessian_positions_;
  // The exact structure (find_structure): df_i/dz columns without and with row i's own state,
  // the packed Hessian pairs of some f_i, and the inputs some f_i depends on.
  std::array<std::array<std::vector<int>, 2>, nx> columns_;
  std::vector<int> hessian_pairs_;
  std::vector<int> gradient_support_;
  // Working data of first_derivatives(): f and df/dz at the stage points of one interval.
  std::vector<Vector<double, nx>> value_;
  std::vector<std::array<double, nx * nz>> jacobian_;
};

}  // namespace collo::detail
