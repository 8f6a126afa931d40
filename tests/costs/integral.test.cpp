// SPDX-License-Identifier: MIT
// IntegralCost by the integrator's quadrature: exact for polynomials of degree up to 2K - 2 in
// time (Radau IIA's order 2K - 1), worked by hand for x0(t) = t.

#include <catch2/catch.hpp>

#include "../support/test_policies.hpp"

using collo_test::DoubleIntegrator;
using Problem = collo::OptimalControlProblem<DoubleIntegrator>;

namespace {
/// The guess with state 0 at every point equal to the point's time.
Eigen::VectorXd time_as_state(const Problem& problem, const collo::nlp::SparseNlp& nlp) {
  Eigen::VectorXd z = nlp.initial_guess();
  const Eigen::VectorXd t = problem.grid().times(z.data());
  for (int k = 0; k < problem.grid().points(); ++k) z[problem.variable(collo::var::x(0), k)] = t[k];
  return z;
}
}  // namespace

TEST_CASE("IntegralCost of t and t^2 over [0, T] is T^2 / 2 and T^3 / 3", "[costs]") {
  // Radau IIA with K = 2 integrates t^2 exactly; T = 3: 4.5 and 9.
  const auto integral_of = [](auto integrand) {
    Problem problem(DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(3, 3.0));
    problem.add_cost(collo::IntegralCost(collo::reads(collo::var::x(0)), integrand));
    collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
    const Eigen::VectorXd z = time_as_state(problem, nlp);
    return nlp.objective(z.data());
  };
  CHECK(integral_of([](const auto& x0) { return x0; }) == Approx(4.5).epsilon(1e-13));
  CHECK(integral_of([](const auto& x0) { return x0 * x0; }) == Approx(9.0).epsilon(1e-13));
  CHECK(integral_of([](const auto& x0) { return 2.0 + 0.0 * x0; }) == Approx(6.0).epsilon(1e-13));
}

TEST_CASE("IntegralCost on a variable mesh integrates over the steps' horizon", "[costs]") {
  // N = 2, TT = 2 (hm = 1), h = (0.5, 1.1): t_N = 1.6; int_0^1.6 t dt = 1.28.
  Problem problem(DoubleIntegrator{}, collo::RadauIIA<3>{}, collo::Mesh::variable(2, 2.0));
  problem.add_cost(
      collo::IntegralCost(collo::reads(collo::var::x(0)), [](const auto& x0) { return x0; }));
  collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd z = nlp.initial_guess();
  z[problem.grid().step(0).variable] = 0.5;
  z[problem.grid().step(1).variable] = 1.1;
  z = [&] {
    Eigen::VectorXd w = z;
    const Eigen::VectorXd t = problem.grid().times(w.data());
    for (int k = 0; k < problem.grid().points(); ++k)
      w[problem.variable(collo::var::x(0), k)] = t[k];
    return w;
  }();
  CHECK(nlp.objective(z.data()) == Approx(1.28).epsilon(1e-13));
  // With x0 held fixed, d/dh[0] of sum hm h[n] b_j x0(k) is hm sum_j b_j x0(interval 0, j),
  // the mean of t over interval 0 times hm: 0.25.
  Eigen::VectorXd grad(nlp.variables());
  nlp.gradient(z.data(), grad.data());
  CHECK(grad[problem.grid().step(0).variable] == Approx(0.25).epsilon(1e-13));
}
