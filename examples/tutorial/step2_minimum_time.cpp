// SPDX-License-Identifier: MIT
// Tutorial step 2 (docs/tutorial.md): free final time and bounds.
// The minimum-time double integrator: x'' = u, |u| <= 1, from rest at 0 to rest at 1. The
// optimum is bang-bang, u = +1 then -1, switching at t = 1, so T* = 2 (Pontryagin).

#include <cmath>
#include <collo/collo.hpp>
#include <collo/solvers/ipopt.hpp>
#include <cstdio>

struct DoubleIntegrator {
  static constexpr int nx = 2, nu = 1;  // x = [position, velocity], u = acceleration
  template <class T>
  void dynamics(const collo::Vector<T, nx>& x, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

int main() {
  using collo::var::u;
  // 20 equal steps of T / 20; T is a decision variable in [0.1, 10] s, first guessed as 5 s.
  collo::OptimalControlProblem problem(DoubleIntegrator{}, collo::RadauIIA<3>{},
                                       collo::Mesh::free_final_time(20, 5.0, 0.1, 10.0));
  problem.bound(u(0), -1.0, 1.0);
  problem.fix_initial_state(Eigen::Vector2d(0.0, 0.0));
  problem.fix_final_state(Eigen::Vector2d(1.0, 0.0));
  problem.add_cost(collo::FinalTime());  // minimise T
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});

  const Eigen::VectorXd accel = s.values(u(0));
  const int mid = static_cast<int>(s.t.size()) / 2;  // a point early on and one late on
  std::printf("status        %s\n", collo::to_string(s.status));
  std::printf("final time    T = %.6f s (expected 2)\n", s.final_time());
  std::printf("control       u(t = %.2f) = %+.3f, u(t = %.2f) = %+.3f\n", s.t[mid / 2],
              accel[mid / 2], s.t[mid + mid / 2], accel[mid + mid / 2]);

  // The checks ctest runs: T* = 2, and the control at its bounds, +1 first and -1 last.
  const bool ok = s.success() && std::abs(s.final_time() - 2.0) < 1e-6 &&
                  std::abs(accel[mid / 2] - 1.0) < 1e-6 &&
                  std::abs(accel[mid + mid / 2] + 1.0) < 1e-6;
  if (!ok)
    std::fprintf(stderr,
                 "step 2: expected T = 2 with u = +1 before t = 1 and -1 after (got T = %.9g)\n",
                 s.final_time());
  return ok ? 0 : 1;
}
