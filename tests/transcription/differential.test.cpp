// SPDX-License-Identifier: MIT
// The differential formulation (transcription/formulation.hpp): its NLP's derivatives against
// finite differences, its sizes, its defects against f evaluated by hand, and the refusal of rate
// handles. Second-order policies' differential form: forward_dynamics.test.cpp.

#include <catch2/catch.hpp>

#include "../../examples/cartpole/cartpole_model.hpp"
#include "../support/derivative_check.hpp"
#include "../support/error_matchers.hpp"
#include "../support/mesh_kinds.hpp"
#include "../support/test_policies.hpp"

using collo_test::mesh_of_kind;

namespace {

using CartPoleProblem = collo::OptimalControlProblem<cartpole::CartPole>;

CartPoleProblem differential_cartpole(int K, collo::Mesh mesh) {
  return CartPoleProblem(cartpole::CartPole{}, collo::radau_iia(K), std::move(mesh),
                         collo::Formulation::differential);
}

}  // namespace

TEST_CASE("differential cart-pole NLP derivatives match finite differences",
          "[transcription][derivatives][differential]") {
  const int K = GENERATE(1, 2, 3, 5);
  const int kind = GENERATE(0, 1, 2);
  CAPTURE(K, kind);
  CartPoleProblem problem = differential_cartpole(K, mesh_of_kind(kind, 4, 2.0));
  problem.fix_initial_state(Eigen::Vector4d::Zero());
  problem.fix_final_state(Eigen::Vector4d(1, M_PI, 0, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  problem.add_cost(collo::FinalTime(0.5));
  problem.add_path_constraint<1>(
      [](const auto& p, auto& g) { g[0] = p.x[0] * sin(p.x[1]) + p.u[0] * p.u[0]; },
      Eigen::Matrix<double, 1, 1>(-5), Eigen::Matrix<double, 1, 1>(5));
  problem.guess_linear(Eigen::Vector4d(0.1, 0.2, 0.3, 0.4), Eigen::Vector4d(1, 3, -0.5, 0.2));
  collo_test::check_derivatives(collo::transcribe_nlp(problem), 23u * K + kind);
}

TEST_CASE("the differential form holds no xdot variables and no dynamics rows",
          "[transcription][layout][differential]") {
  const int K = GENERATE(1, 2, 4);
  const int N = 7;
  CAPTURE(K);
  CartPoleProblem problem = differential_cartpole(K, collo::Mesh::variable(N, 2.0));
  CHECK(problem.formulation() == collo::Formulation::differential);
  auto nlp = collo::transcribe_nlp(problem);
  // x at N*K+1 points, u at N*K points, N step variables.
  CHECK(nlp.variables() == 4 * (N * K + 1) + 1 * N * K + N);
  // the defects only: 4 per collocation point
  CHECK(nlp.constraints() == 4 * N * K);
  // The lifted form of the same problem, for contrast.
  CartPoleProblem lifted(cartpole::CartPole{}, collo::radau_iia(K), collo::Mesh::variable(N, 2.0),
                         collo::Formulation::lifted);
  CHECK(lifted.formulation() == collo::Formulation::lifted);
  CHECK(collo::transcribe_nlp(lifted).variables() == nlp.variables() + 4 * N * K);
}

TEST_CASE("the differential defects are x_p - x_0 - h sum_j A_pj f(x_j, u_j)",
          "[transcription][differential]") {
  const int K = 2, N = 3;
  const double T = 1.5;
  CartPoleProblem problem = differential_cartpole(K, collo::Mesh::fixed(N, T));
  const collo::VariableLayout layout = collo::transcribe(problem).layout();
  Eigen::VectorXd z(layout.variables());
  for (int i = 0; i < z.size(); ++i) z[i] = std::sin(1.0 + 0.7 * i);
  problem.set_guess(z);
  auto nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd g(nlp.constraints());
  nlp.constraint_values(z.data(), g.data());
  const collo::ButcherTableau tableau = collo::radau_iia(K);
  const cartpole::CartPole model;
  const auto state = [&](int k) {
    Eigen::Vector4d x;
    for (int i = 0; i < 4; ++i) x[i] = z[layout.state(k, i)];
    return x;
  };
  const double h = T / N;
  for (int n = 0; n < N; ++n)
    for (int p = 1; p <= K; ++p) {
      Eigen::Vector4d expected = state(layout.point(n, p)) - state(layout.point(n, 0));
      for (int j = 1; j <= K; ++j) {
        const int k = layout.point(n, j);
        const Eigen::Vector4d x = state(k);
        const collo::Vector<double, 1> u(z[problem.variable(collo::var::u(0), k)]);
        collo::Vector<double, 4> f;
        model.dynamics(x, u, f);
        expected -= h * tableau.A(p - 1, j - 1) * f;
      }
      for (int i = 0; i < 4; ++i) CHECK(g[((n * K) + p - 1) * 4 + i] == Approx(expected[i]));
    }
}

TEST_CASE("rate handles are refused in the differential form, and name the lifted one",
          "[transcription][differential][bad_input]") {
  using collo::var::rate;
  using collo_test::MessageContains;
  CartPoleProblem problem = differential_cartpole(2, collo::Mesh::fixed(4, 2.0));
  const MessageContains names_lifted("collo::Formulation::lifted");
  CHECK_THROWS_MATCHES(problem.bound(rate(2), -1.0, 1.0), collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.bound(rate(2), -1.0, 1.0), collo::Error,
                       MessageContains("is the derivative of state 2"));
  CHECK_THROWS_MATCHES(problem.fix(rate(0), 0.0), collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.variable(rate(1), 3), collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.add_path_constraint(
                           collo::reads(rate(3)), [](const auto& a) { return a; }, -1.0, 1.0),
                       collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.add_cost(collo::IntegralCost(collo::reads(rate(3)),
                                                            [](const auto& a) { return a * a; })),
                       collo::Error, names_lifted);
  // The lifted form holds them.
  CartPoleProblem lifted(cartpole::CartPole{}, collo::radau_iia(2), collo::Mesh::fixed(4, 2.0),
                         collo::Formulation::lifted);
  CHECK_NOTHROW(lifted.bound(rate(2), -1.0, 1.0));
  CHECK(lifted.variable(rate(1), 3) >= 0);
  // States and controls are variables in both.
  CHECK_NOTHROW(problem.bound(collo::var::u(0), -1.0, 1.0));
  CHECK(problem.variable(collo::var::u(0), 3) != problem.variable(collo::var::x(3), 3));
}

TEST_CASE("the differential defects register only the entries f can make nonzero",
          "[transcription][sparsity][differential]") {
  // The double integrator's f = (v, u) is linear: no Hessian entries at all on a fixed mesh, and
  // on a variable mesh only (h_n, v) and (h_n, u) at each stage point (the step times f).
  // Row (p, i) of the defects reads x[n, 0]_i, x[n, p]_i and, per stage point j, the one input
  // f_i depends on (v for the position row, u for the velocity row).
  using Problem = collo::OptimalControlProblem<collo_test::DoubleIntegrator>;
  const int K = GENERATE(1, 2, 3);
  const int N = 5;
  CAPTURE(K);
  Problem fixed(collo_test::DoubleIntegrator{}, collo::radau_iia(K), collo::Mesh::fixed(N, 1.0));
  const collo::nlp::SparseNlp a = collo::transcribe_nlp(fixed);
  CHECK(a.hessian_pattern().size() == 0);
  // Per row: x[n, 0]_i, then K inputs, one of which (j = p) may be x[n, p]_i itself: the position
  // row's input at j = p is v (not x_0), so it adds x[n, p]_0 beside it; the velocity row's is u.
  CHECK(a.jacobian_pattern().size() == N * K * 2 * (1 + K + 1));
  Problem variable(collo_test::DoubleIntegrator{}, collo::radau_iia(K),
                   collo::Mesh::variable(N, 1.0));
  const collo::nlp::SparseNlp b = collo::transcribe_nlp(variable);
  CHECK(b.hessian_pattern().size() == N * K * 2);
  collo_test::check_derivatives(collo::transcribe_nlp(variable), 91u + K);
}
