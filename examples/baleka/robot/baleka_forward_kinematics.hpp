// SPDX-License-Identifier: MIT
#pragma once
// Appendix C of the dissertation: motor angles to foot position, in the motor frame (origin
// midway between the two motor axes, X forward, Y DOWN), and the polar leg coordinates r, phi
// that the impedance controller of 6.4 uses.

#include <cmath>
#include <numbers>

#include "baleka_parameters.hpp"

namespace baleka {

struct MotorFrameFoot {
  double ul, ur;  ///< absolute upper-link angles q1, q2 (C.1, C.2) [rad]
  double lr;      ///< absolute LR angle q3 (C.8) [rad]
  double x, y;    ///< foot position, Y down (C.11, C.12) [m]
  double r, phi;  ///< polar leg length and angle from the downward vertical (C.13, C.14)
};

/// Z_offset of C.1-C.2: the angle between the upper links' rest axis and the Y axis [rad].
inline constexpr double kMotorZeroOffset = 2.23;

inline MotorFrameFoot forward_kinematics(const Parameters& p, double motor_left,
                                         double motor_right) {
  using std::numbers::pi;
  const double L1 = p.upper.length, L2 = p.upper.length, L3 = p.lower_right.length,
               L4 = p.lower_left.length, L5 = 2 * p.hip_half_spacing, L6 = p.foot_length,
               mu = p.foot_angle;
  MotorFrameFoot f;
  f.ul = -(kMotorZeroOffset - pi / 2) - motor_left;                                        // (C.1)
  f.ur = (kMotorZeroOffset - pi / 2) + pi - motor_right;                                   // (C.2)
  const double b1x = -0.5 * L5 - L1 * std::cos(f.ul), b1y = L1 * std::sin(f.ul);           // (C.3)
  const double b2x = 0.5 * L5 + L2 * std::cos(pi - f.ur), b2y = L2 * std::sin(pi - f.ur);  // (C.4)
  const double a = std::abs(b1x - b2x), b = b1y - b2y;                                     // (C.5)
  const double b12 = std::sqrt(a * a + b * b);                                             // (C.6)
  const double alpha = std::atan2(b, a);                                                   // (C.7)
  const double beta = std::acos((L4 * L4 - b12 * b12 - L3 * L3) / (-2 * b12 * L3));
  f.lr = alpha + beta;                                                         // (C.8)
  const double c = std::sqrt(L3 * L3 + L6 * L6 - 2 * L3 * L6 * std::cos(mu));  // (C.9)
  const double lambda = std::asin(L6 * std::sin(mu) / c);                      // (C.10)
  f.x = 0.5 * L5 + L2 * std::cos(pi - f.ur) - c * std::cos(f.lr + lambda);     // (C.11)
  f.y = L2 * std::sin(pi - f.ur) + c * std::sin(f.lr + lambda);                // (C.12)
  f.r = std::hypot(f.x, f.y);                                                  // (C.13)
  f.phi = pi / 2 - std::atan2(f.y, f.x);                                       // (C.14)
  return f;
}

}  // namespace baleka
