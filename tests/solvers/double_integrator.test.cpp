// SPDX-License-Identifier: MIT
// Rest-to-rest double integrator x'' = u from 0 to 1 in time T, minimising int u^2: the analytic
// optimum is u(t) = 6/T^2 - 12 t/T^3 with cost 12/T^3 (Bryson & Ho). Each integrator must approach
// it as N grows, in the first-order and in the second-order formulation.

#include <catch2/catch.hpp>
#include <collo/solvers/ipopt.hpp>

#include "../support/test_policies.hpp"

namespace {

constexpr double kT = 2.0;
const double kOptimum = 12.0 / (kT * kT * kT);

template <class Policy>
collo::Solution solve_double_integrator(const collo::ButcherTableau& tableau, int N,
                                        collo::Mesh mesh) {
  collo::OptimalControlProblem<Policy> problem(Policy{}, tableau, std::move(mesh));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  (void)N;
  return collo::solve(problem, collo::IpoptOptions{});
}

template <class Policy>
double objective(const collo::ButcherTableau& tableau, int N) {
  const collo::Solution s = solve_double_integrator<Policy>(tableau, N, collo::Mesh::fixed(N, kT));
  REQUIRE(s.solver_status == "Solve_Succeeded");
  REQUIRE(s.success());
  return s.objective;
}

}  // namespace

TEMPLATE_TEST_CASE("double integrator approaches 12/T^3 as N grows", "[solvers][ipopt][analytic]",
                   collo_test::DoubleIntegrator, collo_test::DoubleIntegrator2) {
  const int K = GENERATE(1, 2, 3);
  CAPTURE(K);
  const collo::ButcherTableau tableau = collo::radau_iia(K);
  const double e10 = std::abs(objective<TestType>(tableau, 10) - kOptimum);
  const double e20 = std::abs(objective<TestType>(tableau, 20) - kOptimum);
  const double e40 = std::abs(objective<TestType>(tableau, 40) - kOptimum);
  if (K == 1) {
    // Backward Euler: at least first order, the error at least halves as N doubles.
    CHECK(e20 < 0.55 * e10);
    CHECK(e40 < 0.55 * e20);
    CHECK(e40 < 0.05 * kOptimum);
  } else if (K == 2) {
    CHECK(e20 < 0.3 * e10 + 1e-9);
    CHECK(e40 < 1e-3 * kOptimum);
  } else {
    // Three stages represent the cubic optimal state exactly.
    CHECK(e10 < 1e-7);
    CHECK(e40 < 1e-7);
  }
}

TEST_CASE("double integrator control matches the analytic optimum", "[solvers][ipopt][analytic]") {
  const collo::Solution s = solve_double_integrator<collo_test::DoubleIntegrator>(
      collo::radau_iia(3), 10, collo::Mesh::fixed(10, kT));
  REQUIRE(s.success());
  for (int k = 1; k < s.t.size(); ++k) {
    const double t = s.t[k];
    CHECK(s.u(k, 0) == Approx(6 / (kT * kT) - 12 * t / (kT * kT * kT)).margin(1e-6));
    CHECK(s.x(k, 0) == Approx(3 * t * t / (kT * kT) - 2 * t * t * t / (kT * kT * kT)).margin(1e-6));
  }
}

TEST_CASE("variable steps keep the horizon free within their bounds", "[solvers][ipopt][mesh]") {
  // With steps hm*h[n], h in [0.5, 1.2], minimising int u^2 wants the longest horizon:
  // every h at its upper bound, t_N = 1.2 T, cost 12/(1.2 T)^3.
  const collo::Solution s = solve_double_integrator<collo_test::DoubleIntegrator>(
      collo::radau_iia(3), 10, collo::Mesh::variable(10, kT, 0.5, 1.2));
  REQUIRE(s.success());
  CHECK(s.final_time() == Approx(1.2 * kT).epsilon(1e-6));
  CHECK(s.objective == Approx(12 / std::pow(1.2 * kT, 3)).epsilon(1e-6));
}

TEST_CASE("free final time with a time cost balances effort and duration",
          "[solvers][ipopt][mesh]") {
  // J(T) = 12/T^3 + w T is minimal at T = (36/w)^(1/4).
  const double w = 2.25;
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<3>{},
      collo::Mesh::free_final_time(10, 1.0, 0.2, 10));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  problem.add_cost(collo::FinalTime(w));
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(s.success());
  const double T = std::pow(36 / w, 0.25);
  CHECK(s.final_time() == Approx(T).epsilon(1e-6));
  CHECK(s.objective == Approx(12 / (T * T * T) + w * T).epsilon(1e-6));
}

TEST_CASE("an infeasible problem is reported as a failure, with Ipopt's status",
          "[solvers][ipopt][status]") {
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(10, 1.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  // |u| <= 1 cannot move 1 m in 1 s from rest to rest (needs 4).
  problem.bound_controls(Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Constant(1, 1));
  problem.add_cost(collo::ControlEffort(1.0));
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  CHECK_FALSE(s.success());
  CHECK(s.status == collo::SolveStatus::infeasible);
  CHECK(s.solver_status == "Infeasible_Problem_Detected");
}

TEST_CASE("an iteration limit is reported as such", "[solvers][ipopt][status]") {
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(10, 1.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  // Unbounded this is a QP that Ipopt solves in one iteration; an active bound needs several.
  problem.bound_controls(Eigen::VectorXd::Constant(1, -5), Eigen::VectorXd::Constant(1, 5));
  problem.add_cost(collo::ControlEffort(1.0));
  collo::IpoptOptions options;
  options.max_iter = 1;
  const collo::Solution s = collo::solve(problem, options);
  CHECK(s.status == collo::SolveStatus::iteration_limit);
  CHECK(s.solver_status == "Maximum_Iterations_Exceeded");
}

TEST_CASE("an unknown Ipopt option is reported, not ignored", "[solvers][ipopt][status]") {
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(5, 1.0));
  problem.add_cost(collo::ControlEffort(1.0));
  collo::IpoptOptions options;
  options.string_options["no_such_option"] = "yes";
  const collo::Solution s = collo::solve(problem, options);
  CHECK(s.status == collo::SolveStatus::invalid_problem);
  CHECK(s.solver_status == "Invalid_Option");
  CHECK_THAT(s.message, Catch::Contains("no_such_option"));
  CHECK_THAT(s.message, Catch::Contains("has no option 'no_such_option'"));  // why, in words
}

TEST_CASE("MUMPS's working space changes the cost of a factorisation, not the solve",
          "[solvers][ipopt]") {
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<3>{}, collo::Mesh::fixed(20, kT));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.bound_controls(Eigen::VectorXd::Constant(1, -2), Eigen::VectorXd::Constant(1, 2));
  problem.add_cost(collo::ControlEffort(1.0));
  // 1 % can leave MUMPS short of space (Ipopt then doubles it and
  // factorises again); 1000 % is Ipopt's own default; collo's default is between.
  collo::IpoptOptions scarce, ipopt_default;
  scarce.mumps_mem_percent = 1;
  ipopt_default.mumps_mem_percent = 1000;
  const collo::Solution a = collo::solve(problem, scarce);
  const collo::Solution b = collo::solve(problem, ipopt_default);
  const collo::Solution c = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(a.success());
  REQUIRE(b.success());
  REQUIRE(c.success());
  CHECK(a.iterations == b.iterations);
  CHECK(c.iterations == b.iterations);
  CHECK(a.objective == Approx(b.objective).epsilon(1e-12));
  CHECK(c.objective == Approx(b.objective).epsilon(1e-12));
}

TEST_CASE("MUMPS's scaling and ordering change the cost of a solve, not its optimum",
          "[solvers][ipopt]") {
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<5>{}, collo::Mesh::fixed(60, kT));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.bound_controls(Eigen::VectorXd::Constant(1, -2), Eigen::VectorXd::Constant(1, 2));
  problem.add_cost(collo::ControlEffort(1.0));
  // Ipopt's defaults (MUMPS chooses both) against collo's (scaling 8, AMF ordering), and an
  // integer option past Ipopt's range, which Ipopt refuses rather than ignores.
  collo::IpoptOptions mumps_chooses;
  mumps_chooses.mumps_scaling = 77;
  mumps_chooses.mumps_pivot_order = 7;
  const collo::Solution a = collo::solve(problem, mumps_chooses);
  const collo::Solution b = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(a.success());
  REQUIRE(b.success());
  CHECK(b.objective == Approx(a.objective).epsilon(1e-9));
  collo::IpoptOptions out_of_range;
  out_of_range.integer_options["mumps_scaling"] = 78;
  const collo::Solution c = collo::solve(problem, out_of_range);
  CHECK_FALSE(c.success());
  CHECK(c.solver_status == "Invalid_Option");
  CHECK_THAT(c.message, Catch::Contains("mumps_scaling is 78, out of Ipopt's range"));
}

TEST_CASE("warm start from a solution converges at once", "[solvers][ipopt][warmstart]") {
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<3>{}, collo::Mesh::fixed(10, kT));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  const collo::Solution cold = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(cold.success());
  problem.set_guess(cold);
  const collo::Solution warm = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(warm.success());
  CHECK(warm.iterations < cold.iterations);
  CHECK(warm.objective == Approx(cold.objective).epsilon(1e-8));

  // A different mesh takes the trajectory by interpolation.
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> finer(
      collo_test::DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(25, kT));
  finer.fix_initial_state(Eigen::Vector2d(0, 0));
  finer.fix_final_state(Eigen::Vector2d(1, 0));
  finer.add_cost(collo::ControlEffort(1.0));
  finer.set_guess(cold);
  const collo::Solution s = collo::solve(finer, collo::IpoptOptions{});
  REQUIRE(s.success());
  CHECK(s.objective == Approx(kOptimum).epsilon(1e-3));
}

TEST_CASE("rate limit: the time-optimal double integrator with a slew-rate limit",
          "[solvers][ipopt][rate_limit]") {
  // Rest to rest over a distance of 1 with |u| <= 1: bang-bang, T = 2. With |u'| <= R as well the
  // optimum is a trapezoid: u = 1 for a seconds, a ramp to -1 over 2/R, u = -1 for a seconds, so
  // T = 2a + 2/R with a^2 + 2a/R + 2/(3R^2) = 1 (the distance), a = -1/R + sqrt(1 + 1/(3R^2)).
  using Policy = collo_test::DoubleIntegrator;
  const int K = GENERATE(1, 2);
  CAPTURE(K);
  const double R = 2.0;
  const int N = 60;
  collo::OptimalControlProblem<Policy> problem(Policy{}, collo::radau_iia(K),
                                               collo::Mesh::free_final_time(N, 2.5, 1.0, 5.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.bound(collo::var::u(0), -1.0, 1.0);
  problem.add_cost(collo::FinalTime());
  const collo::Variable u = collo::var::u(0);
  collo::add_rate_limit(problem, u, R);
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(s.solver_status == "Solve_Succeeded");
  const double a = -1 / R + std::sqrt(1 + 1 / (3 * R * R));
  CHECK(s.final_time() == Approx(2 * a + 2 / R).epsilon(0.01));
  CHECK(s.final_time() > 2.05);  // slower than bang-bang
  double steepest = 0;
  for (int k = 2; k < s.t.size(); ++k) {
    const double slope = std::abs(s.u(k, 0) - s.u(k - 1, 0)) / (s.t[k] - s.t[k - 1]);
    CHECK(slope <= R * (1 + 1e-6) + 1e-6);
    steepest = std::max(steepest, slope);
  }
  CHECK(steepest == Approx(R).epsilon(1e-3));  // the limit binds on the ramp
  // On a fixed mesh, a limit above the min-effort optimum's slope (12/T^3 = 1.5 /s) changes
  // nothing.
  collo::OptimalControlProblem<Policy> effort(Policy{}, collo::radau_iia(K),
                                              collo::Mesh::fixed(20, kT));
  effort.fix_initial_state(Eigen::Vector2d(0, 0));
  effort.fix_final_state(Eigen::Vector2d(1, 0));
  effort.add_cost(collo::ControlEffort(1.0));
  collo::add_rate_limit(effort, u, 2.0);
  const collo::Solution e = collo::solve(effort, collo::IpoptOptions{});
  REQUIRE(e.solver_status == "Solve_Succeeded");
  const collo::Solution free =
      solve_double_integrator<Policy>(collo::radau_iia(K), 20, collo::Mesh::fixed(20, kT));
  CHECK(e.objective == Approx(free.objective).epsilon(1e-6));
  CHECK_THROWS_WITH(collo::add_rate_limit(effort, u, -1.0), Catch::Contains("rate limit is -1"));
  CHECK_THROWS_WITH(collo::add_rate_limit(effort, collo::var::u(99), 1.0),
                    Catch::Contains("u[99] is out of range"));
  CHECK_THROWS_WITH(collo::add_rate_limit(effort, collo::var::x(0), 1.0),
                    Catch::Contains("x[0] is a state"));
}

TEST_CASE("a warm start from a solution passes its multipliers and Ipopt needs fewer iterations",
          "[solvers][ipopt][warm_start]") {
  using Problem = collo::OptimalControlProblem<collo_test::DoubleIntegrator>;
  auto make = [](double max_force) {
    Problem p(collo_test::DoubleIntegrator{}, collo::RadauIIA<3>{}, collo::Mesh::fixed(20, kT));
    p.fix_initial_state(Eigen::Vector2d(0, 0));
    p.fix_final_state(Eigen::Vector2d(1, 0));
    p.bound(collo::var::u(0), -max_force, max_force);  // active near t = 0 and t = T
    p.add_cost(collo::ControlEffort(1.0));
    return p;
  };
  Problem first = make(1.2);
  const collo::Solution s = collo::solve(first, collo::IpoptOptions{});
  REQUIRE(s.success());
  REQUIRE(s.multipliers.fit(s.variables, s.constraints));
  // u <= 1.2 is active at the start (the unbounded optimum is 1.5 - 1.5 t there), so its
  // multiplier is positive at the first point and the lower bound's is not.
  const int u1 = first.variable(collo::var::u(0), 1);
  CHECK(s.multipliers.upper[u1] > 1e-3);
  CHECK(s.multipliers.lower[u1] < 1e-6);

  // The same problem with a slightly looser bound, from s: with the multipliers, and with the
  // primal point alone (a vector guess carries none).
  Problem with_duals = make(1.25), primal_only = make(1.25);
  with_duals.set_guess(s);
  primal_only.set_guess(s.primal);
  CHECK(collo::transcribe(with_duals).nlp().initial_duals().fit(s.variables, s.constraints));
  CHECK(collo::transcribe(primal_only).nlp().initial_duals().constraints.size() == 0);
  const collo::Solution warm = collo::solve(with_duals, collo::IpoptOptions{});
  const collo::Solution cold = collo::solve(primal_only, collo::IpoptOptions{});
  REQUIRE(warm.success());
  REQUIRE(cold.success());
  CHECK(warm.objective == Approx(cold.objective).epsilon(1e-7));
  CHECK(warm.iterations < cold.iterations);
  // Turned off, the same guess is a primal warm start again.
  collo::IpoptOptions off;
  off.warm_start_duals = false;
  CHECK(collo::solve(with_duals, off).iterations == cold.iterations);
}
