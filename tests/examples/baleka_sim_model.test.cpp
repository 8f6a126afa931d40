// SPDX-License-Identifier: MIT
// Baleka II in MuJoCo against collo's model: the planar variant must be the same robot, so
// MuJoCo's mass matrix and bias forces equal collo's AD equations of motion mapped by T.

#include <catch2/catch.hpp>
#include <random>

#include "../../examples/baleka/robot/baleka_model.hpp"
#include "../../examples/baleka/simulation/baleka_sim_mujoco.hpp"

namespace {

baleka::Parameters boomless() {
  baleka::Parameters p;
  p.boom_mass = 0;
  p.boom_inertia = 0;
  return p;
}

// A random state inside the model's range (closure not needed: M and C + G do not see it).
void random_state(std::mt19937& rng, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  std::uniform_real_distribution<double> angle(0.6, 2.5), spread(-0.8, 0.8), unit(-1, 1);
  q.resize(12);
  qd.resize(12);
  q[0] = 2 * unit(rng);
  q[1] = 0.4 + 0.2 * unit(rng);
  for (int base : {2, 7}) {
    q[base] = angle(rng);
    q[base + 1] = q[base] + spread(rng) + 0.9;
    q[base + 2] = angle(rng);
    q[base + 3] = q[base + 2] + spread(rng) - 0.9;
    q[base + 4] = 0.01 * unit(rng);
  }
  for (int i = 0; i < 12; ++i) qd[i] = 3 * unit(rng);
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("MuJoCo's planar Baleka has collo's mass matrix and bias forces",
          "[baleka][sim][model]") {
  const baleka::Parameters p = boomless();
  const baleka::Policy policy{baleka::Model(p)};
  baleka::sim::ModelOptions o;
  o.variant = baleka::sim::Variant::planar;
  o.motor_friction = false;  // collo's model: frictionless motors
  baleka::sim::Mujoco mj(p, o);
  REQUIRE(mj.m->nv == 12);
  const Eigen::MatrixXd T = baleka::sim::relative_to_absolute();
  std::mt19937 rng(14);
  Eigen::VectorXd q, qd;
  double worst_m = 0, worst_bias = 0;
  for (int trial = 0; trial < 50; ++trial) {
    random_state(rng, q, qd);
    mj.set_state(q, qd);
    Eigen::VectorXd q_back(12), qd_back(12);
    mj.get_state(q_back, qd_back);
    REQUIRE((q_back - q).cwiseAbs().maxCoeff() < 1e-12);
    REQUIRE((qd_back - qd).cwiseAbs().maxCoeff() < 1e-12);

    Eigen::Matrix<double, 12, 12, Eigen::RowMajor> m_mj;
    mj_fullM(mj.m, m_mj.data(), mj.d->qM);
    // MuJoCo's order of dofs is collo's (the tree is built in that order).
    for (int i = 0; i < 12; ++i) REQUIRE(mj.dof_of[i] == i);
    const Eigen::MatrixXd m_collo = T.transpose() * policy.mass_matrix(q) * T;
    worst_m = std::max(worst_m, relative_error(m_mj, m_collo));

    // collo's bias holds the sole's spring and damper, which MuJoCo keeps in qfrc_passive.
    Eigen::VectorXd bias_mj(12);
    for (int i = 0; i < 12; ++i) bias_mj[i] = mj.d->qfrc_bias[i] - mj.d->qfrc_passive[i];
    const Eigen::VectorXd bias_collo =
        T.transpose() *
        policy.bias(q, qd, Eigen::Vector4d::Zero(), Eigen::Matrix<double, 10, 1>::Zero());
    worst_bias = std::max(worst_bias, relative_error(bias_mj, bias_collo));
  }
  INFO("largest relative differences: M " << worst_m << ", C + G " << worst_bias);
  CHECK(worst_m < 1e-8);
  CHECK(worst_bias < 1e-8);
}

TEST_CASE("MuJoCo's planar Baleka has collo's energies", "[baleka][sim][model]") {
  const baleka::Parameters p = boomless();
  const baleka::Policy policy{baleka::Model(p)};
  baleka::sim::ModelOptions o;
  o.variant = baleka::sim::Variant::planar;
  o.motor_friction = false;  // collo's model: frictionless motors
  baleka::sim::Mujoco mj(p, o);
  mj.m->opt.enableflags |= mjENBL_ENERGY;
  std::mt19937 rng(7);
  Eigen::VectorXd q, qd;
  for (int trial = 0; trial < 10; ++trial) {
    random_state(rng, q, qd);
    mj.set_state(q, qd);
    const double kinetic = policy.kinetic_energy(q, qd), potential = policy.potential_energy(q);
    CHECK(mj.d->energy[1] == Approx(kinetic).epsilon(1e-9));
    // MuJoCo's gravity energy is relative to z = 0, as collo's is to y = 0.
    CHECK(mj.d->energy[0] == Approx(potential).epsilon(1e-9));
  }
}

TEST_CASE("The planar variant without damping, contact or closures conserves energy",
          "[baleka][sim][model]") {
  baleka::sim::ModelOptions o;
  o.variant = baleka::sim::Variant::planar;
  o.motor_friction = false;  // collo's model: frictionless motors
  o.floor = false;
  o.sole_damping = false;
  o.closures = false;
  o.timestep = 1e-4;
  baleka::sim::Mujoco mj(boomless(), o);
  mj.m->opt.enableflags |= mjENBL_ENERGY;
  mj.m->opt.integrator = mjINT_RK4;
  std::mt19937 rng(5);
  Eigen::VectorXd q, qd;
  random_state(rng, q, qd);
  qd *= 0.3;
  mj.set_state(q, qd);
  const double e0 = mj.d->energy[0] + mj.d->energy[1];
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {  // 0.5 s
    mj_step(mj.m, mj.d);
    mj_energyPos(mj.m, mj.d);
    mj_energyVel(mj.m, mj.d);
    worst = std::max(worst, std::abs(mj.d->energy[0] + mj.d->energy[1] - e0));
  }
  const double kinetic0 = 0.5 * qd.squaredNorm();  // scale only, for the message
  INFO("energy drift " << worst << " J of " << e0 << " J (kinetic scale " << kinetic0 << ")");
  // The legs fall freely and swing: a few joules move between the energies.
  CHECK(worst < 1e-6 * std::max(1.0, std::abs(e0)));
}

TEST_CASE("The generated closures hold the five-bar shut in the reference pose",
          "[baleka][sim][model]") {
  const baleka::Parameters p;
  for (auto variant : {baleka::sim::Variant::planar, baleka::sim::Variant::rig}) {
    baleka::sim::ModelOptions o;
    o.variant = variant;
    baleka::sim::Mujoco mj(p, o);
    mj_forward(mj.m, mj.d);  // qpos0: the reference pose
    CHECK(mj.closure_error(0) < 1e-12);
    CHECK(mj.closure_error(1) < 1e-12);
    // The closed leg from close_leg() at another pose is closed in MuJoCo too.
    const auto [ll, lr] = baleka::sim::close_leg(p, 1.2, 2.1);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(12), qd = Eigen::VectorXd::Zero(12);
    q << 0.0, 0.5, 1.2, ll, 2.1, lr, 0.0, 1.2, ll, 2.1, lr, 0.0;
    mj.set_state(q, qd);
    CHECK(mj.closure_error(0) < 1e-12);
    CHECK(mj.closure_error(1) < 1e-12);
  }
}
