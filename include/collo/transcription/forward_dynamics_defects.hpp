// SPDX-License-Identifier: MIT
#pragma once
// The collocation defects of the differential formulation (formulation.hpp) for a second-order
// policy: forward dynamics, with no qdd variables and no residual rows. With x = [q, qd] and
// z_j = (q, qd, u, f) at stage point j of interval n,
//
//   q[n, p]  - q[n, 0]  - h_n sum_j A_pj qd[n, j]  = 0        (linear in qd, bilinear with v_n)
//   qd[n, p] - qd[n, 0] - h_n sum_j A_pj qdd(z_j)  = 0,       qdd = M(q)^{-1} (-r(q, qd, 0, u, f))
//
// for p = 1..K (model/forward_dynamics.hpp gives qdd from the residual alone). The qd rows are
// DifferentialDefects' rows with f = qdd: their Jacobian on z_j is -h_n A_pj dqdd/dz_j, and the
// Hessian of sum lambda * defect is, with mu_{j,k} = sum_p lambda_{p,qd_k} A_pj,
//
//   on (z_j, z_j):  -h_n sum_k mu_{j,k} Hess qdd_k(z_j)             (one block per stage point)
//   on (v_n, z_j):  -scale_n (sum_k mu_{j,k} grad qdd_k(z_j) + nu_j)  (free steps only)
//
// where nu_j holds the q rows' share, sum_p lambda_{p,q_i} A_pj on qd_i.
//
// The derivatives of qdd come from the implicit function theorem on r(z, qdd(z)) = 0, with the
// residual's own derivatives: the component the lifted form uses for its rows (mechanics'
// term-by-term StructuredDynamics, or AD of the whole residual), built on a layout of one point
// and evaluated at (z_j, qdd(z_j)). With R_z = dr/dz, M = dr/dqdd and J = [I; dqdd/dz],
//
//   dqdd/dz = -M^{-1} R_z,     sum_k mu_k Hess qdd_k = -J^T Hess_(z,qdd) (y . r) J,  M^T y = mu,
//
// (differentiate y . r(z, qdd(z)) = 0 twice; r is linear in qdd). So a stage point costs one
// residual Jacobian and one weighted residual Hessian, as a lifted point does, plus dense algebra
// of its size, instead of nq + 1 residual evaluations in a dual of the point's width. The entries
// registered are those qdd can make nonzero, found once by running forward_dynamics on
// SparsityJet (a planar model's qdd does not depend on its base's x, for one), or every entry of
// z_j if the policy compares values or cannot take a SparsityJet.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <memory>
#include <vector>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/sparsity_jet.hpp"
#include "collo/ad/vector.hpp"
#include "collo/error.hpp"
#include "collo/integrators/butcher_tableau.hpp"
#include "collo/model/forward_dynamics.hpp"
#include "collo/model/policy.hpp"
#include "collo/nlp/component.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/layout.hpp"

namespace collo::detail {

/// The residual rows r = 0 of one point, as the lifted form differentiates them, on a layout of
/// one collocation point (residual_point_layout): the oracle of ForwardDynamicsDefects for R_z, M
/// and the weighted Hessian of r. A copy clones the component and lays it out again.
class ResidualOracle {
 public:
  /// `rows`: the residual rows at point 1 of `layout` (one interval, one stage, no time variable).
  ResidualOracle(std::unique_ptr<nlp::Component> rows, const VariableLayout& layout, int nq, int nu,
                 int nf)
      : rows_(std::move(rows)), layout_(layout), nq_(nq), nu_(nu), nf_(nf) {
    lay_out();
  }
  ResidualOracle(const ResidualOracle& o)
      : rows_(o.rows_->clone()), layout_(o.layout_), nq_(o.nq_), nu_(o.nu_), nf_(o.nf_) {
    lay_out();
  }
  ResidualOracle& operator=(const ResidualOracle&) = delete;

  /// The inputs (z = (q, qd, u, f), then qdd) of the point the oracle evaluates at.
  template <int NZ, int NQ>
  void set_point(const std::array<double, NZ>& z, const Vector<double, NQ>& qdd) {
    const int nx = 2 * nq_;
    for (int i = 0; i < nx; ++i) x_[layout_.state(1, i)] = z[i];
    for (int i = 0; i < nq_; ++i) x_[layout_.stage(1, i)] = qdd[i];
    for (int c = 0; c < nu_ + nf_; ++c) x_[layout_.stage(1, nq_ + c)] = z[nx + c];
  }
  /// R = dr/d(z, qdd) at the point (nq rows, nz + nq columns).
  template <class R>
  void jacobian(R& out) {
    std::fill(jacobian_values_.begin(), jacobian_values_.end(), 0.0);
    rows_->first_derivatives(x_.data(), jacobian_values_.data());
    out.setZero();
    for (std::size_t e = 0; e < jacobian_values_.size(); ++e)
      if (jacobian_rows_[e] >= 0 && jacobian_cols_[e] >= 0)
        out(jacobian_rows_[e], jacobian_cols_[e]) += jacobian_values_[e];
  }
  /// Hess_(z, qdd) (y . r) at the point, both triangles.
  template <class Y, class H>
  void weighted_hessian(const Y& y, H& out) {
    std::fill(hessian_values_.begin(), hessian_values_.end(), 0.0);
    rows_->add_hessian(x_.data(), 0.0, y.data(), hessian_values_.data());
    out.setZero();
    for (std::size_t e = 0; e < hessian_values_.size(); ++e) {
      const int a = hessian_rows_[e], b = hessian_cols_[e];
      if (a < 0 || b < 0) continue;
      out(a, b) += hessian_values_[e];
      if (a != b) out(b, a) += hessian_values_[e];
    }
  }

 private:
  // The place in (z, qdd) of NLP variable v of the one-point layout, or -1 (point 0, a, blocks).
  int input_of(int v) const {
    const int nx = 2 * nq_, nz = nx + nu_ + nf_;
    for (int i = 0; i < nx; ++i)
      if (layout_.state(1, i) == v) return i;
    for (int i = 0; i < nq_; ++i)
      if (layout_.stage(1, i) == v) return nz + i;
    for (int c = 0; c < nu_ + nf_; ++c)
      if (layout_.stage(1, nq_ + c) == v) return nx + c;
    return -1;
  }
  void lay_out() {
    nlp::JacobianPattern jacobian;
    nlp::HessianPattern hessian;
    rows_->structure(0, jacobian, hessian);
    COLLO_CHECK(rows_->rows() == nq_, "the residual rows of one point are "
                                          << rows_->rows() << " (expected nq = " << nq_ << ")");
    jacobian_rows_ = jacobian.rows;
    jacobian_cols_.resize(jacobian.cols.size());
    for (std::size_t e = 0; e < jacobian.cols.size(); ++e)
      jacobian_cols_[e] = input_of(jacobian.cols[e]);
    hessian_rows_.resize(hessian.rows.size());
    hessian_cols_.resize(hessian.cols.size());
    for (std::size_t e = 0; e < hessian.rows.size(); ++e) {
      hessian_rows_[e] = input_of(hessian.rows[e]);
      hessian_cols_[e] = input_of(hessian.cols[e]);
    }
    jacobian_values_.assign(jacobian.rows.size(), 0.0);
    hessian_values_.assign(hessian.rows.size(), 0.0);
    x_.assign(layout_.variables(), 0.0);
  }

  std::unique_ptr<nlp::Component> rows_;
  VariableLayout layout_;
  int nq_, nu_, nf_;
  std::vector<int> jacobian_rows_, jacobian_cols_, hessian_rows_, hessian_cols_;
  std::vector<double> jacobian_values_, hessian_values_, x_;
};

/// The layout of one collocation point (one interval, one stage, no time variable) for a point
/// of nx states and nw stage variables, all held (the lifted form's): a ResidualOracle's.
inline VariableLayout residual_point_layout(int nx, int nw) {
  VariableLayout one;
  one.nx = nx;
  one.nw = nw;
  one.stages = 1;
  one.intervals = 1;
  one.time_count = 0;
  one.derived_rates = 0;
  return one;
}

template <SecondOrderPolicy P>
class ForwardDynamicsDefects final : public nlp::Component {
  static constexpr int nq = P::nq, nu = P::nu, nf = P::nf;
  static constexpr int nx = 2 * nq;
  static constexpr int nz = nx + nu + nf;  // inputs of qdd at one stage point: q, qd, u, f
  static constexpr int kPairs = nz * (nz + 1) / 2;

 public:
  /// input_variable(point, c) gives the NLP index of input c of z = (q, qd, u, f) at a
  /// collocation point; `residual` is the policy's residual rows on a one-point layout.
  template <class InputIndex>
  ForwardDynamicsDefects(P policy, const VariableLayout& layout, const Grid& grid,
                         InputIndex input_variable, ResidualOracle residual)
      : policy_(std::move(policy)),
        stages_(layout.stages),
        A_(grid.tableau().A),
        residual_(std::move(residual)) {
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
        for (int c = 0; c < nz; ++c) z[c] = input_variable(point, c);
        stage_inputs_.push_back(z);
      }
    }
    find_structure();
    value_.resize(K);
    jacobian_.resize(K);
    work_ = std::make_unique<Work>();
  }
  ForwardDynamicsDefects(const ForwardDynamicsDefects& o)
      : policy_(o.policy_),
        stages_(o.stages_),
        A_(o.A_),
        residual_(o.residual_),
        intervals_(o.intervals_),
        stage_inputs_(o.stage_inputs_),
        columns_(o.columns_),
        pairs_(o.pairs_),
        time_columns_(o.time_columns_),
        value_(o.value_),
        jacobian_(o.jacobian_),
        work_(std::make_unique<Work>()) {}

  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<ForwardDynamicsDefects>(*this);
  }
  int rows() const override { return static_cast<int>(intervals_.size()) * stages_ * nx; }
  bool is_cost() const override { return false; }
  void row_bounds(double* lower, double* upper) const override {
    std::fill(lower, lower + rows(), 0.0);
    std::fill(upper, upper + rows(), 0.0);
  }

  // Row (n, p, i), i < nq (q_i): q[n, 0]_i, q[n, p]_i, qd_i at j = 1..K, then v_n if free.
  // Row (n, p, nq + k) (qd_k): qd[n, 0]_k, then for j = 1..K the entries of z_j in columns_[k]
  // (which hold qd_k itself), then v_n if free.
  void structure(int first_row, nlp::JacobianPattern& jacobian,
                 nlp::HessianPattern& hessian) override {
    first_row_ = first_row;
    jacobian_start_ = jacobian.size();
    hessian_positions_.clear();
    for (int n = 0; n < static_cast<int>(intervals_.size()); ++n) {
      const Interval& interval = intervals_[n];
      for (int p = 1; p <= stages_; ++p) {
        for (int i = 0; i < nq; ++i) {
          const int row = row_of(n, p, i);
          jacobian.add(row, interval.start[i]);
          jacobian.add(row, inputs(n, p)[i]);
          for (int j = 1; j <= stages_; ++j) jacobian.add(row, inputs(n, j)[nq + i]);
          if (interval.time >= 0) jacobian.add(row, interval.time);
        }
        for (int k = 0; k < nq; ++k) {
          const int row = row_of(n, p, nq + k);
          jacobian.add(row, interval.start[nq + k]);
          for (int j = 1; j <= stages_; ++j)
            for (int c : columns_[k]) jacobian.add(row, inputs(n, j)[c]);
          if (interval.time >= 0) jacobian.add(row, interval.time);
        }
      }
      for (int j = 1; j <= stages_; ++j) {
        const std::array<int, nz>& z = inputs(n, j);
        for (const auto& [a, b] : pairs_)
          hessian_positions_.push_back(hessian.position(z[a], z[b]));
        if (interval.time >= 0)
          for (int a : time_columns_)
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
        const std::array<int, nz>& z = inputs(n, j);
        Vector<double, nq> qdd;
        evaluate(z, x, qdd);
        for (int p = 1; p <= stages_; ++p) {
          const double w = h * A_(p - 1, j - 1);
          for (int i = 0; i < nq; ++i) {
            g[row_of(n, p, i)] -= w * x[z[nq + i]];
            g[row_of(n, p, nq + i)] -= w * qdd[i];
          }
        }
      }
    }
  }

  void first_derivatives(const double* x, double* values) override {
    double* dst = values + jacobian_start_;
    for (int n = 0; n < static_cast<int>(intervals_.size()); ++n) {
      const Interval& interval = intervals_[n];
      const double h = step(interval, x);
      for (int j = 1; j <= stages_; ++j) {
        differentiate(inputs(n, j), x);
        value_[j - 1] = work_->qdd;
        jacobian_[j - 1] = work_->G;
      }
      for (int p = 1; p <= stages_; ++p) {
        for (int i = 0; i < nq; ++i) {
          *dst++ = -1.0;
          *dst++ = 1.0;
          double quadrature = 0;
          for (int j = 1; j <= stages_; ++j) {
            *dst++ = -h * A_(p - 1, j - 1);
            quadrature += A_(p - 1, j - 1) * x[inputs(n, j)[nq + i]];
          }
          if (interval.time >= 0) *dst++ = -interval.scale * quadrature;
        }
        for (int k = 0; k < nq; ++k) {
          *dst++ = -1.0;
          for (int j = 1; j <= stages_; ++j) {
            const double weight = -h * A_(p - 1, j - 1);
            for (int c : columns_[k])
              *dst++ = weight * jacobian_[j - 1](k, c) + (j == p && c == nq + k ? 1.0 : 0.0);
          }
          if (interval.time >= 0) {
            double quadrature = 0;
            for (int j = 1; j <= stages_; ++j) quadrature += A_(p - 1, j - 1) * value_[j - 1][k];
            *dst++ = -interval.scale * quadrature;
          }
        }
      }
    }
  }

  void add_hessian(const double* x, double, const double* lambda, double* hessian_values) override {
    const int* pos = hessian_positions_.data();
    Work& w = *work_;
    for (int n = 0; n < static_cast<int>(intervals_.size()); ++n) {
      const Interval& interval = intervals_[n];
      const double h = step(interval, x);
      for (int j = 1; j <= stages_; ++j) {
        Vector<double, nq> mu = Vector<double, nq>::Zero();    // the qd rows'
        Vector<double, nq> nu_q = Vector<double, nq>::Zero();  // the q rows'
        for (int p = 1; p <= stages_; ++p)
          for (int i = 0; i < nq; ++i) {
            nu_q[i] += lambda[row_of(n, p, i)] * A_(p - 1, j - 1);
            mu[i] += lambda[row_of(n, p, nq + i)] * A_(p - 1, j - 1);
          }
        Vector<double, nz> cross = Vector<double, nz>::Zero();
        const bool curved = !mu.isZero(0.0);
        if (curved) {
          // sum_k mu_k Hess qdd_k = -J^T Hess (y . r) J with M^T y = mu, J = [I; dqdd/dz].
          differentiate(inputs(n, j), x);
          w.y = w.M.transpose().partialPivLu().solve(mu);
          residual_.weighted_hessian(w.y, w.H);
          w.J.template topRows<nz>().setIdentity();
          w.J.template bottomRows<nq>() = w.G;
          w.HJ.noalias() = w.H * w.J;
          w.block.noalias() = -(w.J.transpose() * w.HJ);
          cross = (mu.transpose() * w.G).transpose();
        }
        for (int i = 0; i < nq; ++i) cross[nq + i] += nu_q[i];
        for (const auto& [a, b] : pairs_)
          hessian_values[*pos++] += curved ? -h * w.block(a, b) : 0.0;
        if (interval.time >= 0)
          for (int a : time_columns_) hessian_values[*pos++] += -interval.scale * cross[a];
      }
    }
  }

  /// The entries of z = (q, qd, u, f) that qdd_k can depend on (for tests and reports).
  const std::vector<int>& columns(int k) const { return columns_[k]; }

 private:
  struct Interval {
    std::array<int, nx> start;  // x[n, 0]
    int time;                   // v_n, or -1 for a fixed step
    double scale;
  };

  int row_of(int n, int p, int i) const { return first_row_ + (n * stages_ + p - 1) * nx + i; }
  const std::array<int, nz>& inputs(int n, int j) const {
    return stage_inputs_[static_cast<std::size_t>(n) * stages_ + j - 1];
  }
  static double step(const Interval& interval, const double* x) {
    return interval.time >= 0 ? interval.scale * x[interval.time] : interval.scale;
  }

  // qdd at stage inputs z (the NLP indices of z), from the policy's residual in double.
  void evaluate(const std::array<int, nz>& z, const double* x, Vector<double, nq>& qdd) const {
    std::array<double, nz> in;
    for (int c = 0; c < nz; ++c) in[c] = x[z[c]];
    apply(in, qdd);
  }

  // work_: qdd at z, M = dr/dqdd there and G = dqdd/dz = -M^{-1} R_z, from the residual oracle's
  // Jacobian at (z, qdd(z)).
  void differentiate(const std::array<int, nz>& z, const double* x) {
    Work& w = *work_;
    for (int c = 0; c < nz; ++c) w.z[c] = x[z[c]];
    apply(w.z, w.qdd);
    residual_.set_point<nz, nq>(w.z, w.qdd);
    residual_.jacobian(w.R);
    w.M = w.R.template rightCols<nq>();
    w.G = -(w.M.partialPivLu().solve(w.R.template leftCols<nz>()));
  }

  template <class S>
  void apply(const std::array<S, nz>& in, Vector<S, nq>& qdd) const {
    Vector<S, nq> q, qd;
    Vector<S, nu> u;
    Vector<S, nf> f;
    for (int i = 0; i < nq; ++i) {
      q[i] = in[i];
      qd[i] = in[nq + i];
    }
    for (int i = 0; i < nu; ++i) u[i] = in[nx + i];
    for (int i = 0; i < nf; ++i) f[i] = in[nx + nu + i];
    forward_dynamics<S>(policy_, q, qd, u, f, qdd);
  }

  // columns_[k]: the entries of z qdd_k may depend on, always with qd_k (its row's own variable);
  // pairs_: the Hessian pairs (a >= b) any qdd_k may make nonzero; time_columns_: the entries of
  // z the step's cross terms touch (the union of columns_ and every qd).
  void find_structure() {
    std::array<std::array<bool, nz>, nq> depends{};
    std::vector<bool> pair(kPairs, false);
    bool known = false;
    if constexpr (requires(const P& policy, Vector<SparsityJet<nz>, nq>& v,
                           Vector<SparsityJet<nz>, nu>& w,
                           Vector<SparsityJet<nz>, nf>& y) { policy.residual(v, v, v, w, y, v); }) {
      try {
        std::array<SparsityJet<nz>, nz> in;
        for (int c = 0; c < nz; ++c) in[c] = SparsityJet<nz>::variable(c);
        Vector<SparsityJet<nz>, nq> qdd;
        apply(in, qdd);
        for (int k = 0; k < nq; ++k) {
          for (int c = 0; c < nz; ++c) depends[k][c] = qdd[k].g[c];
          for (int e = 0; e < kPairs; ++e)
            if (qdd[k].h[e]) pair[e] = true;
        }
        known = true;
      } catch (const StructureUnknown&) {
        known = false;
      }
    }
    columns_.assign(nq, {});
    pairs_.clear();
    time_columns_.clear();
    std::array<bool, nz> any{};
    for (int k = 0; k < nq; ++k)
      for (int c = 0; c < nz; ++c)
        if (!known || depends[k][c] || c == nq + k) {
          columns_[k].push_back(c);
          any[c] = true;
        }
    for (int a = 0; a < nz; ++a)
      for (int b = 0; b <= a; ++b)
        if (!known || pair[HessianJet<nz>::index(a, b)]) pairs_.push_back({a, b});
    for (int a = 0; a < nz; ++a)
      if (any[a] || (a >= nq && a < nx)) time_columns_.push_back(a);
  }

  // The working data of one stage point's derivatives (large for a wide point, so on the heap).
  struct Work {
    std::array<double, nz> z;
    Vector<double, nq> qdd, y;
    Eigen::Matrix<double, nq, nz + nq> R;  // dr/d(z, qdd)
    Eigen::Matrix<double, nq, nq> M;
    Eigen::Matrix<double, nq, nz> G;  // dqdd/dz
    Eigen::Matrix<double, nz + nq, nz + nq> H;
    Eigen::Matrix<double, nz + nq, nz> J, HJ;
    Eigen::Matrix<double, nz, nz> block;
  };

  P policy_;
  int stages_;
  Eigen::MatrixXd A_;
  ResidualOracle residual_;
  std::vector<Interval> intervals_;
  std::vector<std::array<int, nz>> stage_inputs_;
  std::vector<std::vector<int>> columns_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<int> time_columns_;
  int first_row_ = 0;
  int jacobian_start_ = 0;
  std::vector<int> hessian_positions_;
  // Working data of first_derivatives(): qdd and dqdd/dz at the stage points of one interval.
  std::vector<Vector<double, nq>> value_;
  std::vector<Eigen::Matrix<double, nq, nz>> jacobian_;
  std::unique_ptr<Work> work_;
};

}  // namespace collo::detail
