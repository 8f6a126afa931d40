// SPDX-License-Identifier: MIT
#pragma once
// The Baleka II planar biped as a collo Lagrangian model (dissertation appendix B).
//
// q = [x_b, y_b, th_ULA, th_LLA, th_URA, th_LRA, D_A, th_ULB, th_LLB, th_URB, th_LRB, D_B]
// (B.22-B.23): body position, the absolute angles of the four links of each leg and the foot
// deflections. A link of angle th runs from its proximal joint along -(cos th, sin th) (X forward,
// Y up). Each leg is a five-bar: the motors at hip_left = (x_b - XB0, y_b - YB0) and
// hip_right = (x_b + XB0, y_b - YB0) drive UL and UR; LL and LR meet at the ankle, a closure held
// by the connection force lambda (eqs. 10, 27); the foot is rigid on LR and slides by D.
//
// u = [T_ULA, T_URA, T_ULB, T_URB] (eq. 9); f = [lambda_A (x, y), lambda_B (x, y), GRF_A (y, x+,
// x-), GRF_B (y, x+, x-)]. The contact model's own variables (slip speeds and penalties) are not
// the model's: they are blocks the problem declares (baleka_problem.hpp).

#include <collo/ad/seeding.hpp>
#include <collo/contact/complementarity.hpp>
#include <collo/mechanics/lagrangian_system.hpp>
#include <numbers>
#include <tuple>

#include "baleka_parameters.hpp"

namespace baleka {

// Coordinates.
inline constexpr int XB = 0, YB = 1;
struct LegIndex {
  int ul, ll, ur, lr, deflection;
};
inline constexpr LegIndex kLegA{2, 3, 4, 5, 6};
inline constexpr LegIndex kLegB{7, 8, 9, 10, 11};
// Controls.
inline constexpr int T_ULA = 0, T_URA = 1, T_ULB = 2, T_URB = 3;
// Forces.
inline constexpr int LAMBDA_AX = 0, LAMBDA_AY = 1, LAMBDA_BX = 2, LAMBDA_BY = 3;
inline constexpr int GRF_A = 4, GRF_B = 7;  ///< + 0: y, + 1: x+, + 2: x-

/// Planar kinematics of one leg, templated over the scalar.
struct Kinematics {
  template <class S>
  using Vector2 = Eigen::Matrix<S, 2, 1>;

  Parameters p;

  template <class S>
  static Vector2<S> dir(const S& angle) {
    using std::cos;
    using std::sin;
    return Vector2<S>(cos(angle), sin(angle));
  }
  template <class S>
  Vector2<S> hip_left(const S& xb, const S& yb) const {
    return Vector2<S>(xb - p.hip_half_spacing, yb - p.hip_drop);
  }
  template <class S>
  Vector2<S> hip_right(const S& xb, const S& yb) const {
    return Vector2<S>(xb + p.hip_half_spacing, yb - p.hip_drop);
  }
  template <class S>
  Vector2<S> knee_left(const S& xb, const S& yb, const S& ul) const {
    return hip_left(xb, yb) - p.upper.length * dir(ul);
  }
  template <class S>
  Vector2<S> knee_right(const S& xb, const S& yb, const S& ur) const {
    return hip_right(xb, yb) - p.upper.length * dir(ur);
  }
  /// CP_left (B.24): the distal end of LL.
  template <class S>
  Vector2<S> ankle_left(const S& xb, const S& yb, const S& ul, const S& ll) const {
    return knee_left(xb, yb, ul) - p.lower_left.length * dir(ll);
  }
  /// CP_right (B.25): the ankle point of LR.
  template <class S>
  Vector2<S> ankle_right(const S& xb, const S& yb, const S& ur, const S& lr) const {
    return knee_right(xb, yb, ur) - p.lower_right.length * dir(S(lr - p.ankle_offset));
  }
  /// FP (B.10, B.26 read with L_foot + D in both rows): the contact point.
  template <class S>
  Vector2<S> foot(const S& xb, const S& yb, const S& ur, const S& lr, const S& d) const {
    using std::cos;
    using std::sin;
    const S a = p.foot_angle - lr - p.ankle_offset;
    return ankle_right(xb, yb, ur, lr) + (p.foot_length + d) * Vector2<S>(cos(a), -sin(a));
  }
  /// d/dt PF_y of a leg's foot [m/s], from coordinates q and rates qd indexable by coordinate.
  template <class Q, class QD>
  auto foot_vertical_speed(const LegIndex& leg, const Q& q, const QD& qd) const {
    using S = std::decay_t<decltype(q[0] + qd[0])>;
    const int index[5] = {XB, YB, leg.ur, leg.lr, leg.deflection};
    const auto c = collo::seed_along<S, 5>([&](int i) { return q[index[i]]; },
                                           [&](int i) { return qd[index[i]]; });
    return foot(c[0], c[1], c[2], c[3], c[4])[1].v[0];
  }
  /// Knee angles [rad]: 0 folded back onto the upper link, pi straight (singular).
  template <class S>
  S knee_left_angle(const S& ul, const S& ll) const {
    return std::numbers::pi - ll + ul;
  }
  template <class S>
  S knee_right_angle(const S& ur, const S& lr) const {
    return std::numbers::pi - ur + lr - p.ankle_offset;
  }
};

/// The Lagrangian description: bodies, boom, rotors, springs, dampers, motors, forces.
class Model {
 public:
  static constexpr int nq = 12, nu = 4, nf = 10;

  Model() : Model(Parameters{}) {}
  explicit Model(Parameters parameters) : k_{parameters} { parameters.validate(); }
  const Parameters& parameters() const { return k_.p; }
  const Kinematics& kinematics() const { return k_; }

 private:
  template <int UL, int LL, int UR, int LR, int D, int TUL, int TUR, int LAMBDA, int GRF>
  auto leg() const {
    using namespace collo::mechanics;
    const Parameters& p = k_.p;
    const double g = p.gravity;
    const double fc = p.plan_motor_friction ? p.motor_coulomb_friction : 0.0;
    const double fb = p.plan_motor_friction ? p.motor_viscous_friction : 0.0;
    const Kinematics k = k_;
    return std::tuple{
        body<XB, YB, UL>(
            p.upper.mass, p.upper.inertia,
            [k](const auto& c, auto& pose) {
              pose.position =
                  k.hip_left(c[0], c[1]) - k.p.upper.com_distance * Kinematics::dir(c[2]);
              pose.angle = c[2];
            },
            g),
        body<XB, YB, UL, LL>(
            p.lower_left.mass, p.lower_left.inertia,
            [k](const auto& c, auto& pose) {
              pose.position = k.knee_left(c[0], c[1], c[2]) -
                              k.p.lower_left.com_distance * Kinematics::dir(c[3]);
              pose.angle = c[3];
            },
            g),
        body<XB, YB, UR>(
            p.upper.mass, p.upper.inertia,
            [k](const auto& c, auto& pose) {
              pose.position =
                  k.hip_right(c[0], c[1]) - k.p.upper.com_distance * Kinematics::dir(c[2]);
              pose.angle = c[2];
            },
            g),
        body<XB, YB, UR, LR>(
            p.lower_right.mass, p.lower_right.inertia,
            [k](const auto& c, auto& pose) {
              pose.position = k.knee_right(c[0], c[1], c[2]) -
                              k.p.lower_right.com_distance * Kinematics::dir(c[3]);
              pose.angle = c[3];
            },
            g),
        body<XB, YB, UR, LR, D>(
            p.sfoot_mass, 0.0,
            [k](const auto& c, auto& pose) {
              pose.position = k.foot(c[0], c[1], c[2], c[3], c[4]);
              pose.angle = 0.0 * c[0];
            },
            g),
        // Rotors (eq. 8): spin with the upper links' absolute rates (the body does not rotate).
        body<UL>(
            0.0, p.rotor_reflected_inertia(),
            [](const auto& c, auto& pose) {
              pose.position << 0.0 * c[0], 0.0 * c[0];
              pose.angle = c[0];
            },
            g),
        body<UR>(
            0.0, p.rotor_reflected_inertia(),
            [](const auto& c, auto& pose) {
              pose.position << 0.0 * c[0], 0.0 * c[0];
              pose.angle = c[0];
            },
            g),
        // Foot spring (B.15) and damper (B.23, dissipative sign).
        potential<D>([K = p.foot_stiffness](const auto& c) { return 0.5 * K * c[0] * c[0]; }),
        damping<D>(p.foot_damping),
        // Motor torques on the upper links (B.22), less the motors' friction when the plan
        // models it (7.1; zero coefficients otherwise, so that the model's type is one).
        actuation<TUL, UL>({1.0}), actuation<TUR, UR>({1.0}),
        friction<UL>(fc, fb, p.motor_friction_smoothing),
        friction<UR>(fc, fb, p.motor_friction_smoothing),
        // Ground reaction at the foot, GRF_x = GRF_x+ - GRF_x- (eq. 23, B.30).
        point_force<GRF + 1, GRF, XB, YB, UR, LR, D>(
            [k](const auto& c, auto& out) { out = k.foot(c[0], c[1], c[2], c[3], c[4]); }),
        point_force<GRF + 2, -1, XB, YB, UR, LR, D>(
            [k](const auto& c, auto& out) { out = k.foot(c[0], c[1], c[2], c[3], c[4]); }, -1.0),
        // Connection force: +lambda at CP_right, -lambda at CP_left (B.31-B.33).
        point_force<LAMBDA, LAMBDA + 1, XB, YB, UR, LR>(
            [k](const auto& c, auto& out) { out = k.ankle_right(c[0], c[1], c[2], c[3]); }),
        point_force<LAMBDA, LAMBDA + 1, XB, YB, UL, LL>(
            [k](const auto& c, auto& out) { out = k.ankle_left(c[0], c[1], c[2], c[3]); }, -1.0)};
  }

 public:
  auto terms() const {
    using namespace collo::mechanics;
    const Parameters& p = k_.p;
    const double g = p.gravity;
    // The CoM's horizontal ratio is its distance from the yaw axis over the body's, both at the
    // upright height; the hinge sits off the yaw axis (docs/simulation.md, "The boom").
    const double kx = p.boom_com_yaw_radius() / p.boom_radius_x;
    const double ky = p.boom_com_from_pivot / p.boom_radius_y;
    const double rx = p.boom_radius_x, ry = p.boom_radius_y, y0 = p.boom_pivot_height;
    auto global = std::tuple{body<XB, YB>(
                                 p.body_mass, 0.0,
                                 [](const auto& c, auto& pose) {
                                   pose.position << c[0], c[1];
                                   pose.angle = 0.0 * c[0];
                                 },
                                 g),
                             // Appendix A: the boom's CoM follows the body at ratios kx, ky; it
                             // pitches with asin((y_b - y0) / Ry). It swings round its pivot with
                             // yaw x_b / Rx: x_b is the arc length the body has run, so the
                             // equations of motion do not depend on x_b (appendix A's
                             // asin(x_b / Rx) is undefined past |x_b| = Rx, docs/baleka.md).
                             body<XB, YB>(
                                 p.boom_mass, p.boom_inertia,
                                 [=](const auto& c, auto& pose) {
                                   using std::asin;
                                   pose.position << kx * c[0], y0 + ky * (c[1] - y0);
                                   pose.angle = asin((c[1] - y0) / ry);
                                 },
                                 g),
                             body<XB>(
                                 0.0, p.boom_inertia,
                                 [=](const auto& c, auto& pose) {
                                   pose.position << 0.0 * c[0], 0.0 * c[0];
                                   pose.angle = c[0] / rx;
                                 },
                                 g)};
    return std::tuple_cat(global,
                          leg<kLegA.ul, kLegA.ll, kLegA.ur, kLegA.lr, kLegA.deflection, T_ULA,
                              T_URA, LAMBDA_AX, GRF_A>(),
                          leg<kLegB.ul, kLegB.ll, kLegB.ur, kLegB.lr, kLegB.deflection, T_ULB,
                              T_URB, LAMBDA_BX, GRF_B>());
  }

  /// Foot position of leg A or B as contact point S for collo::contact, its force at grf in f.
  template <int S, int UR, int LR, int D>
  auto foot_contact(int grf) const {
    return collo::contact::point<S, XB, YB, UR, LR, D>(
        [k = k_](const auto& c, auto& out) { out = k.foot(c[0], c[1], c[2], c[3], c[4]); },
        {grf, grf + 1, grf + 2});
  }

 private:
  Kinematics k_;
};

using Policy = collo::mechanics::LagrangianSystem<Model>;

}  // namespace baleka
