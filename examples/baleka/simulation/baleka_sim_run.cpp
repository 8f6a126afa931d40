// SPDX-License-Identifier: MIT
// `baleka simulate` (baleka_sim_cli.hpp).

#include <cmath>
#include <collo/atomic_file.hpp>
#include <collo/error.hpp>
#include <filesystem>
#include <iomanip>
#include <limits>

#include "../../common/file_checks.hpp"
#include "baleka_sim_cli.hpp"
#include "baleka_sim_lqr.hpp"

namespace baleka::sim {

void SimulateRequest::check() const {
  parse_variant(variant);
  COLLO_CHECK(!commands.empty() || !write_model.empty(),
              "simulate needs --commands FILE (or --write-model FILE.xml)");
  if (!commands.empty()) {
    examples::check_input_file("--commands", commands);
    COLLO_CHECK(!out.empty(), "simulate needs --out DIR");
    examples::check_output_directory("--out", out);
  }
  COLLO_CHECK(!(options.from_plan && no_plan),
              "--from-plan needs the plan (stitched.csv); it excludes --no-plan");
  if (!plan.empty()) {
    COLLO_CHECK(!no_plan, "--plan '" << plan << "' and --no-plan exclude each other");
    examples::check_input_file("--plan", plan);
  }
  if (!write_model.empty()) examples::check_output_file("--write-model", write_model);
  const double dt = options.model.timestep;
  // The commands come at 1 kHz: at least one MuJoCo step per command, and below 1 us a run of
  // a few seconds takes hours.
  COLLO_CHECK(std::isfinite(dt) && dt >= 1e-6 && dt <= 1e-3,
              "--timestep is " << dt << " s (expected 1e-6 .. 1e-3 s)");
  for (const auto& [gain, name] :
       {std::pair{options.controller.kp, "--kp"}, std::pair{options.controller.kd, "--kd"}})
    COLLO_CHECK(std::isfinite(gain) && gain >= 0,
                name << " is " << gain << " (expected finite, >= 0)");
  const Controller kind = parse_controller(controller);
  COLLO_CHECK(gains.empty() || kind == Controller::lqr,
              "--gains '" << gains << "' needs --controller lqr");
  if (!gains.empty()) examples::check_input_file("--gains", gains);
  COLLO_CHECK(!(kind == Controller::lqr && no_plan),
              "--controller lqr needs the plan (stitched.csv); it excludes --no-plan");
  COLLO_CHECK(std::isfinite(options.sensor_noise) && options.sensor_noise >= 0 &&
                  options.sensor_noise <= 0.1,
              "--sensor-noise is " << options.sensor_noise << " (expected 0 .. 0.1 rad or m)");
  COLLO_CHECK(options.sensor_noise == 0 || noise_seed_given,
              "--sensor-noise " << options.sensor_noise
                                << " needs --noise-seed N (so that the run can be repeated)");
  COLLO_CHECK(std::isfinite(delay_ms) && delay_ms >= 0 && delay_ms <= 100,
              "--delay-ms is " << delay_ms << " (expected 0 .. 100 ms)");
  for (const auto& [weight, name] :
       {std::pair{lqr.body_y, "--lqr-height"}, std::pair{lqr.angle, "--lqr-angle"},
        std::pair{lqr.angle_rate, "--lqr-rate"}, std::pair{lqr.torque, "--lqr-torque"}})
    COLLO_CHECK(std::isfinite(weight) && weight > 0 && weight < 1e6,
                name << " is " << weight << " (expected > 0)");
  const double scale = options.model.motor_friction_scale;
  COLLO_CHECK(std::isfinite(scale) && scale >= 0 && scale <= 100,
              "--motor-friction-scale is " << scale << " (expected finite, 0 .. 100)");
  COLLO_CHECK(!(no_motor_friction && scale != 1.0),
              "--motor-friction-scale " << scale << " and --no-motor-friction exclude each other");
  for (const auto& [seconds, name] :
       {std::pair{options.hold_after, "--hold"}, std::pair{duration, "--duration"}})
    COLLO_CHECK(std::isfinite(seconds) && seconds <= 3600,
                name << " is " << seconds << " s (expected finite, at most 3600 s)");
}

Headline run_simulate(SimulateRequest r, const Parameters& p, std::ostream& log) {
  namespace fs = std::filesystem;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.check();
  r.options.model.variant = parse_variant(r.variant);
  if (r.no_motor_friction) r.options.model.motor_friction = false;
  if (r.pyramidal_cone) r.options.model.elliptic_cone = false;
  const std::string mjcf = make_mjcf(p, r.options.model);
  if (r.commands.empty()) {
    collo::write_atomically(r.write_model, [&](std::ostream& out) { out << mjcf; });
    log << "wrote " << r.write_model << '\n';
    return {nan, nan, nan, nan, false};
  }
  // Every input is read and checked before anything is written.
  const Commands commands = read_commands(r.commands);
  std::optional<Plan> plan;
  if (!r.no_plan) {
    std::string plan_path = r.plan;
    if (plan_path.empty()) {
      const fs::path beside = fs::path(r.commands).parent_path() / "stitched.csv";
      if (fs::exists(beside)) plan_path = beside.string();
    }
    if (!plan_path.empty()) plan = read_plan(plan_path);
  }
  log << "simulate: " << commands.rows() << " commands from " << r.commands << " on the "
      << r.variant << (plan ? ", plan " + plan->path : ", no plan") << '\n';
  r.options.duration = r.duration;
  r.options.delay = 1e-3 * r.delay_ms;
  r.options.controller.kind = parse_controller(r.controller);
  std::optional<TrackingGains> gains;
  if (r.options.controller.kind == Controller::lqr) {
    COLLO_CHECK(plan, "--controller lqr needs the plan: no stitched.csv beside '"
                          << r.commands << "' (give --plan FILE)");
    if (!r.gains.empty()) {
      gains = read_gains(r.gains);
      check_gains_match(*gains, commands);
    } else {
      // The gains know the motors' friction the simulated motors have (smoothed, as in plans).
      Parameters model = p;
      model.plan_motor_friction = r.options.model.motor_friction;
      model.motor_coulomb_friction *= r.options.model.motor_friction_scale;
      model.motor_viscous_friction *= r.options.model.motor_friction_scale;
      gains = tracking_gains(model, commands, *plan, r.lqr);
    }
    if (!r.options.model.motor_friction) r.options.controller.friction_compensation = false;
    r.options.controller.gains = &*gains;
    log << "simulate: LQR gains at " << gains->K.size() << " commands in " << std::fixed
        << std::setprecision(1) << gains->seconds << " s" << std::defaultfloat << '\n';
  }
  if (!r.options.progress)
    r.options.progress = [&log](const std::string& s) { log << "simulate: " << s << std::endl; };
  const SimulationResult result = simulate(p, r.options, commands, plan ? &*plan : nullptr);
  const std::string summary = summary_json(p, r.options, result, commands, plan ? &*plan : nullptr);
  std::error_code ec;
  fs::create_directories(r.out, ec);
  COLLO_CHECK(fs::is_directory(r.out), "cannot create output directory '" << r.out << "'");
  write_sim_csv(result, (fs::path(r.out) / "sim.csv").string());
  if (gains) write_gains_csv(*gains, (fs::path(r.out) / "gains.csv").string());
  collo::write_atomically((fs::path(r.out) / "sim_summary.json").string(),
                          [&](std::ostream& out) { out << summary; });
  if (!r.write_model.empty())
    collo::write_atomically(r.write_model, [&](std::ostream& out) { out << mjcf; });
  const Headline h = headline(p, result, commands, plan ? &*plan : nullptr, r.options);
  log << std::fixed << std::setprecision(3) << "simulated (" << r.variant << "): mean speed "
      << h.mean_speed << " m/s against " << h.planned_speed << " planned; body-height error RMS "
      << h.height_rms << " m, max " << h.height_max << " m; " << (h.fell ? "FELL" : "upright")
      << "; " << result.simulated_seconds << " s in " << result.wall_seconds << " s wall\n"
      << std::defaultfloat;
  return h;
}

}  // namespace baleka::sim
