// SPDX-License-Identifier: MIT
// `baleka pipeline | accelerate | decelerate | stitch`: locomotion (5.3), the whole job or its
// transitions, over baleka_pipeline.hpp; the replay in MuJoCo and the pictures go into the output
// directory before it is moved into place.

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../../common/example_cli.hpp"
#include "baleka_pipeline.hpp"
#include "command.hpp"
#include "help_text.hpp"
#ifdef BALEKA_HAS_MUJOCO
#include "baleka_sim_cli.hpp"
#endif

namespace baleka::cli {
namespace {

using examples::kExitSolved;
using examples::kExitSolverFailed;

struct LocomotionCommand {
  std::string name;
  baleka::PipelineOptions pipe;
  double run_distance = baleka::RunLength::full_rotation(baleka::Parameters{}).value,
         run_duration = 0;
  int run_cycles = 0;
  int feasibility_iter = baleka::TransitionOptions{}.feasibility_max_iterations;
  double match_floor = baleka::TransitionOptions{}.floor;
  bool free_deflections = false;
  bool no_search = false, no_simulate = false;
  std::string replay_controller = "pd";
  CLI::App* sub = nullptr;
};

CLI::App* add_locomotion(CLI::App& app, const std::string& description, LocomotionCommand& l,
                         Common& c) {
  const bool pipeline = l.name == "pipeline";
  CLI::App* sub = l.sub = app.add_subcommand(l.name, description);
  baleka::PipelineOptions& pipe = l.pipe;
  sub->add_option("--speed", pipe.speed, "desired average speed [m/s]")->capture_default_str();
  examples::add_nodes_option(*sub, pipe.nodes, "N of the Radau-2 gait")->capture_default_str();
  examples::add_out_option(*sub, pipe.out_dir, "output directory (written whole or not at all)");
  sub->add_flag("--overwrite", pipe.overwrite, "replace an existing output directory");
  add_max_iter(sub, pipe.max_iterations);
  add_print_level(sub, pipe.print_level);
  sub->add_option("--accel-nodes", pipe.acceleration.problem.nodes, "N of the acceleration")
      ->capture_default_str();
  sub->add_option(
      "--accel-duration", pipe.acceleration.problem.duration,
      "TT of the acceleration [s]; default " +
          by_class([](const baleka::ClassRules& r) { return seconds(r.acceleration_duration); }));
  sub->add_option("--accel-strides", pipe.acceleration.strides,
                  "single-leg stances after the acceleration's push-off; default " +
                      by_class([](const baleka::ClassRules& r) {
                        return std::to_string(r.acceleration_strides) +
                               (r.acceleration_strides == 0 ? " (one push)" : "");
                      }));
  const auto rate_text = [](double rate) {
    return std::isfinite(rate) ? examples::number_text(rate) + " N/s" : std::string("no limit");
  };
  sub->add_option("--accel-grf-rate", pipe.acceleration.problem.touchdown.max_grf_rate,
                  "largest rate of change of GRF_y in the acceleration [N/s]; default " +
                      by_class([&](const baleka::ClassRules& r) {
                        return rate_text(r.acceleration_grf_rate);
                      }))
      ->check(examples::positive());
  sub->add_option("--accel-torque-headroom", pipe.acceleration.torque_headroom,
                  "the acceleration's |T| within 30 N m less this [N m] (room for the PD); "
                  "default " +
                      by_class([](const baleka::ClassRules& r) {
                        return examples::number_text(r.acceleration_torque_headroom) + " N m";
                      }));
  sub->add_option("--decel-grf-rate", pipe.deceleration.problem.touchdown.max_grf_rate,
                  "largest rate of change of GRF_y in the deceleration [N/s]; default " +
                      by_class([&](const baleka::ClassRules& r) {
                        return rate_text(r.deceleration_grf_rate);
                      }))
      ->check(examples::positive());
  sub->add_option("--feasibility-iter", l.feasibility_iter,
                  "iteration limit of each transition's first stage (a feasible point; J_T then "
                  "starts from where it stopped)")
      ->capture_default_str()
      ->check(examples::positive());
  sub->add_option("--decel-nodes", pipe.deceleration.problem.nodes, "N of the deceleration")
      ->capture_default_str();
  sub->add_option(
      "--decel-duration", pipe.deceleration.problem.duration,
      "TT of the deceleration [s]; default " +
          by_class([](const baleka::ClassRules& r) { return seconds(r.deceleration_duration); }));
  sub->add_option("--decel-foot-spread", pipe.deceleration.final_foot_spread,
                  "the feet at least this far apart at the deceleration's end [m] (7.1's stop "
                  "with the legs apart; 0: no bound, 5.3.3)")
      ->capture_default_str();
  sub->add_option("--accel-relaxation", pipe.acceleration.relaxation,
                  "relative slack of the acceleration's final state against the gait's start "
                  "(5.3.2: 0.1; 0: within --match-floor)")
      ->capture_default_str();
  sub->add_option("--decel-relaxation", pipe.deceleration.relaxation,
                  "relative slack of the deceleration's initial state against the gait's end "
                  "(5.3.3: 0.1; 0: within --match-floor); the stitched plan jumps by up to this "
                  "share at the junction")
      ->capture_default_str();
  sub->add_flag("--decel-free-deflections", l.free_deflections,
                "leave the soles' deflections and their rates free at the deceleration's start "
                "(eq. 32; the plan may then start with an impulse the robot cannot give)");
  sub->add_option("--match-floor", l.match_floor,
                  "absolute slack of both junctions' state match for states near zero [m, rad, "
                  "m/s, rad/s]")
      ->capture_default_str();
  CLI::Option* distance =
      sub->add_option("--distance", l.run_distance,
                      "length of the stitched run [m]: as many gait cycles as it takes (default "
                      "one full rotation of the boom, 2 pi Rx)")
          ->capture_default_str();
  CLI::Option* duration = sub->add_option("--duration", l.run_duration,
                                          "length of the stitched run [s], instead of --distance");
  CLI::Option* cycles = sub->add_option(
      "--cycles", l.run_cycles, "full gait cycles in the stitched run, instead of --distance");
  distance->excludes(duration)->excludes(cycles);
  duration->excludes(cycles);
  sub->add_option("--rate", pipe.rate_hz, "controller export rate [Hz]")->capture_default_str();
  add_touchdown_options(sub, pipe.touchdown);
  examples::add_json_flag(*sub, c.json, "print the JSON summary as one line at the end");
  add_visuals_flags(sub, c.visuals);
  if (!pipeline) return sub;
  sub->add_flag("--no-search", l.no_search, "skip the BWE search; use algorithms 1-3's order");
  sub->add_flag("--no-simulate", l.no_simulate, "do not replay commands.csv in MuJoCo at the end");
  sub->add_option("--replay-controller", l.replay_controller,
                  "the replay's controller: pd (each motor's PD of 6.3.1, measured best at 0.5 "
                  "and 1.5 m/s) or lqr (the plan's LQR); the standby carries the robot's weight")
      ->check(CLI::IsMember({"lqr", "pd"}))
      ->capture_default_str();
  sub->add_option("--search-nodes", pipe.search_nodes, "N of the BWE search")
      ->capture_default_str();
  sub->add_option(
         "--search-max-iter", pipe.search_max_iterations,
         "Ipopt iteration limit of each setup's BWE stage (a setup that hits it is skipped)")
      ->capture_default_str()
      ->check(examples::positive());
  sub->add_option("--search-max-seconds", pipe.search_max_seconds,
                  "Ipopt CPU-time limit of each BWE solve [s], a safety net reported when it "
                  "fires (default: none; results then depend on the machine's load)")
      ->default_str("none")
      ->check(examples::positive());
  sub->add_option("--search-setups", pipe.search_setups,
                  "table 4's setups the search runs, comma-separated (all: 1,2,3,4,5)")
      ->delimiter(',')
      ->default_str("1,2");
  sub->add_option("--search-seeds", pipe.search_seeds,
                  "guesses per setup: seed 0 (the kinematic guess), then perturbed ones")
      ->capture_default_str()
      ->check(examples::number_range(1, 1000));
  add_mpcc_options(sub, pipe.mpcc, pipe.homotopy);
  sub->add_option("--seeds", pipe.seeds, "seeded restarts")->capture_default_str();
  // A UINT: strict_numbers refuses "-1" (CLI11 alone would wrap it round to 2^64 - 1).
  sub->add_option("--seed", pipe.seed, "base seed of the restarts")->capture_default_str();
  sub->add_option("--parallel,--threads", pipe.parallel,
                  "restarts and search setups solved at once, each in its own process")
      ->capture_default_str()
      ->check(examples::positive());
  sub->add_option("--restart-timeout", pipe.restart_timeout,
                  "wall-clock limit of each restart and search setup [s]; one past it is killed "
                  "and reported, the others go on")
      ->capture_default_str()
      ->check(examples::positive());
  sub->add_option("--seed-fraction", pipe.seed_fraction,
                  "restart perturbation, a fraction of each state's range")
      ->capture_default_str();
  sub->add_option("--select", pipe.selection,
                  "best-solution rule: a category A-H, or weighted:A=1,B=1,...")
      ->capture_default_str();
  return sub;
}

int run_locomotion(LocomotionCommand& l, const Common& c) {
  baleka::PipelineOptions& pipe = l.pipe;
  pipe.parameters = c.parameters();
  pipe.acceleration.feasibility_max_iterations = l.feasibility_iter;
  pipe.deceleration.feasibility_max_iterations = l.feasibility_iter;
  pipe.acceleration.floor = pipe.deceleration.floor = l.match_floor;
  pipe.deceleration.match_deflections = !l.free_deflections;
  if (l.name != "pipeline") {
    pipe.search = false;
    pipe.seeds = 0;
    pipe.acceleration_phase = l.name != "decelerate";
    pipe.deceleration_phase = l.name != "accelerate";
    pipe.stitch = l.name == "stitch";
  }
  if (l.no_search) pipe.search = false;
  using Kind = baleka::RunLength::Kind;
  pipe.run_length = l.sub->count("--duration") ? baleka::RunLength{Kind::duration, l.run_duration}
                    : l.sub->count("--cycles")
                        ? baleka::RunLength{Kind::cycles, static_cast<double>(l.run_cycles)}
                        : baleka::RunLength{Kind::distance, l.run_distance};
  pipe.run_length.check();
  // The acceleration's TT and strides follow the speed class unless given.
  const baleka::TransitionOptions setup = baleka::acceleration_setup(pipe.speed);
  if (l.sub->count("--accel-duration") == 0)
    pipe.acceleration.problem.duration = setup.problem.duration;
  if (l.sub->count("--accel-strides") == 0) pipe.acceleration.strides = setup.strides;
  if (l.sub->count("--accel-grf-rate") == 0)
    pipe.acceleration.problem.touchdown.max_grf_rate = setup.problem.touchdown.max_grf_rate;
  if (l.sub->count("--accel-torque-headroom") == 0)
    pipe.acceleration.torque_headroom = setup.torque_headroom;
  const baleka::TransitionOptions stop = baleka::deceleration_setup(pipe.speed);
  if (l.sub->count("--decel-duration") == 0)
    pipe.deceleration.problem.duration = stop.problem.duration;
  if (l.sub->count("--decel-grf-rate") == 0)
    pipe.deceleration.problem.touchdown.max_grf_rate = stop.problem.touchdown.max_grf_rate;
  // The replay in MuJoCo and the pictures go into the output directory before it is moved into
  // place, so that a run killed at any moment leaves all of it or none (docs/reliability.md).
  std::string simulation_failure;
  const baleka::FinishOutputs finish = [&](const std::string& dir) {
#ifdef BALEKA_HAS_MUJOCO
    if (l.name == "pipeline" && !l.no_simulate) {
      baleka::sim::SimulateRequest run;
      run.commands = dir + "/commands.csv";
      run.out = dir;
      run.controller = l.replay_controller;
      // The standby carries the weight, so that the plan starts where the robot stands
      // (docs/simulation.md: 0.067 m of sag otherwise).
      run.options.controller.weight_feedforward = true;
      try {
        baleka::sim::run_simulate(run, pipe.parameters, c.json ? std::cerr : std::cout);
      } catch (const collo::Error& e) {
        simulation_failure = e.what();
      }
    }
#endif
    baleka::VisualsOptions visuals = c.visuals;
    visuals.report_as = pipe.out_dir;  // the lines name where the run will be, not its staging
    baleka::write_visuals(dir, pipe.parameters, visuals, std::cout);
  };
  if (c.check_only) {
    pipe.check();
    return checked(c);
  }
  // With --json, stdout holds the JSON only: the progress goes to stderr.
  std::ostream& log = c.json ? std::cerr : std::cout;
  const baleka::PipelineResult r = baleka::run_pipeline(pipe, log, {}, finish);
  if (c.json) std::cout << r.summary.dump() << std::endl;
  if (!r.ok) {
    std::cerr << "error: " << r.failure << "; no results written\n";
    return kExitSolverFailed;
  }
  if (!simulation_failure.empty()) {
    std::cerr << "error: simulate: " << simulation_failure
              << " (the pipeline's outputs are written)\n";
    return kExitSolverFailed;
  }
  return kExitSolved;
}

class Locomotion : public Command {
 public:
  explicit Locomotion(const std::string& name) { l_.name = name; }
  CLI::App* add(CLI::App& app, const std::string&, const std::string& description,
                Common& common) override {
    return add_locomotion(app, description, l_, common);
  }
  int run(const Common& common) override { return run_locomotion(l_, common); }

 private:
  LocomotionCommand l_;
};

}  // namespace

std::unique_ptr<Command> locomotion_command(const std::string& name) {
  return std::make_unique<Locomotion>(name);
}

}  // namespace baleka::cli
