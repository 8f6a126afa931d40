// SPDX-License-Identifier: MIT
// Constraints that couple points of a trajectory: periodicity with a coordinate map, the
// average rate of a state over a free horizon, and links between stage variables of two nodes.
// Each is checked against a problem whose optimum is known in closed form.

#include <catch2/catch.hpp>
#include <collo/solvers/ipopt.hpp>

#include "../support/test_policies.hpp"

namespace {

/// Two independent integrators x' = u.
struct TwoIntegrators {
  static constexpr int nx = 2, nu = 2;
  template <class T>
  void dynamics(const collo::Vector<T, 2>& x, const collo::Vector<T, 2>& u,
                collo::Vector<T, 2>& xdot) const {
    (void)x;
    xdot = u;
  }
};

struct OneIntegrator {
  static constexpr int nx = 1, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, 1>&, const collo::Vector<T, 1>& u,
                collo::Vector<T, 1>& xdot) const {
    xdot = u;
  }
};

collo::IpoptOptions tight() {  // a tighter tolerance than Ipopt's 1e-8
  collo::IpoptOptions o;
  o.tol = 1e-10;
  return o;
}

}  // namespace

TEST_CASE("periodicity with a swap exchanges the two states", "[solvers][coupling][analytic]") {
  // x_0 = (0, 1) fixed and x_0[0] = x_N[1], x_0[1] = x_N[0] force x_N = (1, 0); the cheapest
  // way there is u = (1/T, -1/T), costing int |u|^2 = 2/T.
  const double T = 2.0;
  collo::OptimalControlProblem problem(TwoIntegrators{}, collo::radau_iia(2),
                                       collo::Mesh::fixed(10, T));
  problem.fix_initial_state(Eigen::Vector2d(0, 1));
  collo::add_periodicity(
      problem, {{collo::var::x(0), collo::var::x(1)}, {collo::var::x(1), collo::var::x(0)}});
  problem.add_cost(collo::ControlEffort(1.0));
  const collo::Solution s = collo::solve(problem, tight());
  REQUIRE(s.success());
  const int last = static_cast<int>(s.t.size()) - 1;
  CHECK(s.x(last, 0) == Approx(1.0).margin(1e-8));
  CHECK(s.x(last, 1) == Approx(0.0).margin(1e-8));
  CHECK(s.objective == Approx(2.0 / T).epsilon(1e-8));
  for (int k = 1; k <= last; ++k) {
    CHECK(s.u(k, 0) == Approx(1.0 / T).margin(1e-7));
    CHECK(s.u(k, 1) == Approx(-1.0 / T).margin(1e-7));
  }
}

TEST_CASE("average rate holds over a free horizon", "[solvers][coupling][analytic]") {
  // x' = u from x_0 = 0 with (x_N - x_0) / t_N = v: the cost int u^2 = v^2 t_N at u = v is
  // smallest at the shortest horizon, every step at its lower bound: t_N = 0.5 T.
  const double T = 2.0, v = 0.5;
  collo::OptimalControlProblem problem(OneIntegrator{}, collo::radau_iia(2),
                                       collo::Mesh::variable(8, T, 0.5, 1.2));
  problem.fix_initial_state(Eigen::VectorXd::Zero(1));
  collo::add_average_rate(problem, collo::var::x(0), v);
  problem.add_cost(collo::ControlEffort(1.0));
  const collo::Solution s = collo::solve(problem, tight());
  REQUIRE(s.success());
  const int last = static_cast<int>(s.t.size()) - 1;
  CHECK(s.final_time() == Approx(0.5 * T).epsilon(1e-7));
  CHECK((s.x(last, 0) - s.x(0, 0)) / s.final_time() == Approx(v).epsilon(1e-7));
  CHECK(s.objective == Approx(v * v * 0.5 * T).epsilon(1e-7));
}

TEST_CASE("a stage link equates a control at two nodes", "[solvers][coupling]") {
  // Rest to rest in T: unlinked, u = 6/T^2 - 12 t/T^3 runs from +6/T^2 to -6/T^2. Linking the
  // first node's control to the last node's forces them equal, at a higher cost.
  const double T = 2.0;
  const int N = 10;
  using Policy = collo_test::DoubleIntegrator;
  const auto make = [&] {
    collo::OptimalControlProblem problem(Policy{}, collo::radau_iia(2), collo::Mesh::fixed(N, T));
    problem.fix_initial_state(Eigen::Vector2d(0, 0));
    problem.fix_final_state(Eigen::Vector2d(1, 0));
    problem.add_cost(collo::ControlEffort(1.0));
    return problem;
  };
  auto free_problem = make();
  const collo::Solution unlinked = collo::solve(free_problem, tight());
  REQUIRE(unlinked.success());
  auto linked_problem = make();
  collo::link(linked_problem, collo::var::u(0), 1, collo::var::u(0), N);
  const collo::Solution linked = collo::solve(linked_problem, tight());
  REQUIRE(linked.success());
  const int K = 2;
  for (int p = 1; p <= K; ++p) {
    const int first = p, last = (N - 1) * K + p;
    CHECK(unlinked.u(first, 0) - unlinked.u(last, 0) > 1.0);
    CHECK(linked.u(first, 0) == Approx(linked.u(last, 0)).margin(1e-8));
  }
  CHECK(linked.objective > unlinked.objective + 1e-3);
}

TEST_CASE("piecewise-constant controls: one value per interval", "[solvers][coupling][analytic]") {
  // Rest to rest with a control held over each of N intervals: every collocation point of an
  // interval carries the same u, and the optimum is the projection of the linear optimal control
  // onto piecewise constants: for N = 2 the bang-bang u = +-4/T^2 with cost 16/T^3 (reach x = 1
  // with zero final speed: a = 4/T^2 for T/2, then -a).
  const double T = 2.0;
  collo::OptimalControlProblem problem(collo_test::DoubleIntegrator{}, collo::radau_iia(3),
                                       collo::Mesh::fixed(2, T));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  collo::piecewise_constant_controls(problem);
  problem.add_cost(collo::ControlEffort(1.0));
  const collo::Solution s = collo::solve(problem, tight());
  REQUIRE(s.success());
  for (int k = 1; k <= 3; ++k) CHECK(s.u(k, 0) == Approx(4 / (T * T)).epsilon(1e-8));
  for (int k = 4; k <= 6; ++k) CHECK(s.u(k, 0) == Approx(-4 / (T * T)).epsilon(1e-8));
  CHECK(s.objective == Approx(16 / (T * T * T)).epsilon(1e-8));
}

TEST_CASE("coupling constraints refuse bad input by name", "[solvers][coupling][errors]") {
  using namespace collo::var;
  collo::OptimalControlProblem problem(TwoIntegrators{}, collo::radau_iia(2),
                                       collo::Mesh::fixed(4, 1.0));
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const collo::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message([&] {
               collo::add_periodicity(problem, {{x(0), x(2)}});
             }),
             Catch::Contains("x[2] is out of range"));
  CHECK_THAT(message([&] { collo::add_average_rate(problem, x(-1), 1.0); }),
             Catch::Contains("x[-1] is out of range"));
  CHECK_THAT(message([&] { collo::add_average_rate(problem, u(0), 1.0); }),
             Catch::Contains("average rate: u[0] is not a state"));
  CHECK_THAT(message([&] { collo::link(problem, u(0), 0, u(0), 1); }),
             Catch::Contains("node 0 is out of range"));
  CHECK_THAT(message([&] { collo::link(problem, u(9), 1, u(0), 2); }),
             Catch::Contains("u[9] is out of range"));
  CHECK_THAT(message([&] { collo::link(problem, x(0), 1, u(0), 2); }),
             Catch::Contains("link: x[0] is a state"));
  // A variable named twice is named by handle and place, not by its NLP index alone.
  CHECK_THAT(message([&] {
               collo::add_linear_constraint(problem, {0, 0}, {1.0, 1.0}, 0, 0);
             }),
             Catch::Contains("linear constraint names x[0] at node 0 twice"));
  const int u_at_point_3 = problem.variable(u(0), 3);
  CHECK_THAT(
      message([&] {
        collo::add_linear_constraint(problem, {u_at_point_3, u_at_point_3}, {1.0, 1.0}, 0, 0);
      }),
      Catch::Contains("linear constraint names u[0] at node 2, point 1 twice"));
  CHECK(collo::describe_variable(problem, problem.variable(x(1), 8)) == "x[1] at node 4, point 2");
  CHECK(collo::describe_variable(problem, -1) == "variable -1");
  CHECK_THAT(message([&] {
               collo::add_linear_constraint(problem, {0}, {1.0, 1.0}, 0, 0);
             }),
             Catch::Contains("1 variables and 2 coefficients"));
  CHECK_THAT(message([&] { collo::add_linear_constraint(problem, {0}, {1.0}, 1, 0); }),
             Catch::Contains("expected lower <= upper"));
  CHECK_THAT(message([&] { (void)problem.variable(u(0), 0); }),
             Catch::Contains("point 0 has no stage variables"));
  CHECK_THAT(message([&] { (void)problem.variable(q(0), 1); }),
             Catch::Contains("names a part a first-order policy does not have"));
}
