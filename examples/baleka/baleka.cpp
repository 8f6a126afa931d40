// SPDX-License-Identifier: MIT
// baleka: the Baleka II biped by direct collocation: the validation tasks (dissertation 5.2) and
// locomotion (5.3).
//
//   baleka high-drop    --integrator radau2 --nodes 50 --out high-drop.csv --json
//   baleka low-drop     --integrator bwe --nodes 40
//   baleka leg-rotation
//   baleka gait         --speed 1.5 --schedule dissertation --out gait.csv
//   baleka pipeline     --speed 1.5 --out out/          (the main job: search .. 1 kHz export)
//   baleka accelerate | decelerate | stitch --speed 1.5 --out out/
//   baleka topspeed
//   baleka simulate     --commands out/commands.csv --out out/  (MuJoCo, docs/simulation.md)
//
// Exit codes: 0 solved; 1 the solver did not reach its optimal status (no result is written);
// 2 bad input.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "baleka_gait.hpp"
#include "baleka_pipeline.hpp"
#include "baleka_solve.hpp"
#include "baleka_visuals.hpp"
#ifdef BALEKA_HAS_MUJOCO
#include "baleka_sim_cli.hpp"
#endif

namespace {

nlohmann::json stage_json(const collo::Solution& s) {
  return {{"status", s.solver_status},      {"iterations", s.iterations},
          {"objective", s.objective},       {"solve_seconds", s.solve_seconds},
          {"eval_seconds", s.eval_seconds}, {"constraint_violation", s.constraint_violation},
          {"final_time", s.final_time()}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Baleka II validation tasks (dissertation 5.2) by direct collocation"};
  // The fast-run class's threshold, as the defaults below depend on it (baleka::speed_class).
  const std::string below_fast =
      " below " + (std::ostringstream() << baleka::kFastRunSpeed).str() + " m/s";
  app.require_subcommand(1);
  std::string integrator = "radau2", out;
  int nodes = 0, max_iter = 1000, print_level = 0;
  int feasibility_iter = baleka::TransitionOptions{}.feasibility_max_iterations;
  bool json = false, fixed_steps = false;
  // Plots and animation of every run that writes its outputs (baleka_visuals.hpp).
  baleka::VisualsOptions visuals;
  const auto add_visuals_flags = [&](CLI::App* sub) {
    sub->add_flag(
        "--no-plots", [&](std::int64_t) { visuals.plots = false; },
        "do not write the plots (PNG, SVG) beside the outputs");
    sub->add_flag(
        "--no-animation", [&](std::int64_t) { visuals.animation = false; },
        "do not write animation.html beside the outputs");
  };
  for (const char* name : {"high-drop", "low-drop", "leg-rotation"}) {
    CLI::App* sub = app.add_subcommand(name, std::string("validation task ") + name);
    sub->add_option("--integrator", integrator, "bwe, or radauK (K = 1..20)")
        ->capture_default_str();
    sub->add_option("--nodes,-N", nodes, "mesh intervals N (default: the dissertation's)");
    sub->add_option("--out", out, "write the trajectory as CSV to this file");
    sub->add_flag("--json", json, "print one line of JSON with the result");
    sub->add_flag("--fixed-steps", fixed_steps, "h = 1 at every node instead of h in [0.5, 1.2]");
    sub->add_option("--max-iter", max_iter, "Ipopt iteration limit per stage")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sub->add_option("--print-level", print_level, "Ipopt print_level")->capture_default_str();
    add_visuals_flags(sub);
  }
  baleka::GaitOptions gait;
  std::string gait_schedule = "none";
  CLI::App* gait_cmd = app.add_subcommand("gait", "steady half gait (5.3.1)");
  gait_cmd->add_option("--speed", gait.speed, "desired average speed [m/s]")->capture_default_str();
  gait_cmd->add_option("--duration", gait.duration,
                       "TT [s]; default algorithms 1-3's: 0.7" + below_fast + ", else 0.4");
  gait_cmd->add_option("--knee-max", gait.knee_max_deg, "maximum knee angle [deg]")
      ->capture_default_str();
  gait_cmd->add_option("--integrator", integrator, "bwe, or radauK")->capture_default_str();
  gait_cmd->add_option("--nodes,-N", gait.nodes, "N")->capture_default_str();
  gait_cmd->add_option("--schedule", gait_schedule, "none, or dissertation (algorithms 1-3)")
      ->capture_default_str();
  gait_cmd->add_option("--out", out, "write the trajectory as CSV to this file");
  gait_cmd->add_flag("--json", json, "print one line of JSON with the result");
  gait_cmd->add_option("--max-iter", max_iter, "Ipopt iteration limit per stage")
      ->capture_default_str();
  gait_cmd->add_option("--print-level", print_level, "Ipopt print_level")->capture_default_str();
  add_visuals_flags(gait_cmd);
  std::vector<std::string> ipopt_settings;
  gait_cmd->add_option("--ipopt", ipopt_settings, "extra Ipopt option name=value (repeatable)");
  std::vector<std::string> ipopt2_settings;
  gait_cmd->add_option("--ipopt2", ipopt2_settings, "extra Ipopt option for stage 2 only");
  gait_cmd->add_option("--h-max", gait.h_max, "largest step scale h")->capture_default_str();
  gait_cmd->add_option("--h-guess", gait.h_guess, "initial step scale h of the guess")
      ->capture_default_str();
  gait_cmd
      ->add_option("--transition-nodes", gait.transition_nodes,
                   "nodes i = 1..n of the torque transition (eq. 36)")
      ->capture_default_str();
  const auto add_touchdown_options = [](CLI::App* sub, baleka::TouchdownLimits& limits) {
    sub->add_option("--touchdown-speed", limits.max_foot_speed,
                    "largest downward foot speed before each scheduled stance [m/s] (default: "
                    "no limit)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--grf-rate", limits.max_grf_rate,
                    "largest rate of change of GRF_y between collocation points [N/s] (default: "
                    "no limit)")
        ->check(CLI::PositiveNumber);
  };
  add_touchdown_options(gait_cmd, gait.touchdown);
  bool legs_only_periodicity = false;
  gait_cmd->add_flag("--legs-only-periodicity", legs_only_periodicity,
                     "eq. 35 as written: only the legs' states periodic, not y_b and the body's "
                     "velocities (to compare with the dissertation)");
  baleka::PipelineOptions pipe;
  double run_distance = pipe.run_length.value, run_duration = 0;
  int run_cycles = 0;
  bool no_search = false, no_simulate = false;
  std::map<std::string, CLI::App*> locomotion;
  for (const char* name : {"pipeline", "accelerate", "decelerate", "stitch"}) {
    const std::string help =
        std::string(name) == "pipeline"
            ? "the whole locomotion job: contact-order search, Radau-2 transfer, seeded restarts, "
              "selection, acceleration, deceleration, stitch, controller export"
            : std::string("a Radau-2 gait with the dissertation's contact order, then ") + name;
    CLI::App* sub = app.add_subcommand(name, help);
    locomotion[name] = sub;
    sub->add_option("--speed", pipe.speed, "desired average speed [m/s]")->capture_default_str();
    sub->add_option("--nodes,-N", pipe.nodes, "N of the Radau-2 gait")->capture_default_str();
    sub->add_option("--out", pipe.out_dir, "output directory (written whole or not at all)");
    sub->add_flag("--overwrite", pipe.overwrite, "replace an existing output directory");
    sub->add_option("--max-iter", max_iter, "Ipopt iteration limit per stage")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sub->add_option("--print-level", pipe.print_level, "Ipopt print_level")->capture_default_str();
    sub->add_option("--accel-nodes", pipe.acceleration.nodes, "N of the acceleration")
        ->capture_default_str();
    sub->add_option("--accel-duration", pipe.acceleration.duration,
                    "TT of the acceleration [s]; default 0.6" + below_fast + ", else 1.0");
    sub->add_option("--accel-strides", pipe.acceleration.strides,
                    "single-leg stances after the acceleration's push-off; default 0 (one "
                    "push)" +
                        below_fast + ", else 2");
    sub->add_option("--feasibility-iter", feasibility_iter,
                    "iteration limit of each transition's first stage (a feasible point; J_T "
                    "then starts from where it stopped)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sub->add_option("--decel-nodes", pipe.deceleration.nodes, "N of the deceleration")
        ->capture_default_str();
    sub->add_option("--decel-duration", pipe.deceleration.duration, "TT of the deceleration [s]")
        ->capture_default_str();
    CLI::Option* distance =
        sub->add_option("--distance", run_distance,
                        "length of the stitched run [m]: as many gait cycles as it takes (default "
                        "one full rotation of the boom, 2 pi Rx)")
            ->capture_default_str();
    CLI::Option* duration = sub->add_option(
        "--duration", run_duration, "length of the stitched run [s], instead of --distance");
    CLI::Option* cycles = sub->add_option(
        "--cycles", run_cycles, "full gait cycles in the stitched run, instead of --distance");
    distance->excludes(duration)->excludes(cycles);
    duration->excludes(cycles);
    sub->add_option("--rate", pipe.rate_hz, "controller export rate [Hz]")->capture_default_str();
    add_touchdown_options(sub, pipe.touchdown);
    sub->add_flag("--json", json, "print the JSON summary as one line at the end");
    add_visuals_flags(sub);
    if (std::string(name) == "pipeline") {
      sub->add_flag("--no-search", no_search, "skip the BWE search; use algorithms 1-3's order");
      sub->add_flag("--no-simulate", no_simulate,
                    "do not replay commands.csv in MuJoCo at the end");
      sub->add_option("--search-nodes", pipe.search_nodes, "N of the BWE search")
          ->capture_default_str();
      sub->add_option(
             "--search-max-iter", pipe.search_max_iterations,
             "Ipopt iteration limit of each setup's BWE stage (a setup that hits it is skipped)")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub->add_option("--search-max-seconds", pipe.search_max_seconds,
                      "Ipopt CPU-time limit of each setup's BWE stage [s]")
          ->capture_default_str()
          ->check(CLI::PositiveNumber);
      sub->add_option("--seeds", pipe.seeds, "seeded restarts")->capture_default_str();
      sub->add_option("--seed", pipe.seed, "base seed of the restarts")->capture_default_str();
      sub->add_option("--threads", pipe.threads, "restart threads")->capture_default_str();
      sub->add_option("--seed-fraction", pipe.seed_fraction,
                      "restart perturbation, a fraction of each state's range")
          ->capture_default_str();
      sub->add_option("--select", pipe.selection,
                      "best-solution rule: a category A-H, or weighted:A=1,B=1,...")
          ->capture_default_str();
    }
  }
  double top_start = 2.0, top_step = 0.5, top_resolution = 0.1;
  int top_nodes = 50;
  CLI::App* topspeed = app.add_subcommand(
      "topspeed",
      "highest steady speed: raise the speed until the gait is infeasible, then bisect");
  topspeed->add_option("--start", top_start, "first speed [m/s]")->capture_default_str();
  topspeed->add_option("--step", top_step, "speed increase [m/s]")->capture_default_str();
  topspeed->add_option("--resolution", top_resolution, "bisection resolution [m/s]")
      ->capture_default_str();
  topspeed->add_option("--nodes,-N", top_nodes, "N of the Radau-2 gait")->capture_default_str();
  topspeed->add_option("--max-iter", max_iter, "Ipopt iteration limit per stage")
      ->capture_default_str();
  topspeed->add_flag("--json", json, "print one line of JSON with the result");
#ifdef BALEKA_HAS_MUJOCO
  baleka::sim::SimulateRequest simulate;
  add_visuals_flags(baleka::sim::add_simulate_subcommand(app, simulate));
#endif
  std::string rotor_inertia = "reflected";
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    sub->add_option("--rotor-inertia", rotor_inertia,
                    "reflected (N_GR^2 I, the physical rotor) or printed (eq. 8's N_GR I, to "
                    "compare with the dissertation)")
        ->check(CLI::IsMember({"reflected", "printed"}))
        ->capture_default_str();
  const std::string first = argc > 1 ? argv[1] : "";
  const std::vector<std::string> commands = {"high-drop",  "low-drop", "leg-rotation",
                                             "gait",       "pipeline", "accelerate",
                                             "decelerate", "stitch",   "topspeed"};
  if (!first.empty() && first[0] != '-' && first != "simulate" &&
      std::find(commands.begin(), commands.end(), first) == commands.end()) {
    std::cerr << "error: unknown subcommand '" << argv[1]
              << "' (expected high-drop, low-drop, leg-rotation, gait, pipeline, accelerate, "
                 "decelerate, stitch, topspeed or simulate; see --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  visuals.messages_to_stderr = json;  // with --json, stdout holds the JSON only
  try {
    const std::string name = app.get_subcommands().front()->get_name();
    baleka::Parameters parameters;
    parameters.reflected_rotor_inertia = rotor_inertia == "reflected";
    gait.parameters = pipe.parameters = parameters;
    if (locomotion.count(name)) {
      pipe.max_iterations = max_iter;
      pipe.acceleration.feasibility_max_iterations = feasibility_iter;
      pipe.deceleration.feasibility_max_iterations = feasibility_iter;
      if (name != "pipeline") {
        pipe.search = false;
        pipe.seeds = 0;
        pipe.acceleration_phase = name != "decelerate";
        pipe.deceleration_phase = name != "accelerate";
        pipe.stitch = name == "stitch";
      }
      if (no_search) pipe.search = false;
      // The acceleration's TT and strides follow the speed class unless given.
      const baleka::TransitionOptions setup = baleka::acceleration_setup(pipe.speed);
      CLI::App* sub = locomotion[name];
      using Kind = baleka::RunLength::Kind;
      pipe.run_length = sub->count("--duration") ? baleka::RunLength{Kind::duration, run_duration}
                        : sub->count("--cycles")
                            ? baleka::RunLength{Kind::cycles, static_cast<double>(run_cycles)}
                            : baleka::RunLength{Kind::distance, run_distance};
      pipe.run_length.check();
      if (sub->count("--accel-duration") == 0) pipe.acceleration.duration = setup.duration;
      if (sub->count("--accel-strides") == 0) pipe.acceleration.strides = setup.strides;
      const baleka::PipelineResult r = baleka::run_pipeline(pipe, std::cout);
      if (json) std::cout << r.summary.dump() << std::endl;
      if (!r.ok) {
        std::cerr << "error: " << r.failure << "; no results written\n";
        return 1;
      }
#ifdef BALEKA_HAS_MUJOCO
      // The result in MuJoCo, last (docs/simulation.md).
      if (name == "pipeline" && !no_simulate && !pipe.out_dir.empty()) {
        baleka::sim::SimulateRequest run;
        run.commands = pipe.out_dir + "/commands.csv";
        run.out = pipe.out_dir;
        try {
          baleka::sim::run_simulate(run, parameters, std::cout);
        } catch (const collo::Error& e) {
          std::cerr << "error: simulate: " << e.what() << " (the pipeline's outputs are written)\n";
          return 1;
        }
      }
#endif
      if (!pipe.out_dir.empty())
        baleka::write_visuals(pipe.out_dir, parameters, visuals, std::cout);
      return 0;
    }
#ifdef BALEKA_HAS_MUJOCO
    if (name == "simulate") {
      baleka::sim::run_simulate(simulate, parameters, std::cout);
      if (!simulate.out.empty())
        baleka::write_visuals(simulate.out, parameters, visuals, std::cout);
      return 0;
    }
#endif
    if (name == "topspeed") {
      COLLO_CHECK(top_start > 0 && top_step > 0 && top_resolution > 0,
                  "topspeed needs --start, --step and --resolution > 0");
      const collo::IpoptOptions ipopt = baleka::ipopt_options(max_iter);
      // A speed holds if its gait solves with the contact order and setup (TT, body height) of
      // its speed class, or, at a running speed, with the other running class's: algorithm 2's
      // order stops at 1.75 m/s, the fast class's reaches further. Each solve starts from the
      // closest solved gait of the same class (a continuation), else from the kinematic guess.
      using baleka::SpeedClass;
      std::map<double, std::pair<SpeedClass, collo::Solution>> solved_gaits;
      const auto solve_with = [&](double v, SpeedClass cls) {
        baleka::GaitOptions o = baleka::radau_setup(baleka::class_speed(cls), top_nodes);
        o.parameters = parameters;
        o.speed = v;
        baleka::use_dissertation_order(o, cls);
        const collo::Solution* guess = nullptr;
        double guess_speed = 0;
        for (const auto& [speed, entry] : solved_gaits)
          if (entry.first == cls && (!guess || std::abs(speed - v) < std::abs(guess_speed - v))) {
            guess = &entry.second;
            guess_speed = speed;
          }
        const char* order_name = cls == SpeedClass::walk  ? "walking"
                                 : cls == SpeedClass::run ? "1.5 m/s"
                                                          : "4.0 m/s";
        baleka::GaitResult r;
        try {
          r = baleka::solve_gait(o, ipopt, guess);
        } catch (const collo::Error& e) {
          // E.g. the 1.5 m/s class's TT of 0.7 s carries a fast guess past the boom's reach.
          std::printf("%.3f m/s, %s order: not solvable from this setup: %s\n", v, order_name,
                      e.what());
          std::fflush(stdout);
          return false;
        }
        std::printf("%.3f m/s, %s order: %s", v, order_name, baleka::stage_summary(r).c_str());
        if (guess) std::printf(" (from the %.3f m/s gait)", guess_speed);
        std::printf("\n");
        std::fflush(stdout);
        if (r.final.success()) solved_gaits[v] = {cls, r.final};
        return r.final.success();
      };
      const auto feasible = [&](double v) {
        const SpeedClass own = baleka::speed_class(v);
        if (solve_with(v, own)) return true;
        return own != SpeedClass::walk &&
               solve_with(v, own == SpeedClass::run ? SpeedClass::fast_run : SpeedClass::run);
      };
      // Raise the speed until a gait fails, then bisect between the last solved speed (or
      // start - step, if the first fails) and the failed one. Only a speed that was solved is
      // reported. A failure is any status but Solve_Succeeded: the result is the highest speed
      // this solver reaches, a lower bound on what the model can do.
      double solved = 0, low = std::max(0.0, top_start - top_step), bad = 0;
      for (double v = top_start; v < 20; v += top_step) {
        if (!feasible(v)) {
          bad = v;
          break;
        }
        solved = low = v;
      }
      COLLO_CHECK(bad > 0, "no failing speed below 20 m/s");
      while (bad - low > top_resolution) {
        const double mid = 0.5 * (low + bad);
        if (feasible(mid)) {
          solved = low = mid;
        } else {
          bad = mid;
        }
      }
      if (solved == 0) {
        std::cerr << "error: no speed solved (the first failure was at " << bad << " m/s)\n";
        return 1;
      }
      std::printf("top speed: %.3f m/s (the gait at %.3f m/s did not solve)\n", solved, bad);
      if (json)
        std::cout << nlohmann::json{{"top_speed", solved}, {"failed_at", bad}}.dump() << std::endl;
      return 0;
    }
    if (name == "gait") {
      gait.tableau = collo::integrator_from_name(integrator);
      const int N = gait.nodes;
      // TT and the body-height bound follow the speed class as in algorithms 1-3 (at 4 m/s a
      // 0.7 s guess would carry x_b past the boom's reach, where asin(x_b / R_x) is undefined).
      const baleka::GaitOptions setup = baleka::radau_setup(gait.speed, N);
      if (gait_cmd->count("--duration") == 0) gait.duration = setup.duration;
      gait.min_body_height = setup.min_body_height;
      gait.periodic_body = !legs_only_periodicity;
      COLLO_CHECK(gait_schedule == "none" || gait_schedule == "dissertation",
                  "--schedule '" << gait_schedule << "' (expected none or dissertation)");
      if (gait_schedule == "dissertation") {
        baleka::use_dissertation_order(gait, baleka::speed_class(gait.speed));
      }
      collo::IpoptOptions ipopt = baleka::ipopt_options(max_iter, print_level);
      const auto apply = [](collo::IpoptOptions& ipopt, const std::vector<std::string>& settings) {
        for (const std::string& setting : settings) {
          const auto eq = setting.find('=');
          COLLO_CHECK(eq != std::string::npos, "--ipopt '" << setting << "' (expected name=value)");
          const std::string key = setting.substr(0, eq), val = setting.substr(eq + 1);
          char* end = nullptr;
          const double number = std::strtod(val.c_str(), &end);
          if (end && *end == '\0' && !val.empty()) {
            if (val.find_first_of(".eE") == std::string::npos)
              ipopt.integer_options[key] = static_cast<int>(number);
            else
              ipopt.numeric_options[key] = number;
          } else {
            ipopt.string_options[key] = val;
          }
        }
      };
      apply(ipopt, ipopt_settings);
      collo::IpoptOptions ipopt2 = ipopt;
      apply(ipopt2, ipopt2_settings);
      const auto r = baleka::solve_gait(gait, ipopt, nullptr, &ipopt2);
      for (const auto& [label, stage] :
           {std::pair{"stage 1 (J_GP)", &r.penalty}, std::pair{"stage 2 (J_GP + J_T)", &r.final}})
        std::printf("%-22s %s, %d iterations, objective %.6g, %.2f s (%.2f s in collo)\n", label,
                    stage->solver_status.c_str(), stage->iterations, stage->objective,
                    stage->solve_seconds, stage->eval_seconds);
      std::printf("t[N] = %.4f s\n", r.final.final_time());
      for (const collo::Solution* st : {&r.penalty, &r.final})
        if (!st->worst_violation.empty())
          std::printf("worst violation: %s\n", st->worst_violation.c_str());
      for (const collo::Solution* st : {&r.penalty, &r.final}) {
        const auto& e = st->evaluations;
        std::printf(
            "evals: f %ld/%.3fs  grad %ld/%.3fs  g %ld/%.3fs  jac %ld/%.3fs  hess %ld/%.3fs\n",
            e.objective_calls, e.objective_seconds, e.gradient_calls, e.gradient_seconds,
            e.constraints_calls, e.constraints_seconds, e.jacobian_calls, e.jacobian_seconds,
            e.hessian_calls, e.hessian_seconds);
      }
      if (r.final.success()) {
        const baleka::Metrics m = baleka::metrics_of(baleka::detail::gait_model(gait), r.final);
        std::printf("%s\n%s\n", baleka::table_header().c_str(), baleka::table_row(1, m).c_str());
        if (json) {
          nlohmann::json j = stage_json(r.final);
          j["metrics"] = baleka::metrics_json(m);
          j["penalty_stage"] = stage_json(r.penalty);
          std::cout << j.dump() << std::endl;
        }
      }
      if (!r.final.success()) {
        std::cerr << "error: the solver ended with " << r.final.solver_status
                  << "; no trajectory written\n";
        return 1;
      }
      if (!out.empty()) {
        const baleka::Model model = baleka::detail::gait_model(gait);
        baleka::write_solution_csv(out, model, r.final);
        baleka::write_visuals(out, model.parameters(), visuals, std::cout);
      }
      return 0;
    }
    const baleka::Task task = name == "high-drop"  ? baleka::Task::high_drop
                              : name == "low-drop" ? baleka::Task::low_drop
                                                   : baleka::Task::leg_rotation;
    const baleka::Model model(parameters);
    baleka::ProblemOptions options;
    options.tableau = collo::integrator_from_name(integrator);
    options.nodes = nodes > 0 ? nodes : baleka::setup_of(task).nodes;
    COLLO_CHECK(nodes >= 0, "--nodes is " << nodes << " (expected N >= 1)");
    options.fixed_steps = fixed_steps;
    const auto r =
        baleka::solve_task(model, task, options, baleka::ipopt_options(max_iter, print_level));
    const collo::Solution& s = r.final;
    if (json) {
      nlohmann::json j = stage_json(s);
      j["task"] = name;
      j["integrator"] = integrator;
      j["nodes"] = options.nodes;
      j["variables"] = s.variables;
      j["constraints"] = s.constraints;
      j["penalty_stage"] = stage_json(r.penalty);
      if (task == baleka::Task::low_drop && s.success()) {
        const baleka::Impact im = baleka::impact_of(model, s);
        j["impact"] = {
            {"touchdown_time", im.touchdown_time},    {"peak_GRF_y", im.peak_grf_y},
            {"peak_GRF_y_10ms", im.peak_grf_y_10ms},  {"impulse", im.impulse},
            {"impact_seconds", im.impact_seconds},    {"body_speed_before", im.body_speed_before},
            {"body_speed_after", im.body_speed_after}};
      }
      std::cout << j.dump() << std::endl;
    } else {
      for (const auto& [label, stage] :
           {std::pair{"stage 1 (J_GP)", &r.penalty}, std::pair{"stage 2 (J_GP + J_T)", &r.final}})
        std::printf("%-22s %s, %d iterations, objective %.6g, %.2f s (%.2f s in collo)\n", label,
                    stage->solver_status.c_str(), stage->iterations, stage->objective,
                    stage->solve_seconds, stage->eval_seconds);
      std::printf("size                   %d variables, %d constraints, t[N] = %.4f s\n",
                  s.variables, s.constraints, s.final_time());
      for (const collo::Solution* st : {&r.penalty, &r.final})
        if (!st->worst_violation.empty())
          std::printf("worst violation: %s\n", st->worst_violation.c_str());
      if (task == baleka::Task::low_drop && s.success()) {
        const baleka::Impact im = baleka::impact_of(model, s);
        std::printf(
            "impact                 touchdown at %.4f s, GRF_y peak %.1f N per foot (10 ms mean "
            "%.1f N), impulse %.3f N s (both feet), Y_b' %.3f -> %.3f m/s over %.1f ms\n",
            im.touchdown_time, im.peak_grf_y, im.peak_grf_y_10ms, im.impulse, im.body_speed_before,
            im.body_speed_after, 1e3 * im.impact_seconds);
      }
    }
    if (!s.success()) {
      std::cerr << "error: the solver ended with " << s.solver_status
                << "; no trajectory written\n";
      return 1;
    }
    if (!out.empty()) {
      baleka::write_solution_csv(out, model, s);
      baleka::write_visuals(out, model.parameters(), visuals, std::cout);
    }
    return 0;
  } catch (const collo::Error& e) {
    std::cerr << "error: " << e.what() << '\n';
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << '\n';
  }
  return 2;
}
