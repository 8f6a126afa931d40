// SPDX-License-Identifier: MIT
// Numerical faults end with a status and a message, never a crash or a hang: a model that gives
// NaN or Inf where the solver steps (it backs off, or stops saying where), NaN at the initial
// guess (refused before solving), a singular mass matrix, boundary conditions the bounds make
// unreachable, and bounds with lower > upper (refused).

#include <catch2/catch.hpp>
#include <cmath>
#include <collo/mechanics/lagrangian_system.hpp>
#include <collo/solvers/ipopt.hpp>
#include <collo/solvers/isolated.hpp>
#include <limits>

#include "../support/test_policies.hpp"

using Catch::Matchers::Contains;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// x'' = u, but the acceleration is `bad` wherever `trap(position, velocity, u)` holds.
template <class Trap>
struct Trapped {
  static constexpr int nx = 2, nu = 1;
  Trap trap;
  double bad = kNaN;
  template <class T>
  void dynamics(const collo::Vector<T, 2>& x, const collo::Vector<T, 1>& u,
                collo::Vector<T, 2>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = trap(collo::value(x[0]), collo::value(x[1]), collo::value(u[0])) ? T(bad) : u[0];
  }
};

template <class Policy>
collo::OptimalControlProblem<Policy> rest_to_rest(
    Policy policy, double distance = 1.0,
    collo::Formulation formulation = collo::default_formulation<Policy>) {
  collo::OptimalControlProblem problem(std::move(policy), collo::radau_iia(3),
                                       collo::Mesh::fixed(10, 2.0), formulation);
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(distance, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  return problem;
}

collo::IpoptOptions iterations(int max_iter) {
  collo::IpoptOptions o;
  o.max_iter = max_iter;
  return o;
}

// Rest to rest over 1 in 2 s averages 0.5: every path is faster somewhere (the linear guess,
// at rest throughout, is not).
const auto fast = [](double, double v, double) { return v > 0.55; };
// The optimum's control is 1.5 at most (u = 1.5 - 1.5 t); the first steps go far past it.
const auto large_control = [](double, double, double u) { return std::abs(u) > 2.5; };

}  // namespace

TEST_CASE("NaN where every path must go: a failed status naming the rows", "[solvers][faults]") {
  for (const double bad : {kNaN, kInf}) {
    CAPTURE(bad);
    // The lifted form evaluates the model in its dynamics rows, xdot - f(x, u).
    const auto lifted =
        rest_to_rest(Trapped<decltype(fast)>{fast, bad}, 1.0, collo::Formulation::lifted);
    const collo::Solution s = collo::solve(lifted, iterations(200));
    CHECK_FALSE(s.success());
    CHECK(s.solver_status != "Solve_Succeeded");
    CHECK_THAT(s.message, Contains("not finite") && Contains("dynamics"));
    CHECK_THAT(s.message, Contains(bad != bad ? "nan" : "inf"));
    // The differential form evaluates it in the defects, x_p - x_0 - h sum_j A_pj f_j, where an
    // Inf of f can meet one of the other sign (A has entries of both), so the row may be nan.
    const auto differential =
        rest_to_rest(Trapped<decltype(fast)>{fast, bad}, 1.0, collo::Formulation::differential);
    const collo::Solution d = collo::solve(differential, iterations(200));
    CHECK_FALSE(d.success());
    CHECK(d.solver_status != "Solve_Succeeded");
    CHECK_THAT(d.message, Contains("not finite") && Contains("collocation defects"));
  }
}

TEST_CASE("NaN or Inf in a region the optimum avoids: the solver backs off and converges",
          "[solvers][faults]") {
  const collo::Solution clean =
      collo::solve(rest_to_rest(collo_test::DoubleIntegrator{}), collo::IpoptOptions{});
  REQUIRE(clean.success());
  for (const double bad : {kNaN, kInf}) {
    CAPTURE(bad);
    const auto problem = rest_to_rest(Trapped<decltype(large_control)>{large_control, bad});
    const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
    CHECK(s.success());
    CHECK(s.objective == Approx(clean.objective).epsilon(1e-6));
  }
}

TEST_CASE("NaN at the initial guess is refused before solving", "[solvers][faults]") {
  const auto at_start = [](double x, double, double) { return x < 0.5; };
  const auto problem = rest_to_rest(Trapped<decltype(at_start)>{at_start, kNaN});
  CHECK_THROWS_AS(collo::solve(problem, collo::IpoptOptions{}), collo::Error);
  CHECK_THROWS_WITH(collo::solve(problem, collo::IpoptOptions{}),
                    Contains("is nan at the initial guess"));
  // The same from an isolated solve: the transcription is made, and refused, in this process.
  CHECK_THROWS_WITH(collo::solve_isolated(problem, collo::IpoptOptions{}),
                    Contains("is nan at the initial guess"));
}

namespace {

// A pendulum with a second, massless link: nothing resists q1's acceleration, so M(q) is
// singular (its second row and column are zero). With `stiffness` > 0 a spring holds q1 at 0
// (the residual's second row is stiffness q1 = 0).
struct MasslessLink {
  static constexpr int nq = 2, nu = 1, nf = 0;
  double stiffness = 0;
  auto terms() const {
    using namespace collo::mechanics;
    using std::cos;
    using std::sin;
    return std::tuple{
        body<0>(1.0, 0.01,
                [](const auto& c, auto& pose) {
                  pose.position << sin(c[0]), -cos(c[0]);
                  pose.angle = c[0];
                }),
        body<0, 1>(0.0, 0.0,
                   [](const auto& c, auto& pose) {
                     pose.position << sin(c[0]) + 0.5 * sin(c[1]), -cos(c[0]) - 0.5 * cos(c[1]);
                     pose.angle = c[1];
                   }),
        potential<1>([k = stiffness](const auto& c) { return 0.5 * k * c[0] * c[0]; }),
        actuation<0, 0>({1.0})};
  }
};

collo::Solution swing(double stiffness) {
  collo::OptimalControlProblem problem(
      collo::mechanics::LagrangianSystem<MasslessLink>{MasslessLink{stiffness}},
      collo::radau_iia(2), collo::Mesh::fixed(10, 2.0));
  problem.fix_initial_state(Eigen::Vector4d(0, 0, 0, 0));
  problem.fix_final_state(Eigen::Vector4d(0.5, 0.3, 0, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  return collo::solve(problem, iterations(300));
}

}  // namespace

TEST_CASE("a singular mass matrix ends with a status, not a crash", "[solvers][faults]") {
  SECTION("degenerate: q1 is driven by nothing, so any path the defects allow will do") {
    // The collocation residual is implicit (M qdd + ... = Q), so a singular M is no division by
    // zero: the solver settles on one of the paths. A success must be a real one.
    const collo::Solution s = swing(0.0);
    INFO(s.solver_status << ": " << s.message);
    CHECK(s.success());
    CHECK(s.constraint_violation < 1e-6);
    CHECK(s.x(s.x.rows() - 1, 0) == Approx(0.5).margin(1e-6));
    CHECK(s.x(s.x.rows() - 1, 1) == Approx(0.3).margin(1e-6));
  }
  SECTION("inconsistent: the spring holds q1 at 0, the final state asks for 0.3") {
    const collo::Solution s = swing(5.0);
    INFO(s.solver_status << ": " << s.message);
    CHECK_FALSE(s.success());
    CHECK(s.status == collo::SolveStatus::infeasible);
    CHECK_THAT(s.message, Contains("local infeasibility") && Contains("largest violation"));
  }
}

TEST_CASE("a final state that the bounds make unreachable is reported infeasible",
          "[solvers][faults]") {
  // From rest to x = 2 in 2 s with |velocity| <= 0.5: at most 1 m is reachable.
  auto problem = rest_to_rest(collo_test::DoubleIntegrator{}, 2.0);
  problem.bound(collo::var::x(1), -0.5, 0.5, collo::NodeRange::from(1));
  problem.fix_final_state(Eigen::Vector2d(2, 0));
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  CHECK_FALSE(s.success());
  CHECK(s.status == collo::SolveStatus::infeasible);
  CHECK(s.solver_status == "Infeasible_Problem_Detected");
  CHECK_THAT(s.message, Contains("local infeasibility") && Contains("largest violation"));
  CHECK(s.constraint_violation > 0.1);
}

TEST_CASE("bounds with lower > upper are refused before solving", "[solvers][faults]") {
  auto problem = rest_to_rest(collo_test::DoubleIntegrator{});
  CHECK_THROWS_WITH(problem.bound(collo::var::u(0), 1.0, -1.0),
                    Contains("bounds of") && Contains("are [1, -1] (expected lower <= upper)") &&
                        Contains("numerical_faults.test.cpp"));
  CHECK_THROWS_WITH(problem.bound(collo::var::u(0), kNaN, 1.0),
                    Contains("expected lower <= upper"));
  CHECK_THROWS_WITH(problem.bound_states(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0)),
                    Contains("state bounds") && Contains("lower bound 1 above upper bound 0"));
  // Nothing was changed by the refused calls: the problem still solves.
  CHECK(collo::solve(problem, collo::IpoptOptions{}).success());
}
