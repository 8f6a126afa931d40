// SPDX-License-Identifier: MIT
// The lifted and differential formulations (transcription/formulation.hpp) reach the same
// optimum: the cart-pole swing-up of Kelly (2017) for backward Euler, Radau IIA 2 and 3, and the
// minimum-time double integrator (tutorial step 2) with its free final time; a solution of one
// form warm-starts the other. For second-order policies the differential form is the forward
// dynamics: the cart-pendulum swing-up with one and two rods.

#include <catch2/catch.hpp>
#include <collo/solvers/ipopt.hpp>

#include "../../examples/cartpendulum/cartpendulum_model.hpp"
#include "../../examples/cartpole/cartpole_model.hpp"
#include "../support/test_policies.hpp"

namespace {

collo::Solution solve_swing_up(const char* integrator, int N, collo::Formulation formulation) {
  return collo::solve(
      cartpole::make_swing_up(collo::integrator_from_name(integrator), N, {}, formulation),
      collo::IpoptOptions{});
}

}  // namespace

TEST_CASE("cart-pole: both formulations reach the same optimum", "[examples][differential]") {
  const auto [integrator, N] =
      GENERATE(table<const char*, int>({{"bwe", 100}, {"radau2", 50}, {"radau3", 30}}));
  CAPTURE(integrator, N);
  const collo::Solution lifted = solve_swing_up(integrator, N, collo::Formulation::lifted);
  const collo::Solution differential =
      solve_swing_up(integrator, N, collo::Formulation::differential);
  REQUIRE(lifted.success());
  REQUIRE(differential.success());
  CHECK(differential.constraint_violation < 1e-6);
  // Same problem, fewer variables: nx per collocation point, and as many fewer rows.
  CHECK(lifted.variables - differential.variables == 4 * N * lifted.stages);
  CHECK(lifted.constraints - differential.constraints == 4 * N * lifted.stages);
  CHECK(differential.objective == Approx(lifted.objective).epsilon(1e-6));
  REQUIRE(differential.x.rows() == lifted.x.rows());
  CHECK((differential.x - lifted.x).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((differential.u - lifted.u).cwiseAbs().maxCoeff() < 1e-3);
  // Solution::stage reports xdot = f(x, u) in the differential form: the lifted form's xdot.
  CHECK((differential.stage.leftCols(4) - lifted.stage.leftCols(4)).cwiseAbs().maxCoeff() < 1e-3);
  // (Row 0 repeats the first collocation point, as every stage variable's does.)
  const int rows = static_cast<int>(differential.x.rows()) - 1;
  CHECK(differential.values(collo::var::rate(1))
            .tail(rows)
            .isApprox(differential.x.col(3).tail(rows)));
  CHECK(differential.values(collo::var::rate(1))[0] == differential.x(1, 3));
}

TEST_CASE("a solution of one formulation warm-starts the other", "[examples][differential]") {
  const collo::Solution lifted = solve_swing_up("radau3", 30, collo::Formulation::lifted);
  REQUIRE(lifted.success());
  auto problem =
      cartpole::make_swing_up(collo::radau_iia(3), 30, {}, collo::Formulation::differential);
  problem.set_guess(lifted);
  const collo::Solution warm = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(warm.success());
  CHECK(warm.objective == Approx(lifted.objective).epsilon(1e-6));
  CHECK(warm.iterations < lifted.iterations);
  // And back: the differential solution (its stage reports xdot) warm-starts the lifted form.
  auto back = cartpole::make_swing_up(collo::radau_iia(3), 30, {}, collo::Formulation::lifted);
  back.set_guess(warm);
  const collo::Solution again = collo::solve(back, collo::IpoptOptions{});
  REQUIRE(again.success());
  CHECK(again.objective == Approx(lifted.objective).epsilon(1e-6));
  CHECK(again.iterations < lifted.iterations);
}

TEST_CASE("minimum-time double integrator in the differential form: T* = 2",
          "[examples][differential][mesh]") {
  const int K = GENERATE(1, 3);
  CAPTURE(K);
  collo::OptimalControlProblem problem(collo_test::DoubleIntegrator{}, collo::radau_iia(K),
                                       collo::Mesh::free_final_time(20, 5.0, 0.1, 10.0),
                                       collo::Formulation::differential);
  problem.bound(collo::var::u(0), -1.0, 1.0);
  problem.fix_initial_state(Eigen::Vector2d(0.0, 0.0));
  problem.fix_final_state(Eigen::Vector2d(1.0, 0.0));
  problem.add_cost(collo::FinalTime());
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(s.success());
  CHECK(s.final_time() == Approx(2.0).epsilon(1e-6));
  const Eigen::VectorXd u = s.values(collo::var::u(0));
  const int mid = static_cast<int>(s.t.size()) / 2;
  CHECK(u[mid / 2] == Approx(1.0).margin(1e-6));
  CHECK(u[mid + mid / 2] == Approx(-1.0).margin(1e-6));
}

namespace {

template <int n>
collo::Solution solve_chain(collo::Formulation formulation,
                            const collo::Solution* guess = nullptr) {
  auto problem = cartpendulum::make_swing_up<n>(
      collo::radau_iia(3), cartpendulum::recommended_intervals(n), {}, formulation);
  if (guess) problem.set_guess(*guess);
  return collo::solve(problem, collo::IpoptOptions{});
}

// The forward-dynamics solution against the lifted one: the same optimum, to Ipopt's tolerance.
template <int n>
void check_same_optimum(const collo::Solution& lifted, const collo::Solution& forward) {
  constexpr int nq = n + 1;
  REQUIRE(lifted.success());
  REQUIRE(forward.success());
  CHECK(forward.constraint_violation < 1e-6);
  // nq fewer variables (qdd) and rows (the residual) per collocation point.
  const int points = lifted.intervals * lifted.stages;
  CHECK(lifted.variables - forward.variables == nq * points);
  CHECK(lifted.constraints - forward.constraints == nq * points);
  CHECK(forward.objective == Approx(lifted.objective).epsilon(1e-6));
  REQUIRE(forward.x.rows() == lifted.x.rows());
  CHECK((forward.x - lifted.x).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((forward.u - lifted.u).cwiseAbs().maxCoeff() < 1e-3);
  // Solution::qdd() is the forward dynamics in the differential form: the lifted form's qdd.
  CHECK((forward.qdd() - lifted.qdd()).cwiseAbs().maxCoeff() < 1e-3);
  CHECK(forward.qdd().cwiseAbs().maxCoeff() > 1.0);
}

}  // namespace

TEST_CASE("cart-pendulum: lifted (inverse) and forward dynamics reach the same optimum",
          "[examples][differential][forward_dynamics]") {
  SECTION("one rod, both from the linear guess") {
    check_same_optimum<1>(solve_chain<1>(collo::Formulation::lifted),
                          solve_chain<1>(collo::Formulation::differential));
  }
  SECTION("two rods, the forward form warm-started from the lifted optimum") {
    // From the linear guess the two forms end in different local optima of the two-rod swing-up
    // (docs/benchmarks.md, issue 19); started at the lifted one, the forward form stays there.
    const collo::Solution lifted = solve_chain<2>(collo::Formulation::lifted);
    REQUIRE(lifted.success());
    const collo::Solution forward = solve_chain<2>(collo::Formulation::differential, &lifted);
    check_same_optimum<2>(lifted, forward);
    CHECK(forward.iterations < lifted.iterations);
  }
}
