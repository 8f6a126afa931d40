// SPDX-License-Identifier: MIT
// Every error is a collo::Error. One raised by a public function names the caller's file (its
// base name) and line, the line of the call in this file; no message names a directory of the
// machine that built it.

#include <catch2/catch.hpp>
#include <collo/collo.hpp>

#include <source_location>
#include <string>

#include "support/test_policies.hpp"

using Catch::Contains;
using Catch::EndsWith;
using collo_test::DoubleIntegrator;

namespace {

/// The directory of this file as the compiler names it (an absolute path in a CMake build).
std::string build_machine_directory() {
  const std::string file = std::source_location::current().file_name();
  return file.substr(0, file.find_last_of('/') + 1);
}

/// The message of the collo::Error that `f` throws; fails the test if it throws none.
template <class F>
collo::Error error_of(F&& f) {
  try {
    f();
  } catch (const collo::Error& e) {
    return e;
  }
  FAIL("expected a collo::Error");
  throw;  // not reached
}

/// `e` names this file and `line`, and no directory.
void check_reported_at(const collo::Error& e, std::uint_least32_t line) {
  const std::string what = e.what();
  INFO(what);
  CHECK(e.file() == "error.test.cpp");
  CHECK(e.line() == line);
  CHECK_THAT(what, EndsWith(" [error.test.cpp:" + std::to_string(line) + "]"));
  CHECK(what == e.reason() + " [error.test.cpp:" + std::to_string(line) + "]");
  CHECK(what.find('/') == std::string::npos);
}

// Runs the statements and checks that they throw a collo::Error reported at this line. (In a
// macro, __LINE__ and the call's std::source_location are both the line the macro starts on.)
#define CHECK_ERROR_HERE(...) check_reported_at(error_of([&] { __VA_ARGS__; }), __LINE__)

using Problem = collo::OptimalControlProblem<DoubleIntegrator>;
Problem make_problem() {
  return Problem(DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(4, 1.0));
}

collo::Trajectory two_rows() {
  collo::Trajectory t;
  t.t = Eigen::Vector2d(0.0, 1.0);
  t.x = Eigen::MatrixXd::Zero(2, 2);
  t.u = Eigen::MatrixXd::Zero(2, 1);
  t.phase_names = {"a"};
  t.phase_of_row = {0, 0};
  return t;
}

}  // namespace

TEST_CASE("the mesh reports the caller's line", "[errors]") {
  CHECK_ERROR_HERE((void)collo::Mesh::fixed(0, 1.0));
  CHECK_ERROR_HERE((void)collo::Mesh::fixed(3, -1.0));
  CHECK_ERROR_HERE((void)collo::Mesh::fixed_steps({0.1, -0.2}));
  CHECK_ERROR_HERE((void)collo::Mesh::variable(5, 1.0, 2.0, 1.0));
  CHECK_ERROR_HERE((void)collo::Mesh::free_final_time(5, 9.0, 1.0, 2.0));
}

TEST_CASE("integrators report the caller's line and throw collo::Error", "[errors]") {
  CHECK_ERROR_HERE((void)collo::integrator_from_name("rk4"));
  CHECK_ERROR_HERE((void)collo::radau_iia(0));
  CHECK_ERROR_HERE((void)collo::radau_iia(collo::radau_max_stages + 1));
}

TEST_CASE("costs and rate limits report the caller's line", "[errors]") {
  CHECK_ERROR_HERE((void)collo::ControlEffort(-1.0));
  CHECK_ERROR_HERE((void)collo::ControlEffort(Eigen::Vector2d(1.0, std::nan(""))));
  Problem problem = make_problem();
  // Weights of the wrong size are found when the cost is attached, and reported at the line
  // that made the cost.
  const auto made_at = __LINE__ + 1;
  const collo::ControlEffort three(Eigen::Vector3d(1, 2, 3));
  check_reported_at(error_of([&] { problem.add_cost(three); }), made_at);
  CHECK_ERROR_HERE(collo::add_rate_limit(problem, collo::var::u(99), 1.0));
  CHECK_ERROR_HERE(collo::add_rate_limit(problem, collo::var::u(0), -1.0));
}

TEST_CASE("solutions and trajectories report the caller's line", "[errors]") {
  collo::Solution s;
  s.t = Eigen::Vector2d(0.0, 1.0);
  s.x = Eigen::MatrixXd::Zero(2, 2);
  s.u = Eigen::MatrixXd::Zero(2, 1);
  s.node = {0, 1};
  CHECK_ERROR_HERE(s.write_csv("unused.csv", {"only one name"}));
  CHECK_ERROR_HERE((void)collo::from_solution(collo::Solution{}, "empty"));

  collo::Trajectory bad = two_rows();
  bad.phase_of_row = {0, 3};
  CHECK_ERROR_HERE(collo::check_trajectory(bad));
  CHECK_ERROR_HERE(collo::write_csv(two_rows(), "unused.csv", {"a,b", "c"}));
  CHECK_ERROR_HERE((void)collo::stitch({}));
  CHECK_ERROR_HERE((void)collo::stitch({bad}));
  collo::PhaseTransform transform;
  transform.permutation = {0, 0};
  CHECK_ERROR_HERE((void)collo::apply_transform(two_rows(), transform));
  const collo::ResampleSpec spec = collo::ResampleSpec::second_order(1);
  CHECK_ERROR_HERE((void)collo::resample(two_rows(), -1.0, spec));
  CHECK_ERROR_HERE((void)collo::ResampleSpec::second_order(-1));
  CHECK_ERROR_HERE((void)collo::CubicSpline(Eigen::Vector2d(0, 1), Eigen::Vector3d(0, 1, 2)));
  CHECK_ERROR_HERE((void)collo::CubicSpline(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)));
}

TEST_CASE("multistart reports the caller's line", "[errors]") {
  CHECK_ERROR_HERE((void)collo::restart_seed(1, -1));
  collo::UniformRandom random(1);
  CHECK_ERROR_HERE((void)random.uniform(1.0, 0.0));
  const Eigen::VectorXd center = Eigen::VectorXd::Zero(3);
  CHECK_ERROR_HERE((void)collo::perturb(center, {{5, 0.1}}, 1));
  CHECK_ERROR_HERE((void)collo::run_restarts(-1, 1, 1, [](int, std::uint64_t) { return 0; }));
}

TEST_CASE("a file that cannot be written is reported at the caller's line", "[errors]") {
  const auto write = [](std::ostream&) {};
  const auto line = __LINE__ + 1;
  const collo::Error e = error_of([&] { collo::write_atomically("no-such-dir/out.csv", write); });
  const std::string what = e.what();
  INFO(what);
  CHECK(e.line() == line);
  CHECK(e.file() == "error.test.cpp");
  CHECK_THAT(what, Contains("no-such-dir/out.csv.tmp"));  // the user's own path, as given
  CHECK_THAT(what, EndsWith(" [error.test.cpp:" + std::to_string(line) + "]"));
  CHECK(what.find(build_machine_directory()) == std::string::npos);
}

TEST_CASE("the problem reports the caller's line", "[errors]") {
  using namespace collo::var;
  Problem problem = make_problem();
  const Eigen::VectorXd three = Eigen::VectorXd::Zero(3);
  CHECK_ERROR_HERE(problem.bound_states(three, three));
  CHECK_ERROR_HERE(problem.bound(u(0), 1.0, 0.0));
  CHECK_ERROR_HERE(problem.bound(q(0), 0.0, 1.0));  // a first-order policy has no q
  CHECK_ERROR_HERE(problem.fix_final(u(0), 1.0));
  CHECK_ERROR_HERE(collo::link(problem, u(0), 0, u(0), 1));
  CHECK_ERROR_HERE((void)problem.variable(u(0), 0));
  CHECK_ERROR_HERE(collo::add_average_rate(problem, x(7), 1.0));
  CHECK_ERROR_HERE(collo::add_linear_constraint(problem, {0}, {1.0}, 1.0, 0.0));
  CHECK_ERROR_HERE(problem.add_path_constraint(
      collo::reads(x(0), x(0)), [](const auto& a, const auto& b) { return a * b; }, 0.0, 1.0));
  CHECK_ERROR_HERE(problem.set_guess(three));
  CHECK_ERROR_HERE(problem.add_cost(collo::SumCost(
      collo::reads(u(3)), [](const auto& v) { return v; }, 1.0)));
}

TEST_CASE("an internal check names no location and no path", "[errors]") {
  // A check made with no caller to blame (here, a variable handle placed by the layout alone).
  const collo::Error e =
      error_of([] { (void)collo::PointLayout<DoubleIntegrator>::position(collo::var::u(5)); });
  const std::string what = e.what();
  INFO(what);
  CHECK_THAT(what, Contains("u[5] is out of range"));
  CHECK(e.file().empty());
  CHECK(e.line() == 0);
  CHECK(what == e.reason());
  CHECK(what.find('/') == std::string::npos);
  CHECK(what.find(".hpp") == std::string::npos);
}

TEST_CASE("collo::Error keeps a plain message as it is", "[errors]") {
  const collo::Error plain("bad input");
  CHECK(std::string(plain.what()) == "bad input");
  CHECK(plain.reason() == "bad input");
  CHECK(plain.file().empty());
  const collo::Error located("bad input", std::source_location::current());
  CHECK(located.file() == "error.test.cpp");
  CHECK(located.line() == __LINE__ - 2);
  CHECK(collo::detail::base_name("/a/b/c.cpp") == "c.cpp");
  CHECK(collo::detail::base_name("C:\\x\\y.cpp") == "y.cpp");
  CHECK(collo::detail::base_name("plain.cpp") == "plain.cpp");
}
