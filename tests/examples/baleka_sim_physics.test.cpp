// SPDX-License-Identifier: MIT
// The simulation's physics beyond the planar, unconstrained model of baleka_sim_model.test.cpp:
// the friction cone, the motors' friction, the rig's boom against collo's model entry by entry,
// the five-bar closures' constrained accelerations, and the controller's pieces (the motor
// line, the PD law, the standby's Jacobian) against values worked out by hand.

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "../../examples/baleka/robot/baleka_model.hpp"
#include "../../examples/baleka/simulation/baleka_sim_lqr.hpp"
#include "../../examples/baleka/simulation/baleka_sim_mujoco.hpp"

namespace {

using baleka::sim::Mujoco;
using baleka::sim::Variant;

/// A closed standing pose: both legs at upper-link angles pi/2 -+ spread, the body at height y.
Eigen::VectorXd closed_pose(const baleka::Parameters& p, double spread, double y) {
  const double ul = std::numbers::pi / 2 - spread, ur = std::numbers::pi / 2 + spread;
  const auto [ll, lr] = baleka::sim::close_leg(p, ul, ur);
  Eigen::VectorXd q(12);
  q << 0.0, y, ul, ll, ur, lr, 0.0, ul, ll, ur, lr, 0.0;
  return q;
}

/// Sliding friction over normal force of foot A pressed 1 mm into the floor while the robot
/// slides forward at 0.5 m/s, with the boom turned to `yaw` (the walking direction in the world).
double sliding_friction_ratio(bool elliptic, double yaw) {
  const baleka::Parameters p;
  baleka::sim::ModelOptions o;
  o.elliptic_cone = elliptic;
  Mujoco mj(p, o);
  Eigen::VectorXd q = closed_pose(p, 0.6, 0.35), qd = Eigen::VectorXd::Zero(12);
  q[0] = yaw * p.boom_radius_x;
  // Foot B up out of the way, foot A's point 1 mm below the floor's surface (y = 0).
  q[7] += 0.5, q[9] += 0.5;
  const auto [llb, lrb] = baleka::sim::close_leg(p, q[7], q[9]);
  q[8] = llb, q[10] = lrb;
  mj.set_state(q, qd);
  const int foot = mj.foot_geom[0];
  q[1] -= mj.d->geom_xpos[3 * foot + 2] + 0.002 + 0.001;  // the sphere's centre 2 mm up
  qd[0] = 0.5;
  mj.set_state(q, qd);
  const Eigen::Vector2d f = mj.grf(0);  // vertical, forward
  REQUIRE(f[0] > 1);
  return -f[1] / f[0];
}

}  // namespace

TEST_CASE("The floor's friction is mu in every sliding direction on the rig",
          "[baleka][sim][physics]") {
  // The rig turns the walking direction through 360 deg per boom rotation; with MuJoCo's
  // pyramidal cone mu would depend on it (0.79 along the pyramid's axes, 0.563 at 45 deg).
  const double mu = baleka::Parameters{}.friction;
  for (double yaw : {0.0, std::numbers::pi / 8, std::numbers::pi / 4, 1.0}) {
    const double ratio = sliding_friction_ratio(true, yaw);
    INFO("elliptic cone, walking direction " << yaw << " rad: friction / normal " << ratio);
    CHECK(ratio == Approx(mu).epsilon(0.02));
  }
  // The test tells the two apart: the pyramid's ratio at 45 deg is mu / sqrt(2)-ish.
  const double pyramid_axis = sliding_friction_ratio(false, 0.0);
  const double pyramid_diagonal = sliding_friction_ratio(false, std::numbers::pi / 4);
  INFO("pyramidal: " << pyramid_axis << " along its axis, " << pyramid_diagonal << " at 45 deg");
  CHECK(pyramid_diagonal < 0.8 * pyramid_axis);
}

TEST_CASE("The motors' friction acts at the hip hinges", "[baleka][sim][physics]") {
  const baleka::Parameters p;
  baleka::sim::ModelOptions o;
  o.variant = Variant::planar;
  o.floor = false;
  // Viscous: MuJoCo's passive force on a hip hinge turning at w is -B w, on the hips alone.
  {
    Mujoco mj(p, o);
    Eigen::VectorXd q = closed_pose(p, 0.6, 0.5), qd = Eigen::VectorXd::Zero(12);
    qd[2] = 2.0;  // ULA turns; its LL follows in the absolute angle
    qd[3] = 2.0;
    mj.set_state(q, qd);
    CHECK(mj.d->qfrc_passive[mj.dof_of[2]] == Approx(-p.motor_viscous_friction * 2.0));
    CHECK(mj.d->qfrc_passive[mj.dof_of[3]] == Approx(0.0).margin(1e-12));  // the knee is free
    o.motor_friction = false;
    Mujoco frictionless(p, o);
    frictionless.set_state(q, qd);
    CHECK(frictionless.d->qfrc_passive[frictionless.dof_of[2]] == Approx(0.0).margin(1e-12));
    o.motor_friction = true;
  }
  // Coulomb: a hip under 0.5 N m (below the 1 N m) sticks; under 2 N m it turns, against 1 N m.
  // Closures off: one hinge with its link alone, so the torque is all the friction sees.
  o.closures = false;
  o.motor_friction_scale = 1.0;
  auto hip_rate_after = [&](double torque, bool friction) {
    baleka::sim::ModelOptions m = o;
    m.motor_friction = friction;
    m.sole_damping = true;
    baleka::Parameters zero_g = p;
    zero_g.gravity = 1e-9;  // no weight on the links
    Mujoco mj(zero_g, m);
    mj.set_state(closed_pose(p, 0.6, 0.5), Eigen::VectorXd::Zero(12));
    mj.d->ctrl[mj.actuator_of[0]] = torque;
    for (int k = 0; k < 400; ++k) mj_step(mj.m, mj.d);  // 20 ms
    return mj.d->qvel[mj.dof_of[2]];
  };
  const double stuck = hip_rate_after(0.5, true), free = hip_rate_after(0.5, false);
  const double pushed = hip_rate_after(2.0, true), pushed_free = hip_rate_after(2.0, false);
  INFO("hip rate after 20 ms: 0.5 N m " << stuck << " (frictionless " << free << "), 2 N m "
                                        << pushed << " (frictionless " << pushed_free << ")");
  CHECK(std::abs(stuck) < 0.01 * std::abs(free));
  // Under 2 N m the net torque is 2 - 1 less the viscous part: about half the frictionless rate.
  CHECK(pushed > 0.3 * pushed_free);
  CHECK(pushed < 0.6 * pushed_free);
}

TEST_CASE("A motor with 7.1's friction runs free at most at 20.1 rad/s", "[baleka][sim][physics]") {
  // The motor line of eqs. 20-22 (T <= slope w + T_stall, |T| <= 30 N m) against 7.1's
  // friction Fc + B w: an unloaded hip commanded its full torque settles where the two meet.
  // Worked by hand from table 3: no-load 24 * 100 / 9 rpm = 27.925 rad/s, rated 15 N m at
  // 222 rpm = 23.248 rad/s, slope 15 / (23.248 - 27.925) = -3.207 N m s/rad, T_stall 89.56 N m;
  // above 18.58 rad/s the line is under 30 N m, and 89.56 - 3.207 w = 1 + 1.2 w at 20.10 rad/s.
  // The 4.0 m/s plans turn the hips at up to 25-28 rad/s (docs/simulation.md).
  const baleka::Parameters p;
  const double slope = p.torque_speed_slope(), stall = p.stall_torque();
  CHECK(slope == Approx(-3.207).epsilon(1e-3));
  CHECK(stall == Approx(89.56).epsilon(1e-3));
  const double hand_worked =
      (stall - p.motor_coulomb_friction) / (p.motor_viscous_friction - slope);  // line = friction
  CHECK(hand_worked == Approx(20.10).epsilon(1e-3));
  baleka::sim::ModelOptions o;
  o.variant = Variant::planar;
  o.floor = false;
  o.closures = false;  // one hinge with its link: the motor drives nothing but its own leg
  auto free_running_rate = [&](bool friction) {
    baleka::sim::ModelOptions m = o;
    m.motor_friction = friction;
    baleka::Parameters zero_g = p;
    zero_g.gravity = 1e-9;
    Mujoco mj(zero_g, m);
    mj.set_state(closed_pose(p, 0.6, 0.5), Eigen::VectorXd::Zero(12));
    const int steps_per_ms = static_cast<int>(std::lround(1e-3 / mj.m->opt.timestep));
    double w = 0;
    for (int ms = 0; ms < 1500; ++ms) {  // 1.5 s at the controller's 1 kHz
      w = mj.d->qvel[mj.dof_of[2]];      // the hip hinge (the body does not pitch)
      mj.d->ctrl[mj.actuator_of[0]] = baleka::sim::motor_torque(p, p.torque_limit, w);
      for (int k = 0; k < steps_per_ms; ++k) mj_step(mj.m, mj.d);
    }
    return w;
  };
  const double with_friction = free_running_rate(true), without = free_running_rate(false);
  INFO("free-running hip: " << with_friction << " rad/s with 7.1's friction, " << without
                            << " rad/s without (no-load " << p.no_load_speed() << " rad/s)");
  CHECK(with_friction == Approx(hand_worked).epsilon(0.01));
  CHECK(without == Approx(p.no_load_speed()).epsilon(0.01));
}

namespace {

/// Largest per-entry relative difference |a - b| / |b|, entries with |b| below `floor` times
/// b's largest entry compared absolutely against that floor instead.
double per_entry_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor = 1e-9) {
  const double scale = floor * b.cwiseAbs().maxCoeff();
  double worst = 0;
  for (int i = 0; i < b.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j)
      worst = std::max(worst, std::abs(a(i, j) - b(i, j)) / std::max(std::abs(b(i, j)), scale));
  return worst;
}

/// The robot without its boom, as collo's planar model is compared with MuJoCo's.
baleka::Parameters without_boom() {
  baleka::Parameters p;
  p.boom_mass = 0, p.boom_inertia = 0;
  return p;
}

/// MuJoCo's planar variant in the air with frictionless motors: collo's model and constraints.
baleka::sim::ModelOptions free_planar() {
  baleka::sim::ModelOptions o;
  o.variant = Variant::planar;
  o.floor = false;
  o.motor_friction = false;
  return o;
}

/// The four closure constraints c(q) = ankle_right - ankle_left of legs A and B.
Eigen::Vector4d closures(const baleka::Kinematics& k, const Eigen::VectorXd& q) {
  Eigen::Vector4d c;
  c.head<2>() = k.ankle_right(q[0], q[1], q[4], q[5]) - k.ankle_left(q[0], q[1], q[2], q[3]);
  c.tail<2>() = k.ankle_right(q[0], q[1], q[9], q[10]) - k.ankle_left(q[0], q[1], q[7], q[8]);
  return c;
}

/// d c / d q by central differences.
template <class Constraints>
Eigen::MatrixXd jacobian_by_differences(const Constraints& c, const Eigen::VectorXd& q) {
  constexpr double h = 1e-6;
  Eigen::MatrixXd J(c(q).size(), q.size());
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd a = q, b = q;
    a[i] += h, b[i] -= h;
    J.col(i) = (c(a) - c(b)) / (2 * h);
  }
  return J;
}

Eigen::Matrix<double, 4, 12> closure_jacobian(const baleka::Kinematics& k,
                                              const Eigen::VectorXd& q) {
  return jacobian_by_differences([&](const Eigen::VectorXd& x) { return closures(k, x); }, q);
}

}  // namespace

namespace {

/// The largest per-entry relative difference between MuJoCo's accelerations of closed five-bars
/// and collo's constrained ones over 20 random closed states, closures of impedance d. With
/// `centripetal` false collo's constraint rows leave out J' q' (J qdd = 0), as MuJoCo's do.
double closure_acceleration_error(double impedance, bool centripetal = true) {
  // Independent of collo's closure rows: the constraint Jacobian and its rate by differences of
  // the ankle points, the constrained accelerations from [M J^T; J 0] with collo's M and bias.
  baleka::Parameters p;
  p.boom_mass = 0, p.boom_inertia = 0;
  const baleka::Model model(p);
  const baleka::Policy policy(model);
  baleka::sim::ModelOptions o;
  o.variant = Variant::planar;
  o.floor = false;
  o.motor_friction = false;  // collo's model has none by default
  o.closure_impedance = impedance;
  Mujoco mj(p, o);
  const Eigen::MatrixXd T = baleka::sim::relative_to_absolute();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = closed_pose(p, 0.5 + 0.2 * unit(rng), 0.45 + 0.05 * unit(rng));
    q[7] += 0.3 * unit(rng), q[9] += 0.3 * unit(rng);  // leg B turned: another closed pose
    std::tie(q[8], q[10]) = baleka::sim::close_leg(p, q[7], q[9]);
    q[6] = 0.005 * unit(rng), q[11] = 0.005 * unit(rng);
    const auto& k = model.kinematics();
    REQUIRE(closures(k, q).norm() < 1e-12);
    const Eigen::Matrix<double, 4, 12> J = closure_jacobian(k, q);
    // A velocity the closures allow: a random one projected on J's null space.
    Eigen::VectorXd qd(12);
    for (int i = 0; i < 12; ++i) qd[i] = 2 * unit(rng);
    qd -= J.transpose() * (J * J.transpose()).ldlt().solve(J * qd);
    constexpr double h = 1e-4;
    const Eigen::Vector4d jdot_qd =
        (closures(k, q + h * qd) - 2 * closures(k, q) + closures(k, q - h * qd)) / (h * h);
    const Eigen::Matrix<double, 12, 12> M = policy.mass_matrix(q);
    const Eigen::Matrix<double, 12, 1> bias =
        policy.bias(q, qd, Eigen::Vector4d::Zero(), Eigen::Matrix<double, 10, 1>::Zero());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(16, 16);
    K.topLeftCorner(12, 12) = M;
    K.topRightCorner(12, 4) = J.transpose();
    K.bottomLeftCorner(4, 12) = J;
    Eigen::VectorXd rhs(16);
    rhs << -bias, centripetal ? Eigen::Vector4d(-jdot_qd) : Eigen::Vector4d::Zero();
    const Eigen::VectorXd qdd_collo = K.fullPivLu().solve(rhs).head(12);

    mj.set_state(q, qd);
    Eigen::VectorXd qacc(12);
    for (int i = 0; i < 12; ++i) qacc[i] = mj.d->qacc[mj.dof_of[i]];
    worst = std::max(worst, per_entry_error(T * qacc, qdd_collo, 1e-3));
  }
  return worst;
}

}  // namespace

TEST_CASE("MuJoCo's closed five-bars accelerate as collo's constrained dynamics",
          "[baleka][sim][physics]") {
  const double d = baleka::sim::ModelOptions{}.closure_impedance;
  const double error = closure_acceleration_error(d);
  for (double other : {0.95, 0.99, 0.999, 0.9999, 0.99999})
    WARN("closure impedance " << other << ": largest per-entry relative difference "
                              << closure_acceleration_error(other));
  INFO("default impedance " << d << ": " << error);
  CHECK(error < 0.01);
  // The check tells a soft closure apart: MuJoCo's default-like 0.95 is 30 % off.
  CHECK(closure_acceleration_error(0.95) > 10 * error);
  // The 0.55 % that is left is MuJoCo's: its equality constraints hold J qacc = a_ref, without
  // the centripetal J' q' (the closure drifts by it and solref pulls it back: the replays'
  // closure gap of about 0.2 mm). Collo's accelerations without J' q' agree to 6e-4, and that
  // rest is the soft constraint's regularisation, (1 - d) / d: it shrinks tenfold from d = 0.999
  // to 0.9999. MuJoCo clamps d at 0.9999 (mjMAXIMP), so 0.99999 changes nothing.
  const double without_centripetal = closure_acceleration_error(d, false);
  const double softer = closure_acceleration_error(0.999, false);
  INFO("without J' q': " << without_centripetal << " at d = " << d << ", " << softer
                         << " at 0.999; with it at 0.99999: "
                         << closure_acceleration_error(0.99999));
  CHECK(without_centripetal < 1e-3);
  CHECK(softer > 5 * without_centripetal);
  CHECK(closure_acceleration_error(0.99999) == error);
}

TEST_CASE("The rig's mass matrix is collo's plus the boom's out-of-plane motion, entry by entry",
          "[baleka][sim][physics]") {
  // At the upright height the robot's plane is vertical, Rx from the yaw axis and its body Ry
  // from the pitch hinge. Collo's planar model (appendix A) keeps each point's in-plane velocity:
  // forward x_b' from the yaw, vertical y_b' from the pitch. On the rig a point of mass m at
  // forward offset s and height offset h from the body also moves out of the plane: the yaw
  // gives it a radial velocity -s yaw', the pitch (Ry sin(theta) + h) theta', and every link
  // turns with the yaw and the pitch rates (MuJoCo's link inertias are isotropic). With
  // yaw' = x_b' / Rx, theta' = y_b' / (Ry cos(theta)), the difference is, worked out by hand:
  //   dM_xx = (sum m s^2 + sum I - (I_boom - I_boom,axial) sin^2(theta)) / Rx^2
  //   dM_yy = (sum m (Ry sin(theta) + h)^2 + sum I + m_boom (L sin(theta))^2) / (Ry cos(theta))^2
  //   dM_xy = sum m s (Ry sin(theta) + h) / (Rx Ry cos(theta)),   every other entry 0,
  // the sums over the robot's bodies (the boom's CoM lies in the yaw's radial plane: s = 0), the
  // boom's own yaw inertia less by its tilt (it is I about its across axis, 1 % of I along it).
  const baleka::Parameters p;
  const baleka::Policy policy{baleka::Model(p)};
  baleka::sim::ModelOptions o;
  Mujoco mj(p, o);
  REQUIRE(mj.m->nv == 12);
  const Eigen::MatrixXd T = baleka::sim::relative_to_absolute();
  const Eigen::MatrixXd Tinv = T.inverse();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(-1, 1);
  const int boom = mj_name2id(mj.m, mjOBJ_BODY, "boom");
  double worst = 0, worst_planar = 0, worst_diagonal = 0, worst_coupling = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = closed_pose(p, 0.5 + 0.2 * unit(rng), p.boom_upright_height);
    q[0] = 3 * unit(rng);
    q[2] += 0.3 * unit(rng), q[4] += 0.3 * unit(rng);
    std::tie(q[3], q[5]) = baleka::sim::close_leg(p, q[2], q[4]);
    q[6] = 0.005 * unit(rng), q[11] = 0.005 * unit(rng);
    mj.set_state(q, Eigen::VectorXd::Zero(12));
    Eigen::Matrix<double, 12, 12, Eigen::RowMajor> m_mj;
    mj_fullM(mj.m, m_mj.data(), mj.d->qM);
    const double pitch = mj.d->qpos[mj.pitch_qpos];
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(12, 12);
    P(mj.yaw_dof, 0) = 1 / p.boom_radius_x;
    P(mj.pitch_dof, 1) = 1 / (p.boom_radius_y * std::cos(pitch));
    for (int i = 2; i < 12; ++i)
      for (int j = 2; j < 12; ++j) P(mj.dof_of[i], j) = Tinv(i, j);
    const Eigen::MatrixXd m_rig = P.transpose() * m_mj * P;
    const Eigen::MatrixXd m_collo = policy.mass_matrix(q);

    const double* R = mj.d->xmat + 9 * mj.body_id;
    const Eigen::Vector3d forward(R[0], R[3], R[6]);
    const Eigen::Vector3d centre(mj.d->xpos + 3 * mj.body_id);
    double sxx = 0, syy = 0, sxy = 0;
    for (int b = mj.body_id; b < mj.m->nbody; ++b) {  // the body and everything below it
      const double m = mj.m->body_mass[b];
      const Eigen::Vector3d c(mj.d->xipos + 3 * b);
      const double s = (c - centre).dot(forward), h = c.z() - centre.z();
      const double lever = p.boom_radius_y * std::sin(pitch) + h;
      sxx += m * s * s + mj.m->body_inertia[3 * b];
      syy += m * lever * lever + mj.m->body_inertia[3 * b];
      sxy += m * s * lever;
    }
    syy += mj.m->body_mass[boom] * std::pow(p.boom_com_from_pivot * std::sin(pitch), 2);
    // The boom is pitched: the yaw turns it about an axis theta from its own vertical one.
    const double* boom_inertia = mj.m->body_inertia + 3 * boom;  // tangent, along, across
    sxx -= (boom_inertia[2] - boom_inertia[1]) * std::pow(std::sin(pitch), 2);
    const double rx = p.boom_radius_x, ry = p.boom_radius_y * std::cos(pitch);
    Eigen::MatrixXd dM = Eigen::MatrixXd::Zero(12, 12);
    dM(0, 0) = sxx / (rx * rx);
    dM(1, 1) = syy / (ry * ry);
    dM(0, 1) = dM(1, 0) = sxy / (rx * ry);
    const double e = per_entry_error(m_collo + dM, m_rig, 1e-9);
    worst = std::max(worst, e);
    worst_planar = std::max(worst_planar, per_entry_error(m_collo, m_rig, 1e-9));
    for (int i = 0; i < 12; ++i)
      worst_diagonal = std::max(worst_diagonal, std::abs(m_collo(i, i) / m_rig(i, i) - 1));
    worst_coupling =
        std::max(worst_coupling, std::abs(m_rig(0, 1)) / std::sqrt(m_rig(0, 0) * m_rig(1, 1)));
    INFO("trial " << trial << ": dM_xx " << dM(0, 0) << ", dM_yy " << dM(1, 1) << ", dM_xy "
                  << dM(0, 1) << "; rig - collo " << (m_rig - m_collo).topLeftCorner(2, 2));
    CHECK(e < 1e-6);
  }
  WARN("rig against collo + the out-of-plane terms: largest per-entry relative difference "
       << worst << " (collo alone: " << worst_planar << ", diagonal " << worst_diagonal
       << ", M_xy / sqrt(M_xx M_yy) " << worst_coupling << ")");
  // Collo's own model is within 1 % of the rig's diagonal (M_yy's tan^2 term is the most), and
  // the rig's M_xy, which collo's model does not have, is 1e-3 of the diagonal's scale.
  CHECK(worst_diagonal < 0.012);
  CHECK(worst_coupling < 1e-3);
}

TEST_CASE("The LQR's model accelerates as MuJoCo's closed five-bars", "[baleka][sim][lqr]") {
  // constrained_acceleration() is the model the gains come from: against MuJoCo's planar
  // variant with stiff closures, no floor, no motor friction, torques on the hips.
  const baleka::Parameters p = without_boom();
  baleka::sim::ModelOptions o = free_planar();
  Mujoco mj(p, o);
  const Eigen::MatrixXd T = baleka::sim::relative_to_absolute();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(-1, 1);
  const baleka::Model model(p);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q = closed_pose(p, 0.5 + 0.2 * unit(rng), 0.45);
    const Eigen::Matrix<double, 4, 12> J = closure_jacobian(model.kinematics(), q);
    Eigen::VectorXd qd(12);
    for (int i = 0; i < 12; ++i) qd[i] = unit(rng);
    qd -= J.transpose() * (J * J.transpose()).ldlt().solve(J * qd);
    const Eigen::Vector4d u(3 * unit(rng), 3 * unit(rng), 3 * unit(rng), 3 * unit(rng));
    mj.set_state(q, qd);
    for (int m = 0; m < 4; ++m) mj.d->ctrl[mj.actuator_of[m]] = u[m];
    mj_forward(mj.m, mj.d);
    Eigen::VectorXd qacc(12);
    for (int i = 0; i < 12; ++i) qacc[i] = mj.d->qacc[mj.dof_of[i]];
    Eigen::Matrix<double, 24, 1> x;
    x << q, qd;
    const Eigen::VectorXd collo = baleka::sim::constrained_acceleration(p, x, u, {false, false});
    CHECK(per_entry_error(T * qacc, collo, 1e-3) < 0.01);
    // Its linearisation: qdd's rows only, with xdot = qd on top.
    Eigen::Matrix<double, 24, 24> A;
    Eigen::Matrix<double, 24, 4> B;
    baleka::sim::linearize_constrained(p, x, u, {false, false}, A, B);
    CHECK((A.topLeftCorner<12, 12>()).isZero(0));
    CHECK((A.topRightCorner<12, 12>() - Eigen::Matrix<double, 12, 12>::Identity()).isZero(0));
    CHECK((B.topRows<12>()).isZero(0));
    // qdd is affine in u: B's columns predict a torque step exactly.
    const Eigen::Vector4d du(0.5, -0.3, 0.2, 0.1);
    const Eigen::VectorXd stepped =
        baleka::sim::constrained_acceleration(p, x, u + du, {false, false});
    CHECK((stepped - collo - B.bottomRows<12>() * du).cwiseAbs().maxCoeff() <
          1e-5 * (1 + collo.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("The LQR's model holds the feet in stance as MuJoCo's pinned soles",
          "[baleka][sim][lqr]") {
  // constrained_acceleration() with feet in stance holds each stance foot's point (the sole,
  // after its deflection D) where it is. MuJoCo's planar variant with that sole connected to the
  // world has the same constrained dynamics, entry by entry (the closures' 1 % bound, above).
  const baleka::Parameters p = without_boom();
  baleka::sim::ModelOptions o = free_planar();
  o.foot_pins = true;
  const baleka::Model model(p);
  const baleka::Kinematics& k = model.kinematics();
  const Eigen::MatrixXd T = baleka::sim::relative_to_absolute();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (const std::array<bool, 2> stance : {std::array{true, false}, std::array{true, true}}) {
    const auto held = [&](const Eigen::VectorXd& q) {
      Eigen::VectorXd c(4 + 2 * (stance[0] + stance[1]));
      c.head<4>() = closures(k, q);
      int row = 4;
      for (int leg = 0; leg < 2; ++leg)
        if (stance[leg]) {
          const int b = leg ? 7 : 2;
          c.segment<2>(row) = k.foot(q[0], q[1], q[b + 2], q[b + 3], q[b + 4]);
          row += 2;
        }
      return c;
    };
    double worst = 0, worst_free = 1e300;
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd q = closed_pose(p, 0.5 + 0.2 * unit(rng), 0.45);
      q[6] = 0.003 * unit(rng), q[11] = 0.003 * unit(rng);
      const Eigen::MatrixXd J = jacobian_by_differences(held, q);
      Eigen::VectorXd qd(12);
      for (int i = 0; i < 12; ++i) qd[i] = unit(rng);
      qd -= J.transpose() * (J * J.transpose()).ldlt().solve(J * qd);  // a motion they allow
      const Eigen::Vector4d u(3 * unit(rng), 3 * unit(rng), 3 * unit(rng), 3 * unit(rng));
      Eigen::Matrix<double, 24, 1> x;
      x << q, qd;
      const Eigen::VectorXd lqr = baleka::sim::constrained_acceleration(p, x, u, stance);
      const auto mujoco_acceleration = [&](bool pinned) {
        Mujoco mj(p, o);
        mj.set_state(q, qd);
        for (int leg = 0; leg < 2; ++leg)
          if (pinned && stance[leg]) mj.pin_foot(leg);
        for (int m = 0; m < 4; ++m) mj.d->ctrl[mj.actuator_of[m]] = u[m];
        mj_forward(mj.m, mj.d);
        Eigen::VectorXd qacc(12);
        for (int i = 0; i < 12; ++i) qacc[i] = mj.d->qacc[mj.dof_of[i]];
        return Eigen::VectorXd(T * qacc);
      };
      worst = std::max(worst, per_entry_error(mujoco_acceleration(true), lqr, 1e-3));
      // The check sees the pins: the same robot with its feet free is far off.
      worst_free = std::min(worst_free, per_entry_error(mujoco_acceleration(false), lqr, 1e-3));
    }
    INFO("stance " << stance[0] << stance[1] << ": largest per-entry difference " << worst
                   << ", with the feet free " << worst_free);
    CHECK(worst < 0.01);
    CHECK(worst_free > 0.1);
  }
}

TEST_CASE("The LQR's feedback holds the plan's start, which its feed-forward alone does not",
          "[baleka][sim][lqr]") {
  const baleka::Parameters p;
  const std::string data = BALEKA_TEST_DATA;
  baleka::sim::Commands commands = baleka::sim::read_commands(data + "/baleka_commands_1.5.csv");
  const auto plan = baleka::sim::read_plan(data + "/baleka_stitched_1.5.csv");
  const auto gains = baleka::sim::tracking_gains(p, commands, plan, {});
  REQUIRE(static_cast<int>(gains.K.size()) == commands.rows());
  CHECK(gains.stance[0] != "");
  CHECK(gains.K[0].allFinite());
  CHECK(gains.K[0].cwiseAbs().maxCoeff() > 1);  // N m per rad or m: the feedback is not nil
  // gains.csv round trip, and the refusals of a file that does not fit the commands.
  const std::string file =
      (std::filesystem::temp_directory_path() / "baleka_gains_test.csv").string();
  baleka::sim::write_gains_csv(gains, file);
  const baleka::sim::TrackingGains back = baleka::sim::read_gains(file);
  REQUIRE(back.K.size() == gains.K.size());
  CHECK(back.stance == gains.stance);
  double worst = 0;
  for (std::size_t r = 0; r < gains.K.size(); ++r)
    worst = std::max(worst, (back.K[r] - gains.K[r]).cwiseAbs().maxCoeff() /
                                (1 + gains.K[r].cwiseAbs().maxCoeff()));
  CHECK(worst < 1e-8);
  CHECK_NOTHROW(baleka::sim::check_gains_match(back, commands));
  baleka::sim::Commands shorter = commands;
  shorter.t.conservativeResize(commands.rows() - 1);
  shorter.position.conservativeResize(commands.rows() - 1, 4);
  CHECK_THROWS_WITH(baleka::sim::check_gains_match(back, shorter),
                    Catch::Contains("the gains have " + std::to_string(commands.rows()) + " rows"));
  baleka::sim::TrackingGains shifted = back;
  shifted.t[3] += 1e-3;
  CHECK_THROWS_WITH(baleka::sim::check_gains_match(shifted, commands),
                    Catch::Contains("the gains' row 4 is at t ="));
  {
    std::ifstream in(file);
    std::string header, zeroth, first;
    std::getline(in, header);
    std::getline(in, zeroth);
    std::getline(in, first);
    const std::string bad =
        (std::filesystem::temp_directory_path() / "baleka_gains_nan.csv").string();
    std::ofstream out(bad);
    out << header << '\n' << zeroth << '\n' << first.substr(0, first.rfind(',')) << ",nan\n";
    out.close();
    CHECK_THROWS_WITH(baleka::sim::read_gains(bad), Catch::Contains("line 3"));
  }
  baleka::sim::TrackingGains open_loop = gains;
  for (auto& K : open_loop.K) K.setZero();
  baleka::sim::SimulationOptions o;
  o.from_plan = true;
  o.model.motor_friction = false;
  o.hold_after = 0;
  o.controller.kind = baleka::sim::Controller::lqr;
  o.controller.friction_compensation = false;
  double rms[2];
  for (int c = 0; c < 2; ++c) {
    o.controller.gains = c ? &gains : &open_loop;
    const auto r = baleka::sim::simulate(p, o, commands, &plan);
    const auto h = baleka::sim::headline(p, r, commands, &plan, o);
    INFO((c ? "lqr" : "feed-forward alone") << ": height RMS " << h.height_rms << ", speed "
                                            << h.mean_speed << " of " << h.planned_speed);
    rms[c] = h.height_rms;
    if (c) {
      CHECK_FALSE(h.fell);
      CHECK(h.height_rms < 0.015);
      CHECK(h.mean_speed == Approx(h.planned_speed).epsilon(0.1));
    }
  }
  CHECK(rms[1] < 0.5 * rms[0]);
  // Bad requests: no gains, or gains for other commands.
  o.controller.kind = baleka::sim::Controller::lqr;
  o.controller.gains = nullptr;
  CHECK_THROWS_WITH(baleka::sim::simulate(p, o, commands, &plan),
                    Catch::Contains("the LQR controller needs one gain per command"));
  o.controller.gains = &gains;
  CHECK_THROWS_WITH(baleka::sim::simulate(p, o, commands, nullptr),
                    Catch::Contains("the LQR controller needs the plan"));
  o.delay = -1;
  CHECK_THROWS_WITH(baleka::sim::simulate(p, o, commands, &plan), Catch::Contains("delay is -1"));
}
