// SPDX-License-Identifier: MIT
// TerminalCost reads the final state only, with its exact derivatives.

#include <catch2/catch.hpp>

#include "../support/test_policies.hpp"

using collo_test::DoubleIntegrator;
using Problem = collo::OptimalControlProblem<DoubleIntegrator>;

TEST_CASE("TerminalCost is phi(x_N) with its gradient and Hessian at x_N", "[costs]") {
  Problem problem(DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(3, 1.0));
  // phi = x0^2 x1 + 3 x1 at x_N = (2, -1): -4 - 3 = -7; grad (2 x0 x1, x0^2 + 3) = (-4, 7);
  // Hessian [[2 x1, 2 x0], [2 x0, 0]] = [[-2, 4], [4, 0]].
  problem.add_cost(
      collo::TerminalCost([](const auto& x) { return x[0] * x[0] * x[1] + 3 * x[1]; }));
  collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd z = nlp.initial_guess();
  z.setConstant(5.0);  // every other point: must not count
  const int last = problem.grid().points() - 1;
  const int x0 = problem.variable(collo::var::x(0), last),
            x1 = problem.variable(collo::var::x(1), last);
  z[x0] = 2.0;
  z[x1] = -1.0;
  CHECK(nlp.objective(z.data()) == Approx(-7.0).epsilon(1e-14));

  Eigen::VectorXd grad(nlp.variables());
  nlp.gradient(z.data(), grad.data());
  CHECK(grad[x0] == Approx(-4.0).epsilon(1e-14));
  CHECK(grad[x1] == Approx(7.0).epsilon(1e-14));
  CHECK(grad.cwiseAbs().sum() == Approx(11.0).epsilon(1e-14));  // nothing else

  // The Hessian of sigma f (no constraints here, lambda = 0) at sigma = 1.
  const Eigen::VectorXd lambda = Eigen::VectorXd::Zero(nlp.constraints());
  Eigen::VectorXd hv(nlp.hessian_pattern().size());
  nlp.hessian_values(z.data(), 1.0, lambda.data(), hv.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nlp.variables(), nlp.variables());
  for (int e = 0; e < hv.size(); ++e)
    H(nlp.hessian_pattern().rows[e], nlp.hessian_pattern().cols[e]) += hv[e];
  CHECK(H(x0, x0) == Approx(-2.0).epsilon(1e-14));
  CHECK(H(std::max(x0, x1), std::min(x0, x1)) == Approx(4.0).epsilon(1e-14));
  CHECK(H(x1, x1) == 0.0);
  CHECK(H.cwiseAbs().sum() == Approx(6.0).epsilon(1e-14));
}
