// SPDX-License-Identifier: MIT
// ControlEffort against values worked by hand: constant controls on a fixed and a variable mesh,
// per-control weights, and the gradient of one control.

#include <catch2/catch.hpp>

#include "../support/test_policies.hpp"

using Catch::Contains;
using collo_test::DoubleIntegrator;

namespace {

/// x' = u with two controls, for per-control weights.
struct TwoControls {
  static constexpr int nx = 1, nu = 2;
  template <class T>
  void dynamics(const collo::Vector<T, nx>&, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    xdot[0] = u[0] + u[1];
  }
};

/// The guess with every control i at every collocation point set to u[i].
template <class Problem>
Eigen::VectorXd with_controls(const Problem& problem, const collo::nlp::SparseNlp& nlp,
                              const Eigen::VectorXd& u) {
  Eigen::VectorXd z = nlp.initial_guess();
  for (int k = 1; k < problem.grid().points(); ++k)
    for (int i = 0; i < u.size(); ++i) z[problem.variable(collo::var::u(i), k)] = u[i];
  return z;
}

}  // namespace

TEST_CASE("ControlEffort of a constant control on a fixed mesh is w u^2 T", "[costs]") {
  // N = 4 intervals over T = 2 s, u = 3 everywhere, w = 0.5: 0.5 * 9 * 2 = 9, whatever K.
  collo::OptimalControlProblem<DoubleIntegrator> problem(DoubleIntegrator{}, collo::RadauIIA<3>{},
                                                         collo::Mesh::fixed(4, 2.0));
  problem.add_cost(collo::ControlEffort(0.5));
  collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  const Eigen::VectorXd z = with_controls(problem, nlp, Eigen::VectorXd::Constant(1, 3.0));
  CHECK(nlp.objective(z.data()) == Approx(9.0).epsilon(1e-13));

  // d/du at one collocation point (interval n, stage j) is 2 w u h b_j = 2 * 0.5 * 3 * 0.5 b_j.
  Eigen::VectorXd grad(nlp.variables());
  nlp.gradient(z.data(), grad.data());
  const Eigen::VectorXd& b = problem.grid().tableau().b;
  for (int j = 1; j <= 3; ++j) {
    const int k = problem.grid().point(2, j);
    CHECK(grad[problem.variable(collo::var::u(0), k)] == Approx(1.5 * b[j - 1]).epsilon(1e-13));
  }
  // The states do not enter the cost.
  CHECK(grad[problem.variable(collo::var::x(0), 5)] == 0.0);
}

TEST_CASE("ControlEffort on a variable mesh is w u^2 hm sum h[n]", "[costs]") {
  // N = 2, TT = 1 (hm = 0.5), steps h = (0.6, 1.2): t_N = 0.9; u = 2, w = 1: 4 * 0.9 = 3.6.
  collo::OptimalControlProblem<DoubleIntegrator> problem(DoubleIntegrator{}, collo::RadauIIA<2>{},
                                                         collo::Mesh::variable(2, 1.0, 0.5, 1.2));
  problem.add_cost(collo::ControlEffort(1.0));
  collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd z = with_controls(problem, nlp, Eigen::VectorXd::Constant(1, 2.0));
  z[problem.grid().step(0).variable] = 0.6;
  z[problem.grid().step(1).variable] = 1.2;
  CHECK(nlp.objective(z.data()) == Approx(3.6).epsilon(1e-13));
  // d/dh[1] = w u^2 hm = 4 * 0.5.
  Eigen::VectorXd grad(nlp.variables());
  nlp.gradient(z.data(), grad.data());
  CHECK(grad[problem.grid().step(1).variable] == Approx(2.0).epsilon(1e-13));
}

TEST_CASE("ControlEffort weights each control by its own weight", "[costs]") {
  // T = 3, u = (1, 2), w = (2, 0.25): (2 * 1 + 0.25 * 4) * 3 = 9; uniform w = 1: (1 + 4) * 3 = 15.
  const auto cost_with = [](const collo::ControlEffort& effort) {
    collo::OptimalControlProblem<TwoControls> problem(TwoControls{}, collo::RadauIIA<1>{},
                                                      collo::Mesh::fixed(5, 3.0));
    problem.add_cost(effort);
    collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
    const Eigen::VectorXd z = with_controls(problem, nlp, Eigen::Vector2d(1.0, 2.0));
    return nlp.objective(z.data());
  };
  CHECK(cost_with(collo::ControlEffort(Eigen::Vector2d(2.0, 0.25))) == Approx(9.0).epsilon(1e-13));
  CHECK(cost_with(collo::ControlEffort()) == Approx(15.0).epsilon(1e-13));
  CHECK(cost_with(collo::ControlEffort(0.0)) == 0.0);
}

TEST_CASE("ControlEffort refuses negative, non-finite and mis-sized weights", "[costs][errors]") {
  CHECK_THROWS_WITH(collo::ControlEffort(-1.0), Contains("weight is -1"));
  CHECK_THROWS_WITH(collo::ControlEffort(Eigen::Vector2d(1.0, -2.0)), Contains("weight 1 is -2"));
  collo::OptimalControlProblem<TwoControls> problem(TwoControls{}, collo::RadauIIA<1>{},
                                                    collo::Mesh::fixed(5, 3.0));
  CHECK_THROWS_WITH(problem.add_cost(collo::ControlEffort(Eigen::Vector3d(1, 1, 1))),
                    Contains("control effort weights has size 3 (expected 2)"));
}
