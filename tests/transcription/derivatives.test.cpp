// SPDX-License-Identifier: MIT
// The NLP's gradient, Jacobian and Hessian of the Lagrangian against central finite differences
// at random points, for every example problem, integrator family member and mesh kind.

#include <catch2/catch.hpp>
#include <random>

#include "../../examples/cartpole/cartpole_model.hpp"
#include "../support/test_policies.hpp"

namespace {

struct Dense {
  Eigen::MatrixXd jacobian, hessian;
  Eigen::VectorXd gradient;
};

Dense dense_derivatives(const collo::nlp::SparseNlp& nlp, const Eigen::VectorXd& x, double sigma,
                        const Eigen::VectorXd& lambda) {
  const int n = nlp.variables(), m = nlp.constraints();
  Dense d;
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

// Checks every derivative of the NLP at a random point near its initial guess.
void check_derivatives(const collo::nlp::SparseNlp& nlp, unsigned seed) {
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
  const Dense d = dense_derivatives(nlp, x, sigma, lambda);

  const double step = 1e-6;
  Eigen::VectorXd gp(m), gm(m), gradp(n), gradm(n);
  Eigen::MatrixXd jp(m, n), jm(m, n);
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
    const Dense dp = dense_derivatives(nlp, xp, sigma, lambda);
    const Dense dm = dense_derivatives(nlp, xm, sigma, lambda);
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

collo::Mesh mesh_of_kind(int kind, int N, double T) {
  switch (kind) {
    case 0:
      return collo::Mesh::fixed(N, T);
    case 1:
      return collo::Mesh::variable(N, T, 0.5, 1.2);
    default:
      return collo::Mesh::free_final_time(N, T, 0.5 * T, 2 * T);
  }
}

}  // namespace

TEST_CASE("cart-pole NLP derivatives match finite differences", "[transcription][derivatives]") {
  const int K = GENERATE(1, 2, 3, 5);
  const int kind = GENERATE(0, 1, 2);
  CAPTURE(K, kind);
  collo::OptimalControlProblem<cartpole::CartPole> problem(
      cartpole::CartPole{}, collo::radau_iia(K), mesh_of_kind(kind, 4, 2.0));
  problem.fix_initial_state(Eigen::Vector4d::Zero());
  problem.fix_final_state(Eigen::Vector4d(1, M_PI, 0, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  problem.add_final_time_cost(0.5);
  problem.add_terminal_cost([](const auto& x) { return x[2] * x[2] * x[3]; });
  problem.add_path_constraint<1>(
      [](const auto& p, auto& g) { g[0] = p.x[0] * sin(p.x[1]) + p.u[0] * p.u[0]; },
      Eigen::Matrix<double, 1, 1>(-5), Eigen::Matrix<double, 1, 1>(5));
  problem.add_boundary_constraint<1>(
      [](const auto& x0, const auto& xN, auto& g) { g[0] = x0[0] * xN[1] + cos(xN[0]); },
      Eigen::Matrix<double, 1, 1>(-10), Eigen::Matrix<double, 1, 1>(10));
  problem.guess_linear(Eigen::Vector4d(0.1, 0.2, 0.3, 0.4), Eigen::Vector4d(1, 3, -0.5, 0.2));
  check_derivatives(problem.transcribe(), 17u * K + kind);
}

TEST_CASE("second-order NLP derivatives match finite differences", "[transcription][derivatives]") {
  const int K = GENERATE(1, 2, 3);
  const int kind = GENERATE(0, 1, 2);
  CAPTURE(K, kind);
  collo::OptimalControlProblem<collo_test::ForcedArm> problem(
      collo_test::ForcedArm{}, collo::radau_iia(K), mesh_of_kind(kind, 3, 1.0));
  problem.add_integral_cost(
      [](const auto& p) { return p.u[0] * p.u[0] + p.f[0] * p.qdd[1] * p.q[0]; });
  problem.add_path_constraint<2>(
      [](const auto& p, auto& g) {
        g[0] = cos(p.q[0]) + sin(p.q[1]) * p.f[0];
        g[1] = p.qd[0] * p.qd[1];
      },
      Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  problem.guess_linear(Eigen::Vector4d(0.1, -0.2, 0.3, 0.4), Eigen::Vector4d(0.5, 0.7, -0.5, 0.2));
  check_derivatives(problem.transcribe(), 31u * K + kind);
}

TEST_CASE("transcription sizes follow the layout", "[transcription][layout]") {
  const int K = GENERATE(1, 2, 4);
  const int N = 7;
  collo::OptimalControlProblem<cartpole::CartPole> problem(
      cartpole::CartPole{}, collo::radau_iia(K), collo::Mesh::variable(N, 2.0));
  const auto nlp = problem.transcribe();
  // x at N*K+1 points, [xdot, u] at N*K points, N step variables.
  CHECK(nlp.variables() == 4 * (N * K + 1) + 5 * N * K + N);
  // defects (4 per collocation point) + dynamics (4 per collocation point)
  CHECK(nlp.constraints() == 8 * N * K);
}
