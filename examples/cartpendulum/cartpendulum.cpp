// SPDX-License-Identifier: MIT
// cartpendulum: swing-up of a chain of n rods on a cart (n = 1, 2, 3), a Lagrangian model whose
// equations of motion collo generates from the bodies' poses, solved by direct collocation.
//
//   cartpendulum --links 2 --integrator radau3 --nodes 80 --solver ipopt --out chain.csv --json
//   cartpendulum --links 3 --formulation differential   (forward dynamics; the default is lifted)
//
// Without --nodes the mesh is cartpendulum::recommended_intervals(n), not the common default 30.
// The CSV columns are t, node, x, q1..qn, xd, q1d..qnd, u, qdd0..qddn.

#include <string>
#include <vector>

#include "../common/example_cli.hpp"
#include "cartpendulum_model.hpp"

namespace {

// Column names: x, q1..qn, xd, q1d..qnd.
std::vector<std::string> state_names(int links) {
  std::vector<std::string> names{"x"};
  for (int i = 1; i <= links; ++i) names.push_back("q" + std::to_string(i));
  names.push_back("xd");
  for (int i = 1; i <= links; ++i) names.push_back("q" + std::to_string(i) + "d");
  return names;
}

template <int n>
int run(const examples::CommonOptions& options, const cartpendulum::SwingUpTask& task,
        collo::Formulation formulation, const CLI::App& app) {
  const collo::ButcherTableau tableau = collo::integrator_from_name(options.integrator);
  const auto problem = cartpendulum::make_swing_up<n>(tableau, options.nodes, task, formulation);
  if (options.check_only) {
    std::cout << examples::check_only_report(app);
    return examples::kExitSolved;
  }
  const collo::Solution solution = examples::solve_with(problem, options);
  examples::print_summary(solution, options);
  if (!solution.success()) {
    std::cerr << "error: the solver ended with " << solution.solver_status
              << "; no trajectory written\n";
    return examples::kExitSolverFailed;
  }
  if (!options.out.empty()) {
    solution.write_csv(options.out, state_names(n), {"u"});
    if (!options.json) std::printf("trajectory    %s\n", options.out.c_str());
  }
  return examples::kExitSolved;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Swing-up of a chain of n rods on a cart by direct collocation"};
  examples::CommonOptions options;
  examples::add_common_options(app, options);
  int links = 1;
  cartpendulum::SwingUpTask task;
  app.add_option("--links", links,
                 "number of rods n in the chain (1, 2 or 3); without --nodes, N is 30, 80 or 60 "
                 "(faithful with radau3; see cartpendulum_model.hpp)")
      ->capture_default_str();
  examples::add_swing_up_options(app, task);
  std::string formulation = "lifted";
  app.add_option("--formulation", formulation,
                 "how the dynamics enter the NLP: lifted (qdd variables with residual rows "
                 "r(q, qd, qdd, u) = 0) or differential (the defects call the forward dynamics "
                 "qdd = M(q)^-1 (-r(q, qd, 0, u)))")
      ->check(CLI::IsMember({"differential", "lifted"}))
      ->capture_default_str();
  examples::strict_numbers(app);
  return examples::parse_and_run(app, argc, argv, [&] {
    examples::check_common_options(options);
    if (app.count("--nodes") == 0 && links >= 1 && links <= 3)
      options.nodes = cartpendulum::recommended_intervals(links);
    const collo::Formulation form =
        formulation == "lifted" ? collo::Formulation::lifted : collo::Formulation::differential;
    switch (links) {
      case 1:
        return run<1>(options, task, form, app);
      case 2:
        return run<2>(options, task, form, app);
      case 3:
        return run<3>(options, task, form, app);
      default:
        throw collo::Error("--links is " + std::to_string(links) + " (expected 1, 2 or 3)");
    }
  });
}
