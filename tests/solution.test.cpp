// SPDX-License-Identifier: MIT
// collo::Solution: status names and success, the violation report of a solver's answer, and
// the CSV file read back. The answers are made by hand: no solver.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_policies.hpp"

using Catch::Contains;
using collo_test::DoubleIntegrator;
using collo_test::DoubleIntegrator2;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Csv read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  Csv csv;
  std::string line;
  REQUIRE(std::getline(in, line));
  csv.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& f : split(line)) row.push_back(std::stod(f));
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace

TEST_CASE("every SolveStatus has its own name, and only success is a success", "[solution]") {
  using S = collo::SolveStatus;
  const std::vector<std::pair<S, std::string>> names = {{S::success, "success"},
                                                        {S::acceptable, "acceptable"},
                                                        {S::infeasible, "infeasible"},
                                                        {S::iteration_limit, "iteration_limit"},
                                                        {S::time_limit, "time_limit"},
                                                        {S::numerical_error, "numerical_error"},
                                                        {S::invalid_problem, "invalid_problem"},
                                                        {S::error, "error"}};
  for (const auto& [status, name] : names) {
    CAPTURE(name);
    CHECK(collo::to_string(status) == name);
    collo::Solution s;
    s.status = status;
    CHECK(s.success() == (status == S::success));
  }
  CHECK_FALSE(collo::Solution{}.success());  // a default Solution is an error, never a success
  CHECK(collo::Solution{}.status == S::error);
}

TEST_CASE("decode keeps the solver's status and reports the worst violation", "[solution]") {
  using Problem = collo::OptimalControlProblem<DoubleIntegrator>;
  Problem problem(DoubleIntegrator{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(3, 1.5));
  problem.bound(collo::var::x(0), -1.0, 0.2);
  problem.fix_initial(collo::var::x(0), 0.0);  // after: a later bound replaces an earlier one
  const collo::Transcription transcription = collo::transcribe(problem);
  const collo::nlp::SparseNlp& nlp = transcription.nlp();

  // x = (0.5, 0) and u = 0 everywhere satisfies the dynamics; x0 = 0.5 is 0.5 above the fixed
  // initial value 0 and 0.3 above the state bound 0.2 elsewhere: the worst is the initial value.
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nlp.variables());
  for (int k = 0; k < problem.grid().points(); ++k) z[problem.variable(collo::var::x(0), k)] = 0.5;
  collo::NlpResult r;
  r.status = collo::SolveStatus::infeasible;
  r.solver = "hand";
  r.solver_status = "Infeasible_Problem_Detected";
  r.iterations = 7;
  r.objective = 1.25;
  r.primal = z;
  const collo::Solution s = transcription.decode(r);
  CHECK(s.status == collo::SolveStatus::infeasible);
  CHECK_FALSE(s.success());
  CHECK(s.solver_status == "Infeasible_Problem_Detected");
  CHECK(s.iterations == 7);
  CHECK(s.objective == 1.25);
  CHECK(s.constraint_violation == Approx(0.5).epsilon(1e-14));
  CHECK(collo::constraint_violation(nlp, z) == Approx(0.5).epsilon(1e-14));
  // After transcription a variable is named by its handle and its place, not its NLP index.
  CHECK(s.worst_violation == "x[0] at node 0: 0.5, 0.5 above its upper bound 0");
  CHECK(nlp.describe_variable(problem.variable(collo::var::u(0), 5)) == "u[0] at node 3, point 1");
  CHECK(nlp.describe_variable(problem.variable(collo::var::x(1), 4)) == "x[1] at node 2, point 2");
  CHECK(s.intervals == 3);
  CHECK(s.stages == 2);
  REQUIRE(s.t.size() == 7);
  CHECK(s.final_time() == Approx(1.5).epsilon(1e-14));
  CHECK(s.x.col(0).isConstant(0.5));
  CHECK(s.u(0, 0) == s.u(1, 0));  // row 0 repeats the first collocation point

  // A constraint row that is violated more is named by its label.
  Problem with_path = problem;
  with_path.add_path_constraint(
      collo::reads(collo::var::u(0)), [](const auto& u) { return u; }, -2.0, -1.0);
  collo::nlp::SparseNlp path_nlp = collo::transcribe_nlp(with_path);
  CHECK(collo::constraint_violation(path_nlp, z) == Approx(1.0).epsilon(1e-14));
  const std::string worst = collo::describe_worst_violation(path_nlp, z);
  CHECK_THAT(worst, Contains("path constraint"));
  CHECK_THAT(worst, Contains(": 0, 1 above its upper bound -1"));

  // Within the tolerance there is nothing to report; a feasible point has violation 0.
  CHECK(collo::describe_worst_violation(nlp, z, 0.6).empty());
  CHECK(collo::constraint_violation(nlp, Eigen::VectorXd::Zero(nlp.variables())) == 0.0);

  // An answer without a primal of the right size gives no trajectories.
  r.primal.resize(0);
  const collo::Solution empty = transcription.decode(r);
  CHECK(empty.status == collo::SolveStatus::infeasible);
  CHECK(empty.t.size() == 0);
}

TEST_CASE("write_csv writes every column of a second-order solution, and it reads back",
          "[solution][csv]") {
  using Problem = collo::OptimalControlProblem<DoubleIntegrator2>;
  Problem problem(DoubleIntegrator2{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(2, 1.0));
  const collo::Transcription transcription = collo::transcribe(problem);
  const collo::nlp::SparseNlp& nlp = transcription.nlp();
  collo::NlpResult r;
  r.status = collo::SolveStatus::success;
  r.primal = Eigen::VectorXd::LinSpaced(nlp.variables(), 0.1, 0.1 * nlp.variables());
  r.primal[problem.variable(collo::var::x(0), 2)] = 1.0 / 3.0;  // needs every digit to read back
  const collo::Solution s = transcription.decode(r);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "collo-solution-test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "traj.csv";
  std::filesystem::remove(path);
  s.write_csv(path.string(), {"q", "qd"}, {"tau"});
  CHECK_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  const Csv named = read_csv(path);
  CHECK(named.header == std::vector<std::string>{"t", "node", "q", "qd", "tau", "qdd0"});
  REQUIRE(named.rows.size() == 5);  // N K + 1 points
  for (int k = 0; k < 5; ++k) {
    CAPTURE(k);
    REQUIRE(named.rows[k].size() == 6);
    CHECK(named.rows[k][0] == s.t[k]);  // exact: 17 digits
    CHECK(named.rows[k][1] == s.node[k]);
    CHECK(named.rows[k][2] == s.x(k, 0));
    CHECK(named.rows[k][3] == s.x(k, 1));
    CHECK(named.rows[k][4] == s.u(k, 0));
    CHECK(named.rows[k][5] == s.qdd()(k, 0));
  }
  CHECK(named.rows[2][2] == 1.0 / 3.0);
  CHECK(named.rows[4][0] == 1.0);

  s.write_csv(path.string());  // default names
  CHECK(read_csv(path).header == std::vector<std::string>{"t", "node", "x0", "x1", "u0", "qdd0"});

  CHECK_THROWS_WITH(s.write_csv(path.string(), {"q"}), Contains("state_names has size 1"));
  CHECK_THROWS_WITH(s.write_csv((dir / "missing" / "x.csv").string()), Contains("cannot open"));
  std::filesystem::remove_all(dir);
}
