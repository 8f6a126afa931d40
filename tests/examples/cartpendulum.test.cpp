// SPDX-License-Identifier: MIT
// The cart with a chain of n rods (examples/cartpendulum): the generated equations of motion
// against the closed form for a chain of uniform rods, the swing-up for n = 1, 2, 3 (Ipopt's
// optimal status, boundary conditions, bounds, and the work-energy balance), and the NLP
// derivatives of the n = 2 problem against finite differences.

#include <catch2/catch.hpp>
#include <cmath>
#include <collo/solvers/ipopt.hpp>
#include <random>
#include <type_traits>

#include "../../examples/cartpendulum/cartpendulum_model.hpp"
#include "../support/derivative_check.hpp"

namespace {

// Every n is solved with Radau IIA, K = 3, on cartpendulum::recommended_intervals(n) = 30, 80, 60
// intervals (measured: 28, 28, 25 Ipopt iterations; 0.25, 1.4, 2.0 s). N = 30 also converges for
// n = 2, 3, but to trajectories that violate the work-energy balance checked below.
constexpr int kStages = 3;

/// Closed-form M(q) and C(q, qd) qd + G(q) - B u of n uniform rods (mass m, length l, inertia
/// I = m l^2 / 12) hanging from a cart of mass mc, absolute angles. Rod k's CoM moves with theta_i
/// by a_ki = l (i < k), l / 2 (i = k), 0 (i > k), so with s_i = n - i + 1/2 (i = 1..n):
///   M_00 = mc + n m,   M_0i = m l s_i cos th_i,   M_ii = m l^2 (s_i - 1/4) + I,
///   M_ij = m l^2 s_max(i,j) cos(th_i - th_j),
///   bias_0 = -sum_i m l s_i sin th_i thd_i^2 - u,
///   bias_i = sum_{j != i} m l^2 s_max(i,j) sin(th_i - th_j) thd_j^2 + m g l s_i sin th_i.
template <int n>
void chain_closed_form(const cartpendulum::CartPendulum<n>& p,
                       const Eigen::Matrix<double, n + 1, 1>& q,
                       const Eigen::Matrix<double, n + 1, 1>& qd, double u,
                       Eigen::Matrix<double, n + 1, n + 1>& M,
                       Eigen::Matrix<double, n + 1, 1>& bias) {
  const double m = p.rod_mass, l = p.rod_length, g = p.gravity;
  const double I = m * l * l / 12.0;
  const auto s = [&](int i) { return n - i + 0.5; };
  M.setZero();
  bias.setZero();
  M(0, 0) = p.cart_mass + n * m;
  bias[0] = -u;
  for (int i = 1; i <= n; ++i) {
    M(0, i) = M(i, 0) = m * l * s(i) * std::cos(q[i]);
    M(i, i) = m * l * l * (s(i) - 0.25) + I;
    bias[0] -= m * l * s(i) * std::sin(q[i]) * qd[i] * qd[i];
    bias[i] += m * g * l * s(i) * std::sin(q[i]);
    for (int j = 1; j <= n; ++j) {
      if (j == i) continue;
      const double c = m * l * l * s(std::max(i, j));
      M(i, j) = c * std::cos(q[i] - q[j]);
      bias[i] += c * std::sin(q[i] - q[j]) * qd[j] * qd[j];
    }
  }
}

}  // namespace

TEMPLATE_TEST_CASE("cart-pendulum equations of motion match the closed-form chain",
                   "[examples][cartpendulum]", (std::integral_constant<int, 1>),
                   (std::integral_constant<int, 2>), (std::integral_constant<int, 3>)) {
  constexpr int n = TestType::value;
  using V = Eigen::Matrix<double, n + 1, 1>;
  const cartpendulum::CartPendulum<n> model;
  const cartpendulum::System<n> system(model);
  std::mt19937 rng(1000u + n);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    V q, qd;
    for (int i = 0; i <= n; ++i) {
      q[i] = 3.0 * unit(rng);
      qd[i] = 4.0 * unit(rng);
    }
    const double u = 30.0 * unit(rng);
    CAPTURE(n, trial, q.transpose(), qd.transpose(), u);
    Eigen::Matrix<double, n + 1, n + 1> M;
    V bias;
    chain_closed_form<n>(model, q, qd, u, M, bias);
    CHECK((system.mass_matrix(q) - M).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((system.bias(q, qd, collo::Vector<double, 1>(u), collo::Vector<double, 0>()) - bias)
              .cwiseAbs()
              .maxCoeff() < 1e-12);
  }
}

TEMPLATE_TEST_CASE("cart-pendulum swing-up solves to Ipopt's optimal status",
                   "[examples][cartpendulum]", (std::integral_constant<int, 1>),
                   (std::integral_constant<int, 2>), (std::integral_constant<int, 3>)) {
  constexpr int n = TestType::value;
  const cartpendulum::SwingUpTask task;
  const int N = cartpendulum::recommended_intervals(n);
  const auto problem = cartpendulum::make_swing_up<n>(collo::radau_iia(kStages), N, task);
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
  INFO("n = " << n << ": " << s.solver_status << " after " << s.iterations << " iterations, "
              << s.solve_seconds << " s, objective " << s.objective);
  CHECK(s.solver_status == "Solve_Succeeded");
  REQUIRE(s.success());
  CHECK(s.constraint_violation < 1e-6);
  CHECK(s.final_time() == Approx(task.duration));

  // Boundary conditions: hanging at rest at x = 0, upright at rest at x = d.
  const Eigen::VectorXd start = s.x.row(0).transpose(), end = s.x.bottomRows(1).transpose();
  CHECK(start.cwiseAbs().maxCoeff() < 1e-9);
  CHECK(end[0] == Approx(task.distance).margin(1e-9));
  for (int i = 1; i <= n; ++i) CHECK(end[i] == Approx(M_PI).margin(1e-9));
  CHECK(end.tail(n + 1).cwiseAbs().maxCoeff() < 1e-9);

  // Bounds: |u| <= 100 N, |x| <= 3 m.
  CHECK(s.u.cwiseAbs().maxCoeff() <= task.max_force + 1e-6);
  CHECK(s.x.col(0).cwiseAbs().maxCoeff() <= task.max_position + 1e-6);
  CHECK(s.u.cwiseAbs().maxCoeff() > 1.0);  // it did push

  // Work-energy: the energy E = T + V of the solution changes by the work of the cart force,
  // E(t_n) - E(0) = int_0^t_n u xd dt (Radau quadrature at the collocation points), at every mesh
  // point; at the end, at rest at both ends, both equal the potential energy gained, rod i's CoM
  // rising by (2i - 1) l: m g l sum (2i - 1) = m g l n^2. A solution that exploits the
  // discretisation error of too coarse a mesh fails this.
  const cartpendulum::CartPendulum<n> model;
  const cartpendulum::System<n> system(model);
  const auto energy = [&](int k) {
    const Eigen::Matrix<double, n + 1, 1> q = s.x.row(k).head(n + 1).transpose();
    const Eigen::Matrix<double, n + 1, 1> qd = s.x.row(k).tail(n + 1).transpose();
    return system.kinetic_energy(q, qd) + system.potential_energy(q);
  };
  const double gained = model.rod_mass * model.gravity * model.rod_length * n * n;
  const collo::ButcherTableau tableau = collo::radau_iia(kStages);
  const double h = task.duration / N;
  double work = 0, worst_balance = 0;
  for (int interval = 0; interval < N; ++interval) {
    for (int j = 1; j <= kStages; ++j) {
      const int k = interval * kStages + j;
      work += h * tableau.b[j - 1] * s.u(k, 0) * s.x(k, n + 1);
    }
    const double change = energy((interval + 1) * kStages) - energy(0);
    worst_balance = std::max(worst_balance, std::abs(change - work));
  }
  INFO("work " << work << ", potential energy gained " << gained << ", worst imbalance "
               << worst_balance);
  CHECK(energy(s.x.rows() - 1) - energy(0) == Approx(gained).epsilon(1e-9));
  CHECK(work == Approx(gained).epsilon(1e-3));
  CHECK(worst_balance < 1e-3 * gained);
}

TEST_CASE("cart-pendulum n = 2 NLP derivatives match finite differences",
          "[examples][cartpendulum][derivatives]") {
  const int K = GENERATE(2, 3);
  CAPTURE(K);
  const auto problem = cartpendulum::make_swing_up<2>(collo::radau_iia(K), 3);
  collo_test::check_derivatives(collo::transcribe_nlp(problem), 41u + K);
}
