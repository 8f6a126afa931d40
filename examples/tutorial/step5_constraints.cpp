// SPDX-License-Identifier: MIT
// Tutorial step 5 (docs/tutorial.md): path constraints, periodicity and a custom cost.
//
// (a) A path constraint: the minimum-time double integrator of step 2 with a speed limit written
//     as the path constraint v^2 <= 1/4. The optimum accelerates to v = 1/2 (0.5 s, 1/8 m),
//     cruises 3/4 m (1.5 s) and brakes (0.5 s): T* = 2.5.
// (b) Periodicity and a custom cost: x' = u tracking sin t over one period T = 2 pi,
//     minimising J = integral of (x - sin t)^2 + u^2 with x(0) = x(T). The Euler-Lagrange
//     equation x'' = x - sin t has the periodic solution x = sin(t) / 2, so J* = pi / 2.

#include <cmath>
#include <collo/collo.hpp>
#include <collo/solvers/ipopt.hpp>
#include <cstdio>
#include <limits>
#include <numbers>

struct DoubleIntegrator {
  static constexpr int nx = 2, nu = 1;  // [position, velocity], acceleration
  template <class T>
  void dynamics(const collo::Vector<T, nx>& x, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

struct Tracker {
  static constexpr int nx = 2, nu = 1;  // [x, clock t], u = x'
  template <class T>
  void dynamics(const collo::Vector<T, nx>&, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    xdot[0] = u[0];
    xdot[1] = T(1.0);  // the clock: a cost or constraint that needs t reads this state
  }
};

int main() {
  using collo::reads, collo::var::u, collo::var::x;
  const double inf = std::numeric_limits<double>::infinity();

  // (a) T is free; the speed limit is a function of the variables it reads, here v = x(1).
  collo::OptimalControlProblem limited(DoubleIntegrator{}, collo::RadauIIA<3>{},
                                       collo::Mesh::free_final_time(20, 5.0, 0.1, 10.0));
  limited.bound(u(0), -1.0, 1.0);
  limited.fix_initial_state(Eigen::Vector2d(0, 0));
  limited.fix_final_state(Eigen::Vector2d(1, 0));
  limited.add_path_constraint(
      reads(x(1)), [](const auto& v) { return v * v; }, -inf, 0.25);
  limited.add_cost(collo::FinalTime());
  const collo::Solution a = collo::solve(limited, collo::IpoptOptions{});
  std::printf("(a) speed limit: %s, T = %.6f s (expected 2.5), top speed %.4f m/s\n",
              collo::to_string(a.status), a.final_time(), a.values(x(1)).maxCoeff());

  // (b) x(0) = x(T) by add_periodicity; the cost is any function of the reads, differentiated
  // by AD like everything else.
  const double period = 2 * std::numbers::pi;
  collo::OptimalControlProblem tracking(Tracker{}, collo::RadauIIA<3>{},
                                        collo::Mesh::fixed(20, period));
  tracking.fix_initial(x(1), 0.0);  // the clock starts at 0
  collo::add_periodicity(tracking, {{x(0), x(0)}});
  tracking.add_cost(collo::IntegralCost(reads(x(0), x(1), u(0)),
                                        [](const auto& xv, const auto& t, const auto& uv) {
                                          using std::sin;
                                          return (xv - sin(t)) * (xv - sin(t)) + uv * uv;
                                        }));
  const collo::Solution b = collo::solve(tracking, collo::IpoptOptions{});
  const Eigen::VectorXd xb = b.values(x(0));
  std::printf(
      "(b) periodic tracking: %s, J = %.6f (expected pi/2 = %.6f), max x = %.4f (expected 0.5)\n",
      collo::to_string(b.status), b.objective, std::numbers::pi / 2, xb.maxCoeff());

  bool ok = true;
  if (!a.success() || std::abs(a.final_time() - 2.5) > 1e-6 ||
      a.values(x(1)).maxCoeff() > 0.5 + 1e-6) {
    std::fprintf(stderr, "step 5 (a): expected T = 2.5 and |v| <= 0.5 (got T = %.9g)\n",
                 a.final_time());
    ok = false;
  }
  if (!b.success() || std::abs(b.objective - std::numbers::pi / 2) > 1e-6 ||
      std::abs(xb[0] - xb[xb.size() - 1]) > 1e-9 || std::abs(xb.maxCoeff() - 0.5) > 1e-3) {
    std::fprintf(stderr,
                 "step 5 (b): expected J = pi/2, x(0) = x(T) and amplitude 0.5 (got J = %.9g)\n",
                 b.objective);
    ok = false;
  }
  return ok ? 0 : 1;
}
