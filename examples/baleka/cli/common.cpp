// SPDX-License-Identifier: MIT
// The option groups and outputs that several `baleka` subcommands share (command.hpp).

#include <iostream>
#include <map>

#include "../../common/example_cli.hpp"
#include "baleka_report.hpp"
#include "command.hpp"

namespace baleka::cli {

Parameters Common::parameters() const {
  Parameters p;
  p.reflected_rotor_inertia = rotor_inertia == "reflected";
  p.plan_motor_friction = plan_motor_friction;
  p.plan_torque_headroom = torque_headroom;
  p.plan_friction_margin = friction_margin;
  return p;
}

void add_visuals_flags(CLI::App* sub, VisualsOptions& visuals) {
  sub->add_flag(
      "--no-plots", [&visuals](std::int64_t) { visuals.plots = false; },
      "do not write the plots (PNG, SVG) beside the outputs");
  sub->add_flag(
      "--no-animation", [&visuals](std::int64_t) { visuals.animation = false; },
      "do not write animation.html beside the outputs");
}

void add_touchdown_options(CLI::App* sub, TouchdownLimits& limits) {
  sub->add_option("--touchdown-speed", limits.max_foot_speed,
                  "largest downward foot speed before each scheduled stance [m/s] (default: no "
                  "limit)")
      ->check(examples::positive());
  sub->add_option("--grf-rate", limits.max_grf_rate,
                  "largest rate of change of GRF_y between collocation points [N/s] (default: no "
                  "limit)")
      ->check(examples::positive());
}

void add_mpcc_options(CLI::App* sub, Mpcc& mpcc, Homotopy& homotopy) {
  const std::map<std::string, Mpcc> names{{"homotopy", Mpcc::homotopy}, {"penalty", Mpcc::penalty}};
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

void add_shared_options(CLI::App* sub, Common& common, bool plan_options) {
  sub->add_option("--rotor-inertia", common.rotor_inertia,
                  "reflected (N_GR^2 I, the physical rotor) or printed (eq. 8's N_GR I, to "
                  "compare with the dissertation)")
      ->check(CLI::IsMember({"reflected", "printed"}))
      ->capture_default_str();
  examples::add_check_only_flag(*sub, common.check_only);
  examples::add_resource_options(*sub);  // --time-limit, --memory-limit
  if (!plan_options) return;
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

void write_outputs(const std::string& out, const Model& model, const collo::Solution& s,
                   const Common& c) {
  if (out.empty()) return;
  write_solution_csv(out, model, s);
  write_visuals(out, model.parameters(), c.visuals, std::cout);
}

int checked(const Common& c) {
  std::cout << examples::check_only_report(*c.app);
  return examples::kExitSolved;
}

int solver_failed(const collo::Solution& s) {
  std::cerr << "error: the solver ended with " << s.solver_status << "; no trajectory written\n";
  return examples::kExitSolverFailed;
}

}  // namespace baleka::cli
