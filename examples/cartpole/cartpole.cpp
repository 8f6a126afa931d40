// SPDX-License-Identifier: MIT
// cartpole: the swing-up of Kelly (2017), section 6, solved by direct collocation.
//
//   cartpole --integrator radau3 --nodes 30 --solver ipopt --out cartpole.csv --json
//   cartpole --formulation lifted    (xdot as variables; the default is differential)

#include "../common/example_cli.hpp"
#include "cartpole_model.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Cart-pole swing-up (Kelly 2017, section 6) by direct collocation"};
  examples::CommonOptions options;
  examples::add_common_options(app, options);
  cartpole::SwingUpTask task;
  examples::add_swing_up_options(app, task);
  std::string formulation = collo::to_string(collo::default_formulation<cartpole::CartPole>);
  app.add_option("--formulation", formulation,
                 "how the dynamics enter the NLP: differential (the defects call f) or lifted "
                 "(xdot variables with rows xdot - f(x, u) = 0)")
      ->check(CLI::IsMember({"differential", "lifted"}))
      ->capture_default_str();
  examples::strict_numbers(app);
  return examples::parse_and_run(app, argc, argv, [&] {
    examples::check_common_options(options);
    const collo::ButcherTableau tableau = collo::integrator_from_name(options.integrator);
    const auto problem = cartpole::make_swing_up(
        tableau, options.nodes, task,
        formulation == "lifted" ? collo::Formulation::lifted : collo::Formulation::differential);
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
      solution.write_csv(options.out, {"q1", "q2", "q1d", "q2d"}, {"u"});
      if (!options.json) std::printf("trajectory    %s\n", options.out.c_str());
    }
    return examples::kExitSolved;
  });
}
