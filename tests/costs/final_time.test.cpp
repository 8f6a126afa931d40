// SPDX-License-Identifier: MIT
// FinalTime against values worked by hand on each mesh kind.

#include <catch2/catch.hpp>

#include "../support/test_policies.hpp"

using collo_test::DoubleIntegrator;
using Problem = collo::OptimalControlProblem<DoubleIntegrator>;

TEST_CASE("FinalTime on a fixed mesh is the constant w T", "[costs]") {
  Problem problem(DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(4, 2.5));
  problem.add_cost(collo::FinalTime(3.0));
  collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd z = nlp.initial_guess();
  CHECK(nlp.objective(z.data()) == Approx(7.5).epsilon(1e-14));
  z.setConstant(42.0);  // no variable moves it
  CHECK(nlp.objective(z.data()) == Approx(7.5).epsilon(1e-14));
  Eigen::VectorXd grad(nlp.variables());
  nlp.gradient(z.data(), grad.data());
  CHECK(grad.cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("FinalTime on a variable mesh is w hm sum h[n]", "[costs]") {
  // N = 3, TT = 1.5 (hm = 0.5), h = (0.5, 1, 1.2): t_N = 1.35; w = 2: 2.7, d/dh[n] = w hm = 1.
  Problem problem(DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::variable(3, 1.5));
  problem.add_cost(collo::FinalTime(2.0));
  collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd z = nlp.initial_guess();
  const double h[3] = {0.5, 1.0, 1.2};
  for (int n = 0; n < 3; ++n) z[problem.grid().step(n).variable] = h[n];
  CHECK(nlp.objective(z.data()) == Approx(2.7).epsilon(1e-14));
  Eigen::VectorXd grad(nlp.variables());
  nlp.gradient(z.data(), grad.data());
  for (int n = 0; n < 3; ++n)
    CHECK(grad[problem.grid().step(n).variable] == Approx(1.0).epsilon(1e-14));
  CHECK(grad.sum() == Approx(3.0).epsilon(1e-14));  // nothing else
}

TEST_CASE("FinalTime with a free final time is w T", "[costs]") {
  Problem problem(DoubleIntegrator{}, collo::RadauIIA<3>{},
                  collo::Mesh::free_final_time(5, 2.0, 1.0, 4.0));
  problem.add_cost(collo::FinalTime(0.5));
  collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd z = nlp.initial_guess();
  CHECK(nlp.objective(z.data()) == Approx(1.0).epsilon(1e-14));  // the guess T = 2
  z[problem.grid().step(0).variable] = 3.2;
  CHECK(nlp.objective(z.data()) == Approx(1.6).epsilon(1e-14));
  Eigen::VectorXd grad(nlp.variables());
  nlp.gradient(z.data(), grad.data());
  CHECK(grad[problem.grid().step(0).variable] == Approx(0.5).epsilon(1e-14));
}
