// SPDX-License-Identifier: MIT
#pragma once
// Feedback from the plan's own linearisation (docs/simulation.md, "The LQR controller"): at each
// 1 kHz command, collo's model about the plan's state, with the five-bar closures and the feet
// the plan has on the ground held by their constraints, is linearised, discretised over the
// millisecond (collo::control::zero_order_hold) and given to the time-varying Riccati recursion
// (collo::control::time_varying_lqr). The controller then applies
//
//   u = u_ff + K_k (x_plan(t_k) - x),   clipped by the motor line,
//
// x the 24 states in collo's coordinates (q, qd). This header does not include the model's
// templates; baleka_sim_lqr.cpp does.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "baleka_sim.hpp"

namespace baleka::sim {

/// The LQR's weights, by Bryson's rule: each state's or torque's largest acceptable deviation.
struct LqrWeights {
  double body_x = 0.05;          ///< x_b [m]: the robot keeps to the plan's place on the circle
  double body_y = 0.01;          ///< y_b [m]: the height error target of 6.5
  double angle = 0.05;           ///< each link angle [rad]
  double deflection = 0.005;     ///< each sole's D [m]
  double body_rate = 0.1;        ///< x_b', y_b' [m/s]
  double angle_rate = 1.0;       ///< each link's rate [rad/s]
  double deflection_rate = 1.0;  ///< D' [m/s]
  double torque = 10.0;          ///< each motor [N m]
};

/// A foot counts as in stance in the plan while its point is below this height [m].
inline constexpr double kPlanStanceHeight = 1e-3;

/// The gains at the commands' times.
struct TrackingGains {
  Eigen::VectorXd t;                            ///< the commands' times [s]
  std::vector<Eigen::Matrix<double, 4, 24>> K;  ///< per command: u = u_ff + K (x_plan - x)
  std::vector<std::string> stance;              ///< per command: "A", "B", "AB" or "-"
  double seconds = 0;                           ///< time taken to compute them [s]
};

/// The plan's continuous linearisation at state x (24) and torques u (4): xdot = A x + B u of
/// collo's model with the closures and the feet in `stance` ({A, B}) held; qdd by solving
/// [M J^T; J 0] with the constraint Jacobians by central differences of the ankle and foot
/// points, A and B by central differences of qdd.
void linearize_constrained(const Parameters& p, const Eigen::Matrix<double, 24, 1>& x,
                           const Eigen::Vector4d& u, const std::array<bool, 2>& stance,
                           Eigen::Matrix<double, 24, 24>& A, Eigen::Matrix<double, 24, 4>& B);

/// The constrained accelerations qdd of collo's model at (q, qd, u) with the closures and the
/// feet in `stance` held (the function linearize_constrained() differentiates).
Eigen::Matrix<double, 12, 1> constrained_acceleration(const Parameters& p,
                                                      const Eigen::Matrix<double, 24, 1>& x,
                                                      const Eigen::Vector4d& u,
                                                      const std::array<bool, 2>& stance);

/// The time-varying LQR gains along the plan at every command. Throws collo::Error when the
/// plan does not cover the commands' times or a weight is not positive.
TrackingGains tracking_gains(const Parameters& p, const Commands& commands, const Plan& plan,
                             const LqrWeights& w);

/// gains.csv: t, stance, then K_<motor>_<state> for the 4 motors x 24 states (the plan's state
/// names), one row per command, written atomically.
void write_gains_csv(const TrackingGains& g, const std::string& path);

/// gains.csv read back (write_gains_csv()'s columns, in that order); every defect (a missing or
/// unknown column, a short row, a non-number, NaN, time not increasing, an unknown stance)
/// throws collo::Error naming the file and line.
TrackingGains read_gains(const std::string& path);

/// Throws collo::Error unless `g` has one gain per command at the commands' times (to 1 us).
void check_gains_match(const TrackingGains& g, const Commands& commands);

}  // namespace baleka::sim
