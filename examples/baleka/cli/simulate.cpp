// SPDX-License-Identifier: MIT
// `baleka simulate`: a replay in MuJoCo (docs/simulation.md); its options and run are the
// simulation's (baleka_sim_cli.hpp), the pictures this program's.

#include <iostream>
#include <optional>

#include <collo/directory_lock.hpp>

#include "../../common/example_cli.hpp"
#include "baleka_sim_cli.hpp"
#include "command.hpp"

namespace baleka::cli {
namespace {

class Simulate : public Command {
 public:
  /// The description is the simulation's own (add_simulate_subcommand).
  CLI::App* add(CLI::App& app, const std::string&, const std::string&, Common& common) override {
    CLI::App* sub = sim::add_simulate_subcommand(app, simulate_);
    add_visuals_flags(sub, common.visuals);
    return sub;
  }

  int run(const Common& common) override {
    const Parameters parameters = common.parameters();
    if (common.check_only) {
      simulate_.check();
      return checked(common);
    }
    // The output directory is this run's until it ends (its files and the pictures): a second
    // simulate on the same --out is refused at once, as a pipeline's is.
    simulate_.check();
    std::optional<collo::PathLock> lock;
    if (!simulate_.commands.empty()) lock.emplace(simulate_.out, "--out");
    sim::run_simulate(simulate_, parameters, std::cout);
    if (!simulate_.out.empty()) write_visuals(simulate_.out, parameters, common.visuals, std::cout);
    return examples::kExitSolved;
  }

 private:
  sim::SimulateRequest simulate_;
};

}  // namespace

std::unique_ptr<Command> simulate_command(const std::string&) {
  return std::make_unique<Simulate>();
}

}  // namespace baleka::cli
