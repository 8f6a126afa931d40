// SPDX-License-Identifier: MIT
#pragma once
// The NLP's gradient, constraint Jacobian and Hessian of the Lagrangian against central finite
// differences, shared by every test that checks a transcription's derivatives.
//
//   collo_test::check_derivatives(collo::transcribe_nlp(problem), seed);
//
// The point is the NLP's initial guess perturbed by up to 0.3 per variable (kept inside the
// bounds, fixed variables left fixed); the multipliers are random in [-1, 1].

#include <catch2/catch.hpp>
#include <collo/collo.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace collo_test {

/// The NLP's own derivatives at x, as dense matrices.
struct DenseDerivatives {
  Eigen::MatrixXd jacobian, hessian;
  Eigen::VectorXd gradient;
};

inline DenseDerivatives dense_derivatives(collo::nlp::SparseNlp& nlp, const Eigen::VectorXd& x,
                                          double sigma, const Eigen::VectorXd& lambda) {
  const int n = nlp.variables(), m = nlp.constraints();
  DenseDerivatives d;
  d.gradient.resize(n);
  nlp.gradient(x.data(), d.gradient.data());
  Eigen::VectorXd jv(nlp.jacobian_pattern().size());
  nlp.jacobian_values(x.data(), jv.data());
  d.jacobian = Eigen::MatrixXd::Zero(m, n);
  for (int e = 0; e < jv.size(); ++e)
    d.jacobian(nlp.jacobian_pattern().rows[e], nlp.jacobian_pattern().cols[e]) += jv[e];
  Eigen::VectorXd hv(nlp.hessian_pattern().size());
  nlp.hessian_values(x.data(), sigma, lambda.data(), hv.data());
  d.hessian = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e < hv.size(); ++e) {
    const int i = nlp.hessian_pattern().rows[e], j = nlp.hessian_pattern().cols[e];
    REQUIRE(i >= j);  // lower triangle
    d.hessian(i, j) += hv[e];
    if (i != j) d.hessian(j, i) += hv[e];
  }
  return d;
}

/// Checks every derivative of the NLP at a random point near its initial guess.
inline void check_derivatives(collo::nlp::SparseNlp& nlp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int n = nlp.variables(), m = nlp.constraints();
  Eigen::VectorXd x = nlp.initial_guess();
  for (int i = 0; i < n; ++i) {
    x[i] += 0.3 * unit(rng);
    const double lo = nlp.variable_lower()[i], hi = nlp.variable_upper()[i];
    if (lo == hi) continue;
    x[i] = std::clamp(x[i], lo + 1e-3 * std::min(1.0, hi - lo), hi - 1e-3 * std::min(1.0, hi - lo));
  }
  Eigen::VectorXd lambda(m);
  for (int i = 0; i < m; ++i) lambda[i] = unit(rng);
  const double sigma = 0.7;
  const DenseDerivatives d = dense_derivatives(nlp, x, sigma, lambda);

  const double step = 1e-6;
  Eigen::VectorXd gp(m), gm(m);
  double worst_grad = 0, worst_jac = 0, worst_hess = 0;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += step;
    xm[j] -= step;
    // gradient and Jacobian column j
    const double fd_grad = (nlp.objective(xp.data()) - nlp.objective(xm.data())) / (2 * step);
    worst_grad = std::max(worst_grad, std::abs(fd_grad - d.gradient[j]) / (1 + std::abs(fd_grad)));
    nlp.constraint_values(xp.data(), gp.data());
    nlp.constraint_values(xm.data(), gm.data());
    const Eigen::VectorXd fd_col = (gp - gm) / (2 * step);
    for (int i = 0; i < m; ++i)
      worst_jac =
          std::max(worst_jac, std::abs(fd_col[i] - d.jacobian(i, j)) / (1 + std::abs(fd_col[i])));
    // Hessian column j: difference of the Lagrangian's gradient sigma grad f + J^T lambda
    const DenseDerivatives dp = dense_derivatives(nlp, xp, sigma, lambda);
    const DenseDerivatives dm = dense_derivatives(nlp, xm, sigma, lambda);
    const Eigen::VectorXd lp = sigma * dp.gradient + dp.jacobian.transpose() * lambda;
    const Eigen::VectorXd lm = sigma * dm.gradient + dm.jacobian.transpose() * lambda;
    const Eigen::VectorXd fd_h = (lp - lm) / (2 * step);
    for (int i = 0; i < n; ++i)
      worst_hess =
          std::max(worst_hess, std::abs(fd_h[i] - d.hessian(i, j)) / (1 + std::abs(fd_h[i])));
  }
  CHECK(worst_grad < 1e-6);
  CHECK(worst_jac < 1e-6);
  CHECK(worst_hess < 1e-5);
  // The derivatives are not trivially zero.
  CHECK(d.jacobian.norm() > 0);
  CHECK(d.hessian.norm() > 0);
}

/// For a freshly transcribed NLP: check_derivatives(collo::transcribe_nlp(problem), seed).
inline void check_derivatives(collo::nlp::SparseNlp&& nlp, unsigned seed) {
  check_derivatives(nlp, seed);
}

}  // namespace collo_test
