// SPDX-License-Identifier: MIT
#pragma once
// Inverse kinematics of a Baleka II leg (a five-bar with the foot rigid on LR): the link angles
// that put the foot at a given point, knees outward, and the joint-space state of a robot at rest.

#include <Eigen/Core>
#include <cmath>

#include "baleka_model.hpp"

namespace baleka {

struct LegAngles {
  double ul, ll, ur, lr;
};

namespace detail {
// The intersection of circles (a, ra) and (b, rb) on the side of +x (side > 0) or -x.
inline Eigen::Vector2d circle_intersection(const Eigen::Vector2d& a, double ra,
                                           const Eigen::Vector2d& b, double rb, double side,
                                           const char* what) {
  const Eigen::Vector2d d = b - a;
  const double dist = d.norm();
  COLLO_CHECK(dist > 1e-12 && dist <= ra + rb && dist >= std::abs(ra - rb),
              "the foot position cannot be reached: "
                  << what << " (distance " << dist << " m, links " << ra << " and " << rb << " m)");
  const double along = (ra * ra - rb * rb + dist * dist) / (2 * dist);
  const double h = std::sqrt(std::max(0.0, ra * ra - along * along));
  const Eigen::Vector2d mid = a + along * d / dist;
  const Eigen::Vector2d normal(-d.y() / dist, d.x() / dist);
  const Eigen::Vector2d p1 = mid + h * normal, p2 = mid - h * normal;
  return (side > 0) == (p1.x() > p2.x()) ? p1 : p2;
}
// The angle th with -(cos th, sin th) pointing from `proximal` to `distal`, near `reference`.
inline double link_angle(const Eigen::Vector2d& proximal, const Eigen::Vector2d& distal,
                         double reference) {
  const Eigen::Vector2d v = proximal - distal;
  double th = std::atan2(v.y(), v.x());
  while (th - reference > std::numbers::pi) th -= 2 * std::numbers::pi;
  while (th - reference < -std::numbers::pi) th += 2 * std::numbers::pi;
  return th;
}
}  // namespace detail

/// Link angles placing the foot (D = 0) at `foot` relative to the body CoM [m] (y up).
inline LegAngles leg_inverse_kinematics(const Kinematics& k, const Eigen::Vector2d& foot) {
  const Parameters& p = k.p;
  const Eigen::Vector2d hip_l(-p.hip_half_spacing, -p.hip_drop);
  const Eigen::Vector2d hip_r(p.hip_half_spacing, -p.hip_drop);
  // LR and the foot form one rigid body: knee_R -> foot has fixed length c.
  const auto rigid = [&](double lr) -> Eigen::Vector2d {
    return k.foot(0.0, 0.0, 0.0, lr, 0.0) - k.knee_right(0.0, 0.0, 0.0);
  };
  const double c = rigid(0.0).norm();
  const Eigen::Vector2d knee_r =
      detail::circle_intersection(hip_r, p.upper.length, foot, c, +1, "right knee");
  const double ur = detail::link_angle(hip_r, knee_r, std::numbers::pi);
  // The direction knee_R -> foot fixes LR: rotate the rigid body's reference direction.
  const Eigen::Vector2d ref = rigid(0.0), want = foot - knee_r;
  const double lr = std::atan2(want.y(), want.x()) - std::atan2(ref.y(), ref.x());
  const double lr_wrapped = std::remainder(lr, 2 * std::numbers::pi);
  const Eigen::Vector2d ankle = k.ankle_right(0.0, 0.0, ur, lr_wrapped);
  const Eigen::Vector2d knee_l = detail::circle_intersection(hip_l, p.upper.length, ankle,
                                                             p.lower_left.length, -1, "left knee");
  const double ul = detail::link_angle(hip_l, knee_l, 0.0);
  const double ll = detail::link_angle(knee_l, ankle, std::numbers::pi / 2);
  return {ul, ll, ur, lr_wrapped};
}

/// The state [q, qd] of the robot at rest with its body at (x_b, y_b) and both feet at
/// (foot_x, foot_y) in the world frame.
inline Eigen::VectorXd rest_state(const Kinematics& k, double xb, double yb, double foot_x,
                                  double foot_y) {
  COLLO_CHECK(std::isfinite(yb) && std::isfinite(foot_y) && foot_y < yb,
              "body height " << yb << " m is not above the feet at " << foot_y << " m");
  COLLO_CHECK(foot_y >= 0, "foot height " << foot_y << " m is below the ground (expected >= 0)");
  const LegAngles a = leg_inverse_kinematics(k, Eigen::Vector2d(foot_x - xb, foot_y - yb));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  x[XB] = xb;
  x[YB] = yb;
  for (const LegIndex& leg : {kLegA, kLegB}) {
    x[leg.ul] = a.ul;
    x[leg.ll] = a.ll;
    x[leg.ur] = a.ur;
    x[leg.lr] = a.lr;
  }
  return x;
}

}  // namespace baleka
