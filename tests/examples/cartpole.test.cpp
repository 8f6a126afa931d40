// SPDX-License-Identifier: MIT
// The cart-pole swing-up of Kelly (2017): every integrator reaches Ipopt's optimal status, the
// objectives agree as N grows, and NLopt agrees with Ipopt on a small instance.

#include <catch2/catch.hpp>
#include <collo/solvers/ipopt.hpp>

#include "../../examples/cartpole/cartpole_model.hpp"

#ifdef COLLO_HAS_NLOPT
#include <collo/solvers/nlopt.hpp>
#endif

namespace {
collo::Solution solve_cartpole(const char* integrator, int N, collo::IpoptOptions options = {}) {
  return collo::solve(cartpole::make_swing_up(collo::integrator_from_name(integrator), N), options);
}
}  // namespace

TEST_CASE("cart-pole solves to Ipopt's optimal status", "[examples][cartpole]") {
  const auto [integrator, N] =
      GENERATE(table<const char*, int>({{"bwe", 100}, {"radau2", 50}, {"radau3", 30}}));
  CAPTURE(integrator, N);
  const collo::Solution s = solve_cartpole(integrator, N);
  CHECK(s.solver_status == "Solve_Succeeded");
  REQUIRE(s.success());
  CHECK(s.constraint_violation < 1e-6);
  // Boundary conditions and bounds hold on the solution.
  CHECK(s.x(0, 0) == Approx(0).margin(1e-9));
  CHECK(s.x(s.x.rows() - 1, 0) == Approx(1.0).margin(1e-9));
  CHECK(s.x(s.x.rows() - 1, 1) == Approx(M_PI).margin(1e-9));
  CHECK(s.u.cwiseAbs().maxCoeff() <= 20.0 + 1e-6);
  CHECK(s.x.col(0).cwiseAbs().maxCoeff() <= 2.0 + 1e-6);
  CHECK(s.final_time() == Approx(2.0));
}

TEST_CASE("cart-pole objectives of the integrators agree as N grows", "[examples][cartpole]") {
  // Reference: Radau IIA with 5 stages, N = 40 (order 9).
  const double reference = solve_cartpole("radau5", 40).objective;
  const double radau3_coarse = solve_cartpole("radau3", 15).objective;
  const double radau3_fine = solve_cartpole("radau3", 30).objective;
  const double radau2 = solve_cartpole("radau2", 50).objective;
  const double bwe_coarse = solve_cartpole("bwe", 100).objective;
  const double bwe_fine = solve_cartpole("bwe", 200).objective;
  CHECK(std::abs(radau3_fine - reference) < std::abs(radau3_coarse - reference));
  CHECK(std::abs(radau3_fine - reference) < 1e-3 * reference);
  CHECK(std::abs(radau2 - reference) < 1e-2 * reference);
  CHECK(std::abs(bwe_fine - reference) < std::abs(bwe_coarse - reference));
  // Backward Euler is first order: doubling N roughly halves its objective error.
  CHECK(std::abs(bwe_fine - reference) / std::abs(bwe_coarse - reference) ==
        Approx(0.5).margin(0.15));
}

TEST_CASE("cart-pole with L-BFGS reaches the same optimum as the exact Hessian",
          "[examples][cartpole][lbfgs]") {
  collo::IpoptOptions lbfgs;
  lbfgs.exact_hessian = false;
  // (At N = 20 L-BFGS stops at Solved_To_Acceptable_Level; N = 30 converges fully.)
  const collo::Solution exact = solve_cartpole("radau3", 30);
  const collo::Solution approx = solve_cartpole("radau3", 30, lbfgs);
  REQUIRE(exact.success());
  REQUIRE(approx.success());
  CHECK(approx.solver == "ipopt-lbfgs");
  CHECK(approx.objective == Approx(exact.objective).epsilon(1e-6));
  CHECK(approx.evaluations.hessian_calls == 0);
  CHECK(exact.evaluations.hessian_calls > 0);
}

#ifdef COLLO_HAS_NLOPT
TEST_CASE("NLopt and Ipopt agree on a small cart-pole", "[examples][cartpole][nlopt]") {
  // The lifted form and Ipopt's monotone barrier: from the default guess they and SLSQP reach
  // the same local minimum (J = 71.87); the differential form, or collo's adaptive barrier,
  // reach another (J = 56.47), which SLSQP keeps when started there (the case below).
  const auto problem =
      cartpole::make_swing_up(collo::radau_iia(2), 10, {}, collo::Formulation::lifted);
  collo::IpoptOptions monotone;
  monotone.mu_strategy = "monotone";
  const collo::Solution ipopt = collo::solve(problem, monotone);
  const collo::Solution nlopt = collo::solve(problem, collo::NloptOptions{});
  REQUIRE(ipopt.success());
  INFO(nlopt.solver_status << " " << nlopt.message);
  REQUIRE(nlopt.success());
  CHECK(nlopt.solver == "nlopt-slsqp");
  CHECK(nlopt.objective == Approx(ipopt.objective).epsilon(1e-5));
  CHECK(nlopt.constraint_violation < 1e-7);
  CHECK((nlopt.x - ipopt.x).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("NLopt stays at Ipopt's optimum of the differential form",
          "[examples][cartpole][nlopt]") {
  auto problem =
      cartpole::make_swing_up(collo::radau_iia(2), 10, {}, collo::Formulation::differential);
  const collo::Solution ipopt = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(ipopt.success());
  problem.set_guess(ipopt);
  const collo::Solution nlopt = collo::solve(problem, collo::NloptOptions{});
  INFO(nlopt.solver_status << " " << nlopt.message);
  REQUIRE(nlopt.success());
  CHECK(nlopt.objective == Approx(ipopt.objective).epsilon(1e-5));
  CHECK(nlopt.constraint_violation < 1e-7);
  CHECK((nlopt.x - ipopt.x).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("NLopt reports an evaluation limit honestly", "[examples][cartpole][nlopt]") {
  collo::NloptOptions options;
  options.max_evaluations = 3;
  const collo::Solution s = collo::solve(cartpole::make_swing_up(collo::radau_iia(2), 10), options);
  CHECK_FALSE(s.success());
  CHECK(s.status == collo::SolveStatus::iteration_limit);
  CHECK(s.solver_status == "NLOPT_MAXEVAL_REACHED");
}
#endif
