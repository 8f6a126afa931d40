// SPDX-License-Identifier: MIT
// The Baleka II model and its validation tasks (dissertation 5.2), on settings that run in CI.

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <random>

#include "../../examples/baleka/baleka_forward_kinematics.hpp"
#include "../../examples/baleka/baleka_solve.hpp"

using Catch::Contains;

namespace {
const baleka::Model& model() {
  static const baleka::Model m;
  return m;
}
}  // namespace

TEST_CASE("Baleka mass matrix is symmetric positive definite within the bounds",
          "[baleka][model]") {
  const baleka::Policy policy(model());
  const auto& k = model().kinematics();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> height(0.45, 0.95), fx(-0.15, 0.15), fy(0.2, 0.42),
      deflection(-0.01, 0.01), xb(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const double y = height(rng), x_body = xb(rng);
    Eigen::VectorXd x = baleka::rest_state(k, x_body, y, x_body + fx(rng), y - fy(rng));
    Eigen::Matrix<double, 12, 1> q = x.head(12);
    q[baleka::kLegA.deflection] = deflection(rng);
    q[baleka::kLegB.deflection] = deflection(rng);
    const Eigen::Matrix<double, 12, 12> M = policy.mass_matrix(q);
    CHECK((M - M.transpose()).cwiseAbs().maxCoeff() < 1e-12);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    CHECK(eig.eigenvalues().minCoeff() > 0);
  }
}

TEST_CASE("Baleka kinematics agree with appendix C's forward kinematics", "[baleka][model]") {
  const auto& k = model().kinematics();
  const auto& p = model().parameters();
  for (double left : {-1.2, -0.9, -0.5, -0.2})
    for (double right : {0.2, 0.6, 1.0, 1.24}) {
      CAPTURE(left, right);
      const baleka::MotorFrameFoot c = baleka::forward_kinematics(p, left, right);
      // Appendix B's foot (Y up, relative to the body CoM) from the same link angles.
      const Eigen::Vector2d foot = k.foot(0.0, 0.0, c.ur, c.lr, 0.0);
      CHECK(foot.x() == Approx(c.x).margin(1e-12));
      CHECK(-foot.y() - p.hip_drop == Approx(c.y).margin(1e-12));
      // C.8's LR angle closes the chain: |ankle_R - knee_L| = L_LL.
      const Eigen::Vector2d gap = k.ankle_right(0.0, 0.0, c.ur, c.lr) - k.knee_left(0.0, 0.0, c.ul);
      CHECK(gap.norm() == Approx(p.lower_left.length).margin(1e-12));
      CHECK(c.r == Approx(std::hypot(c.x, c.y)));
    }
  // Rest (motors at 0): the dissertation's rest pose, knees near 0 (about 10 deg here).
  const baleka::MotorFrameFoot rest = baleka::forward_kinematics(p, 0.0, 0.0);
  CHECK(rest.phi == Approx(0.0).margin(0.05));
}

TEST_CASE("Baleka standby pose has knees near 77 degrees", "[baleka][model]") {
  // Foot straight below the body at r = 0.35 m (dissertation 6.4: body 0.35 m, knees 77 deg).
  const auto& k = model().kinematics();
  const baleka::LegAngles a =
      baleka::leg_inverse_kinematics(k, Eigen::Vector2d(0.0, -0.35 - 0.00836));
  const double left = k.knee_left_angle(a.ul, a.ll) * 180 / M_PI;
  const double right = k.knee_right_angle(a.ur, a.lr) * 180 / M_PI;
  CHECK(left == Approx(77).margin(3));
  CHECK(right == Approx(77).margin(3));
}

TEST_CASE("Baleka bad parameters and poses are refused by name", "[baleka][errors]") {
  baleka::Parameters bad;
  bad.body_mass = -1;
  CHECK_THROWS_WITH(baleka::Model(bad), Contains("body_mass is -1"));
  bad = {};
  bad.knee_min = bad.knee_max + 0.1;
  CHECK_THROWS_WITH(baleka::Model(bad), Contains("knee bounds"));
  bad = {};
  bad.lower_left.mass = 0;
  CHECK_THROWS_WITH(baleka::Model(bad), Contains("lower_left mass is 0"));
  const auto& k = model().kinematics();
  CHECK_THROWS_WITH(baleka::rest_state(k, 0, 0.3, 0, 0.5), Contains("not above the feet"));
  CHECK_THROWS_WITH(baleka::rest_state(k, 0, 0.95, 0, 0.1), Contains("cannot be reached"));
  baleka::ProblemOptions o;
  o.nodes = 0;
  CHECK_THROWS_WITH(baleka::make_problem(model(), o), Contains("N is 0"));
}

TEST_CASE("Baleka high drop: free fall on the boom, no contact, nothing sideways",
          "[baleka][validation][slow]") {
  const char* integrator = GENERATE("radau2", "bwe");
  CAPTURE(integrator);
  baleka::ProblemOptions o;
  o.tableau = collo::integrator_from_name(integrator);
  o.nodes = std::string(integrator) == "bwe" ? 40 : 20;
  const auto r = baleka::solve_task(model(), baleka::Task::high_drop, o, baleka::ipopt_options());
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  const collo::Solution& s = r.final;
  const Eigen::MatrixXd feet = baleka::foot_positions(model(), s);
  // Nothing drives x: it moves only by the legs' small passive swing (below 0.1 mm here).
  CHECK(s.x.col(baleka::XB).cwiseAbs().maxCoeff() < 1e-4);
  CHECK(s.x.col(12 + baleka::XB).cwiseAbs().maxCoeff() < 1e-3);
  CHECK(s.u.cwiseAbs().maxCoeff() < 1e-9);
  CHECK(s.x.col(baleka::kLegA.deflection).cwiseAbs().maxCoeff() < 1e-4);
  for (int grf : {baleka::GRF_A, baleka::GRF_B}) CHECK(s.forces().col(grf).maxCoeff() < 1e-3);
  CHECK(std::min(feet.col(1).minCoeff(), feet.col(3).minCoeff()) > 0.2);  // never touches
  // The body falls, and the body-foot distance stays (nearly) constant.
  CHECK(s.x(s.x.rows() - 1, baleka::YB) < 0.95 - 0.2);
  const Eigen::VectorXd gap = s.x.col(baleka::YB) - feet.col(1);
  CHECK(gap.maxCoeff() - gap.minCoeff() < 0.02);
  // Initial vertical acceleration: the boom makes it exceed g (eq. 31). By hand, from the
  // parameters: a boom pendulum carrying the robot at its tip, with the legs either locked to the
  // body or (the other bound) floating free of it.
  const auto& p = model().parameters();
  const double ky = p.boom_com_from_pivot / p.boom_radius_y;
  const double c2 = 1 - std::pow((0.95 - p.boom_pivot_height) / p.boom_radius_y, 2);
  auto accel = [&](double carried) {
    return -(carried + p.boom_mass * ky) * p.gravity /
           (carried + p.boom_mass * ky * ky +
            p.boom_inertia / (p.boom_radius_y * p.boom_radius_y * c2));
  };
  const double locked = accel(p.robot_mass()), floating = accel(p.body_mass);
  const double ydd = s.qdd()(1, baleka::YB);
  CHECK(-ydd > p.gravity);
  CHECK(ydd < locked + 1e-3);
  CHECK(ydd > floating - 1e-3);
}

TEST_CASE("Baleka low drop: the feet reach the ground at the free-fall time",
          "[baleka][validation][slow]") {
  // With zero torque the horizon ends at the landing (see baleka_tasks.hpp): check the fall, the
  // contact conditions up to and at the landing, and the bounds.
  baleka::ProblemOptions o;
  o.nodes = 20;
  const auto r = baleka::solve_task(model(), baleka::Task::low_drop, o, baleka::ipopt_options());
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  const collo::Solution& s = r.final;
  const Eigen::MatrixXd feet = baleka::foot_positions(model(), s);
  const Eigen::VectorXd grf = s.forces().col(baleka::GRF_A);
  const int last = static_cast<int>(s.t.size()) - 1;
  // Free fall of 0.3 m at 9.81 to 10.2 m/s^2 takes 0.243-0.247 s.
  CHECK(feet(last, 1) < 1e-4);
  CHECK(s.t[last] == Approx(0.245).margin(0.01));
  for (int k = 0; k < s.t.size(); ++k) {
    CHECK(feet(k, 1) >= -1e-6);                   // never below ground
    if (feet(k, 1) > 1e-3) CHECK(grf[k] < 1e-2);  // no force in flight
    CHECK(feet(k, 1) * grf[k] <= 1e-6 + 1e-8);    // complementarity
  }
  CHECK(grf.maxCoeff() <= model().parameters().max_force() + 1e-6);
  CHECK(s.x.col(baleka::kLegA.deflection).cwiseAbs().maxCoeff() <= 0.01 + 1e-9);
  for (int foot : {baleka::AUX_A, baleka::AUX_B})  // GP / GP_max <= 1
    CHECK(s.auxiliary().middleCols(foot + 2, 4).maxCoeff() <= 1.0 + 1e-9);
  CHECK(s.x.col(baleka::XB).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("Baleka leg rotation: terminal foot positions within the motor limits",
          "[baleka][validation][slow]") {
  baleka::ProblemOptions o;
  o.nodes = 20;
  const auto r =
      baleka::solve_task(model(), baleka::Task::leg_rotation, o, baleka::ipopt_options());
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  const collo::Solution& s = r.final;
  const Eigen::MatrixXd feet = baleka::foot_positions(model(), s);
  const int last = static_cast<int>(s.t.size()) - 1;
  CHECK(feet(last, 0) < -0.05 + 1e-6);
  CHECK(feet(last, 2) > 0.05 - 1e-6);
  const auto& p = model().parameters();
  const int motors[4][2] = {{baleka::T_ULA, baleka::kLegA.ul},
                            {baleka::T_URA, baleka::kLegA.ur},
                            {baleka::T_ULB, baleka::kLegB.ul},
                            {baleka::T_URB, baleka::kLegB.ur}};
  for (int k = 1; k < s.t.size(); ++k)
    for (const auto& m : motors) {
      const double torque = s.u(k, m[0]), speed = s.x(k, 12 + m[1]);
      CHECK(std::abs(torque) <= p.torque_limit + 1e-6);
      // Eqs. 20-22: inside the torque-speed line in the motoring quadrants.
      if (speed >= 0) CHECK(torque <= p.torque_speed_slope() * speed + p.stall_torque() + 1e-6);
      if (speed < 0) CHECK(torque >= p.torque_speed_slope() * speed - p.stall_torque() - 1e-6);
    }
  // The legs were driven: foot A moved back by at least 0.15 m (from PF_x = 0.1 m), under
  // torque. Light links on free joints need little: the optimum stays far below 30 N m.
  CHECK(feet(last, 0) - feet(0, 0) < -0.15 + 1e-6);
  CHECK(s.u.cwiseAbs().maxCoeff() > 1e-2);
}
