// SPDX-License-Identifier: MIT
// The NLP's gradient, Jacobian and Hessian of the Lagrangian against central finite differences
// at random points, for every example problem, integrator family member and mesh kind.

#include <catch2/catch.hpp>

#include "../../examples/cartpole/cartpole_model.hpp"
#include "../support/derivative_check.hpp"
#include "../support/mesh_kinds.hpp"
#include "../support/test_policies.hpp"

using collo_test::mesh_of_kind;

TEST_CASE("cart-pole NLP derivatives match finite differences", "[transcription][derivatives]") {
  const int K = GENERATE(1, 2, 3, 5);
  const int kind = GENERATE(0, 1, 2);
  CAPTURE(K, kind);
  // The lifted form (the differential form's derivatives: transcription/differential.test.cpp).
  collo::OptimalControlProblem<cartpole::CartPole> problem(
      cartpole::CartPole{}, collo::radau_iia(K), mesh_of_kind(kind, 4, 2.0),
      collo::Formulation::lifted);
  problem.fix_initial_state(Eigen::Vector4d::Zero());
  problem.fix_final_state(Eigen::Vector4d(1, M_PI, 0, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  problem.add_cost(collo::FinalTime(0.5));
  problem.add_cost(collo::TerminalCost([](const auto& x) { return x[2] * x[2] * x[3]; }));
  problem.add_path_constraint<1>(
      [](const auto& p, auto& g) { g[0] = p.x[0] * sin(p.x[1]) + p.u[0] * p.u[0]; },
      Eigen::Matrix<double, 1, 1>(-5), Eigen::Matrix<double, 1, 1>(5));
  collo::add_boundary_constraint<1>(
      problem, [](const auto& x0, const auto& xN, auto& g) { g[0] = x0[0] * xN[1] + cos(xN[0]); },
      Eigen::Matrix<double, 1, 1>(-10), Eigen::Matrix<double, 1, 1>(10));
  problem.guess_linear(Eigen::Vector4d(0.1, 0.2, 0.3, 0.4), Eigen::Vector4d(1, 3, -0.5, 0.2));
  collo_test::check_derivatives(collo::transcribe_nlp(problem), 17u * K + kind);
}

TEST_CASE("second-order NLP derivatives match finite differences", "[transcription][derivatives]") {
  const int K = GENERATE(1, 2, 3);
  const int kind = GENERATE(0, 1, 2);
  CAPTURE(K, kind);
  collo::OptimalControlProblem<collo_test::ForcedArm> problem(
      collo_test::ForcedArm{}, collo::radau_iia(K), mesh_of_kind(kind, 3, 1.0));
  using namespace collo::var;
  problem.add_cost(collo::IntegralCost(collo::reads(u(0), f(0), qdd(1), q(0)),
                                       [](const auto& u0, const auto& f0, const auto& qdd1,
                                          const auto& q0) { return u0 * u0 + f0 * qdd1 * q0; }));
  problem.add_path_constraint<2>(
      [](const auto& p, auto& g) {
        g[0] = cos(p.q[0]) + sin(p.q[1]) * p.f[0];
        g[1] = p.qd[0] * p.qd[1];
      },
      Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  problem.guess_linear(Eigen::Vector4d(0.1, -0.2, 0.3, 0.4), Eigen::Vector4d(0.5, 0.7, -0.5, 0.2));
  collo_test::check_derivatives(collo::transcribe_nlp(problem), 31u * K + kind);
}

namespace {

// x0^2 x1 as a path constraint that supplies its own weighted Hessian and counts its calls.
struct CountedProduct {
  int* calls;
  template <class T>
  T operator()(const T& x0, const T& x1) const {
    return x0 * x0 * x1;
  }
  void weighted_hessian(const std::array<double, 2>& z, double, const std::array<double, 1>& w,
                        std::array<double, 3>& h) const {
    ++*calls;
    h = {w[0] * 2 * z[1], w[0] * 2 * z[0], 0.0};  // (0, 0), (1, 0), (1, 1)
  }
};

}  // namespace

TEST_CASE("a path constraint's own weighted Hessian replaces the AD one",
          "[transcription][derivatives]") {
  int calls = 0;
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::radau_iia(2), collo::Mesh::fixed(3, 1.0));
  problem.add_path_constraint(collo::reads(collo::var::x(0), collo::var::x(1)),
                              CountedProduct{&calls}, -5.0, 5.0);
  problem.guess_linear(Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(1, 3));
  auto nlp = collo::transcribe_nlp(problem);
  collo_test::check_derivatives(nlp, 3u);
  CHECK(calls > 0);
}

TEST_CASE("transcription sizes follow the layout", "[transcription][layout]") {
  const int K = GENERATE(1, 2, 4);
  const int N = 7;
  collo::OptimalControlProblem<cartpole::CartPole> problem(
      cartpole::CartPole{}, collo::radau_iia(K), collo::Mesh::variable(N, 2.0),
      collo::Formulation::lifted);
  auto nlp = collo::transcribe_nlp(problem);
  // The lifted form: x at N*K+1 points, [xdot, u] at N*K points, N step variables.
  CHECK(nlp.variables() == 4 * (N * K + 1) + 5 * N * K + N);
  // defects (4 per collocation point) + dynamics (4 per collocation point)
  CHECK(nlp.constraints() == 8 * N * K);
}
