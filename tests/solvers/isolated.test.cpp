// SPDX-License-Identifier: MIT
// A solve in a child process: the same answer as in this process, a crash or a hang reported,
// not inherited. (Several at once: process_pool.test.cpp.)

#include <catch2/catch.hpp>
#include <chrono>
#include <collo/solvers/ipopt.hpp>
#include <collo/solvers/isolated.hpp>
#include <cstdlib>
#include <thread>

#include <sys/wait.h>

#include "../support/rest_to_rest.hpp"
#include "../support/test_policies.hpp"

namespace {

using collo_test::rest_to_rest;

/// x'' = u, but the process aborts as soon as the solver tries a control above 0.1.
struct AbortingIntegrator {
  static constexpr int nx = 2, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, 2>& x, const collo::Vector<T, 1>& u,
                collo::Vector<T, 2>& xdot) const {
    if (collo::value(u[0]) > 0.1) std::abort();
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

/// x'' = u, but the solve hangs as soon as the solver tries a control above 0.1.
struct HangingIntegrator {
  static constexpr int nx = 2, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, 2>& x, const collo::Vector<T, 1>& u,
                collo::Vector<T, 2>& xdot) const {
    if (collo::value(u[0]) > 0.1) std::this_thread::sleep_for(std::chrono::hours(1));
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

template <class Policy>
collo::OptimalControlProblem<Policy> trap() {
  collo::OptimalControlProblem problem(Policy{}, collo::radau_iia(2), collo::Mesh::fixed(5, 2.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  return problem;
}

}  // namespace

TEST_CASE("an isolated solve returns what an ordinary solve returns", "[solvers][isolated]") {
  const auto problem = rest_to_rest(1.0);
  const collo::Solution here = collo::solve(problem, collo::IpoptOptions{});
  const collo::Solution there = collo::solve_isolated(problem, collo::IpoptOptions{});
  REQUIRE(here.success());
  REQUIRE(there.success());
  CHECK(there.solver_status == "Solve_Succeeded");
  CHECK(there.iterations == here.iterations);
  CHECK(there.objective == Approx(12.0 / 8.0).epsilon(1e-8));
  CHECK((there.primal - here.primal).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(there.evaluations.hessian_calls > 0);  // the child's counts, carried back
  CHECK(there.x.rows() == here.x.rows());
}

TEST_CASE("a solve that crashes is reported with its signal", "[solvers][isolated]") {
  const collo::Solution s =
      collo::solve_isolated(trap<AbortingIntegrator>(), collo::IpoptOptions{});
  CHECK_FALSE(s.success());
  CHECK(s.status == collo::SolveStatus::error);
  CHECK(s.solver_status == "Solver_Process_Died");
  CHECK_THAT(s.message, Catch::Contains("signal 6 (SIGABRT)"));
}

TEST_CASE("a solve that hangs is killed at its wall-clock limit", "[solvers][isolated]") {
  const collo::Solution s = collo::solve_isolated(trap<HangingIntegrator>(), collo::IpoptOptions{},
                                                  {.wall_seconds = 1.0});
  CHECK_FALSE(s.success());
  CHECK(s.status == collo::SolveStatus::time_limit);
  CHECK(s.solver_status == "Wall_Clock_Limit_Exceeded");
  CHECK_THAT(s.message,
             Catch::Contains("wall-clock limit of 1 s") && Catch::Contains("killed (SIGKILL)"));
  int status = 0;
  CHECK((::waitpid(-1, &status, WNOHANG) == -1 && errno == ECHILD));  // reaped
}
