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
// subcommand's options map onto the library's options, and its run_* function calls the
// library. Option groups that several subcommands share are declared once, below.
//
// Exit codes: 0 solved; 1 the solver did not reach its optimal status (no result is written);
// 2 bad input.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/example_cli.hpp"
#include "../common/ipopt_registered.hpp"
#include "baleka_pipeline.hpp"
#include "baleka_study.hpp"
#include "baleka_sweep.hpp"
#include "baleka_tasks.hpp"
#include "baleka_topspeed.hpp"
#include "baleka_visuals.hpp"
#ifdef BALEKA_HAS_MUJOCO
#include "baleka_sim_cli.hpp"
#endif
#ifdef BALEKA_HAS_MPI
#include "baleka_sweep_mpi.hpp"
#endif

namespace {

using examples::kExitBadInput;
using examples::kExitSolved;
using examples::kExitSolverFailed;

// ------------------------------------------------------------------ shared option groups
/// What every subcommand shares: --json, the pictures and the robot's rotor inertia.
struct Common {
  bool json = false;
  bool check_only = false;         ///< --check-only: check every option, report, exit 0
  const CLI::App* app = nullptr;   ///< for --check-only's report
  baleka::VisualsOptions visuals;  ///< plots and animation of every run (baleka_visuals.hpp)
  std::string rotor_inertia = "reflected";
  bool plan_motor_friction = false;
  double torque_headroom = 0, friction_margin = 0;

  baleka::Parameters parameters() const {
    baleka::Parameters p;
    p.reflected_rotor_inertia = rotor_inertia == "reflected";
    p.plan_motor_friction = plan_motor_friction;
    p.plan_torque_headroom = torque_headroom;
    p.plan_friction_margin = friction_margin;
    return p;
  }
};

void add_visuals_flags(CLI::App* sub, baleka::VisualsOptions& visuals) {
  sub->add_flag(
      "--no-plots", [&visuals](std::int64_t) { visuals.plots = false; },
      "do not write the plots (PNG, SVG) beside the outputs");
  sub->add_flag(
      "--no-animation", [&visuals](std::int64_t) { visuals.animation = false; },
      "do not write animation.html beside the outputs");
}

void add_touchdown_options(CLI::App* sub, baleka::TouchdownLimits& limits) {
  sub->add_option("--touchdown-speed", limits.max_foot_speed,
                  "largest downward foot speed before each scheduled stance [m/s] (default: no "
                  "limit)")
      ->check(examples::positive());
  sub->add_option("--grf-rate", limits.max_grf_rate,
                  "largest rate of change of GRF_y between collocation points [N/s] (default: no "
                  "limit)")
      ->check(examples::positive());
}

void add_rotor_option(CLI::App* sub, std::string& rotor_inertia) {
  sub->add_option("--rotor-inertia", rotor_inertia,
                  "reflected (N_GR^2 I, the physical rotor) or printed (eq. 8's N_GR I, to "
                  "compare with the dissertation)")
      ->check(CLI::IsMember({"reflected", "printed"}))
      ->capture_default_str();
}

/// How the complementarity is solved without a contact order (baleka_solve.hpp, Mpcc).
void add_mpcc_options(CLI::App* sub, baleka::Mpcc& mpcc, baleka::Homotopy& homotopy) {
  const std::map<std::string, baleka::Mpcc> names{{"homotopy", baleka::Mpcc::homotopy},
                                                  {"penalty", baleka::Mpcc::penalty}};
  sub->add_option("--mpcc", mpcc,
                  "without a contact order: homotopy (the products' bound eps driven down to "
                  "1e-6 over warm-started solves) or penalty (one solve at 1e-6)")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->default_str("homotopy");
  sub->add_option("--homotopy", homotopy.bounds,
                  "the homotopy's bounds eps, decreasing, comma-separated (the last is GP_max)")
      ->delimiter(',')
      ->default_str("1e-2,1e-3,1e-4,1e-5,1e-6");
  sub->add_option("--homotopy-step-iter", homotopy.step_max_iterations,
                  "Ipopt iterations of each homotopy step but the last")
      ->capture_default_str();
}

void add_max_iter(CLI::App* sub, int& max_iter) {
  examples::add_max_iter_option(*sub, max_iter, "Ipopt iteration limit per stage");
}

void add_print_level(CLI::App* sub, int& print_level) {
  examples::add_print_level_option(*sub, print_level, "Ipopt print_level");
}

/// "<run's> below 2.75 m/s, else <fast run's>": a default that follows the speed class
/// (baleka_speed_class.hpp).
template <class Rule>
std::string by_class(Rule rule) {
  using baleka::SpeedClass;
  std::ostringstream s;
  s << rule(baleka::rules_of(SpeedClass::run)) << " below " << baleka::kFastRunSpeed
    << " m/s, else " << rule(baleka::rules_of(SpeedClass::fast_run));
  return s.str();
}
/// A duration as the help prints it: one decimal.
std::string seconds(double t) {
  return (std::ostringstream() << std::fixed << std::setprecision(1) << t).str();
}

/// The trajectory CSV and the pictures of a task or gait that solved.
void write_outputs(const std::string& out, const baleka::Model& model, const collo::Solution& s,
                   const Common& c) {
  if (out.empty()) return;
  baleka::write_solution_csv(out, model, s);
  baleka::write_visuals(out, model.parameters(), c.visuals, std::cout);
}

/// --check-only: every option passed its checks; print them as parsed and stop before any work.
int checked(const Common& c) {
  std::cout << examples::check_only_report(*c.app);
  return kExitSolved;
}

int solver_failed(const collo::Solution& s) {
  std::cerr << "error: the solver ended with " << s.solver_status << "; no trajectory written\n";
  return kExitSolverFailed;
}

// ------------------------------------------------------------------ validation tasks (5.2)
struct TaskCommand {
  baleka::Task task = baleka::Task::high_drop;
  std::string integrator = "radau2", out;
  int nodes = 0;  ///< 0: the dissertation's
  bool fixed_steps = false;
  int max_iter = 1000, print_level = 0;
};

void add_task(CLI::App& app, const char* name, TaskCommand& t, Common& c) {
  CLI::App* sub = app.add_subcommand(name, std::string("validation task ") + name);
  examples::add_integrator_option(*sub, t.integrator, "bwe, or radauK (K = 1..20)");
  examples::add_nodes_option(*sub, t.nodes, "mesh intervals N (default: the dissertation's)");
  examples::add_out_option(*sub, t.out);
  examples::add_json_flag(*sub, c.json);
  sub->add_flag("--fixed-steps", t.fixed_steps, "h = 1 at every node instead of h in [0.5, 1.2]");
  add_max_iter(sub, t.max_iter);
  add_print_level(sub, t.print_level);
  add_visuals_flags(sub, c.visuals);
}

int run_task(const TaskCommand& t, const Common& c) {
  // Every option before any work (docs/input-checks.md).
  COLLO_CHECK(t.nodes >= 0 && t.nodes <= baleka::kMaxNodes,
              "--nodes is " << t.nodes << " (expected N >= 1, at most " << baleka::kMaxNodes
                            << "; 0: the dissertation's)");
  baleka::check_ipopt_limits(t.max_iter, t.print_level);
  if (!t.out.empty()) examples::check_output_file("--out", t.out);
  const baleka::Model model(c.parameters());
  baleka::ProblemOptions options;
  options.tableau = collo::integrator_from_name(t.integrator);
  if (c.check_only) return checked(c);
  options.nodes = t.nodes > 0 ? t.nodes : baleka::setup_of(t.task).nodes;
  options.fixed_steps = t.fixed_steps;
  const baleka::StagedResult r =
      baleka::solve_task(model, t.task, options, baleka::ipopt_options(t.max_iter, t.print_level));
  const collo::Solution& s = r.final;
  const bool impact = t.task == baleka::Task::low_drop && s.success();
  if (c.json) {
    nlohmann::json j = baleka::stage_json(s);
    j["task"] = baleka::setup_of(t.task).name;
    j["integrator"] = t.integrator;
    j["nodes"] = options.nodes;
    j["variables"] = s.variables;
    j["constraints"] = s.constraints;
    j["penalty_stage"] = baleka::stage_json(r.penalty);
    if (impact) j["impact"] = baleka::impact_json(baleka::impact_of(model, s));
    std::cout << j.dump() << std::endl;
  } else {
    std::printf("%s", baleka::stage_lines(r).c_str());
    std::printf("size                   %d variables, %d constraints, t[N] = %.4f s\n", s.variables,
                s.constraints, s.final_time());
    std::printf("%s", baleka::worst_violations(r).c_str());
    if (impact) std::printf("%s", baleka::impact_line(baleka::impact_of(model, s)).c_str());
  }
  if (!s.success()) return solver_failed(s);
  write_outputs(t.out, model, s, c);
  return kExitSolved;
}

// ------------------------------------------------------------------ steady half gait (5.3.1)
struct GaitCommand {
  baleka::GaitOptions gait;
  std::string integrator = "radau2", schedule = "search", out;
  int search_setup = 2;  ///< table 4's setup of the order stage (schedule "search")
  int max_iter = 1000, print_level = 0;
  std::vector<std::string> ipopt, ipopt2;  ///< name=value
  bool legs_only_periodicity = false;
  std::string formulation = "lifted";  ///< lifted or differential (every solve of the command)
  CLI::App* sub = nullptr;
};

void add_gait(CLI::App& app, GaitCommand& g, Common& c) {
  CLI::App* sub = g.sub = app.add_subcommand("gait", "steady half gait (5.3.1)");
  baleka::GaitOptions& o = g.gait;
  sub->add_option("--speed", o.speed, "desired average speed [m/s]")->capture_default_str();
  sub->add_option("--duration", o.problem.duration,
                  "TT [s]; default algorithms 1-3's: " +
                      by_class([](const baleka::ClassRules& r) { return seconds(r.duration); }));
  sub->add_option("--knee-max", o.knee_max_deg, "maximum knee angle [deg]")->capture_default_str();
  examples::add_integrator_option(*sub, g.integrator, "bwe, or radauK");
  examples::add_nodes_option(*sub, o.problem.nodes, "N")->capture_default_str();
  sub->add_option("--schedule", g.schedule,
                  "the contact order: search (found first by table 4's BWE stage, --search-setup, "
                  "then fixed in the gait; algorithms 1-3's if that fails), dissertation "
                  "(algorithms 1-3's), or none (complementarity in the gait itself)")
      ->capture_default_str();
  sub->add_option("--search-setup", g.search_setup,
                  "table 4's setup whose BWE stage finds the order (--schedule search)")
      ->capture_default_str()
      ->check(examples::number_range(1, 5));
  examples::add_out_option(*sub, g.out);
  examples::add_json_flag(*sub, c.json);
  add_max_iter(sub, g.max_iter);
  add_print_level(sub, g.print_level);
  add_visuals_flags(sub, c.visuals);
  sub->add_option("--ipopt", g.ipopt, "extra Ipopt option name=value (repeatable)");
  sub->add_option("--ipopt2", g.ipopt2, "extra Ipopt option for stage 2 only");
  sub->add_option("--h-max", o.problem.h_max, "largest step scale h")->capture_default_str();
  sub->add_option("--h-guess", o.problem.h_guess, "initial step scale h of the guess")
      ->capture_default_str();
  sub->add_option("--transition-nodes", o.transition_nodes,
                  "nodes i = 1..n of the torque transition (eq. 36)")
      ->capture_default_str();
  add_touchdown_options(sub, o.problem.touchdown);
  add_mpcc_options(sub, o.mpcc, o.homotopy);
  sub->add_flag("--legs-only-periodicity", g.legs_only_periodicity,
                "eq. 35 as written: only the legs' states periodic, not y_b and the body's "
                "velocities (to compare with the dissertation)");
  sub->add_option("--formulation", g.formulation,
                  "how the dynamics enter the NLP: lifted (qdd variables with the residual rows, "
                  "the dissertation's) or differential (the defects call the forward dynamics "
                  "qdd = M(q)^-1 (-r(q, qd, 0, u, f)))")
      ->check(CLI::IsMember({"lifted", "differential"}))
      ->capture_default_str();
}

int run_gait(GaitCommand& g, const Common& c) {
  // With --json, stdout holds the JSON only: the text lines go to stderr.
  FILE* const text = c.json ? stderr : stdout;
  baleka::GaitOptions& gait = g.gait;
  // Every option before any work (docs/input-checks.md); gait.check() below has the rest.
  baleka::check_speed(gait.speed, "--speed");
  COLLO_CHECK(g.schedule == "search" || g.schedule == "none" || g.schedule == "dissertation",
              "--schedule '" << g.schedule << "' (expected search, dissertation or none)");
  // Options that the schedule would ignore are refused, not dropped.
  COLLO_CHECK(g.schedule == "search" || g.sub->count("--search-setup") == 0,
              "--search-setup " << g.search_setup << " needs --schedule search (--schedule "
                                << g.schedule << " searches no contact order)");
  COLLO_CHECK(g.schedule != "search" || g.ipopt2.empty(),
              "--ipopt2 with --schedule search: the gait with the found order is solved with "
              "--ipopt only, so --ipopt2 would be ignored (expected --schedule dissertation or "
              "none for --ipopt2)");
  baleka::check_ipopt_limits(g.max_iter, g.print_level);
  if (!g.out.empty()) examples::check_output_file("--out", g.out);
  gait.parameters = c.parameters();
  gait.problem.tableau = collo::integrator_from_name(g.integrator);
  // TT and the body-height bound follow the speed class as in algorithms 1-3 (at 4 m/s a 0.7 s
  // guess would carry x_b past the boom's reach, where asin(x_b / R_x) is undefined).
  const baleka::GaitOptions setup = baleka::gait_setup(gait.speed, gait.problem.nodes);
  if (g.sub->count("--duration") == 0) gait.problem.duration = setup.problem.duration;
  gait.min_body_height = setup.min_body_height;
  gait.problem.formulation = g.formulation == "differential" ? collo::Formulation::differential
                                                             : collo::Formulation::lifted;
  gait.periodic_body = !g.legs_only_periodicity;
  if (g.schedule == "dissertation") {
    // N first: the contact order is built for it (gait.check() below has the rest).
    COLLO_CHECK(gait.problem.nodes >= 2 && gait.problem.nodes <= baleka::kMaxNodes,
                "--nodes is " << gait.problem.nodes << " (expected N >= 2, at most "
                              << baleka::kMaxNodes << ")");
    baleka::use_dissertation_order(gait, baleka::speed_class(gait.speed));
  }
  gait.check();
  collo::IpoptOptions ipopt = baleka::ipopt_options(g.max_iter, g.print_level);
  examples::apply_checked_ipopt_settings(ipopt, g.ipopt, "--ipopt");
  collo::IpoptOptions ipopt2 = ipopt;
  examples::apply_checked_ipopt_settings(ipopt2, g.ipopt2, "--ipopt2");
  if (g.schedule == "search") {
    const baleka::SearchOptions search{.speed = gait.speed,
                                       .radau_nodes = gait.problem.nodes,
                                       .setups = {g.search_setup},
                                       .parameters = gait.parameters};
    (void)search.chosen_setups();  // checks the setup against the speed's table 4
  }
  if (c.check_only) return checked(c);
  baleka::StagedResult r;
  if (g.schedule == "search") {
    // The order first (5.3.1's search for one setup), then the gait with it fixed.
    const baleka::SearchOptions search{.speed = gait.speed,
                                       .radau_nodes = gait.problem.nodes,
                                       .setups = {g.search_setup},
                                       .mpcc = gait.mpcc,
                                       .homotopy = gait.homotopy,
                                       .parameters = gait.parameters};
    (void)search.chosen_setups();  // checks the setup against the speed's table 4
    const baleka::GaitOptions bwe = baleka::order_stage_setup(search, g.search_setup);
    collo::IpoptOptions search_ipopt = ipopt;
    search_ipopt.max_iter = std::min(ipopt.max_iter, baleka::kSearchMaxIterations);
    baleka::OrderThenGait found = baleka::solve_order_then_gait(bwe, gait, search_ipopt, ipopt);
    const collo::Solution& order = found.result.penalty;
    std::fprintf(text,
                 "contact order stage: table 4's setup %d (TT %.2f s, knees <= %.0f deg), Backward "
                 "Euler N = %d, %s: %s, %d iterations, %.1f s\n",
                 g.search_setup, bwe.problem.duration, bwe.knee_max_deg, search.nodes,
                 baleka::to_string(bwe.mpcc), order.solver_status.c_str(), order.iterations,
                 order.solve_seconds);
    if (found.result.final.success()) {
      gait = std::move(*found.gait);
      r = std::move(found.result);
      std::fprintf(text, "contact order from the search:\n  foot A %s\n  foot B %s\n",
                   baleka::schedule_string(*gait.problem.schedule_a).c_str(),
                   baleka::schedule_string(*gait.problem.schedule_b).c_str());
    } else {
      std::fprintf(text, "%s; using algorithms 1-3's contact order\n",
                   order.success() ? ("the gait with the found order ended with " +
                                      found.result.final.solver_status)
                                         .c_str()
                                   : ("the order stage ended with " + order.solver_status).c_str());
      baleka::use_dissertation_order(gait, baleka::speed_class(gait.speed));
      r = baleka::solve_gait(gait, ipopt, nullptr, &ipopt2);
    }
  } else {
    r = baleka::solve_gait(gait, ipopt, nullptr, &ipopt2);
  }
  std::fprintf(text, "%s", baleka::stage_lines(r).c_str());
  std::fprintf(text, "t[N] = %.4f s\n", r.final.final_time());
  std::fprintf(text, "%s%s", baleka::worst_violations(r).c_str(),
               baleka::evaluation_lines(r).c_str());
  if (!r.final.success()) return solver_failed(r.final);
  const baleka::Model model = baleka::detail::gait_model(gait);
  const baleka::Metrics m = baleka::metrics_of(model, r.final);
  std::fprintf(text, "%s\n%s\n", baleka::table_header().c_str(), baleka::table_row(1, m).c_str());
  if (c.json) {
    nlohmann::json j = baleka::stage_json(r.final);
    j["metrics"] = baleka::metrics_json(m);
    j["penalty_stage"] = baleka::stage_json(r.penalty);
    std::cout << j.dump() << std::endl;
  }
  write_outputs(g.out, model, r.final, c);
  return kExitSolved;
}

// ------------------------------------------------------------------ locomotion (5.3)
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

void add_locomotion(CLI::App& app, LocomotionCommand& l, Common& c) {
  const bool pipeline = l.name == "pipeline";
  const std::string help =
      pipeline
          ? "the whole locomotion job: contact-order search, Radau-2 transfer, seeded restarts, "
            "selection, acceleration, deceleration, stitch, controller export"
          : "a Radau-2 gait with the dissertation's contact order, then " + l.name;
  CLI::App* sub = l.sub = app.add_subcommand(l.name, help);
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
  if (!pipeline) return;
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

// ------------------------------------------------------------------ top speed
void add_topspeed(CLI::App& app, baleka::TopSpeedOptions& t, Common& c) {
  CLI::App* sub = app.add_subcommand(
      "topspeed",
      "highest steady speed: raise the speed until the gait is infeasible, then bisect");
  sub->add_option("--start", t.start, "first speed [m/s]")->capture_default_str();
  sub->add_option("--step", t.step, "speed increase [m/s]")->capture_default_str();
  sub->add_option("--resolution", t.resolution, "bisection resolution [m/s]")
      ->capture_default_str();
  examples::add_nodes_option(*sub, t.nodes, "N of the Radau-2 gait")->capture_default_str();
  add_max_iter(sub, t.max_iterations);
  examples::add_json_flag(*sub, c.json);
}

int run_topspeed(baleka::TopSpeedOptions& t, const Common& c) {
  t.parameters = c.parameters();
  if (c.check_only) {
    t.check();
    return checked(c);
  }
  FILE* const text = c.json ? stderr : stdout;
  const baleka::TopSpeed top = baleka::find_top_speed(t, c.json ? std::cerr : std::cout);
  if (top.solved == 0) {
    std::cerr << "error: no speed solved (the first failure was at " << top.failed << " m/s)\n";
    return kExitSolverFailed;
  }
  if (top.failed == 0)
    std::fprintf(text, "top speed: at least %.3f m/s, the highest speed a gait is set up for\n",
                 top.solved);
  else
    std::fprintf(text, "top speed: %.3f m/s (the gait at %.3f m/s did not solve)\n", top.solved,
                 top.failed);
  if (c.json)
    std::cout << nlohmann::json{{"top_speed", top.solved}, {"failed_at", top.failed}}.dump()
              << std::endl;
  return kExitSolved;
}

// ------------------------------------------------------------------ sweep (docs/sweep.md)
struct SweepCommand {
  baleka::sweep::SweepGrid grid;  ///< the options' values (applied over --tasks' when given)
  std::string tasks_file, out;
  bool overwrite = false;
  int parallel = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  double timeout = std::numeric_limits<double>::infinity();
  CLI::App* sub = nullptr;
};

void add_sweep(CLI::App& app, SweepCommand& s, Common& c) {
  CLI::App* sub = s.sub = app.add_subcommand(
      "sweep",
      "a grid of study tasks (speeds x setups x seeds x integrators x N) as independent solves, "
      "on this machine's cores or on MPI (mpirun -np R baleka sweep ...); one table of results");
  baleka::sweep::SweepGrid& g = s.grid;
  sub->add_option("--tasks", s.tasks_file,
                  "a JSON task file with the grid's axes and budgets (docs/sweep.md); options "
                  "given beside it replace its keys");  // checked by read_task_file
  sub->add_option("--speeds", g.speeds, "speeds [m/s], comma-separated")
      ->delimiter(',')
      ->default_str("1.5");
  sub->add_option("--setups", g.setups,
                  "setups, comma-separated: 0 is algorithms 1-3's order (no order stage), 1.. "
                  "table 4's (default: all of table 4's)")
      ->delimiter(',');
  sub->add_option("--seeds", g.seeds,
                  "guess seeds, comma-separated (0: the unperturbed kinematic guess)")
      ->delimiter(',')
      ->default_str("0");
  sub->add_option("--integrators", g.integrators,
                  "integrators of the order stage, comma-separated: bwe or radauK")
      ->delimiter(',')
      ->default_str("bwe");
  sub->add_option("--nodes", g.nodes, "N of the order stage, comma-separated")
      ->delimiter(',')
      ->default_str("100");
  sub->add_option("--mpcc", g.mpcc,
                  "how the order stage solves the complementarity, comma-separated: homotopy, "
                  "penalty")
      ->delimiter(',')
      ->default_str("homotopy");
  baleka::StudyBudgets& b = g.budgets;
  sub->add_option("--order-max-iter", b.order_max_iterations,
                  "Ipopt iterations of the order stage's last (or only) solve")
      ->capture_default_str();
  sub->add_option("--homotopy", b.homotopy.bounds,
                  "the homotopy's bounds eps, decreasing, comma-separated (the last is GP_max)")
      ->delimiter(',')
      ->default_str("1e-2,1e-3,1e-4,1e-5,1e-6");
  sub->add_option("--homotopy-step-iter", b.homotopy.step_max_iterations,
                  "Ipopt iterations of each homotopy step but the last")
      ->capture_default_str();
  sub->add_option("--max-iter", b.max_iterations,
                  "Ipopt iterations of the gait and each acceleration stage")
      ->capture_default_str();
  sub->add_option("--gait-nodes", b.gait_nodes, "N of the Radau-2 gait")->capture_default_str();
  sub->add_option(
         "--seed-jitter", b.seed_jitter,
         "a seeded guess's stances: each end moved by up to this fraction of the half gait")
      ->capture_default_str();
  sub->add_flag(
      "--no-acceleration", [&b](std::int64_t) { b.acceleration = false; },
      "skip each task's acceleration step");
  const std::map<std::string, baleka::Cost> costs{
      {"penalty", baleka::Cost::penalty}, {"penalty_and_torque", baleka::Cost::penalty_and_torque}};
  sub->add_option("--order-cost", b.order_cost,
                  "the order stage's cost: penalty (J_GP, the dissertation's search) or "
                  "penalty_and_torque (J_GP + J_T)")
      ->transform(CLI::CheckedTransformer(costs, CLI::ignore_case))
      ->default_str("penalty");
  sub->add_option("--out", s.out,
                  "output directory: results.jsonl (appended as tasks end; a sweep killed "
                  "halfway resumes from it), then sweep.csv and sweep.json")
      ->required()
      ->check(examples::non_empty_path());
  sub->add_flag("--overwrite", s.overwrite,
                "discard the results already in --out instead of resuming them");
  sub->add_option("--parallel", s.parallel,
                  "without MPI: tasks solved at once, each in its own process (default: the "
                  "machine's cores); under mpirun each rank solves one task at a time")
      ->capture_default_str()
      ->check(examples::number_range(1, 256));
  sub->add_option("--task-timeout", s.timeout,
                  "wall-clock limit of each task [s]; a task past it is killed and recorded as "
                  "timed_out, the sweep goes on (default: none)")
      ->check(examples::positive_finite());
  examples::add_json_flag(*sub, c.json, "print a JSON summary as one line at the end");
}

/// The grid: the task file's values, then the options given on the command line.
baleka::sweep::SweepGrid sweep_grid(const SweepCommand& s, const Common& c) {
  baleka::sweep::SweepGrid g;
  if (!s.tasks_file.empty()) baleka::sweep::read_task_file(s.tasks_file, g);
  const auto given = [&](const char* name) { return s.sub->count(name) > 0; };
  const baleka::sweep::SweepGrid& o = s.grid;
  if (given("--speeds")) g.speeds = o.speeds;
  if (given("--setups")) g.setups = o.setups;
  if (given("--seeds")) g.seeds = o.seeds;
  if (given("--integrators")) g.integrators = o.integrators;
  if (given("--nodes")) g.nodes = o.nodes;
  if (given("--mpcc")) g.mpcc = o.mpcc;
  if (given("--order-max-iter")) g.budgets.order_max_iterations = o.budgets.order_max_iterations;
  if (given("--homotopy")) g.budgets.homotopy.bounds = o.budgets.homotopy.bounds;
  if (given("--homotopy-step-iter"))
    g.budgets.homotopy.step_max_iterations = o.budgets.homotopy.step_max_iterations;
  if (given("--max-iter")) g.budgets.max_iterations = o.budgets.max_iterations;
  if (given("--gait-nodes")) g.budgets.gait_nodes = o.budgets.gait_nodes;
  if (given("--seed-jitter")) g.budgets.seed_jitter = o.budgets.seed_jitter;
  if (given("--no-acceleration")) g.budgets.acceleration = false;
  if (given("--order-cost")) g.budgets.order_cost = o.budgets.order_cost;
  if (given("--rotor-inertia") || s.tasks_file.empty()) g.rotor_inertia = c.rotor_inertia;
  g.check();
  return g;
}

/// The table once every task has a row, and the summary.
int finish_sweep(const std::string& out, const nlohmann::json& identity,
                 const baleka::sweep::ResultsLog& log, std::size_t total, const Common& c) {
  // With --json, stdout holds the JSON only: the text lines go to stderr.
  FILE* const text = c.json ? stderr : stdout;
  std::vector<baleka::sweep::SweepRow> rows;
  int ok = 0, not_run = 0;
  for (const auto& [index, row] : log.rows()) {
    rows.push_back(row);
    ok += row.ok();
    not_run += row.run_status != "ok";
  }
  if (rows.size() != total) {
    std::cerr << "error: " << rows.size() << " of " << total
              << " tasks have a row; no table written (run the same command again to resume)\n";
    return kExitSolverFailed;
  }
  baleka::sweep::write_table(out, identity, rows);
  std::fprintf(text,
               "sweep: %zu tasks, %d ok (the gait and the acceleration solved), %d whose process "
               "failed (crash, timeout, exception)\ntable: %s/sweep.csv, %s/sweep.json\n",
               total, ok, not_run, out.c_str(), out.c_str());
  if (c.json)
    std::cout << nlohmann::json{{"tasks", total},
                                {"ok", ok},
                                {"process_failures", not_run},
                                {"csv", out + "/sweep.csv"},
                                {"json", out + "/sweep.json"}}
                     .dump()
              << std::endl;
  return kExitSolved;
}

int run_sweep(const SweepCommand& s, const Common& c, const char* argv0) {
  FILE* const text = c.json ? stderr : stdout;
  // Every option before any work (docs/input-checks.md).
  const baleka::sweep::SweepGrid grid = sweep_grid(s, c);
  const std::vector<baleka::StudyTask> tasks = grid.tasks();
  const nlohmann::json identity = baleka::sweep::grid_identity(grid);
  examples::check_output_directory("--out", s.out);
  if (c.check_only) return checked(c);
  const auto record = [&](baleka::sweep::ResultsLog& log) {
    return [&log, text, total = tasks.size()](const baleka::sweep::SweepRow& row) {
      log.append(row);
      std::fprintf(text, "%s\n",
                   baleka::sweep::progress_line(row, log.rows().size(), total).c_str());
      std::fflush(text);
    };
  };
  const auto pending_of = [&](const baleka::sweep::ResultsLog& log) {
    std::vector<int> pending;
    for (int i = 0; i < static_cast<int>(tasks.size()); ++i)
      if (!log.has(i)) pending.push_back(i);
    if (log.resumed() > 0)
      std::fprintf(text, "sweep: resuming %s: %zu of %zu tasks already have a row\n",
                   log.path().c_str(), log.resumed(), tasks.size());
    return pending;
  };
#ifdef BALEKA_HAS_MPI
  if (baleka::sweep::launched_by_mpi()) {
    MPI_Init(nullptr, nullptr);
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {  // examples/baleka/CMakeLists.txt: libmpi must come before MUMPS
      std::cerr << "error: MPI_Init did not initialise Open MPI (another library's MPI_Init, "
                   "e.g. sequential MUMPS's dummy, was bound first; expected libmpi linked "
                   "before Ipopt)\n";
      return kExitSolverFailed;
    }
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    const std::string exe = baleka::sweep::self_executable(argv0);
    int code = kExitSolved;
    std::unique_ptr<baleka::sweep::ResultsLog> log;
    if (rank == 0) {
      try {
        log = std::make_unique<baleka::sweep::ResultsLog>(s.out, identity, s.overwrite);
      } catch (const collo::Error& e) {
        std::cerr << "error: " << e.what() << '\n';
        code = kExitBadInput;
      }
    }
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (code == kExitSolved) {
      try {
        if (rank == 0) {
          std::fprintf(text, "sweep: %zu tasks on %d MPI ranks (one task per rank at a time)\n",
                       tasks.size(), ranks);
          baleka::sweep::coordinate(ranks, exe, pending_of(*log), tasks, grid, s.timeout,
                                    record(*log));
          code = finish_sweep(s.out, identity, *log, tasks.size(), c);
        } else {
          baleka::sweep::work(rank, exe, s.timeout);
        }
      } catch (const std::exception& e) {
        std::cerr << "error: rank " << rank << ": " << e.what() << '\n';
        MPI_Abort(MPI_COMM_WORLD, kExitSolverFailed);
      }
    }
    MPI_Finalize();
    return code;
  }
#else
  COLLO_CHECK(!baleka::sweep::launched_by_mpi(),
              "this baleka was built without MPI, so under mpirun or srun every rank would run "
              "the whole sweep into the same --out (expected: run it without a launcher, or "
              "build with libopenmpi-dev installed and COLLO_WITH_MPI=ON; docs/sweep.md)");
#endif
  (void)argv0;
  baleka::sweep::ResultsLog log(s.out, identity, s.overwrite);
  const std::vector<int> pending = pending_of(log);
  std::fprintf(text, "sweep: %zu tasks on this machine, %d at a time\n", tasks.size(), s.parallel);
  std::fflush(text);
  baleka::sweep::run_local(pending, tasks, grid, s.parallel, s.timeout, record(log));
  return finish_sweep(s.out, identity, log, tasks.size(), c);
}

/// The hidden per-task child of an MPI rank: one task's spec in, its outcome out on a pipe.
struct SweepTaskCommand {
  std::string spec;
  int result_fd = 3;
};

void add_sweep_task(CLI::App& app, SweepTaskCommand& t) {
  CLI::App* sub = app.add_subcommand("sweep-task", "one task of a sweep (internal)");
  sub->group("");  // hidden: `baleka sweep` starts it
  sub->add_option("--spec", t.spec, "the task as JSON")->required();
  sub->add_option("--result-fd", t.result_fd, "where the outcome goes")->capture_default_str();
}

int run_sweep_task(const SweepTaskCommand& t, const Common& c) {
  nlohmann::json spec;
  try {
    spec = nlohmann::json::parse(t.spec);
  } catch (const nlohmann::json::exception& e) {
    throw collo::Error("--spec is not JSON (" + examples::printable(e.what()) +
                       "; expected the task object that baleka sweep writes)");
  }
  COLLO_CHECK(spec.is_object(), "--spec is a JSON " << spec.type_name()
                                                    << " (expected the task object that baleka "
                                                       "sweep writes)");
  if (c.check_only) return checked(c);
  const std::string reply = baleka::sweep::child_reply(spec).dump() + "\n";
  std::size_t done = 0;
  while (done < reply.size()) {
    const ssize_t n = ::write(t.result_fd, reply.data() + done, reply.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      std::cerr << "error: --result-fd " << t.result_fd << ": cannot write the task's outcome ("
                << std::strerror(errno) << ")\n";
      return kExitSolverFailed;
    }
    done += static_cast<std::size_t>(n);
  }
  return kExitSolved;
}

const std::vector<std::string> kCommands = {"high-drop", "low-drop",   "leg-rotation", "gait",
                                            "pipeline",  "accelerate", "decelerate",   "stitch",
                                            "topspeed",  "sweep",      "sweep-task"};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Baleka II validation tasks (dissertation 5.2) by direct collocation"};
  app.require_subcommand(1);
  Common common;
  std::map<std::string, TaskCommand> tasks;
  for (const auto& [name, task] : {std::pair{"high-drop", baleka::Task::high_drop},
                                   std::pair{"low-drop", baleka::Task::low_drop},
                                   std::pair{"leg-rotation", baleka::Task::leg_rotation}}) {
    tasks[name].task = task;
    add_task(app, name, tasks[name], common);
  }
  GaitCommand gait;
  add_gait(app, gait, common);
  std::map<std::string, LocomotionCommand> locomotion;
  for (const char* name : {"pipeline", "accelerate", "decelerate", "stitch"}) {
    locomotion[name].name = name;
    add_locomotion(app, locomotion[name], common);
  }
  baleka::TopSpeedOptions topspeed;
  add_topspeed(app, topspeed, common);
  SweepCommand sweep;
  add_sweep(app, sweep, common);
  SweepTaskCommand sweep_task;
  add_sweep_task(app, sweep_task);
#ifdef BALEKA_HAS_MUJOCO
  baleka::sim::SimulateRequest simulate;
  add_visuals_flags(baleka::sim::add_simulate_subcommand(app, simulate), common.visuals);
#endif
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    add_rotor_option(sub, common.rotor_inertia);
    examples::add_check_only_flag(*sub, common.check_only);
    examples::add_resource_options(*sub);  // --time-limit, --memory-limit
    // The sweep's tasks and the simulation do not take it (the simulation's motors always have
    // their friction unless --no-motor-friction).
    const std::string& name = sub->get_name();
    if (name != "sweep" && name != "sweep-task" && name != "simulate") {
      sub->add_flag("--plan-motor-friction", common.plan_motor_friction,
                    "plan with the motors' friction (7.1: 1 N m Coulomb, smoothed over 0.05 "
                    "rad/s, and 1.2 N m s/rad viscous; docs/baleka.md, \"Motor friction\")");
      sub->add_option("--torque-headroom", common.torque_headroom,
                      "plan with |T| and the motor line this much inside the motor's [N m], "
                      "for the feedback (0 .. 30)")
          ->check(examples::number_range(0.0, 29.0))
          ->capture_default_str();
      sub->add_option("--friction-margin", common.friction_margin,
                      "plan with mu this much below the ground's 0.8 (0 .. 0.7)")
          ->check(examples::number_range(0.0, 0.7))
          ->capture_default_str();
    }
  }

  const std::string first = argc > 1 ? argv[1] : "";
  if (!first.empty() && first[0] != '-' && first != "simulate" &&
      std::find(kCommands.begin(), kCommands.end(), first) == kCommands.end()) {
    std::cerr << "error: unknown subcommand '" << argv[1]
              << "' (expected high-drop, low-drop, leg-rotation, gait, pipeline, accelerate, "
                 "decelerate, stitch, topspeed, sweep or simulate; see --help)\n";
    return kExitBadInput;
  }
  // Every numeric option, the simulation's too: one strict parser (strict_number.hpp).
  examples::strict_numbers(app);
  // Every path option given as '' is refused (the --out of examples::add_out_option already).
  examples::non_empty_paths(
      app, {"--out", "--tasks", "--commands", "--plan", "--gains", "--write-model", "--spec"});
  common.app = &app;
  return examples::parse_and_run(app, argc, argv, [&] {
    common.visuals.messages_to_stderr = common.json;  // with --json, stdout holds the JSON only
    const std::string name = app.get_subcommands().front()->get_name();
    if (tasks.count(name)) return run_task(tasks[name], common);
    if (name == "gait") return run_gait(gait, common);
    if (locomotion.count(name)) return run_locomotion(locomotion[name], common);
    if (name == "topspeed") return run_topspeed(topspeed, common);
    if (name == "sweep") return run_sweep(sweep, common, argv[0]);
    if (name == "sweep-task") return run_sweep_task(sweep_task, common);
#ifdef BALEKA_HAS_MUJOCO
    if (name == "simulate") {
      const baleka::Parameters parameters = common.parameters();
      if (common.check_only) {
        simulate.check();
        return checked(common);
      }
      // The output directory is this run's until it ends (its files and the pictures): a
      // second simulate on the same --out is refused at once, as a pipeline's is.
      simulate.check();
      std::optional<collo::PathLock> lock;
      if (!simulate.commands.empty()) lock.emplace(simulate.out, "--out");
      baleka::sim::run_simulate(simulate, parameters, std::cout);
      if (!simulate.out.empty())
        baleka::write_visuals(simulate.out, parameters, common.visuals, std::cout);
      return kExitSolved;
    }
#endif
    return kExitBadInput;
  });
}
