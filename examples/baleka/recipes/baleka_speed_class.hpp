// SPDX-License-Identifier: MIT
#pragma once
// The dissertation's speed classes (algorithms 1-3, table 4, 5.3.2), every rule that depends on
// them in one place: a walk below 1 m/s, a run below 2.75 m/s (set up at 1.5 m/s) and a fast run
// from 2.75 m/s (set up at 4.0 m/s). Each class has its own contact order and n = 1 conditions,
// Radau-2 TT and body-height bound, search setups (table 4) and acceleration.
//
//   const baleka::ClassRules& r = baleka::rules_of(baleka::speed_class(1.5));  // TT 0.7 s, ...

#include <array>
#include <cmath>
#include <collo/contact/complementarity.hpp>
#include <limits>
#include <string>
#include <vector>

namespace baleka {

enum class SpeedClass { walk, run, fast_run };
inline constexpr double kRunSpeed = 1.0, kFastRunSpeed = 2.75;

/// The highest speed a gait is set up for [m/s]: the fast run's class covers 2.75 m/s up to here.
/// Above every speed this code has solved (5.0 m/s with eq. 8's printed rotor, 4.25 m/s with the
/// physical one; 5.25 and 5.5 m/s failed; the dissertation's top speed is 4.0 m/s), with room for
/// `topspeed` to bisect past them, and below what the motors allow: at their no-load speed
/// (27.9 rad/s at the output) a 0.35 m leg sweeps its foot at about 9.8 m/s, which a stance foot
/// must match backwards. At 100 m/s the guess ran 40 m in one half gait and Ipopt went nowhere.
inline constexpr double kMaxSpeed = 6.0;

/// A desired speed given as `option`: finite, 0 (> 0 if `positive`) .. kMaxSpeed.
inline void check_speed(double speed, const std::string& option, bool positive = false) {
  COLLO_CHECK(std::isfinite(speed) && (positive ? speed > 0 : speed >= 0) && speed <= kMaxSpeed,
              option << " is " << speed << " m/s (expected " << (positive ? "> 0" : ">= 0")
                     << " and <= " << kMaxSpeed
                     << " m/s, the fast run's class; walk below 1, run below 2.75)");
}

inline SpeedClass speed_class(double speed) {
  return speed < kRunSpeed       ? SpeedClass::walk
         : speed < kFastRunSpeed ? SpeedClass::run
                                 : SpeedClass::fast_run;
}

/// The speed each class was set up at in the dissertation.
inline double class_speed(SpeedClass c) {
  return c == SpeedClass::walk ? 0.5 : c == SpeedClass::run ? 1.5 : 4.0;
}

/// The name of a class's contact order in progress lines.
inline const char* order_name(SpeedClass c) {
  return c == SpeedClass::walk ? "walking" : c == SpeedClass::run ? "1.5 m/s" : "4.0 m/s";
}

/// The other running class (a run's gait may hold with the fast run's order and setup, and the
/// other way round); a walk has none, and is returned itself.
inline SpeedClass other_running_class(SpeedClass c) {
  return c == SpeedClass::walk ? c : c == SpeedClass::run ? SpeedClass::fast_run : SpeedClass::run;
}

/// One line of table 4: TT and the maximum knee angle of a search solve.
struct SearchSetup {
  double duration, knee_max_deg;
};

/// The setup numbers of a class.
struct ClassRules {
  double duration;                  ///< TT of the Radau-2 gait (algorithms 1-3) [s]
  double min_body_height;           ///< Y_b lower bound of the Radau-2 gait (algorithms 2-3) [m]
  std::vector<SearchSetup> search;  ///< table 4's setups of the contact-order search
  /// The acceleration's TT [s] and single-leg strides after the push-off. To 0.5 and 1.5 m/s one
  /// push-off and flight reach the gait in TT 0.6 s. To 4 m/s that failed
  /// (Infeasible_Problem_Detected with TT 0.6 and 1.0 s): friction (mu = 0.8) and the motors
  /// cannot give 4 m/s in one 30 % push. Two running strides after the push, in TT 1.0 s, solve
  /// it (docs/baleka.md).
  double acceleration_duration;
  int acceleration_strides;
  /// The deceleration's TT [s]. 5.3.3's 0.5 s stops the 0.5 and 1.5 m/s gaits; from 4 m/s it
  /// asks for 8 m/s^2, and replayed in MuJoCo a knee reaches its limit 0.2 s into it, where
  /// with 1.0 s the robot stops upright (docs/simulation.md, "4.0 m/s").
  double deceleration_duration;
  /// The acceleration's largest GRF_y rate [N/s] (TouchdownLimits::max_grf_rate; infinite: no
  /// limit). Unlimited, the 4.0 m/s acceleration landed its first stride with 880 N and 489 N
  /// forward at one collocation point, 0.45 m/s gained in 8 ms that MuJoCo's feet do not give,
  /// and the replay fell 0.47 m/s behind there; 2e4 N/s (880 N over 44 ms) keeps the landing
  /// where the robot can follow it (docs/simulation.md, "The 4.0 m/s stop and start").
  double acceleration_grf_rate = std::numeric_limits<double>::infinity();
  /// The acceleration's torque headroom [N m] (TransitionOptions::torque_headroom): the plan's
  /// |T| within 30 N m less this, so that the PD has room above the feed-forward where the
  /// 4.0 m/s acceleration rides the torque limit and the friction cone at once. 2 N m left the
  /// replay at 96.9 % of the plan, 3 N m at 97.2 %; with 4 N m it does not solve
  /// (docs/simulation.md, "The 4.0 m/s stop and start").
  double acceleration_torque_headroom = 0;
  /// The deceleration's largest GRF_y rate [N/s]: the 4.0 m/s stop's touchdown, unlimited,
  /// left the replay 0.033 m below the plan; with 2e4 N/s, 0.011 m.
  double deceleration_grf_rate = std::numeric_limits<double>::infinity();
};

inline const ClassRules& rules_of(SpeedClass c) {
  static const ClassRules walk{
      .duration = 0.7,
      .min_body_height = 0.25,
      .search = {{0.4, 150}, {0.6, 160}, {0.7, 145}, {1.0, 145}, {1.4, 150}},
      .acceleration_duration = 0.6,
      .acceleration_strides = 0,
      .deceleration_duration = 0.5};
  static const ClassRules run{
      .duration = 0.7,
      .min_body_height = 0.27,
      .search = {{0.3, 145}, {0.6, 150}, {1.0, 160}, {1.2, 150}, {1.5, 160}},
      .acceleration_duration = 0.6,
      .acceleration_strides = 0,
      .deceleration_duration = 0.5};
  static const ClassRules fast_run{.duration = 0.4,
                                   .min_body_height = 0.25,
                                   .search = {{0.4, 160}, {0.6, 160}},
                                   .acceleration_duration = 1.0,
                                   .acceleration_strides = 2,
                                   .deceleration_duration = 1.0,
                                   .acceleration_grf_rate = 2e4,
                                   .acceleration_torque_headroom = 3,
                                   .deceleration_grf_rate = 2e4};
  return c == SpeedClass::walk ? walk : c == SpeedClass::run ? run : fast_run;
}

/// Table 4's setups for the speed class of `speed` (0.5, 1.5 or 4.0 m/s, nearest).
inline std::vector<SearchSetup> table4_setups(double speed) {
  return rules_of(speed_class(speed)).search;
}

/// A contact schedule for N nodes: in contact for first * N <= n < last * N, as the
/// dissertation's "if n < 0.75 N" conditions read (fractions of N; last >= 1 includes n = N).
inline collo::contact::Schedule schedule_between(int nodes, double first, double last) {
  COLLO_CHECK(nodes >= 1, "a contact schedule for N = " << nodes << " (expected N >= 1)");
  collo::contact::Schedule s(nodes + 1, false);
  for (int n = 1; n <= nodes; ++n) s[n] = n >= first * nodes && n < last * nodes;
  if (last >= 1.0 && first < 1.0) s[nodes] = true;  // "n >= 0.9 N" includes n = N
  return s;
}

/// A contact order per foot, entries 1..N.
struct ContactOrder {
  collo::contact::Schedule a, b;
};

/// The dissertation's contact order of a class (algorithms 1-3), for N nodes.
inline ContactOrder contact_order(SpeedClass c, int nodes) {
  if (c == SpeedClass::walk)
    return {schedule_between(nodes, 0.0, 0.9), schedule_between(nodes, 0.65, 1.0)};
  if (c == SpeedClass::run)
    return {schedule_between(nodes, 0.0, 0.75), schedule_between(nodes, 0.9, 1.0)};
  // Algorithm 3 puts foot A down for 0.45 N < n < 0.65 N. With the body's height and velocities
  // periodic that stance cannot carry the weight within the +-0.01 m foot deflection (Ipopt ends
  // infeasible or at its iteration limit; docs/baleka.md): its vertical impulse must equal the
  // weight times the half gait. The dissertation's 4.0 m/s gait has a 271 N peak GRF against the
  // 380 N mean stance force that would need. We widen the stance to 0.35 N <= n < 0.75 N.
  return {schedule_between(nodes, 0.35, 0.75), schedule_between(nodes, 2.0, 2.0)};
}

/// Conditions at n = 1 as one of algorithms 1-3 states them: whose deflection and its rate are
/// zero, and how high each foot is at least [m].
struct StartConditions {
  std::array<bool, 2> zero_deflection;  ///< feet A, B
  std::array<double, 2> min_height;     ///< PF_y of feet A, B at n = 1 [m]
};

/// A foot held at least `height` above the ground at the nodes first * N < n < last * N
/// (algorithm 3's PF_YB > 0.03 m while foot A is down).
struct Clearance {
  int foot;  ///< 0: A, 1: B
  double first, last, height;
};

/// Algorithms 1-3's conditions besides the contact order, line by line where the code can follow
/// them (docs/baleka.md, "Algorithms 1-3, line by line"):
///   1 (walk):     Delta_B = Delta_B' = 0, PF_YB > 0.05 m
///   2 (run):      Delta_B = Delta_B' = 0, PF_YB > 0.03 m
///   3 (fast run): Delta_A = Delta_A' = 0, and PF_YB > 0.03 m for 0.45 N < n < 0.65 N
/// Two departures, both measured on the 4.0 m/s gait (N = 25): algorithm 3 leaves Delta_B free,
/// and the solver then started foot B's sole at Delta_B' = -928 m/s, its momentum carrying half
/// the weight's impulse over the half gait, so Delta_B = Delta_B' = 0 too; and every foot starts
/// on or above the ground (PF_y >= 0 at n = 1; foot B started 13 mm below it).
struct ClassConditions {
  StartConditions start;
  std::vector<Clearance> clearances;
};

inline ClassConditions conditions_of(SpeedClass c) {
  if (c == SpeedClass::fast_run) return {{{true, true}, {0.0, 0.0}}, {{1, 0.45, 0.65, 0.03}}};
  return {{{false, true}, {0.0, c == SpeedClass::walk ? 0.05 : 0.03}}, {}};
}

}  // namespace baleka
