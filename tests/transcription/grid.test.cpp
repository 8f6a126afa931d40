// SPDX-License-Identifier: MIT
// The grid against steps and times worked by hand for each mesh kind; the description kept in
// call order (a later bound replaces an earlier one, a guess is clipped by the bounds before it);
// guesses written by handle and the point map that reads them back.

#include <catch2/catch.hpp>
#include <collo/collo.hpp>

#include "../support/test_policies.hpp"

namespace {

using Catch::Matchers::Contains;
using GridProblem = collo::OptimalControlProblem<collo_test::DoubleIntegrator>;

std::vector<int> points_of(const collo::Grid& grid, collo::NodeRange nodes, bool collocation) {
  std::vector<int> out;
  grid.for_points(nodes, collocation, std::source_location::current(),
                  [&](int k) { out.push_back(k); });
  return out;
}

}  // namespace

TEST_CASE("grid: a fixed mesh's steps, substeps, horizon and times", "[transcription][grid]") {
  // Radau IIA with K = 2 has c = (1/3, 1).
  const collo::Grid grid(collo::Mesh::fixed_steps({0.5, 1.0, 1.5}), collo::radau_iia(2), 20);
  CHECK(grid.points() == 7);
  CHECK(grid.point(1, 2) == 4);
  CHECK(grid.node_of(0) == 0);
  CHECK(grid.node_of(3) == 2);
  CHECK(grid.node_of(4) == 2);
  CHECK(grid.nlp_variables() == 20);  // no time variables
  for (int n = 0; n < 3; ++n) CHECK(grid.step(n).variable == -1);
  CHECK(grid.step(2).scale == 1.5);
  CHECK(grid.substep(1, 1).scale == Approx(1.0 / 3.0));
  CHECK(grid.substep(1, 2).scale == Approx(2.0 / 3.0));
  const collo::LinearForm T = grid.final_time();
  CHECK(T.variables.empty());
  CHECK(T.constant == Approx(3.0));
  const Eigen::VectorXd t = grid.times(nullptr);
  CHECK(t[0] == 0.0);
  CHECK(t[3] == Approx(0.5 + 1.0 / 3.0));
  CHECK(t[6] == Approx(3.0));
  CHECK((grid.nominal_times() - t).norm() == 0.0);
}

TEST_CASE("grid: a variable mesh has one time variable per step", "[transcription][grid]") {
  // hm = TT / N = 2 / 4 = 0.5; the time variables follow the NLP's other variables (here 10).
  const collo::Grid grid(collo::Mesh::variable(4, 2.0, 0.5, 1.5, 1.2), collo::radau_iia(1), 10);
  CHECK(grid.nlp_variables() == 14);
  for (int n = 0; n < 4; ++n) {
    CHECK(grid.step(n).variable == 10 + n);
    CHECK(grid.step(n).scale == 0.5);
  }
  const collo::LinearForm T = grid.final_time();
  CHECK(T.constant == 0.0);
  REQUIRE(T.variables.size() == 4u);
  for (double c : T.coefficients) CHECK(c == 0.5);
  std::vector<double> z(14, 0.0);
  const double h[4] = {0.5, 1.5, 1.0, 1.2};
  for (int n = 0; n < 4; ++n) z[10 + n] = h[n];
  CHECK(T.value(z.data()) == Approx(0.5 * (0.5 + 1.5 + 1.0 + 1.2)));
  CHECK(grid.times(z.data())[2] == Approx(0.5 * (0.5 + 1.5)));
  CHECK(grid.nominal_times()[4] == Approx(4 * 0.5 * 1.2));  // every step at its guess, 1.2
}

TEST_CASE("grid: a free final time is one variable for every step", "[transcription][grid]") {
  const collo::Grid grid(collo::Mesh::free_final_time(5, 2.0, 1.0, 3.0), collo::radau_iia(3), 7);
  CHECK(grid.nlp_variables() == 8);
  for (int n = 0; n < 5; ++n) CHECK(grid.step(n).variable == 7);
  const collo::LinearForm T = grid.final_time();  // five terms of 1/5 merged into one
  REQUIRE(T.variables.size() == 1u);
  CHECK(T.variables[0] == 7);
  CHECK(T.coefficients[0] == Approx(1.0));
}

TEST_CASE("grid: the points of a node range", "[transcription][grid]") {
  const collo::Grid grid(collo::Mesh::fixed(3, 3.0), collo::radau_iia(2), 0);
  CHECK(points_of(grid, collo::NodeRange::only(0), false) == std::vector<int>{0});
  CHECK(points_of(grid, collo::NodeRange::only(0), true).empty());
  CHECK(points_of(grid, collo::NodeRange::only(2), true) == std::vector<int>{3, 4});
  CHECK(points_of(grid, collo::NodeRange::from(3), false) == std::vector<int>{5, 6});
  CHECK(points_of(grid, collo::NodeRange::all(), true) == std::vector<int>{1, 2, 3, 4, 5, 6});
  CHECK_THROWS_WITH(points_of(grid, collo::NodeRange{2, 1}, false), Contains("empty or invalid"));
  CHECK_THROWS_WITH(points_of(grid, collo::NodeRange{4, 5}, false), Contains("nodes 0..3"));
}

TEST_CASE("description: bounds apply in call order and a guess is clipped by the bounds before it",
          "[transcription][grid]") {
  using collo::var::u;
  using collo::var::x;
  GridProblem problem(collo_test::DoubleIntegrator{}, collo::radau_iia(1),
                      collo::Mesh::fixed(4, 1.0));
  problem.bound(x(0), -1.0, 1.0);
  problem.bound(x(0), 0.0, 2.0, collo::NodeRange::only(2));  // replaces node 2's
  problem.guess_linear(Eigen::Vector2d(5.0, 0.0), Eigen::Vector2d(5.0, 0.0));
  problem.bound(x(0), -10.0, 10.0, collo::NodeRange::only(4));  // after the guess
  problem.bound(u(0), -3.0, 3.0);
  const collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  for (int k = 0; k <= 4; ++k) {
    const int v = problem.variable(x(0), k);
    const double lower = k == 2 ? 0.0 : k == 4 ? -10.0 : -1.0;
    const double upper = k == 2 ? 2.0 : k == 4 ? 10.0 : 1.0;
    CHECK(nlp.variable_lower()[v] == lower);
    CHECK(nlp.variable_upper()[v] == upper);
    // The guess saw only the bounds given before it: x(0) = 5 clipped to 1 (2 at node 2), and
    // at node 4 to the then-current 1, not to the later 10.
    CHECK(nlp.initial_guess()[v] == (k == 2 ? 2.0 : 1.0));
  }
  for (int k = 1; k <= 4; ++k) CHECK(nlp.variable_upper()[problem.variable(u(0), k)] == 3.0);
}

TEST_CASE("a guess written by handle is read back by handle and interpolated onto the grid",
          "[transcription][grid]") {
  using collo::var::rate;
  using collo::var::u;
  using collo::var::x;
  collo::Solution g =
      collo::trajectory_guess<GridProblem>(Eigen::VectorXd::LinSpaced(11, 0.0, 1.0));
  for (int i = 0; i < g.t.size(); ++i) {
    g.at(x(0), i) = 2.0 * g.t[i];  // p = 2 t, v = 2
    g.at(x(1), i) = 2.0;
    g.at(u(0), i) = -1.0;
  }
  CHECK(g.values(x(0))[10] == 2.0);
  CHECK(g.x(5, 1) == 2.0);  // x(1) is state column 1
  CHECK(g.value(u(0), 3) == -1.0);
  CHECK(g.values(rate(0)).norm() == 0.0);
  CHECK_THROWS_WITH(g.values(u(1)), Contains("no variable u[1]"));
  CHECK_THROWS_WITH(collo::trajectory_guess<GridProblem>(Eigen::Vector2d(1.0, 1.0)),
                    Contains("not increasing at sample 1"));

  GridProblem problem(collo_test::DoubleIntegrator{}, collo::radau_iia(2),
                      collo::Mesh::fixed(4, 1.0));
  problem.set_guess(g);
  const collo::Transcription<GridProblem> t = collo::transcribe(problem);
  const Eigen::VectorXd times = problem.grid().times(t.guess().data());
  for (int k = 0; k < problem.grid().points(); ++k) {
    CHECK(t.guess()[problem.variable(x(0), k)] == Approx(2.0 * times[k]));
    CHECK(t.guess()[problem.variable(x(1), k)] == Approx(2.0));
    if (k > 0) CHECK(t.guess()[problem.variable(u(0), k)] == Approx(-1.0));
  }
}
