// SPDX-License-Identifier: MIT
// The Baleka II model and its validation tasks (dissertation 5.2), on settings that run in CI.

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <random>

#include "../../examples/baleka/recipes/baleka_tasks.hpp"
#include "../../examples/baleka/report/baleka_metrics.hpp"
#include "../../examples/baleka/robot/baleka_forward_kinematics.hpp"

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

TEST_CASE("Baleka rotor stores 1/2 I (N_GR w)^2: the reflected inertia N_GR^2 I",
          "[baleka][model]") {
  // By hand: a rotor of inertia I geared N_GR = 9 to its link spins at 9 w when the link turns
  // at w, so a rate w of th_ULA alone adds 1/2 I (9 w)^2 to the kinetic energy.
  baleka::Parameters reflected, printed, none;
  printed.reflected_rotor_inertia = false;
  none.rotor_inertia = 0;
  const baleka::Policy with_rotor{baleka::Model(reflected)}, as_printed{baleka::Model(printed)},
      without{baleka::Model(none)};
  const Eigen::VectorXd x = baleka::rest_state(model().kinematics(), 0.3, 0.6, 0.32, 0.25);
  const Eigen::Matrix<double, 12, 1> q = x.head(12);
  for (int motor : {baleka::kLegA.ul, baleka::kLegA.ur, baleka::kLegB.ul, baleka::kLegB.ur}) {
    Eigen::Matrix<double, 12, 1> qd = Eigen::Matrix<double, 12, 1>::Zero();
    const double w = 3.7;  // [rad/s]
    qd[motor] = w;
    const double I = 181877e-9, n = 9;
    CHECK(with_rotor.kinetic_energy(q, qd) - without.kinetic_energy(q, qd) ==
          Approx(0.5 * I * (n * w) * (n * w)).epsilon(1e-12));
    CHECK(as_printed.kinetic_energy(q, qd) - without.kinetic_energy(q, qd) ==
          Approx(0.5 * n * I * w * w).epsilon(1e-12));
  }
  CHECK(reflected.rotor_reflected_inertia() == Approx(1.47e-2).epsilon(5e-3));
  CHECK(baleka::Parameters{}.reflected_rotor_inertia);  // the default
}

TEST_CASE("Baleka dynamics do not depend on x_b: the boom's yaw is the arc length",
          "[baleka][model]") {
  // The robot runs round the boom's circle, the same robot at every x_b: the residual at
  // (x_b, rest) equals that at (x_b + 10 m, rest), far past appendix A's |x_b| < Rx.
  const baleka::Policy policy(model());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), height(0.45, 0.9);
  for (int trial = 0; trial < 50; ++trial) {
    const double y = height(rng), xb = 3 * uniform(rng);
    const Eigen::VectorXd x =
        baleka::rest_state(model().kinematics(), xb, y, xb + 0.1 * uniform(rng), y - 0.3);
    Eigen::Matrix<double, 12, 1> q = x.head(12), qd, qdd;
    for (int i = 0; i < 12; ++i) {
      qd[i] = 2 * uniform(rng);
      qdd[i] = 20 * uniform(rng);
    }
    Eigen::Matrix<double, 4, 1> u;
    Eigen::Matrix<double, 10, 1> f;
    for (int i = 0; i < 4; ++i) u[i] = 30 * uniform(rng);
    for (int i = 0; i < 10; ++i) f[i] = 100 * uniform(rng);
    Eigen::Matrix<double, 12, 1> r0, r1;
    policy.residual<double>(q, qd, qdd, u, f, r0);
    q[baleka::XB] += 10.0;
    policy.residual<double>(q, qd, qdd, u, f, r1);
    CHECK((r1 - r0).cwiseAbs().maxCoeff() <= 1e-10 * (1 + r0.cwiseAbs().maxCoeff()));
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

namespace {
// The vertical momentum conjugate to y_b, by hand from the parameters: every robot body moves
// up with y_b, so it contributes m v_y of its centre of mass; the boom (appendix A) contributes
// m_boom ky^2 Y_b' through its centre of mass and I_boom theta' d(theta')/d(Y_b') through its
// pitch theta = asin((y_b - y0) / Ry).
double vertical_momentum(const baleka::Model& m, const Eigen::VectorXd& x) {
  using J = collo::Jet<double, 1>;
  const baleka::Parameters& p = m.parameters();
  const baleka::Kinematics& k = m.kinematics();
  auto jet = [&](int i) {
    J j(x[i]);
    j.v[0] = x[12 + i];
    return j;
  };
  double momentum = p.body_mass * x[12 + baleka::YB];
  const J xb = jet(baleka::XB), yb = jet(baleka::YB);
  for (const baleka::LegIndex& leg : {baleka::kLegA, baleka::kLegB}) {
    const J ul = jet(leg.ul), ll = jet(leg.ll), ur = jet(leg.ur), lr = jet(leg.lr),
            d = jet(leg.deflection);
    const auto dir = [](const J& a) { return baleka::Kinematics::dir(a); };
    const std::pair<double, J> bodies[5] = {
        {p.upper.mass, (k.hip_left(xb, yb) - p.upper.com_distance * dir(ul))[1]},
        {p.lower_left.mass, (k.knee_left(xb, yb, ul) - p.lower_left.com_distance * dir(ll))[1]},
        {p.upper.mass, (k.hip_right(xb, yb) - p.upper.com_distance * dir(ur))[1]},
        {p.lower_right.mass, (k.knee_right(xb, yb, ur) - p.lower_right.com_distance * dir(lr))[1]},
        {p.sfoot_mass, k.foot(xb, yb, ur, lr, d)[1]}};
    for (const auto& [mass, height] : bodies) momentum += mass * height.v[0];
  }
  const double ky = p.boom_com_from_pivot / p.boom_radius_y;
  const double s = (x[baleka::YB] - p.boom_pivot_height) / p.boom_radius_y;
  momentum +=
      (p.boom_mass * ky * ky + p.boom_inertia / (p.boom_radius_y * p.boom_radius_y * (1 - s * s))) *
      x[12 + baleka::YB];
  return momentum;
}
}  // namespace

TEST_CASE(
    "Baleka low drop: free fall, touchdown at the free-fall time, an impact that momentum "
    "explains",
    "[baleka][validation][slow]") {
  // Zero torque, feet in flight, then on the ground over the last kImpactNodes nodes (see
  // baleka_tasks.hpp): the free steps place the touchdown, and the GRF stops the feet.
  baleka::ProblemOptions o;
  o.nodes = 20;
  const auto r = baleka::solve_task(model(), baleka::Task::low_drop, o, baleka::ipopt_options());
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  const collo::Solution& s = r.final;
  const baleka::Parameters& p = model().parameters();
  const Eigen::MatrixXd feet = baleka::foot_positions(model(), s), f = s.forces();
  const baleka::Impact im = baleka::impact_of(model(), s);
  // Free fall of 0.3 m at 9.81 to 10.2 m/s^2 (the boom, see the high drop) takes 0.243-0.247 s.
  CHECK(im.touchdown_time == Approx(0.245).margin(0.004));
  const int N = s.intervals, K = s.stages;
  for (int k = 1; k < s.t.size(); ++k) {
    CHECK(feet(k, 1) >= -1e-6);
    if (s.node[k] <= N - baleka::kImpactNodes) {
      CHECK(f(k, baleka::GRF_A) < 1e-6);  // in flight, no force
    } else {
      CHECK(std::abs(feet(k, 1)) < 1e-6);  // on the ground
      CHECK(f(k, baleka::GRF_A) >= -1e-6);
    }
  }
  // Just before touchdown the robot falls at the free-fall speed sqrt(2 g' h), h = 0.3 m less
  // what is left of the last flight step.
  const int before = (N - baleka::kImpactNodes) * K, after = before + K;
  const double fallen = 0.3 - feet(before, 1);
  CHECK(-s.x(before, 12 + baleka::YB) == Approx(std::sqrt(2 * 10.0 * fallen)).epsilon(0.02));
  // Momentum balance over the impact interval: the GRF impulse of both feet equals the change of
  // the vertical momentum plus the weight's impulse, (robot + boom's share) g dt.
  const Eigen::VectorXd b = collo::radau_iia(K).b;
  const double h = s.t[after] - s.t[before];
  double impulse = 0;
  for (int j = 1; j <= K; ++j)
    impulse += b[j - 1] * h * (f(before + j, baleka::GRF_A) + f(before + j, baleka::GRF_B));
  const double ky = p.boom_com_from_pivot / p.boom_radius_y;
  const double weight = (p.robot_mass() + p.boom_mass * ky) * p.gravity;
  const double expected = vertical_momentum(model(), s.x.row(after).transpose()) -
                          vertical_momentum(model(), s.x.row(before).transpose()) + weight * h;
  CHECK(impulse == Approx(expected).epsilon(0.03));
  // The impact is real: it takes more than the weight's impulse, and it cannot be more than
  // stopping everything that falls.
  CHECK(impulse > 5 * weight * h);
  CHECK(impulse < -vertical_momentum(model(), s.x.row(before).transpose()) + weight * h);
  // The dissertation's ~600 N peak (5.2.2): of that order per foot, within the eq. 19 bound.
  CHECK(im.peak_grf_y_10ms > 300);
  CHECK(im.peak_grf_y_10ms < 1200);
  CHECK(im.peak_grf_y <= p.max_force() + 1e-6);
  CHECK(im.body_speed_after > im.body_speed_before + 0.5);  // the body is slowed
  CHECK(s.x.col(baleka::kLegA.deflection).cwiseAbs().maxCoeff() <= 0.01 + 1e-9);
  // Nothing drives x: the impact's friction moves it by millimetres (1.5 mm at N = 20).
  CHECK(s.x.col(baleka::XB).cwiseAbs().maxCoeff() < 5e-3);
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
