// SPDX-License-Identifier: MIT
// Tutorial step 1 (docs/tutorial.md): a first-order policy and a fixed-time swing-up.
// The cart-pole of Kelly (2017), section 6: from hanging at rest at x = 0 to upright at rest at
// x = 1 m in T = 2 s, |u| <= 20 N, minimising the integral of u^2.

#include <cmath>
#include <collo/collo.hpp>
#include <collo/solvers/ipopt.hpp>
#include <cstdio>
#include <numbers>

struct CartPole {                       // a dynamics policy: sizes + a template over the scalar
  static constexpr int nx = 4, nu = 1;  // x = [cart position, pole angle, their rates], u = force
  double m1 = 1.0, m2 = 0.3, l = 0.5, g = 9.81;

  template <class T>  // T is double, or a Jet when collo differentiates
  void dynamics(const collo::Vector<T, nx>& x, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {  // Kelly (2017) eqs. 6.1-6.2
    using std::cos, std::sin;
    const T s = sin(x[1]), c = cos(x[1]);
    const T denom = m1 + m2 * (1.0 - c * c);
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (l * m2 * s * x[3] * x[3] + u[0] + m2 * g * c * s) / denom;
    xdot[3] = -(l * m2 * c * s * x[3] * x[3] + u[0] * c + (m1 + m2) * g * s) / (l * denom);
  }
};

int main() {
  using collo::var::u, collo::var::x;
  collo::OptimalControlProblem problem(CartPole{}, collo::RadauIIA<3>{},
                                       collo::Mesh::fixed(30, 2.0));
  problem.bound(x(0), -2.0, 2.0);  // variables by handle: var::x(i), var::u(i), ...
  problem.bound(u(0), -20.0, 20.0);
  problem.fix_initial_state(Eigen::Vector4d::Zero());  // after the bounds: a later call wins
  problem.fix_final_state(Eigen::Vector4d(1.0, std::numbers::pi, 0, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  // s.status, s.solver_status, s.objective, s.t, s.x, s.u, s.values(handle), ...
  const collo::Solution s = collo::solve(problem, collo::IpoptOptions{});

  std::printf("status        %s (%s)\n", collo::to_string(s.status), s.solver_status.c_str());
  std::printf("objective     %.2f N^2 s\n", s.objective);
  std::printf("points        %d (N = %d intervals, K = %d stages, t from %.1f to %.1f s)\n",
              static_cast<int>(s.t.size()), s.intervals, s.stages, s.t[0], s.final_time());
  const int last = static_cast<int>(s.t.size()) - 1;
  std::printf("final state   x = %.3f m, theta = %.4f rad\n", s.x(last, 0), s.x(last, 1));
  const Eigen::VectorXd force = s.values(u(0));
  std::printf("largest |u|   %.2f N\n", force.cwiseAbs().maxCoeff());

  // The checks ctest runs: a converged solve that ends where it was asked to, inside the bounds.
  const bool ok = s.success() && std::abs(s.x(last, 0) - 1.0) < 1e-6 &&
                  std::abs(s.x(last, 1) - std::numbers::pi) < 1e-6 &&
                  force.cwiseAbs().maxCoeff() <= 20.0 + 1e-6;
  if (!ok) std::fprintf(stderr, "step 1: expected a successful swing-up to x = 1, theta = pi\n");
  return ok ? 0 : 1;
}
