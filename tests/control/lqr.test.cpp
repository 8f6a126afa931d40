// SPDX-License-Identifier: MIT
// The discretisation and the time-varying LQR against closed forms: the double integrator's and
// a scalar system's zero-order hold, the scalar Riccati equation's fixed point, and the optimal
// cost and inputs of a random time-varying problem solved as one least-squares problem.

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <collo/control/lqr.hpp>
#include <collo/error.hpp>
#include <random>

using Catch::Contains;
using collo::control::DiscreteLinearSystem;

TEST_CASE("The zero-order hold of the double integrator and of a scalar system", "[control][lqr]") {
  const double dt = 0.01;
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const DiscreteLinearSystem d = collo::control::zero_order_hold(A, B, dt);
  Eigen::MatrixXd Ad(2, 2), Bd(2, 1);
  Ad << 1, dt, 0, 1;
  Bd << dt * dt / 2, dt;
  CHECK((d.A - Ad).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((d.B - Bd).cwiseAbs().maxCoeff() < 1e-15);
  // xdot = a x + b u: Ad = e^(a dt), Bd = (e^(a dt) - 1) b / a.
  const double a = -3.0, b = 2.0;
  const DiscreteLinearSystem s = collo::control::zero_order_hold(
      Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b), 0.1);
  CHECK(s.A(0, 0) == Approx(std::exp(a * 0.1)).epsilon(1e-14));
  CHECK(s.B(0, 0) == Approx((std::exp(a * 0.1) - 1) * b / a).epsilon(1e-14));
}

TEST_CASE("A long horizon's first gain is the scalar Riccati equation's", "[control][lqr]") {
  // x+ = a x + b u, cost q x^2 + r u^2: the stationary p solves
  // b^2 p^2 + (r - q b^2 - a^2 r) p - q r = 0, the gain k = a b p / (r + b^2 p).
  const double a = 1.1, b = 0.5, q = 2.0, r = 0.3;
  const double c = r - q * b * b - a * a * r;
  const double p = (-c + std::sqrt(c * c + 4 * b * b * q * r)) / (2 * b * b);
  const double k = a * b * p / (r + b * b * p);
  std::vector<DiscreteLinearSystem> systems(
      200, {Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b)});
  collo::control::LqrWeights w{{Eigen::MatrixXd::Constant(1, 1, q)},
                               {Eigen::MatrixXd::Constant(1, 1, r)},
                               Eigen::MatrixXd::Zero(1, 1)};
  const auto g = collo::control::time_varying_lqr(systems, w);
  REQUIRE(g.K.size() == 200);
  REQUIRE(g.P.size() == 201);
  CHECK(g.P[0](0, 0) == Approx(p).epsilon(1e-12));
  CHECK(g.K[0](0, 0) == Approx(k).epsilon(1e-12));
  CHECK(g.P[200](0, 0) == 0.0);
  // The closed loop is stable: |a - b k| < 1 although a > 1.
  CHECK(std::abs(a - b * k) < 1);
}

TEST_CASE("The LQR's cost and inputs are the least-squares optimum of the same problem",
          "[control][lqr]") {
  // Stack x = S x0 + T u over the horizon; the cost is then a quadratic in u whose minimiser and
  // minimum follow from one linear solve, with no Riccati recursion.
  constexpr int n = 3, m = 2, N = 6;
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  auto random = [&](int rows, int cols) {
    Eigen::MatrixXd M(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) M(i, j) = gauss(rng);
    return M;
  };
  std::vector<DiscreteLinearSystem> systems;
  collo::control::LqrWeights w;
  for (int k = 0; k < N; ++k) {
    systems.push_back({random(n, n), random(n, m)});
    const Eigen::MatrixXd L = random(n, n), G = random(m, m);
    w.Q.push_back(L * L.transpose());
    w.R.push_back(G * G.transpose() + 0.1 * Eigen::MatrixXd::Identity(m, m));
  }
  const Eigen::MatrixXd F = random(n, n);
  w.Qf = F * F.transpose();
  const Eigen::VectorXd x0 = random(n, 1);

  // x_k = S_k x0 + T_k u (u = [u_0; ...; u_{N-1}]).
  std::vector<Eigen::MatrixXd> S(N + 1), T(N + 1);
  S[0] = Eigen::MatrixXd::Identity(n, n);
  T[0] = Eigen::MatrixXd::Zero(n, N * m);
  for (int k = 0; k < N; ++k) {
    S[k + 1] = systems[k].A * S[k];
    T[k + 1] = systems[k].A * T[k];
    T[k + 1].middleCols(k * m, m) += systems[k].B;
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(N * m, N * m);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(N * m);
  double c0 = 0;
  for (int k = 0; k <= N; ++k) {
    const Eigen::MatrixXd& Q = k < N ? w.Q[k] : w.Qf;
    H += T[k].transpose() * Q * T[k];
    g += T[k].transpose() * Q * S[k] * x0;
    c0 += x0.dot(S[k].transpose() * Q * S[k] * x0);
  }
  for (int k = 0; k < N; ++k) H.block(k * m, k * m, m, m) += w.R[k];
  const Eigen::VectorXd u = -H.ldlt().solve(g);
  const double best = c0 + 2 * g.dot(u) + u.dot(H * u);

  const auto lqr = collo::control::time_varying_lqr(systems, w);
  CHECK(x0.dot(lqr.P[0] * x0) == Approx(best).epsilon(1e-9));
  Eigen::VectorXd x = x0;
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd uk = -lqr.K[k] * x;
    CHECK((uk - u.segment(k * m, m)).cwiseAbs().maxCoeff() < 1e-9 * (1 + u.cwiseAbs().maxCoeff()));
    x = systems[k].A * x + systems[k].B * uk;
  }
}

TEST_CASE("The LQR refuses weights and systems that do not fit, by name", "[control][lqr]") {
  const DiscreteLinearSystem s{Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1)};
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2), I1 = Eigen::MatrixXd::Identity(1, 1);
  using collo::control::time_varying_lqr;
  CHECK_THROWS_WITH(time_varying_lqr({}, {{I2}, {I1}, I2}), Contains("no steps"));
  CHECK_THROWS_WITH(time_varying_lqr({s}, {{I1}, {I1}, I2}),
                    Contains("Q[0] is 1 x 1 (expected 2 x 2)"));
  CHECK_THROWS_WITH(time_varying_lqr({s}, {{-I2}, {I1}, I2}),
                    Contains("Q[0] is not symmetric positive semi-definite"));
  CHECK_THROWS_WITH(time_varying_lqr({s}, {{I2}, {-I1}, Eigen::MatrixXd::Zero(2, 2)}),
                    Contains("step 0: R + B' P B is not positive definite"));
  CHECK_THROWS_WITH(time_varying_lqr({s, s}, {{I2, I2, I2}, {I1}, I2}),
                    Contains("Q has 3 entries (expected 1 or 2)"));
  DiscreteLinearSystem bad = s;
  bad.B = Eigen::MatrixXd::Ones(2, 2);
  CHECK_THROWS_WITH(time_varying_lqr({s, bad}, {{I2}, {I1}, I2}), Contains("step 1: A is 2 x 2"));
  CHECK_THROWS_AS(collo::control::zero_order_hold(I2, I1, 0.01), collo::Error);
  CHECK_THROWS_WITH(collo::control::zero_order_hold(I2, Eigen::MatrixXd::Ones(2, 1), -1.0),
                    Contains("dt is -1 (expected > 0)"));
}
