// SPDX-License-Identifier: MIT
// Variable handles: their positions against the layout worked by hand, blocks owned by a
// component, reads whose values are the function's arguments (an undeclared read does not
// compile), and a solution read back by handle.

#include <catch2/catch.hpp>
#include <collo/collo.hpp>
#include <collo/solvers/ipopt.hpp>

#include "../support/test_policies.hpp"

namespace {

using namespace collo::var;

struct Excess {
  static constexpr int width = 2;
  static constexpr const char* name = "excess";
};
struct Unused {
  static constexpr int width = 1;
  static constexpr const char* name = "unused";
};

template <class Problem, class R, class G>
concept AddsPathConstraint = requires(Problem& p, const R& r, const G& g) {
  p.add_path_constraint(r, g, 0.0, 1.0);
};

}  // namespace

TEST_CASE("handles name the positions of a point's variables", "[transcription][variables]") {
  // First order, x = [p, v], w = [xdot (2), u (1), excess (2)].
  using First = collo::OptimalControlProblem<collo_test::DoubleIntegrator, Excess>;
  CHECK(First::nw == 5);
  CHECK(First::position(x(1)) == 1);
  CHECK(First::position(rate(1)) == 3);
  CHECK(First::position(u(0)) == 4);
  CHECK(First::position(in<Excess>(0)) == 5);
  CHECK(First::position(in<Excess>(1)) == 6);
  // Second order, x = [q (2), qd (2)], w = [qdd (2), u (1), f (1)].
  using Second = collo::OptimalControlProblem<collo_test::ForcedArm>;
  CHECK(Second::position(q(1)) == 1);
  CHECK(Second::position(qd(0)) == 2);
  CHECK(Second::position(rate(0)) == 2);  // the rate of q_0 is qd_0
  CHECK(Second::position(rate(2)) == 4);  // the rate of qd_0 is qdd_0
  CHECK(Second::position(qdd(1)) == 5);
  CHECK(Second::position(u(0)) == 6);
  CHECK(Second::position(f(0)) == 7);
  CHECK(in<Excess>(1).describe() == "excess[1]");
  CHECK(qd(3).describe() == "qd[3]");
}

TEST_CASE("a handle the problem cannot place is refused by name", "[transcription][variables]") {
  using First = collo::OptimalControlProblem<collo_test::DoubleIntegrator, Excess>;
  CHECK_THROWS_WITH(First::position(q(0)),
                    Catch::Contains("q[0] names a part a first-order policy does not have"));
  CHECK_THROWS_WITH(First::position(u(1)), Catch::Contains("u[1] is out of range"));
  CHECK_THROWS_WITH(First::position(in<Excess>(2)), Catch::Contains("excess[2] is out of range"));
  CHECK_THROWS_WITH(First::position(in<Unused>(0)),
                    Catch::Contains("unused[0] names a block this problem does not declare"));
  using Second = collo::OptimalControlProblem<collo_test::ForcedArm>;
  CHECK_THROWS_WITH(Second::position(a(0)), Catch::Contains("but the policy has none"));
}

TEST_CASE("a function takes exactly the reads it declares", "[transcription][variables]") {
  using Problem = collo::OptimalControlProblem<collo_test::DoubleIntegrator>;
  const auto one = collo::reads(x(0));
  const auto two = collo::reads(x(0), u(0));
  const auto of_two = [](const auto& p, const auto& force) { return p * force; };
  STATIC_REQUIRE(AddsPathConstraint<Problem, decltype(two), decltype(of_two)>);
  // g reads a second variable that `one` does not declare: the call does not compile.
  STATIC_REQUIRE_FALSE(AddsPathConstraint<Problem, decltype(one), decltype(of_two)>);
}

TEST_CASE("a block's variables are laid out, constrained and read back by handle",
          "[transcription][variables][solvers]") {
  // Rest to rest over a unit distance at least effort: p(t) = 3t^2 - 2t^3 on T = 1. The block's
  // two entries are tied to the position and the force by path constraints, so reading them
  // back by handle must give those trajectories at every collocation point.
  collo::OptimalControlProblem<collo_test::DoubleIntegrator, Excess> problem(
      collo_test::DoubleIntegrator{}, collo::radau_iia(2), collo::Mesh::fixed(10, 1.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  problem.add_path_constraint(
      collo::reads(x(0), in<Excess>(0)), [](const auto& p, const auto& e) { return e - p; }, 0.0,
      0.0);
  problem.add_path_constraint(
      collo::reads(u(0), in<Excess>(1)),
      [](const auto& force, const auto& e) { return e - 2.0 * force; }, 0.0, 0.0);
  problem.bound(in<Excess>(0), -1.0, 2.0);
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(s.success());
  const Eigen::VectorXd e0 = s.values(in<Excess>(0)), e1 = s.values(in<Excess>(1));
  const Eigen::VectorXd p = s.values(x(0)), force = s.values(u(0));
  for (int k = 1; k < s.t.size(); ++k) {
    const double t = s.t[k];
    CHECK(p[k] == Approx(3 * t * t - 2 * t * t * t).margin(1e-3));  // N = 10: within 4e-4
    CHECK(e0[k] == Approx(p[k]).margin(1e-8));
    CHECK(e1[k] == Approx(2 * force[k]).margin(1e-8));
    CHECK(force[k] == Approx(6 - 12 * t).margin(1e-5));
  }
}

TEST_CASE("links and fixes by handle", "[transcription][variables][solvers]") {
  // Fixing the force at the first node's points and linking the last node's force to the first
  // node's: the last node must carry the same value.
  collo::OptimalControlProblem<collo_test::DoubleIntegrator> problem(
      collo_test::DoubleIntegrator{}, collo::radau_iia(1), collo::Mesh::fixed(6, 1.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final(x(0), 1.0);
  problem.add_cost(collo::ControlEffort(1.0));
  problem.fix(u(0), 3.0, collo::NodeRange::only(1));
  collo::link(problem, u(0), 6, u(0), 1);
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  REQUIRE(s.success());
  CHECK(s.values(u(0))[1] == Approx(3.0).margin(1e-9));
  CHECK(s.values(u(0))[6] == Approx(3.0).margin(1e-8));
}
