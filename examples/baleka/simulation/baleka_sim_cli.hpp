// SPDX-License-Identifier: MIT
#pragma once
// `baleka simulate`: the subcommand's options (CLI11) and its run (baleka_sim_run.cpp).

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

#include "baleka_sim.hpp"
#include "baleka_sim_lqr.hpp"

namespace baleka::sim {

struct SimulateRequest {
  std::string commands;            ///< commands.csv
  std::string plan;                ///< stitched.csv; empty: the one beside commands.csv, if any
  bool no_plan = false;            ///< ignore any plan
  bool no_motor_friction = false;  ///< --no-motor-friction
  bool pyramidal_cone = false;     ///< --pyramidal-cone
  std::string controller = "pd";   ///< --controller
  std::string gains;               ///< --gains: gains.csv to use instead of computing them
  bool noise_seed_given = false;   ///< --noise-seed was given
  double delay_ms = 0;             ///< --delay-ms
  LqrWeights lqr;                  ///< --lqr-*
  std::string variant = "rig";
  double duration = 0;      ///< <= 0: the commands' length (plus the sequence and the hold)
  std::string out;          ///< output directory of sim.csv and sim_summary.json
  std::string write_model;  ///< write the MJCF here
  SimulationOptions options;

  /// Every option checked before any work (run_simulate() calls it first): the variant, the
  /// files (--commands and --plan readable, --out and --write-model writable), the timestep,
  /// gains and times; the messages name the options (docs/input-checks.md).
  void check() const;
};

/// Runs a request: reads and checks every input before anything is written, simulates, writes
/// sim.csv and sim_summary.json (atomically) and prints the headline. Bad input throws
/// collo::Error. Returns the headline (NaN fields when there was nothing to simulate).
Headline run_simulate(SimulateRequest request, const Parameters& p, std::ostream& log);

/// The subcommand and its options, filling `r`.
inline CLI::App* add_simulate_subcommand(CLI::App& app, SimulateRequest& r) {
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "replay commands.csv in MuJoCo through the motors' PD loops (dissertation chapter 6)");
  sub->add_option("--commands", r.commands, "the pipeline's 1 kHz commands.csv");
  sub->add_option("--plan", r.plan,
                  "the plan to compare with (default: stitched.csv beside commands.csv)");
  sub->add_flag("--no-plan", r.no_plan, "compare with no plan");
  sub->add_option("--variant", r.variant, "rig (the boom) or planar (x/y slides, no boom)")
      ->capture_default_str();
  sub->add_option("--duration", r.duration,
                  "simulated seconds (default: rest, standby, the commands and a 1 s hold)");
  sub->add_option("--out", r.out, "output directory for sim.csv and sim_summary.json");
  sub->add_option("--write-model", r.write_model, "write the generated MJCF to this file");
  sub->add_option("--timestep", r.options.model.timestep, "MuJoCo's timestep [s]")
      ->capture_default_str();
  sub->add_option("--kp", r.options.controller.kp, "motor PD Kp [N m/rad]")->capture_default_str();
  sub->add_option("--kd", r.options.controller.kd, "motor PD Kd [N m s/rad]")
      ->capture_default_str();
  sub->add_flag("--from-plan", r.options.from_plan,
                "start at the plan's first state with the commands at t = 0 (no rest, standby)");
  sub->add_flag("--standby-feedforward", r.options.controller.weight_feedforward,
                "add half the weight to each leg's radial force in the standby (not in 6.4)");
  sub->add_option("--hold", r.options.hold_after, "seconds simulated after the commands end")
      ->capture_default_str();
  sub->add_flag("--no-motor-friction", r.no_motor_friction,
                "frictionless motors (default: 7.1's 1 N m Coulomb and 1.2 N m s/rad at the hips)");
  sub->add_option("--motor-friction-scale", r.options.model.motor_friction_scale,
                  "the motors' friction times this (>= 0)")
      ->capture_default_str();
  sub->add_option("--controller", r.controller,
                  "pd (each motor's PD of 6.3.1) or lqr (the time-varying LQR from the plan's "
                  "linearisation, gains.csv beside sim.csv)")
      ->capture_default_str();
  sub->add_option("--gains", r.gains,
                  "with --controller lqr: the gains.csv to use (default: computed from the plan)");
  sub->add_option("--sensor-noise", r.options.sensor_noise,
                  "noise on every measured coordinate [rad or m] (rates: it / 0.01 s); needs "
                  "--noise-seed")
      ->capture_default_str();
  sub->add_option_function<std::uint64_t>(
      "--noise-seed",
      [&r](std::uint64_t seed) {
        r.options.noise_seed = seed;
        r.noise_seed_given = true;
      },
      "seed of the sensor noise");
  sub->add_option("--lqr-height", r.lqr.body_y,
                  "LQR: the body height error weighed as acceptable (Bryson) [m]")
      ->capture_default_str();
  sub->add_option("--lqr-angle", r.lqr.angle,
                  "LQR: the link angle error weighed as acceptable [rad]")
      ->capture_default_str();
  sub->add_option("--lqr-rate", r.lqr.angle_rate,
                  "LQR: the link rate error weighed as acceptable [rad/s]")
      ->capture_default_str();
  sub->add_option("--lqr-torque", r.lqr.torque, "LQR: the torque weighed as acceptable [N m]")
      ->capture_default_str();
  sub->add_option("--delay-ms", r.delay_ms, "the torques are applied this much later [ms]")
      ->capture_default_str();
  sub->add_flag("--pyramidal-cone", r.pyramidal_cone,
                "MuJoCo's pyramidal friction cone (default: elliptic, mu the same in every "
                "direction)");
  return sub;
}

}  // namespace baleka::sim
