// SPDX-License-Identifier: MIT
// The whole Baleka II NLP against central finite differences: the constraint Jacobian, the cost
// gradient and the Hessian of the Lagrangian (random multipliers), with their sparsity patterns,
// at random points near the guess of two small half-gait problems (scheduled contact with the
// touchdown limits, and the complementarity of eqs. 23-26), and of both in the forward-dynamics
// form (Formulation::differential).
//
// The problems are built as tests/examples/baleka_locomotion.test.cpp builds them
// (GaitOptions, use_dissertation_order, make_gait); nothing else of the example is used.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../../examples/baleka/recipes/baleka_gait.hpp"

namespace {

/// The worst disagreements between the NLP's derivatives and finite differences at one point.
struct Disagreement {
  double gradient = 0, jacobian = 0, hessian = 0;  ///< |fd - exact| / max(1, |fd|, |exact|)
  double off_jacobian = 0, off_hessian = 0;        ///< largest |fd| where the pattern has no entry
  double gradient_norm = 0, jacobian_norm = 0, hessian_norm = 0;  ///< exact: not trivially zero
  double symmetry = 0;  ///< of the finite-difference Hessian: |H_ij - H_ji| / max(1, |H_ij|)
};

double relative(double fd, double exact) {
  return std::abs(fd - exact) / std::max({1.0, std::abs(fd), std::abs(exact)});
}

class Checker {
 public:
  explicit Checker(collo::nlp::SparseNlp& nlp)
      : nlp_(nlp), n_(nlp.variables()), m_(nlp.constraints()) {
    const auto& jp = nlp.jacobian_pattern();
    for (int e = 0; e < jp.size(); ++e) in_jacobian_.push_back(jp.rows[e] * n_ + jp.cols[e]);
    const auto& hp = nlp.hessian_pattern();
    for (int e = 0; e < hp.size(); ++e) {
      in_hessian_.push_back(hp.rows[e] * n_ + hp.cols[e]);
      in_hessian_.push_back(hp.cols[e] * n_ + hp.rows[e]);
    }
    std::sort(in_jacobian_.begin(), in_jacobian_.end());
    std::sort(in_hessian_.begin(), in_hessian_.end());
  }

  /// A point near the guess: each free variable moved by up to 5 % of (1 + |guess|), kept
  /// strictly inside its bounds.
  Eigen::VectorXd point_near_guess(unsigned seed) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Eigen::VectorXd x = nlp_.initial_guess();
    for (int i = 0; i < n_; ++i) {
      const double lo = nlp_.variable_lower()[i], hi = nlp_.variable_upper()[i];
      if (lo == hi) continue;
      x[i] += 0.05 * (1 + std::abs(x[i])) * unit(rng);
      const double margin = 1e-3 * std::min(1.0, hi - lo);
      x[i] = std::clamp(x[i], lo + margin, hi - margin);
    }
    return x;
  }

  Disagreement check(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, double sigma) const {
    Disagreement d;
    Eigen::VectorXd gradient(n_);
    nlp_.gradient(x.data(), gradient.data());
    const Eigen::MatrixXd J = jacobian(x);
    const Eigen::MatrixXd H = hessian(x, sigma, lambda);
    d.gradient_norm = gradient.norm();
    d.jacobian_norm = J.norm();
    d.hessian_norm = H.norm();

    Eigen::VectorXd gp(m_), gm(m_);
    Eigen::MatrixXd fd_hessian(n_, n_);
    for (int j = 0; j < n_; ++j) {
      const double step = 1e-5 * std::max(1.0, std::abs(x[j]));
      Eigen::VectorXd xp = x, xm = x;
      xp[j] += step;
      xm[j] -= step;
      const double width = xp[j] - xm[j];  // the step as represented
      const double fd_gradient = (nlp_.objective(xp.data()) - nlp_.objective(xm.data())) / width;
      d.gradient = std::max(d.gradient, relative(fd_gradient, gradient[j]));
      nlp_.constraint_values(xp.data(), gp.data());
      nlp_.constraint_values(xm.data(), gm.data());
      for (int i = 0; i < m_; ++i) {
        const double fd = (gp[i] - gm[i]) / width;
        d.jacobian = std::max(d.jacobian, relative(fd, J(i, j)));
        if (!has(in_jacobian_, i, j)) d.off_jacobian = std::max(d.off_jacobian, std::abs(fd));
      }
      fd_hessian.col(j) =
          (lagrangian_gradient(xp, sigma, lambda) - lagrangian_gradient(xm, sigma, lambda)) / width;
      for (int i = 0; i < n_; ++i) {
        d.hessian = std::max(d.hessian, relative(fd_hessian(i, j), H(i, j)));
        if (!has(in_hessian_, i, j))
          d.off_hessian = std::max(d.off_hessian, std::abs(fd_hessian(i, j)));
      }
    }
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < j; ++i)
        d.symmetry = std::max(d.symmetry, relative(fd_hessian(i, j), fd_hessian(j, i)));
    return d;
  }

  int variables() const { return n_; }
  int constraints() const { return m_; }

 private:
  bool has(const std::vector<long>& pattern, int i, int j) const {
    return std::binary_search(pattern.begin(), pattern.end(), static_cast<long>(i) * n_ + j);
  }

  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const {
    const auto& jp = nlp_.jacobian_pattern();
    Eigen::VectorXd values(jp.size());
    nlp_.jacobian_values(x.data(), values.data());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m_, n_);
    for (int e = 0; e < jp.size(); ++e) J(jp.rows[e], jp.cols[e]) += values[e];
    return J;
  }

  Eigen::MatrixXd hessian(const Eigen::VectorXd& x, double sigma,
                          const Eigen::VectorXd& lambda) const {
    const auto& hp = nlp_.hessian_pattern();
    Eigen::VectorXd values(hp.size());
    nlp_.hessian_values(x.data(), sigma, lambda.data(), values.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n_, n_);
    for (int e = 0; e < hp.size(); ++e) {
      const int i = hp.rows[e], j = hp.cols[e];
      REQUIRE(i >= j);  // the lower triangle
      H(i, j) += values[e];
      if (i != j) H(j, i) += values[e];
    }
    return H;
  }

  /// sigma grad f + J^T lambda, with J kept sparse.
  Eigen::VectorXd lagrangian_gradient(const Eigen::VectorXd& x, double sigma,
                                      const Eigen::VectorXd& lambda) const {
    Eigen::VectorXd out(n_);
    nlp_.gradient(x.data(), out.data());
    out *= sigma;
    const auto& jp = nlp_.jacobian_pattern();
    Eigen::VectorXd values(jp.size());
    nlp_.jacobian_values(x.data(), values.data());
    for (int e = 0; e < jp.size(); ++e) out[jp.cols[e]] += lambda[jp.rows[e]] * values[e];
    return out;
  }

  collo::nlp::SparseNlp& nlp_;
  int n_, m_;
  std::vector<long> in_jacobian_, in_hessian_;
};

/// Checks the NLP at three random points near its guess; the tolerances bound the Jacobian's
/// disagreement, and the Hessian's with the finite-difference Hessian's own asymmetry (the
/// patterns are checked exactly).
void check_against_differences(collo::nlp::SparseNlp nlp, double jacobian_tolerance = 1e-7,
                               double hessian_tolerance = 1e-6) {
  Checker checker(nlp);
  INFO(checker.variables() << " variables, " << checker.constraints() << " constraints");
  for (unsigned seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const Eigen::VectorXd x = checker.point_near_guess(seed);
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Eigen::VectorXd lambda(nlp.constraints());
    for (int i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
    const Disagreement d = checker.check(x, lambda, 0.7);
    CAPTURE(d.gradient, d.jacobian, d.hessian, d.off_jacobian, d.off_hessian, d.symmetry);
    // Central differences with a step of 1e-5 (relative) agree to 1e-10 (gradient), 2e-8
    // (Jacobian) and 2e-7 (Hessian) at these points, and are exactly 0 outside the patterns; an
    // entry wrong by 0.1 %, or one missing from a pattern, is off by far more.
    CHECK(d.gradient < 1e-7);
    CHECK(d.jacobian < jacobian_tolerance);
    CHECK(d.hessian < hessian_tolerance);
    CHECK(d.off_jacobian < 1e-8);
    CHECK(d.off_hessian < 1e-8);
    CHECK(d.symmetry < hessian_tolerance);
    CHECK(d.gradient_norm > 0);
    CHECK(d.jacobian_norm > 0);
    CHECK(d.hessian_norm > 0);
  }
}

/// A 1.5 m/s half gait on N = 6 nodes (Radau IIA, K = 2, a variable mesh).
baleka::GaitOptions small_gait() {
  baleka::GaitOptions o;
  o.speed = 1.5;
  o.problem.nodes = 6;
  o.transition_nodes = 2;
  return o;
}

}  // namespace

TEST_CASE("Baleka NLP with scheduled contact and touchdown limits matches finite differences",
          "[baleka][derivatives]") {
  baleka::GaitOptions o = small_gait();
  baleka::use_dissertation_order(o, baleka::SpeedClass::run);
  o.problem.touchdown.max_foot_speed = 0.5;
  o.problem.touchdown.max_grf_rate = 4e4;
  const baleka::Model model = baleka::detail::gait_model(o);
  const baleka::Problem problem = baleka::make_gait(model, o, baleka::Cost::penalty_and_torque);
  check_against_differences(collo::transcribe_nlp(problem));
}

TEST_CASE("Baleka NLP with complementarity contact matches finite differences",
          "[baleka][derivatives]") {
  const baleka::GaitOptions o = small_gait();  // no contact order: eqs. 23-26 and J_GP
  const baleka::Model model = baleka::detail::gait_model(o);
  const baleka::Problem problem = baleka::make_gait(model, o, baleka::Cost::penalty);
  check_against_differences(collo::transcribe_nlp(problem));
}

TEST_CASE("Baleka NLP in the forward-dynamics form matches finite differences",
          "[baleka][derivatives][forward_dynamics]") {
  // Formulation::differential: no qdd variables or residual rows; the qd defects call
  // qdd = M(q)^-1 (-r(q, qd, 0, u, f)), differentiated through the residual rows
  // (transcription/forward_dynamics_defects.hpp). Both contact models, and nothing outside the
  // patterns SparsityJet found.
  const bool scheduled = GENERATE(true, false);
  CAPTURE(scheduled);
  baleka::GaitOptions o = small_gait();
  if (scheduled) baleka::use_dissertation_order(o, baleka::SpeedClass::run);
  o.problem.formulation = collo::Formulation::differential;
  const baleka::Model model = baleka::detail::gait_model(o);
  const baleka::Problem problem = baleka::make_gait(
      model, o, scheduled ? baleka::Cost::penalty_and_torque : baleka::Cost::penalty);
  REQUIRE(problem.formulation() == collo::Formulation::differential);
  // qdd is stiff here: at these points it reaches 1e5-1e6 (M's eigenvalues span 0.008-8.9) and
  // its derivatives 1e6, so central differences of the defects disagree with the exact Jacobian
  // and Hessian by up to 6e-4 (2026-12-16), and the finite-difference Hessian is as asymmetric
  // as it is far from the exact one: the differences' error, not the derivatives'. (Against
  // HessianJet through forward_dynamics, exact on one Baleka point, they agree to 1e-8.) An entry
  // wrong by 1 % still fails, and the patterns are checked as strictly as the lifted form's.
  check_against_differences(collo::transcribe_nlp(problem), 3e-3, 3e-3);
}
