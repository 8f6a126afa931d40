// SPDX-License-Identifier: MIT
#pragma once
// Baleka II's physical parameters. Sources: the dissertation (cited by table and equation) and,
// where it leaves a dimension out, the values listed with their reasons in docs/baleka.md.

#include <cmath>
#include <numbers>

#include <collo/error.hpp>

namespace baleka {

struct Link {
  double mass;          ///< [kg]
  double length;        ///< joint to joint [m]
  double com_distance;  ///< proximal joint to CoM [m]
  double inertia;       ///< about the CoM [kg m^2]
};

struct Parameters {
  // Table 9 (masses, inertias); lengths unrounded (docs/baleka.md, "Choices").
  double body_mass = 5.76;                        ///< body with motors [kg]
  Link upper{0.15, 0.1745, 0.04114, 0.0006};      ///< UL and UR links
  Link lower_left{0.35, 0.300, 0.1322, 0.004};    ///< LL links
  Link lower_right{0.50, 0.2955, 0.1904, 0.007};  ///< LR links (the foot is rigid on it)
  double sfoot_mass = 0.01;                       ///< sliding foot sole at the contact point [kg]

  // Boom (Table 9, appendix A); geometry from docs/baleka.md.
  double boom_mass = 2.47;             ///< [kg]
  double boom_inertia = 1.95;          ///< about its CoM, pitch and yaw [kg m^2]
  double boom_radius_x = 2.575;        ///< pivot to body CoM, horizontal swing (L_boom_x + L_x) [m]
  double boom_radius_y = 2.493;        ///< pivot to body CoM, pitch (L_boom_y + L_y) [m]
  double boom_pivot_height = 0.101;    ///< L_y_offset [m]
  double boom_com_from_pivot = 1.149;  ///< along the boom from its pitch hinge [m]
  /// Body height at which the robot's plane is vertical on the rig, and at which the boom's
  /// geometry below is taken [m] (the standby height of 6.4).
  double boom_upright_height = 0.35;
  /// Fraction of the boom's pitch radius within which appendix A's pitch asin((y_b - y0) / Ry) is
  /// used (the yaw is the arc length x_b / Rx, valid at every x_b).
  double boom_valid_fraction = 0.8;

  // Motors (tables 2-3, eqs. 8, 20-22).
  double gear_ratio = 9.0;           ///< N_GR
  double rotor_inertia = 181877e-9;  ///< [kg m^2] (181877 g mm^2)
  /// true: the rotor spins at N_GR times its link's rate and stores 1/2 I (N_GR w)^2, a reflected
  /// inertia N_GR^2 I (docs/baleka.md, "Rotor inertia"); false: eq. 8 as printed, N_GR I (9 times
  /// smaller), to compare with the dissertation.
  bool reflected_rotor_inertia = true;
  double torque_limit = 30.0;      ///< T_Des [N m]
  double rated_torque = 15.0;      ///< T_rated [N m]
  double rated_speed_rpm = 222.0;  ///< output speed at rated torque [rpm]
  double supply_voltage = 24.0;    ///< [V]
  double kv = 100.0;               ///< [rpm/V], motor side
  /// The motors' friction (7.1: 1 N m Coulomb from the motor tests, B = 1.2 N m s/rad from the
  /// two points of its torque-speed line), as torques at the hip joints the motors drive.
  double motor_coulomb_friction = 1.0;  ///< [N m]
  double motor_viscous_friction = 1.2;  ///< [N m s/rad]
  /// true: the optimiser's model has the motor friction too, its Coulomb part smoothed as
  /// Fc tanh(w / w_s) (docs/baleka.md, "Motor friction"); false (default): the plans ignore it.
  bool plan_motor_friction = false;
  double motor_friction_smoothing = 0.05;  ///< w_s [rad/s]
  /// Margins the plans keep for the feedback and the ground (issue 31; 0: none): the optimiser
  /// bounds |T| by torque_limit less the headroom and moves the motor line in by it, and plans
  /// with mu less the friction margin. The simulation keeps the physical torque_limit and mu.
  double plan_torque_headroom = 0.0;  ///< [N m]
  double plan_friction_margin = 0.0;  ///< [-]

  // Hip and foot geometry (not in the dissertation; docs/baleka.md).
  double hip_half_spacing = 0.06;                        ///< XB0 [m]
  double hip_drop = 0.00836;                             ///< YB0 [m]
  double foot_length = 0.0425;                           ///< L_foot [m]
  double foot_angle = 135.0 * std::numbers::pi / 180.0;  ///< theta_foot [rad]
  double ankle_offset = 0.0;                             ///< theta_offset [rad]

  // Foot and ground (4.1, 5.1.3-5.1.4).
  double foot_stiffness = 1e4;   ///< K [N/m]
  double foot_damping = 1e3;     ///< D [N s/m]
  double max_deflection = 0.01;  ///< |Delta| bound [m]
  double friction = 0.8;         ///< mu

  double knee_min = 10.0 * std::numbers::pi / 180.0;   ///< [rad]
  double knee_max = 170.0 * std::numbers::pi / 180.0;  ///< [rad]
  double gravity = 9.81;                               ///< [m/s^2]

  /// Mass of body, links and feet [kg] (8.08 with table 9).
  double robot_mass() const {
    return body_mass + 2 * (2 * upper.mass + lower_left.mass + lower_right.mass + sfoot_mass);
  }
  /// TM of eqs. 19 and 30: the robot plus the half of the boom it carries [kg] (9.315; the GRF
  /// bound 915.3 N of table 5 implies 9.33).
  double total_mass() const { return robot_mass() + 0.5 * boom_mass; }
  /// The boom's pitch at the upright height [rad] (appendix A, A.3).
  double boom_upright_pitch() const {
    return std::asin((boom_upright_height - boom_pivot_height) / boom_radius_y);
  }
  /// The pitch hinge's radial distance from the yaw axis [m]: the body is Rx from the yaw axis
  /// and Ry from the pitch hinge at the upright height, so the hinge sits Rx - Ry cos(pitch)
  /// out (0.0945 m; docs/simulation.md, "The boom").
  double boom_hinge_offset() const {
    return boom_radius_x - boom_radius_y * std::cos(boom_upright_pitch());
  }
  /// The boom's CoM distance from the yaw axis at the upright height [m]: the hinge's offset
  /// plus the CoM's 1.149 m along the boom, projected (1.238 m).
  double boom_com_yaw_radius() const {
    return boom_hinge_offset() + boom_com_from_pivot * std::cos(boom_upright_pitch());
  }
  /// Force bound of eq. 19 [N].
  double max_force() const { return 10.0 * total_mass() * gravity; }

  // Motor line of eqs. 20-21.
  double no_load_speed() const {  ///< [rad/s], output side
    return supply_voltage * (kv / gear_ratio) * (2 * std::numbers::pi / 60);
  }
  double rated_speed() const { return rated_speed_rpm * (2 * std::numbers::pi / 60); }
  double torque_speed_slope() const { return rated_torque / (rated_speed() - no_load_speed()); }
  double stall_torque() const { return -torque_speed_slope() * no_load_speed(); }
  /// The rotor's inertia as the upper link sees it [kg m^2] (1.47e-2 reflected, 1.64e-3 printed).
  double rotor_reflected_inertia() const {
    return (reflected_rotor_inertia ? gear_ratio * gear_ratio : gear_ratio) * rotor_inertia;
  }

  /// Throws collo::Error naming the first parameter that makes no physical sense.
  void validate() const {
    auto positive = [](double v, const char* name) {
      COLLO_CHECK(std::isfinite(v) && v > 0,
                  "parameter " << name << " is " << v << " (expected a finite value > 0)");
    };
    auto nonnegative = [](double v, const char* name) {
      COLLO_CHECK(std::isfinite(v) && v >= 0,
                  "parameter " << name << " is " << v << " (expected a finite value >= 0)");
    };
    positive(body_mass, "body_mass");
    for (const auto& [link, name] : {std::pair{upper, "upper"}, std::pair{lower_left, "lower_left"},
                                     std::pair{lower_right, "lower_right"}}) {
      COLLO_CHECK(std::isfinite(link.mass) && link.mass > 0,
                  "link " << name << " mass is " << link.mass << " (expected > 0)");
      COLLO_CHECK(std::isfinite(link.length) && link.length > 0,
                  "link " << name << " length is " << link.length << " (expected > 0)");
      COLLO_CHECK(link.com_distance >= 0 && link.com_distance <= link.length,
                  "link " << name << " CoM distance is " << link.com_distance
                          << " (expected within [0, length = " << link.length << "])");
      COLLO_CHECK(std::isfinite(link.inertia) && link.inertia >= 0,
                  "link " << name << " inertia is " << link.inertia << " (expected >= 0)");
    }
    nonnegative(sfoot_mass, "sfoot_mass");
    nonnegative(boom_mass, "boom_mass");
    nonnegative(boom_inertia, "boom_inertia");
    positive(boom_radius_x, "boom_radius_x");
    positive(boom_radius_y, "boom_radius_y");
    nonnegative(boom_com_from_pivot, "boom_com_from_pivot");
    COLLO_CHECK(boom_com_from_pivot <= std::min(boom_radius_x, boom_radius_y),
                "parameter boom_com_from_pivot is " << boom_com_from_pivot
                                                    << " (expected <= the boom radius)");
    COLLO_CHECK(std::isfinite(boom_upright_height) && boom_upright_height > boom_pivot_height &&
                    boom_upright_height < boom_pivot_height + boom_radius_y,
                "parameter boom_upright_height is " << boom_upright_height
                                                    << " m (expected within the boom's reach above "
                                                    << boom_pivot_height << " m)");
    COLLO_CHECK(
        boom_valid_fraction > 0 && boom_valid_fraction < 1,
        "parameter boom_valid_fraction is " << boom_valid_fraction << " (expected in (0, 1))");
    positive(gear_ratio, "gear_ratio");
    nonnegative(rotor_inertia, "rotor_inertia");
    positive(torque_limit, "torque_limit");
    positive(rated_torque, "rated_torque");
    positive(supply_voltage, "supply_voltage");
    positive(kv, "kv");
    nonnegative(motor_coulomb_friction, "motor_coulomb_friction");
    nonnegative(motor_viscous_friction, "motor_viscous_friction");
    positive(motor_friction_smoothing, "motor_friction_smoothing");
    COLLO_CHECK(std::isfinite(plan_torque_headroom) && plan_torque_headroom >= 0 &&
                    plan_torque_headroom < torque_limit,
                "parameter plan_torque_headroom is " << plan_torque_headroom
                                                     << " N m (expected 0 <= it < torque_limit "
                                                     << torque_limit << ")");
    COLLO_CHECK(std::isfinite(plan_friction_margin) && plan_friction_margin >= 0 &&
                    plan_friction_margin < friction,
                "parameter plan_friction_margin is "
                    << plan_friction_margin << " (expected 0 <= it < mu " << friction << ")");
    COLLO_CHECK(rated_speed() < no_load_speed(),
                "motor rated speed " << rated_speed() << " rad/s is not below the no-load speed "
                                     << no_load_speed() << " rad/s");
    nonnegative(hip_half_spacing, "hip_half_spacing");
    positive(foot_length, "foot_length");
    positive(foot_stiffness, "foot_stiffness");
    nonnegative(foot_damping, "foot_damping");
    positive(max_deflection, "max_deflection");
    positive(friction, "friction");
    positive(gravity, "gravity");
    COLLO_CHECK(knee_min >= 0 && knee_min < knee_max && knee_max <= std::numbers::pi,
                "knee bounds are [" << knee_min * 180 / std::numbers::pi << ", "
                                    << knee_max * 180 / std::numbers::pi
                                    << "] deg (expected 0 <= min < max <= 180)");
  }
};

}  // namespace baleka
