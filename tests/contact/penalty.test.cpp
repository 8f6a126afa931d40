// SPDX-License-Identifier: MIT
// The penalty ground (contact/penalty.hpp), a contact model written against the problem's public
// interface only, against the physics of a block sliding to a stop: in steady stance the ground
// carries the weight at a penetration of m g / k, and Coulomb friction decelerates the block at
// mu g until it stops.

#include <catch2/catch.hpp>
#include <collo/collo.hpp>
#include <collo/contact/penalty.hpp>
#include <collo/solvers/ipopt.hpp>

#include "../support/derivative_check.hpp"

namespace {

// A point mass in the plane: q = [x, y], f = [GRF_y, GRF_x] at the point, u a horizontal push.
struct SlidingMass {
  static constexpr int nq = 2, nu = 1, nf = 2;
  double mass = 2.0, gravity = 9.81;
  template <class T>
  void residual(const collo::Vector<T, 2>&, const collo::Vector<T, 2>&,
                const collo::Vector<T, 2>& qdd, const collo::Vector<T, 1>& u,
                const collo::Vector<T, 2>& f, collo::Vector<T, 2>& r) const {
    r[0] = mass * qdd[0] - f[1] - u[0];
    r[1] = mass * qdd[1] + mass * gravity - f[0];
  }
  static auto position() {
    return [](const auto& c, auto& p) {
      p[0] = c[0];
      p[1] = c[1];
    };
  }
};

using Depth = collo::contact::Penetration<0>;
using Problem = collo::OptimalControlProblem<SlidingMass, Depth>;

Problem sliding(double speed, double duration, int N, const collo::contact::PenaltyOptions& o) {
  const SlidingMass body;
  const double sink = body.mass * body.gravity / o.stiffness;
  Problem problem(body, collo::radau_iia(2), collo::Mesh::fixed(N, duration));
  problem.fix_initial_state(Eigen::Vector4d(0, -sink, speed, 0));
  problem.fix(collo::var::u(0), 0.0);
  const auto foot = collo::contact::penalty_point<0, 0, 1>(SlidingMass::position(), {0, 1});
  collo::contact::add_penalty_contact(problem, o, foot);
  problem.guess_linear(Eigen::Vector4d(0, -sink, speed, 0),
                       Eigen::Vector4d(speed * duration, -sink, speed, 0));
  return problem;
}

}  // namespace

TEST_CASE("penalty ground: a sliding block decelerates at mu g on a penetration of m g / k",
          "[contact][penalty][physics]") {
  collo::contact::PenaltyOptions o;
  o.friction = 0.5;
  const double v0 = 1.5, T = 0.2, g = 9.81, m = 2.0;
  const collo::Solution s = collo::solve(sliding(v0, T, 40, o), collo::IpoptOptions{});
  REQUIRE(s.success());
  const Eigen::VectorXd vx = s.values(collo::var::qd(0)), y = s.values(collo::var::q(1));
  const Eigen::VectorXd depth = s.values(Depth::depth()), grf_y = s.values(collo::var::f(0)),
                        grf_x = s.values(collo::var::f(1));
  const double sink = m * g / o.stiffness;
  for (int k = 1; k < s.t.size(); ++k) {
    CHECK(vx[k] == Approx(v0 - o.friction * g * s.t[k]).epsilon(1e-3));
    CHECK(depth[k] == Approx(sink).epsilon(1e-3));
    CHECK(y[k] == Approx(-sink).epsilon(1e-3));
    CHECK(grf_y[k] == Approx(m * g).epsilon(1e-3));
    CHECK(grf_x[k] == Approx(-o.friction * m * g).epsilon(1e-3));
  }
}

TEST_CASE("penalty ground: the block stops and stays stopped", "[contact][penalty][physics]") {
  collo::contact::PenaltyOptions o;
  o.friction = 0.5;
  const double v0 = 0.5, g = 9.81;
  const double stop = v0 / (o.friction * g);  // 0.102 s
  const collo::Solution s = collo::solve(sliding(v0, 0.3, 60, o), collo::IpoptOptions{});
  REQUIRE(s.success());
  const Eigen::VectorXd x = s.values(collo::var::q(0)), vx = s.values(collo::var::qd(0));
  // The stopping distance v0^2 / (2 mu g), less the creep below v_slip, which is of order
  // v_slip times the time left.
  CHECK(x[x.size() - 1] == Approx(v0 * v0 / (2 * o.friction * g)).margin(0.3 * o.slip_speed));
  for (int k = 1; k < s.t.size(); ++k)
    if (s.t[k] > stop + 0.02) CHECK(std::abs(vx[k]) < o.slip_speed);
}

TEST_CASE("penalty ground: derivatives match finite differences",
          "[contact][penalty][derivatives]") {
  Problem problem = sliding(1.0, 0.1, 4, {});
  problem.guess_linear(Eigen::Vector4d(0.1, 0.002, 0.8, -0.3),
                       Eigen::Vector4d(0.3, -0.004, 0.5, 0.2));
  collo_test::check_derivatives(collo::transcribe_nlp(problem), 7u);
}

TEST_CASE("penalty ground: bad options are refused by name", "[contact][penalty][errors]") {
  collo::contact::PenaltyOptions o;
  o.stiffness = -1;
  CHECK_THROWS_WITH(sliding(1.0, 0.1, 4, o), Catch::Contains("penalty contact needs stiffness"));
}

TEST_CASE("contact blocks are named by their point", "[contact][variables]") {
  CHECK(std::string(Depth::name) == "contact 0 penetration");
  CHECK(collo::contact::Slacks<1>::gp_contact().describe() == "contact 1 slacks[2]");
  CHECK(collo::contact::Penetration<12>::depth().describe() == "contact 12 penetration[0]");
}
