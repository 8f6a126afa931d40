// SPDX-License-Identifier: MIT
// Bad input gets a collo::Error that names what is wrong and what was expected.

#include <catch2/catch.hpp>
#include "../support/error_matchers.hpp"

// ForgetfulPolicy leaves an output unwritten on purpose; collo must report it, and g++ warns.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <collo/solvers/ipopt_options.hpp>
#include <collo/solvers/nlopt_options.hpp>

#include "../support/test_policies.hpp"

using Catch::Contains;
using collo_test::DoubleIntegrator;

namespace {
collo::OptimalControlProblem<DoubleIntegrator> make_problem(int N = 5) {
  return collo::OptimalControlProblem<DoubleIntegrator>(DoubleIntegrator{}, collo::RadauIIA<2>{},
                                                        collo::Mesh::fixed(N, 1.0));
}
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

struct ForgetfulPolicy {
  static constexpr int nx = 3, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, 3>& x, const collo::Vector<T, 1>& u,
                collo::Vector<T, 3>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];  // xdot[2] never written
  }
};

struct DoubleOnlyPolicy {  // not a template over the scalar
  static constexpr int nx = 1, nu = 1;
  void dynamics(const collo::Vector<double, 1>& x, const collo::Vector<double, 1>& u,
                collo::Vector<double, 1>& xdot) const {
    xdot = x + u;
  }
};
struct NoSizes {
  template <class T>
  void dynamics(const T&, const T&, T&) const {}
};
}  // namespace

TEST_CASE("a policy that is not a template over the scalar is rejected at compile time",
          "[transcription][policy]") {
  STATIC_REQUIRE(collo::DynamicsPolicy<DoubleIntegrator>);
  STATIC_REQUIRE(collo::DynamicsPolicy<collo_test::DoubleIntegrator2>);
  STATIC_REQUIRE(collo::FirstOrderPolicy<DoubleIntegrator>);
  STATIC_REQUIRE_FALSE(collo::SecondOrderPolicy<DoubleIntegrator>);
  STATIC_REQUIRE_FALSE(collo::DynamicsPolicy<DoubleOnlyPolicy>);
  STATIC_REQUIRE_FALSE(collo::DynamicsPolicy<NoSizes>);
  STATIC_REQUIRE_FALSE(collo::DynamicsPolicy<int>);
}

TEST_CASE("N < 1 and bad meshes are refused", "[transcription][mesh][errors]") {
  CHECK_THROWS_WITH(collo::Mesh::fixed(0, 1.0), Contains("0 intervals") && Contains("N >= 1"));
  CHECK_THROWS_WITH(collo::Mesh::fixed(-3, 1.0), Contains("-3 intervals"));
  CHECK_THROWS_WITH(collo::Mesh::fixed(5, -1.0), Contains("duration is -1"));
  CHECK_THROWS_WITH(collo::Mesh::fixed(5, kNaN), Contains("duration"));
  CHECK_THROWS_WITH(collo::Mesh::variable(5, 1.0, 1.2, 0.5),
                    Contains("step bounds are [1.2, 0.5]") && Contains("h_min <= h_max"));
  CHECK_THROWS_WITH(collo::Mesh::variable(5, 1.0, -0.1, 0.5), Contains("0 < h_min"));
  CHECK_THROWS_WITH(collo::Mesh::variable(5, 1.0, 0.5, 1.2, kNaN), Contains("step guess is nan"));
  CHECK(collo::Mesh::variable(5, 1.0, 0.5, 1.2, 0.7).time_guess() == 0.7);
  CHECK(collo::Mesh::variable(5, 1.0, 0.5, 1.2, 3.0).time_guess() == 1.2);  // clipped
  CHECK_THROWS_WITH(collo::Mesh::free_final_time(5, 1.0, 2.0, 1.0), Contains("final-time bounds"));
  CHECK_THROWS_WITH(collo::Mesh::free_final_time(5, 3.0, 0.5, 2.0), Contains("guess is 3"));
  CHECK_THROWS_WITH(collo::Mesh::fixed_steps({0.1, 0.0}), Contains("mesh step 1 is 0"));
}

TEST_CASE("inverted, NaN and unsatisfiable bounds are refused", "[transcription][errors]") {
  auto problem = make_problem();
  CHECK_THROWS_WITH(problem.bound_states(Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1)),
                    Contains("component 1 has lower bound 2 above upper bound 1"));
  CHECK_THROWS_WITH(
      problem.bound_controls(Eigen::VectorXd::Constant(1, kNaN), Eigen::VectorXd::Constant(1, 1)),
      Contains("control bounds") && Contains("NaN"));
  CHECK_THROWS_WITH(problem.bound_states(Eigen::Vector2d(kInf, 0), Eigen::Vector2d(kInf, 1)),
                    Contains("no finite value satisfies"));
  CHECK_THROWS_WITH(problem.fix_initial_state(Eigen::Vector2d(kNaN, 0)), Contains("NaN"));
  CHECK_THROWS_WITH(problem.fix_final(collo::var::x(5), 1.0), Contains("x[5] is out of range"));
  CHECK_THROWS_WITH(problem.fix_final(collo::var::x(0), kInf), Contains("expected finite"));
  CHECK_THROWS_WITH(problem.fix_final(collo::var::u(0), 1.0), Contains("u[0] is not a state"));
  CHECK_THROWS_WITH(problem.bound(collo::var::u(0), 2.0, 1.0), Contains("u[0] are [2, 1]"));
  CHECK_THROWS_WITH(problem.bound(collo::var::u(3), 0.0, 1.0), Contains("u[3] is out of range"));
}

template <class Problem, class V>
concept BoundsStates = requires(Problem& p, const V& v) {
  p.bound_states(v, v);
};

TEST_CASE("wrong vector sizes are refused with both sizes named", "[transcription][errors]") {
  auto problem = make_problem();
  // A size known at compile time is checked there: the call does not compile.
  STATIC_REQUIRE_FALSE(BoundsStates<decltype(problem), Eigen::Vector3d>);
  STATIC_REQUIRE(BoundsStates<decltype(problem), Eigen::Vector2d>);
  CHECK_THROWS_WITH(problem.bound_states(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)),
                    Contains("state bounds (lower) has size 3 (expected 2)"));
  CHECK_THROWS_WITH(problem.bound_controls(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(2)),
                    Contains("control bounds (upper) has size 2 (expected 1)"));
  CHECK_THROWS_WITH(problem.fix_initial_state(Eigen::VectorXd::Zero(4)),
                    Contains("has size 4 (expected 2)"));
  CHECK_THROWS_WITH(problem.set_guess(Eigen::VectorXd::Zero(3)),
                    Contains("initial guess has size 3 (expected"));
  CHECK_THROWS_WITH(problem.guess_linear(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(2)),
                    Contains("start state has size 1 (expected 2)"));
  CHECK_THROWS_WITH(problem.add_cost(collo::ControlEffort(Eigen::VectorXd::Ones(3))),
                    Contains("control effort weights has size 3 (expected 1)"));
}

TEST_CASE("NaN or Inf in the initial guess is refused", "[transcription][errors]") {
  auto problem = make_problem();
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(problem.grid().nlp_variables());
  guess[4] = kNaN;
  CHECK_THROWS_WITH(problem.set_guess(guess), Contains("entry 4 is nan"));
  guess[4] = kInf;
  CHECK_THROWS_WITH(problem.set_guess(guess), Contains("entry 4 is inf"));
  CHECK_THROWS_WITH(problem.guess_linear(Eigen::Vector2d(0, kInf), Eigen::Vector2d(1, 0)),
                    Contains("entry 1 is inf"));
}

TEST_CASE("an unwritten policy output is reported by name", "[transcription][errors]") {
  collo::OptimalControlProblem<ForgetfulPolicy> problem(ForgetfulPolicy{}, collo::RadauIIA<1>{},
                                                        collo::Mesh::fixed(3, 1.0));
  CHECK_THROWS_WITH(collo::transcribe_nlp(problem),
                    Contains("dynamics xdot[2]") && Contains("unwritten"));
}

TEST_CASE("bad integrator names and stage counts are refused", "[integrators][errors]") {
  CHECK_THROWS_WITH(collo::integrator_from_name("rk4"), Contains("'rk4'") && Contains("bwe"));
  CHECK_THROWS_WITH(collo::radau_iia(0), Contains("K = 0"));
}

TEST_CASE("an empty node range is refused", "[transcription][errors]") {
  auto problem = make_problem(5);
  CHECK_THROWS_WITH(problem.bound_controls(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1),
                                           collo::NodeRange{4, 2}),
                    Contains("node range [4, 2]"));
}

TEST_CASE("CSV output is atomic and its failure is an error", "[solution][errors]") {
  collo::Solution s;
  CHECK_THROWS_WITH(s.write_csv("/nonexistent-dir/x.csv"), Contains("cannot open"));
}

TEST_CASE("solver options outside their ranges are refused by name", "[solvers][errors]") {
  const auto ipopt = [](auto change) {
    collo::IpoptOptions o;
    change(o);
    return o;
  };
  CHECK_NOTHROW(collo::IpoptOptions{}.check());
  CHECK_THROWS_MATCHES(
      ipopt([](auto& o) { o.tol = 0; }).check(), collo::Error,
      collo_test::MessageContains("IpoptOptions::tol is 0 (expected finite and > 0)"));
  CHECK_THROWS_MATCHES(ipopt([](auto& o) { o.tol = kNaN; }).check(), collo::Error,
                       collo_test::MessageContains("IpoptOptions::tol is nan"));
  CHECK_THROWS_MATCHES(ipopt([](auto& o) { o.max_iter = -1; }).check(), collo::Error,
                       collo_test::MessageContains("IpoptOptions::max_iter is -1 (expected >= 0)"));
  CHECK_THROWS_MATCHES(ipopt([](auto& o) { o.max_cpu_time = 0; }).check(), collo::Error,
                       collo_test::MessageContains("IpoptOptions::max_cpu_time is 0 s"));
  CHECK_THROWS_MATCHES(
      ipopt([](auto& o) { o.print_level = 13; }).check(), collo::Error,
      collo_test::MessageContains("IpoptOptions::print_level is 13 (expected 0 .. 12)"));
  CHECK_THROWS_MATCHES(
      ipopt([](auto& o) { o.mumps_mem_percent = -1; }).check(), collo::Error,
      collo_test::MessageContains("IpoptOptions::mumps_mem_percent is -1 (expected >= 0)"));
  CHECK_THROWS_MATCHES(ipopt([](auto& o) { o.mumps_scaling = 9; }).check(), collo::Error,
                       collo_test::MessageContains("IpoptOptions::mumps_scaling is 9 (expected -2 "
                                                   ".. 8, or 77 for MUMPS's choice)"));
  CHECK_NOTHROW(ipopt([](auto& o) { o.mumps_scaling = 77; }).check());
  CHECK_THROWS_MATCHES(
      ipopt([](auto& o) { o.mumps_pivot_order = 8; }).check(), collo::Error,
      collo_test::MessageContains("IpoptOptions::mumps_pivot_order is 8 (expected 0 .. 7)"));
  CHECK_THROWS_MATCHES(ipopt([](auto& o) { o.linear_solver.clear(); }).check(), collo::Error,
                       collo_test::MessageContains("IpoptOptions::linear_solver is empty"));

  const auto nlopt = [](auto change) {
    collo::NloptOptions o;
    change(o);
    return o;
  };
  CHECK_NOTHROW(collo::NloptOptions{}.check());
  CHECK_THROWS_MATCHES(nlopt([](auto& o) { o.constraint_tolerance = -1e-8; }).check(), collo::Error,
                       collo_test::MessageContains("NloptOptions::constraint_tolerance is -1e-08"));
  CHECK_THROWS_MATCHES(nlopt([](auto& o) { o.xtol_rel = kInf; }).check(), collo::Error,
                       collo_test::MessageContains("xtol_rel inf (expected finite and >= 0)"));
  CHECK_THROWS_MATCHES(
      nlopt([](auto& o) { o.max_evaluations = 0; }).check(), collo::Error,
      collo_test::MessageContains("NloptOptions::max_evaluations is 0 (expected >= 1)"));
  CHECK_THROWS_MATCHES(nlopt([](auto& o) { o.max_seconds = -1; }).check(), collo::Error,
                       collo_test::MessageContains("NloptOptions::max_seconds is -1"));
}

TEST_CASE("final-time bounds that no horizon meets are refused", "[transcription][errors]") {
  collo::OptimalControlProblem<DoubleIntegrator> problem(DoubleIntegrator{}, collo::RadauIIA<2>{},
                                                         collo::Mesh::variable(5, 1.0, 0.5, 1.5));
  CHECK_THROWS_MATCHES(problem.bound_final_time(kInf, kInf), collo::Error,
                       collo_test::MessageContains("no finite horizon t_N > 0 satisfies"));
  CHECK_THROWS_MATCHES(problem.bound_final_time(-2.0, -1.0), collo::Error,
                       collo_test::MessageContains("final-time bounds are [-2, -1]"));
  CHECK_THROWS_MATCHES(problem.bound_final_time(2.0, 1.0), collo::Error,
                       collo_test::MessageContains("expected lower <= upper"));
  CHECK_NOTHROW(problem.bound_final_time(0.5, 2.0));
}

TEST_CASE("a link, an average rate and a node range outside the mesh are refused",
          "[transcription][errors]") {
  auto problem = make_problem(5);
  CHECK_THROWS_MATCHES(collo::link(problem, collo::var::u(0), 0, collo::var::u(0), 3), collo::Error,
                       collo_test::MessageContains("link: node 0 is out of range (expected 1..5)"));
  CHECK_THROWS_MATCHES(collo::link(problem, collo::var::u(0), 2, collo::var::u(0), 6), collo::Error,
                       collo_test::MessageContains("link: node 6 is out of range"));
  CHECK_THROWS_MATCHES(collo::add_average_rate(problem, collo::var::x(0), kNaN), collo::Error,
                       collo_test::MessageContains("average rate is nan (expected finite)"));
  CHECK_THROWS_MATCHES(problem.bound(collo::var::x(0), 0.0, 1.0, collo::NodeRange::only(9)),
                       collo::Error, collo_test::MessageContains("node range [9, 9]"));
  CHECK_THROWS_MATCHES(problem.bound(collo::var::x(0), 0.0, 1.0, collo::NodeRange{-1, 2}),
                       collo::Error, collo_test::MessageContains("node range [-1, 2]"));
}
