// SPDX-License-Identifier: MIT
// baleka: the Baleka II biped by direct collocation: the validation tasks (dissertation 5.2) and
// locomotion (5.3).
//
//   baleka high-drop    --integrator radau2 --nodes 50 --out high-drop.csv --json
//   baleka low-drop     --integrator bwe --nodes 40
//   baleka leg-rotation
//   baleka gait         --speed 1.5 --schedule dissertation --out gait.csv
//   baleka gait         --speed 1.5 --schedule dissertation --formulation differential
//   baleka pipeline     --speed 1.5 --out out/          (the main job: search .. 1 kHz export)
//   baleka accelerate | decelerate | stitch --speed 1.5 --out out/
//   baleka topspeed
//   baleka simulate     --commands out/commands.csv --out out/  (MuJoCo, docs/simulation.md)
//   baleka sweep        --speeds 1.5,2 --setups 1,2 --seeds 0,1 --out sweep/  (docs/sweep.md;
//                       also as `mpirun -np 64 baleka sweep ...`, one rank per task)
//
// The program is a thin layer over the Baleka library (docs/baleka.md, "The code"): each
// subcommand lives in its own file in cli/ (its options map onto the library's options, and its
// run calls the library); this file holds the table of subcommands and what they all share.
//
// Exit codes: 0 solved; 1 the solver did not reach its optimal status (no result is written);
// 2 bad input.

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "../../common/example_cli.hpp"
#include "command.hpp"

namespace {

using baleka::cli::Command;

/// A subcommand as the table lists it.
struct Subcommand {
  const char* name;
  const char* description;  ///< empty: the command's own (simulate's)
  std::unique_ptr<Command> (*make)(const std::string& name);  ///< null: not built in this program
  bool hidden = false;       ///< started by the program itself, not listed (sweep-task)
  bool plan_options = true;  ///< takes --plan-motor-friction, --torque-headroom, --friction-margin
};

#ifdef BALEKA_HAS_MUJOCO
constexpr auto kSimulate = &baleka::cli::simulate_command;
#else
constexpr std::unique_ptr<Command> (*kSimulate)(const std::string&) = nullptr;
#endif

/// Every subcommand, in the order of --help. The sweep's tasks and the simulation take no
/// planning margins (the simulation's motors always have their friction unless
/// --no-motor-friction).
const std::vector<Subcommand> kSubcommands = {
    {"high-drop", "validation task high-drop", &baleka::cli::task_command},
    {"low-drop", "validation task low-drop", &baleka::cli::task_command},
    {"leg-rotation", "validation task leg-rotation", &baleka::cli::task_command},
    {"gait", "steady half gait (5.3.1)", &baleka::cli::gait_command},
    {"pipeline",
     "the whole locomotion job: contact-order search, Radau-2 transfer, seeded restarts, "
     "selection, acceleration, deceleration, stitch, controller export",
     &baleka::cli::locomotion_command},
    {"accelerate", "a Radau-2 gait with the dissertation's contact order, then accelerate",
     &baleka::cli::locomotion_command},
    {"decelerate", "a Radau-2 gait with the dissertation's contact order, then decelerate",
     &baleka::cli::locomotion_command},
    {"stitch", "a Radau-2 gait with the dissertation's contact order, then stitch",
     &baleka::cli::locomotion_command},
    {"topspeed", "highest steady speed: raise the speed until the gait is infeasible, then bisect",
     &baleka::cli::topspeed_command},
    {"sweep",
     "a grid of study tasks (speeds x setups x seeds x integrators x N) as independent solves, "
     "on this machine's cores or on MPI (mpirun -np R baleka sweep ...); one table of results",
     &baleka::cli::sweep_command, false, false},
    {"sweep-task", "one task of a sweep (internal)", &baleka::cli::sweep_task_command, true, false},
    {"simulate", "", kSimulate, false, false},
};

/// "high-drop, low-drop, ..., sweep or simulate": the listed subcommands.
std::string listed_names() {
  std::vector<std::string> names;
  for (const Subcommand& s : kSubcommands)
    if (!s.hidden) names.emplace_back(s.name);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Baleka II validation tasks (dissertation 5.2) by direct collocation"};
  app.require_subcommand(1);
  baleka::cli::Common common;
  common.argv0 = argv[0];
  std::vector<std::pair<CLI::App*, std::unique_ptr<Command>>> commands;
  for (const Subcommand& s : kSubcommands) {
    if (!s.make) continue;
    std::unique_ptr<Command> command = s.make(s.name);
    CLI::App* sub = command->add(app, s.name, s.description, common);
    baleka::cli::add_shared_options(sub, common, s.plan_options);
    commands.emplace_back(sub, std::move(command));
  }

  const std::string first = argc > 1 ? argv[1] : "";
  const auto known = [&](const Subcommand& s) { return first == s.name; };
  if (!first.empty() && first[0] != '-' &&
      std::none_of(kSubcommands.begin(), kSubcommands.end(), known)) {
    std::cerr << "error: unknown subcommand '" << argv[1] << "' (expected " << listed_names()
              << "; see --help)\n";
    return examples::kExitBadInput;
  }
  // Every numeric option, the simulation's too: one strict parser (strict_number.hpp).
  examples::strict_numbers(app);
  // Every path option given as '' is refused (the --out of examples::add_out_option already).
  examples::non_empty_paths(
      app, {"--out", "--tasks", "--commands", "--plan", "--gains", "--write-model", "--spec"});
  common.app = &app;
  return examples::parse_and_run(app, argc, argv, [&] {
    common.visuals.messages_to_stderr = common.json;  // with --json, stdout holds the JSON only
    const CLI::App* chosen = app.get_subcommands().front();
    for (auto& [sub, command] : commands)
      if (sub == chosen) return command->run(common);
    return examples::kExitBadInput;
  });
}
