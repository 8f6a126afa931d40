// SPDX-License-Identifier: MIT
// collo::mechanics::LagrangianSystem against mathematics from outside collo: the textbook
// equations of motion of a double pendulum with distributed links, the structure of a mass
// matrix, conservation and dissipation of energy along collocation solutions, an independent
// Runge-Kutta integration of the same ODE, and generalised forces J^T F from a hand-written
// Jacobian.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <collo/mechanics/lagrangian_system.hpp>
#include <collo/solvers/ipopt.hpp>
#include <random>
#include <tuple>
#include <vector>

#include "../../examples/cartpendulum/cartpendulum_model.hpp"

namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

// Two links, absolute angles q1, q2 from the downward vertical, counter-clockwise positive. Link 1
// hangs from a fixed pivot, link 2 from the tip of link 1. Different values per link on purpose.
struct Links {
  double m1 = 1.3, l1 = 0.9, lc1 = 0.35, I1 = 0.08;  // mass, length, pivot-to-CoM, inertia
  double m2 = 0.7, l2 = 0.6, lc2 = 0.25, I2 = 0.03;
  double g = 9.81;
};

auto link_bodies(const Links& p) {
  using namespace collo::mechanics;
  return std::tuple{body<0>(
                        p.m1, p.I1,
                        [lc1 = p.lc1](const auto& c, auto& pose) {
                          using std::cos;
                          using std::sin;
                          pose.position[0] = lc1 * sin(c[0]);
                          pose.position[1] = -lc1 * cos(c[0]);
                          pose.angle = c[0];
                        },
                        p.g),
                    body<0, 1>(
                        p.m2, p.I2,
                        [l1 = p.l1, lc2 = p.lc2](const auto& c, auto& pose) {
                          using std::cos;
                          using std::sin;
                          pose.position[0] = l1 * sin(c[0]) + lc2 * sin(c[1]);
                          pose.position[1] = -l1 * cos(c[0]) - lc2 * cos(c[1]);
                          pose.angle = c[1];
                        },
                        p.g)};
}

/// Free and undamped: no controls, no forces.
struct DoublePendulum {
  static constexpr int nq = 2, nu = 0, nf = 0;
  Links p;
  auto terms() const { return link_bodies(p); }
};

/// With viscous damping on both (absolute) coordinates.
struct DampedDoublePendulum {
  static constexpr int nq = 2, nu = 0, nf = 0;
  Links p;
  double d1 = 0.15, d2 = 0.05;  // [N m s/rad]
  auto terms() const {
    using namespace collo::mechanics;
    return std::tuple_cat(link_bodies(p), std::tuple{damping<0>(d1), damping<1>(d2)});
  }
};

// The tip of link 2.
struct Tip {
  double l1, l2;
  template <class C, class P>
  void operator()(const C& c, P& p) const {
    using std::cos;
    using std::sin;
    p[0] = l1 * sin(c[0]) + l2 * sin(c[1]);
    p[1] = -l1 * cos(c[0]) - l2 * cos(c[1]);
  }
};

/// A force (f0, f1) applied at the tip of link 2.
struct TipForcedDoublePendulum {
  static constexpr int nq = 2, nu = 0, nf = 2;
  Links p;
  auto terms() const {
    using namespace collo::mechanics;
    return std::tuple_cat(link_bodies(p), std::tuple{point_force<0, 1, 0, 1>(Tip{p.l1, p.l2})});
  }
};

/// Only a vertical force f0 at the tip (no horizontal component: index -1).
struct TipLiftedDoublePendulum {
  static constexpr int nq = 2, nu = 0, nf = 1;
  Links p;
  auto terms() const {
    using namespace collo::mechanics;
    return std::tuple_cat(link_bodies(p), std::tuple{point_force<-1, 0, 0, 1>(Tip{p.l1, p.l2})});
  }
};

// ------------------------------------------------------------- the textbook equations of motion
// (e.g. Spong, Hutchinson & Vidyasagar, "Robot modeling and control", the two-link arm with
// absolute angles): T = 1/2 qd^T M qd, V = -(m1 lc1 + m2 l1) g cos q1 - m2 lc2 g cos q2.

Mat2 textbook_mass(const Links& p, const Vec2& q) {
  Mat2 M;
  M(0, 0) = p.m1 * p.lc1 * p.lc1 + p.I1 + p.m2 * p.l1 * p.l1;
  M(0, 1) = M(1, 0) = p.m2 * p.l1 * p.lc2 * std::cos(q[0] - q[1]);
  M(1, 1) = p.m2 * p.lc2 * p.lc2 + p.I2;
  return M;
}

/// C(q, qd) qd: with h = m2 l1 lc2 sin(q1 - q2), (h qd2^2, -h qd1^2).
Vec2 textbook_coriolis(const Links& p, const Vec2& q, const Vec2& qd) {
  const double h = p.m2 * p.l1 * p.lc2 * std::sin(q[0] - q[1]);
  return Vec2(h * qd[1] * qd[1], -h * qd[0] * qd[0]);
}

Vec2 textbook_gravity(const Links& p, const Vec2& q) {
  return Vec2((p.m1 * p.lc1 + p.m2 * p.l1) * p.g * std::sin(q[0]),
              p.m2 * p.lc2 * p.g * std::sin(q[1]));
}

double textbook_potential(const Links& p, const Vec2& q) {
  return -(p.m1 * p.lc1 + p.m2 * p.l1) * p.g * std::cos(q[0]) - p.m2 * p.lc2 * p.g * std::cos(q[1]);
}

/// Jacobian of the tip position (x, y) with respect to (q1, q2).
Mat2 tip_jacobian(const Links& p, const Vec2& q) {
  Mat2 J;
  J << p.l1 * std::cos(q[0]), p.l2 * std::cos(q[1]), p.l1 * std::sin(q[0]), p.l2 * std::sin(q[1]);
  return J;
}

template <int n>
Eigen::Matrix<double, n, 1> random_vector(std::mt19937& rng, double half_width) {
  std::uniform_real_distribution<double> d(-half_width, half_width);
  Eigen::Matrix<double, n, 1> v;
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

// ------------------------------------------------------------------ trajectories and energy

using Free = collo::mechanics::LagrangianSystem<DoublePendulum>;
using Damped = collo::mechanics::LagrangianSystem<DampedDoublePendulum>;

const Eigen::Vector4d kStart(1.0, -0.5, 0.0, 0.0);  // q = (1.0, -0.5), at rest
constexpr double kDuration = 2.0;

/// The unforced motion from kStart: Ipopt solves the collocation equations as a square system
/// (no controls, no cost, the initial state fixed).
template <class System>
collo::Solution simulate_by_collocation(int N) {
  collo::OptimalControlProblem problem(System{}, collo::RadauIIA<3>{},
                                       collo::Mesh::fixed(N, kDuration));
  problem.fix_initial_state(kStart);
  problem.guess_linear(kStart, kStart);
  return collo::solve(problem, collo::IpoptOptions{});
}

template <class System>
double energy(const System& system, const Eigen::Vector4d& x) {
  const Vec2 q = x.head<2>(), qd = x.tail<2>();
  return system.kinetic_energy(q, qd) + system.potential_energy(q);
}

/// Rows of the solution at the mesh points t_n = n h (Radau IIA: every K-th point, c_K = 1).
std::vector<int> mesh_points(const collo::Solution& s) {
  std::vector<int> rows;
  for (int k = 0; k < s.t.size(); k += s.stages) rows.push_back(k);
  return rows;
}

/// Largest |E(t_n) - E(0)| over the mesh points, relative to the energy above the resting state
/// (E(0) - V(0, 0)), which is the scale of the motion.
template <class System>
double relative_energy_drift(const collo::Solution& s) {
  const System system;
  const double e0 = energy(system, kStart);
  const double scale = e0 - system.potential_energy(Vec2::Zero());
  double worst = 0;
  for (int k : mesh_points(s))
    worst = std::max(worst, std::abs(energy(system, s.x.row(k).transpose()) - e0) / scale);
  return worst;
}

/// qdd = M(q)^-1 (-(C qd + G)) by classical RK4 with `steps` equal steps over [0, duration],
/// returning the state at `samples` equally spaced times (including 0 and the end).
template <class System>
std::vector<Eigen::Vector4d> integrate_rk4(const System& system, Eigen::Vector4d x, double duration,
                                           int samples, int steps_per_sample) {
  const auto f = [&](const Eigen::Vector4d& s) {
    const Vec2 q = s.head<2>(), qd = s.tail<2>();
    const Vec2 qdd = system.mass_matrix(q).lu().solve(
        -system.bias(q, qd, collo::Vector<double, 0>(), collo::Vector<double, 0>()));
    Eigen::Vector4d out;
    out << qd, qdd;
    return out;
  };
  const double h = duration / ((samples - 1) * steps_per_sample);
  std::vector<Eigen::Vector4d> out{x};
  for (int i = 1; i < samples; ++i) {
    for (int j = 0; j < steps_per_sample; ++j) {
      const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                            k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    out.push_back(x);
  }
  return out;
}

}  // namespace

TEST_CASE("double pendulum: M, C qd and G match the textbook closed form", "[mechanics]") {
  const Links p;
  const collo::mechanics::LagrangianSystem<DoublePendulum> system;
  const collo::Vector<double, 0> none;
  std::mt19937 rng(20240601u);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec2 q = random_vector<2>(rng, M_PI), qd = random_vector<2>(rng, 3.0),
               qdd = random_vector<2>(rng, 5.0);
    CAPTURE(trial, q.transpose(), qd.transpose());
    const Mat2 M = textbook_mass(p, q);
    const Vec2 bias = textbook_coriolis(p, q, qd) + textbook_gravity(p, q);
    CHECK((system.mass_matrix(q) - M).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((system.bias(q, qd, none, none) - bias).cwiseAbs().maxCoeff() < 1e-12);
    // The residual itself: M qdd + C qd + G.
    Vec2 r;
    system.residual<double>(q, qd, qdd, none, none, r);
    CHECK((r - (M * qdd + bias)).cwiseAbs().maxCoeff() < 1e-12);
    // The energies.
    CHECK(system.kinetic_energy(q, qd) == Approx(0.5 * qd.dot(M * qd)).epsilon(1e-13));
    CHECK(system.potential_energy(q) == Approx(textbook_potential(p, q)).epsilon(1e-13));
  }
}

TEST_CASE("damping adds d qd to the residual", "[mechanics]") {
  const Links p;
  const DampedDoublePendulum model;
  const collo::mechanics::LagrangianSystem<DampedDoublePendulum> system(model);
  const collo::Vector<double, 0> none;
  std::mt19937 rng(7u);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec2 q = random_vector<2>(rng, M_PI), qd = random_vector<2>(rng, 3.0);
    const Vec2 expected = textbook_coriolis(p, q, qd) + textbook_gravity(p, q) +
                          Vec2(model.d1 * qd[0], model.d2 * qd[1]);
    CHECK((system.bias(q, qd, none, none) - expected).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((system.mass_matrix(q) - textbook_mass(p, q)).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("point force at the double pendulum's tip gives Q = J^T F", "[mechanics]") {
  const Links p;
  const collo::mechanics::LagrangianSystem<TipForcedDoublePendulum> forced;
  const collo::mechanics::LagrangianSystem<TipLiftedDoublePendulum> lifted;
  const collo::Vector<double, 0> none;
  std::mt19937 rng(99u);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec2 q = random_vector<2>(rng, M_PI), qd = random_vector<2>(rng, 3.0),
               F = random_vector<2>(rng, 20.0);
    CAPTURE(trial, q.transpose(), F.transpose());
    const Mat2 J = tip_jacobian(p, q);
    const Vec2 free_bias = textbook_coriolis(p, q, qd) + textbook_gravity(p, q);
    // The residual is M qdd + C qd + G - Q, so the bias is C qd + G - J^T F.
    CHECK((forced.bias(q, qd, none, F) - (free_bias - J.transpose() * F)).cwiseAbs().maxCoeff() <
          1e-12);
    CHECK((forced.bias(q, qd, none, Vec2::Zero()) - free_bias).cwiseAbs().maxCoeff() < 1e-12);
    // A vertical force only: Q = J^T (0, f).
    const collo::Vector<double, 1> f(F[1]);
    CHECK((lifted.bias(q, qd, none, f) - (free_bias - J.transpose() * Vec2(0, F[1])))
              .cwiseAbs()
              .maxCoeff() < 1e-12);
    // The force is not inertia: M is unchanged.
    CHECK((forced.mass_matrix(q) - textbook_mass(p, q)).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("mass matrices are symmetric positive definite", "[mechanics]") {
  std::mt19937 rng(12345u);
  const auto check_spd = [](const auto& M) {
    CHECK((M - M.transpose()).cwiseAbs().maxCoeff() < 1e-13);
    CHECK(M.llt().info() == Eigen::Success);
    Eigen::SelfAdjointEigenSolver<std::decay_t<decltype(M)>> eig(M);
    REQUIRE(eig.info() == Eigen::Success);
    CHECK(eig.eigenvalues().minCoeff() > 0);
  };
  SECTION("double pendulum") {
    const collo::mechanics::LagrangianSystem<DoublePendulum> system;
    for (int trial = 0; trial < 100; ++trial) {
      const Vec2 q = random_vector<2>(rng, 2 * M_PI);
      CAPTURE(trial, q.transpose());
      check_spd(system.mass_matrix(q));
    }
  }
  SECTION("cart with three rods") {
    const cartpendulum::System<3> system;
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::Vector4d q = random_vector<4>(rng, 2 * M_PI);
      CAPTURE(trial, q.transpose());
      check_spd(system.mass_matrix(q));
    }
  }
}

TEST_CASE("free double pendulum: Radau IIA collocation conserves energy and matches RK4",
          "[mechanics]") {
  const collo::Solution coarse = simulate_by_collocation<Free>(80);
  CHECK(coarse.solver_status == "Solve_Succeeded");
  REQUIRE(coarse.success());
  CHECK(coarse.constraint_violation < 1e-9);
  const collo::Solution fine = simulate_by_collocation<Free>(160);
  REQUIRE(fine.success());
  // The motion is not trivial: it starts at rest away from equilibrium.
  CHECK(coarse.qd().cwiseAbs().maxCoeff() > 1.0);

  // Radau IIA is not symplectic: a small drift (measured 1.6e-6 at N = 80, 5.0e-8 at N = 160)
  // that shrinks with the order 2K - 1 = 5 of the scheme at the mesh points (1/32 per halving).
  const double drift_coarse = relative_energy_drift<Free>(coarse);
  const double drift_fine = relative_energy_drift<Free>(fine);
  INFO("energy drift N = 80: " << drift_coarse << ", N = 160: " << drift_fine);
  CHECK(drift_coarse < 1e-5);
  CHECK(drift_fine < drift_coarse / 16);

  // An independent integration of qdd = M^-1 (-(C qd + G)): classical RK4 with 25 (and, to show
  // the reference is converged, 50) steps per mesh interval of the coarse solution.
  const auto reference = integrate_rk4(Free{}, kStart, kDuration, 81, 50);
  const auto reference_25 = integrate_rk4(Free{}, kStart, kDuration, 81, 25);
  double rk4_self = 0, worst_coarse = 0, worst_fine = 0;
  for (int n = 0; n <= 80; ++n) {
    REQUIRE(coarse.t[n * coarse.stages] == Approx(n * kDuration / 80).margin(1e-12));
    REQUIRE(fine.t[2 * n * fine.stages] == Approx(n * kDuration / 80).margin(1e-12));
    rk4_self = std::max(rk4_self, (reference_25[n] - reference[n]).cwiseAbs().maxCoeff());
    worst_coarse = std::max(
        worst_coarse,
        (coarse.x.row(n * coarse.stages).transpose() - reference[n]).cwiseAbs().maxCoeff());
    worst_fine = std::max(
        worst_fine,
        (fine.x.row(2 * n * fine.stages).transpose() - reference[n]).cwiseAbs().maxCoeff());
  }
  INFO("largest deviation from RK4 at the mesh points: N = 80: "
       << worst_coarse << ", N = 160: " << worst_fine << " (RK4 25 vs 50 steps: " << rk4_self
       << ")");
  CHECK(rk4_self < 1e-7);
  // The swing is fast (|qd2| up to 3.6 rad/s) and the double pendulum amplifies errors, so the
  // global error of Radau IIA K = 3 at h = 0.025 s is measured 3.7e-4 (1.4e-5 at h = 0.0125 s), at
  // t = 2 s; it falls with order 5.
  CHECK(worst_coarse < 1e-3);
  CHECK(worst_fine < 5e-5);
  CHECK(worst_fine < worst_coarse / 16);
}

TEST_CASE("damped double pendulum: energy decreases by the dissipated work", "[mechanics]") {
  const collo::Solution s = simulate_by_collocation<Damped>(80);
  REQUIRE(s.success());
  const Damped system;
  const DampedDoublePendulum& model = system.model();
  const std::vector<int> rows = mesh_points(s);
  // Monotone decrease from mesh point to mesh point.
  for (std::size_t n = 1; n < rows.size(); ++n) {
    CAPTURE(n);
    CHECK(energy(system, s.x.row(rows[n]).transpose()) <
          energy(system, s.x.row(rows[n - 1]).transpose()));
  }
  // Energy balance: E(0) - E(T) = int_0^T (d1 qd1^2 + d2 qd2^2) dt, integrated with the Radau
  // weights at the collocation points.
  const collo::ButcherTableau tableau = collo::radau_iia(3);
  const double h = kDuration / s.intervals;
  double dissipated = 0;
  for (int n = 0; n < s.intervals; ++n)
    for (int j = 1; j <= s.stages; ++j) {
      const int k = n * s.stages + j;
      const double w1 = s.x(k, 2), w2 = s.x(k, 3);
      dissipated += h * tableau.b[j - 1] * (model.d1 * w1 * w1 + model.d2 * w2 * w2);
    }
  const double e0 = energy(system, s.x.row(0).transpose());
  const double eT = energy(system, s.x.bottomRows(1).transpose());
  INFO("E(0) - E(T) = " << e0 - eT << ", dissipated " << dissipated);
  CHECK(e0 - eT > 0.05);  // the damping is not negligible
  CHECK(e0 - eT == Approx(dissipated).epsilon(1e-4));
}
