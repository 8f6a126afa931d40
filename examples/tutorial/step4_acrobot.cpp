// SPDX-License-Identifier: MIT
// Tutorial step 4 (docs/tutorial.md): a second-order model written with collo/mechanics.
// The acrobot: two links on a fixed pivot, q1 the angle of link 1 from the downward vertical,
// q2 the angle of link 2 relative to link 1, a motor torque u on q2 only. collo generates its
// equations of motion by AD from the two bodies' poses; this program checks them against the
// textbook ones (Spong 1995, Tedrake's Underactuated Robotics, ch. 3) at random states, then
// swings the acrobot up.

#include <cmath>
#include <collo/collo.hpp>
#include <collo/mechanics/lagrangian_system.hpp>
#include <collo/solvers/ipopt.hpp>
#include <cstdio>
#include <numbers>
#include <random>
#include <tuple>

struct Acrobot {
  static constexpr int nq = 2, nu = 1, nf = 0;          // q = [q1, q2], u = torque at the elbow
  double m1 = 1.0, l1 = 1.0, lc1 = 0.5, I1 = 1.0 / 12;  // mass, length, pivot-to-CoM, inertia
  double m2 = 1.0, lc2 = 0.5, I2 = 1.0 / 12;            // (uniform rods of 1 kg and 1 m)
  double g = 9.81;

  auto terms() const {
    using namespace collo::mechanics;
    using std::cos, std::sin;
    auto link1 = body<0>(  // its pose depends on q1 only
        m1, I1,
        [lc1 = lc1](const auto& c, auto& pose) {
          pose.position << lc1 * sin(c[0]), -lc1 * cos(c[0]);
          pose.angle = c[0];
        },
        g);
    auto link2 = body<0, 1>(  // on q1 and q2: c[0] = q1, c[1] = q2
        m2, I2,
        [l1 = l1, lc2 = lc2](const auto& c, auto& pose) {
          pose.position << l1 * sin(c[0]) + lc2 * sin(c[0] + c[1]),
              -l1 * cos(c[0]) - lc2 * cos(c[0] + c[1]);
          pose.angle = c[0] + c[1];
        },
        g);
    return std::tuple{link1, link2, actuation<0, 1>({1.0})};  // u_0 drives q2 with gain 1
  }
};

using System = collo::mechanics::LagrangianSystem<Acrobot>;

// The textbook residual M(q) qdd + C(q, qd) qd + G(q) - B u, written out by hand.
Eigen::Vector2d textbook_residual(const Acrobot& a, const Eigen::Vector2d& q,
                                  const Eigen::Vector2d& qd, const Eigen::Vector2d& qdd, double u) {
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double s1 = std::sin(q[0]), s12 = std::sin(q[0] + q[1]);
  const double h = a.m2 * a.l1 * a.lc2;
  Eigen::Matrix2d M;
  M(0, 0) = a.I1 + a.I2 + a.m1 * a.lc1 * a.lc1 + a.m2 * (a.l1 * a.l1 + a.lc2 * a.lc2) + 2 * h * c2;
  M(0, 1) = M(1, 0) = a.I2 + a.m2 * a.lc2 * a.lc2 + h * c2;
  M(1, 1) = a.I2 + a.m2 * a.lc2 * a.lc2;
  const Eigen::Vector2d coriolis(-h * s2 * (2 * qd[0] * qd[1] + qd[1] * qd[1]),
                                 h * s2 * qd[0] * qd[0]);
  const Eigen::Vector2d gravity((a.m1 * a.lc1 + a.m2 * a.l1) * a.g * s1 + a.m2 * a.g * a.lc2 * s12,
                                a.m2 * a.g * a.lc2 * s12);
  return M * qdd + coriolis + gravity - Eigen::Vector2d(0, u);
}

int main() {
  const System system;
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> pick(-3.0, 3.0);
  double largest_difference = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector2d q(pick(rng), pick(rng)), qd(pick(rng), pick(rng)),
        qdd(pick(rng), pick(rng));
    const collo::Vector<double, 1> u(pick(rng));
    collo::Vector<double, 2> r;
    system.residual<double>(q, qd, qdd, u, collo::Vector<double, 0>(), r);
    const Eigen::Vector2d expected = textbook_residual(system.model(), q, qd, qdd, u[0]);
    largest_difference = std::max(largest_difference, (r - expected).cwiseAbs().maxCoeff());
  }
  std::printf("equations of motion: largest |AD - textbook| over 100 random states %s 1e-12\n",
              largest_difference < 1e-12 ? "<" : ">=");

  // The swing-up: from hanging at rest to upright at rest in 4 s, |u| <= 15 N m.
  using collo::var::u;
  collo::OptimalControlProblem problem(system, collo::RadauIIA<3>{}, collo::Mesh::fixed(40, 4.0));
  problem.bound(u(0), -15.0, 15.0);
  const Eigen::Vector4d hanging(0, 0, 0, 0), upright(std::numbers::pi, 0, 0, 0);  // [q, qd]
  problem.fix_initial_state(hanging);
  problem.fix_final_state(upright);
  problem.guess_linear(hanging, upright);
  problem.add_cost(collo::ControlEffort(1.0));
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  std::printf("swing-up: %s, q1(T) = %.4f rad\n", collo::to_string(s.status),
              s.q()(s.t.size() - 1, 0));

  const bool ok = largest_difference < 1e-12 && s.success();
  if (!ok)
    std::fprintf(stderr,
                 "step 4: expected the AD residual within 1e-12 of the textbook one (largest "
                 "difference %.3g) and a successful swing-up (%s)\n",
                 largest_difference, s.solver_status.c_str());
  return ok ? 0 : 1;
}
