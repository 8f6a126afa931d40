// SPDX-License-Identifier: MIT
#pragma once
// Baleka II in MuJoCo (dissertation chapter 6): the model generated from Parameters as MJCF, the
// motors' PD loops (6.3.1), the impedance standby (6.4) and the replay of the pipeline's 1 kHz
// commands.csv, with the metrics of docs/simulation.md.
//
//   baleka::sim::SimulationOptions o;            // rig, Kp 250, Kd 4, defaults below
//   auto commands = baleka::sim::read_commands("out/commands.csv");
//   auto plan = baleka::sim::read_plan("out/stitched.csv");
//   auto result = baleka::sim::simulate(Parameters{}, o, commands, &plan);
//   baleka::sim::write_sim_csv(result, "sim/sim.csv");
//
// Collo's coordinates (baleka_model.hpp) are absolute link angles in the X-Y plane; MuJoCo's are
// the joints' relative angles in its x-z plane (X -> x, Y -> z, a positive angle turns about -y).
// With the planar variant q_collo = T q_mujoco exactly (relative_to_absolute()).
//
// This header does not include mujoco.h; baleka_sim_mujoco.hpp does, for the tests.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "baleka_parameters.hpp"

namespace baleka::sim {

enum class Variant {
  rig,    ///< the body carried by the boom (yaw and pitch hinges at the appendix A pivot)
  planar  ///< the body on x and y slides, no boom: collo's model with boom mass 0
};
/// "rig" or "planar"; anything else throws collo::Error.
Variant parse_variant(const std::string& name);
const char* variant_name(Variant v);

struct ModelOptions {
  Variant variant = Variant::rig;
  /// [s] MuJoCo's step, 20 per 1 kHz command: the headline metrics change by about 1 % at
  /// half of it (docs/simulation.md).
  double timestep = 5e-5;
  bool floor = true;         ///< ground contact (mu = Parameters::friction)
  bool sole_damping = true;  ///< the sole's D (B.23); off for the energy test
  bool closures = true;      ///< the five-bar closures as equality constraints
  /// MuJoCo's elliptic friction cone: the same mu in every sliding direction (the rig's walking
  /// direction turns through 360 deg per rotation); false: the pyramidal default, whose mu is
  /// 0.79 along its axes and 0.563 at 45 deg (docs/simulation.md, "Choices of MuJoCo").
  bool elliptic_cone = true;
  /// The motors' Coulomb and viscous friction at the hip hinges (Parameters, 7.1), times
  /// `motor_friction_scale`; false: frictionless motors, as the dissertation's Simscape model.
  bool motor_friction = true;
  double motor_friction_scale = 1.0;
  double contact_timeconst = 0.002;  ///< solref of the foot contact [s]
  double closure_timeconst = 0.002;  ///< solref of the closures [s]
  /// MuJoCo's impedance d of the closures (and the motors' dry friction) and of the foot
  /// contacts (solimp d d 0.001): a constraint enforces the share d of its acceleration at once,
  /// 1 - d of it is soft (docs/simulation.md, "Choices of MuJoCo").
  double closure_impedance = 0.9999;
  double contact_impedance = 0.95;
  /// An inactive connect of each sole to the world, for Mujoco::pin_foot() (the tests of the
  /// feet held in stance); off in the simulation, where the floor's contact holds them.
  bool foot_pins = false;
};

/// The MJCF text of the model (loadable by MuJoCo's own viewer).
std::string make_mjcf(const Parameters& p, const ModelOptions& o);

/// The 12 x 12 matrix with q_collo = T q_mujoco for the planar variant (the links' absolute
/// angles are sums of the joints' relative angles; x, y, deflections map 1:1).
Eigen::MatrixXd relative_to_absolute();

/// The five-bar closed: the lower links' absolute angles (ll, lr) that close a leg whose upper
/// links are at ul, ur: the ankle below the knees, or with `near_ll` the branch whose LL angle
/// is nearer it (unwrapped to it). Throws if the knees are too far apart.
std::pair<double, double> close_leg(const Parameters& p, double ul, double ur,
                                    double near_ll = std::numeric_limits<double>::quiet_NaN());

// ------------------------------------------------------------------------------ input files
/// The pipeline's commands.csv: t, phase, pos_/vel_ of ULA URA ULB URB, torque_ of the same.
struct Commands {
  std::string path;
  Eigen::VectorXd t;
  Eigen::MatrixXd position;        ///< rows x 4 [rad], the upper links' angles (motor order below)
  Eigen::MatrixXd velocity;        ///< rows x 4 [rad/s]
  Eigen::MatrixXd torque;          ///< rows x 4 [N m], feed-forward
  std::vector<std::string> phase;  ///< per row
  int rows() const { return static_cast<int>(t.size()); }
};
/// Motor order of Commands and of the simulated torques: ULA, URA, ULB, URB.
inline constexpr const char* kMotorNames[4] = {"ULA", "URA", "ULB", "URB"};

/// Reads commands.csv; every defect (missing file, missing or unknown column, short row,
/// non-number, NaN, time not increasing) throws collo::Error naming the file and line.
Commands read_commands(const std::string& path);

/// The plan: the pipeline's stitched.csv (t, phase, the 24 states, the 4 torques).
struct Plan {
  std::string path;
  Eigen::VectorXd t;
  Eigen::MatrixXd x;  ///< rows x 24: q (collo order) then qd
  std::vector<std::string> phase;
  int rows() const { return static_cast<int>(t.size()); }
  /// The plan's state at time s (linear between rows, held outside).
  Eigen::VectorXd state_at(double s) const;
};
Plan read_plan(const std::string& path);

// ------------------------------------------------------------------------------ simulation
/// What drives the motors while the commands run.
enum class Controller {
  pd,  ///< each motor's PD of 6.3.1 about the commanded angle and rate, plus the feed-forward
  lqr  ///< the feed-forward plus the time-varying LQR on the whole state (baleka_sim_lqr.hpp)
};
/// "pd" or "lqr"; anything else throws collo::Error.
Controller parse_controller(const std::string& name);

struct TrackingGains;

struct ControllerOptions {
  Controller kind = Controller::pd;
  /// The LQR's gains at the commands' times (kind lqr; not owned).
  const TrackingGains* gains = nullptr;
  /// LQR: add the motors' friction at the planned rates to the feed-forward (for a plan made
  /// without it; `baleka simulate --plan-had-motor-friction` turns it off).
  bool friction_compensation = true;
  double kp = 250;  ///< motor PD (6.3.1) [N m/rad]
  double kd = 4;    ///< [N m s/rad]
  // Impedance standby (6.4, table 11).
  double r_des = 0.35, phi_des = 0;
  double kp_r = 600, kd_r = 60, kp_phi = 60, kd_phi = 6;
  /// Adds half the carried weight (TM g / 2, eq. 19's TM) to each leg's F_r: not in 6.4, whose
  /// P-only law sags by the load / Kp_r (about 0.07 m); off by default.
  bool weight_feedforward = false;
};

// ------------------------------------------------------------------------------ controller
/// The virtual leg of 6.4 (appendix C): r from the body centre to the foot of a closed leg with
/// upper links at ul, ur, and phi from the downward vertical (positive with the foot forward);
/// `near_ll` picks the five-bar's branch as close_leg() does.
Eigen::Vector2d virtual_leg(const Parameters& p, double ul, double ur,
                            double near_ll = std::numeric_limits<double>::quiet_NaN());
/// d(r, phi)/d(ul, ur) of virtual_leg(), by central differences (the standby's J, eq. 42).
Eigen::Matrix2d virtual_leg_jacobian(const Parameters& p, double ul, double ur,
                                     double near_ll = std::numeric_limits<double>::quiet_NaN());
/// A demanded torque limited by the motor line (eqs. 20-22: slope w -+ T_stall) and
/// |T| <= T_Des at output speed w [rad/s]; `saturated` (if given) says whether it was cut.
double motor_torque(const Parameters& p, double demand, double w, bool* saturated = nullptr);
/// The motor's PD law of 6.3.1: Kp (theta_cmd - theta) + Kd (w_cmd - w) + T_ff.
double pd_demand(const ControllerOptions& c, double position_command, double position,
                 double velocity_command, double velocity, double feed_forward);

struct SimulationOptions {
  ModelOptions model;
  ControllerOptions controller;
  /// The sequence of 6.5: unactuated rest from t = 0, impedance standby from `standby_start`,
  /// the commands from `commands_start`. With `from_plan` the run instead starts at the plan's
  /// first state and the commands at t = 0.
  bool from_plan = false;
  double standby_start = 3.0;
  double commands_start = 5.0;
  /// Simulated time after the commands end (the last command held) [s]; negative: none beyond
  /// --duration.
  double hold_after = 1.0;
  /// Total simulated time [s]; <= 0: commands_start + the commands' length + hold_after.
  double duration = 0;
  /// Standard deviation of the noise on every measured coordinate the controllers read [rad or
  /// m]; the rates get it divided by 0.01 s (a rate from a 10 ms filter). 0: exact state.
  double sensor_noise = 0;
  std::uint64_t noise_seed = 0;  ///< the noise's seed (reproducible runs)
  /// The torques computed at a command are applied this much later [s] (>= 0).
  double delay = 0;
  double fall_height = 0.15;      ///< the body below this height [m] counts as a fall
  double closure_broken = 0.005;  ///< closure error above this [m] counts as broken
  std::function<void(const std::string&)> progress;  ///< progress lines (may be empty)
};

/// One 1 kHz sample of the run.
struct Sample {
  double t;
  std::string phase;               ///< rest, standby, the commands' phase, hold
  Eigen::Matrix<double, 24, 1> x;  ///< collo's q and qd (rig: x_b = boom arc, y_b = height)
  Eigen::Vector4d motor_command, motor_velocity_command, feed_forward, torque;
  Eigen::Vector4d saturated;     ///< 1 where the limits cut the PD torque
  Eigen::Vector2d grf_y, grf_x;  ///< feet A, B, world vertical and forward [N]
  /// Feet A, B: the vertical force averaged over the physics steps of the millisecond that
  /// follows the sample (the impulse over 1 ms) [N]; the instant `grf_y` aliases a touchdown's
  /// spike, this converges with the timestep.
  Eigen::Vector2d grf_y_mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d closure_error;        ///< legs A, B [m]
  Eigen::Vector4d knee;                 ///< knee angles LA RA LB RB [rad]
  double boom_yaw = 0, boom_pitch = 0;  ///< rig [rad]
};

struct SimulationResult {
  std::vector<Sample> samples;
  double wall_seconds = 0;
  double simulated_seconds = 0;
  double commands_start = 0;  ///< sim time of the commands' first row
  std::string variant;
  double timestep = 0;
};

SimulationResult simulate(const Parameters& p, const SimulationOptions& o, const Commands& commands,
                          const Plan* plan);

/// sim.csv: t, phase, the 24 states under the plan's names, cmd_/velcmd_/ff_/torque_/sat_ per
/// motor, GRF_yA GRF_xA GRF_yB GRF_xB, closure_A closure_B, knee_*, boom_yaw, boom_pitch.
void write_sim_csv(const SimulationResult& r, const std::string& path);

/// The metrics of docs/simulation.md as JSON text.
std::string summary_json(const Parameters& p, const SimulationOptions& o, const SimulationResult& r,
                         const Commands& commands, const Plan* plan);

/// The headline of a summary: mean speed reached against planned over the commands, and the
/// body-height RMS error against the plan (NaN without a plan).
struct Headline {
  double planned_speed, mean_speed, height_rms, height_max;
  bool fell;
};
Headline headline(const Parameters& p, const SimulationResult& r, const Commands& commands,
                  const Plan* plan, const SimulationOptions& o);

}  // namespace baleka::sim
