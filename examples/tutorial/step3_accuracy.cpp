// SPDX-License-Identifier: MIT
// Tutorial step 3 (docs/tutorial.md): choosing the integrator and N, and what accuracy costs.
// A problem with a known optimum that no polynomial reproduces exactly: x' = u, x(0) = 1,
// minimise J = integral over [0, T] of (x^2 + u^2). The Riccati equation -p' = 1 - p^2,
// p(T) = 0 gives p(t) = tanh(T - t), so J* = p(0) x(0)^2 = tanh(T).

#include <cmath>
#include <collo/collo.hpp>
#include <collo/solvers/ipopt.hpp>
#include <cstdio>
#include <string>
#include <vector>

struct Integrator1 {
  static constexpr int nx = 1, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, nx>&, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    xdot[0] = u[0];
  }
};

constexpr double kHorizon = 3.0;

collo::Solution solve_with(const std::string& integrator, int intervals) {
  using collo::var::u, collo::var::x;
  // The tableau chosen at run time by name: one problem type for every integrator.
  collo::OptimalControlProblem problem(Integrator1{}, collo::integrator_from_name(integrator),
                                       collo::Mesh::fixed(intervals, kHorizon));
  problem.fix_initial(x(0), 1.0);
  problem.add_cost(collo::IntegralCost(
      collo::reads(x(0), u(0)), [](const auto& xv, const auto& uv) { return xv * xv + uv * uv; }));
  return collo::solve(problem, collo::IpoptOptions{});
}

int main() {
  const double optimum = std::tanh(kHorizon);
  std::printf("J* = tanh(3) = %.8f\n", optimum);
  std::printf("%-8s %4s %10s %10s\n", "scheme", "N", "variables", "|J - J*|");
  bool ok = true;
  for (const std::string scheme : {"bwe", "radau2", "radau3"}) {
    double previous_error = INFINITY;
    for (const int intervals : {5, 10, 20}) {
      const collo::Solution s = solve_with(scheme, intervals);
      const double error = std::abs(s.objective - optimum);
      std::printf("%-8s %4d %10d %10.1e\n", scheme.c_str(), intervals, s.variables, error);
      // The checks ctest runs: each solve converges and halving the step shrinks the error
      // (backward Euler is first order: by about 2; Radau IIA K = 2 and 3 by far more).
      if (!s.success() || !(error < 0.6 * previous_error)) {
        std::fprintf(stderr, "step 3: %s N = %d: status %s, error %.3g (expected below %.3g)\n",
                     scheme.c_str(), intervals, collo::to_string(s.status), error,
                     0.6 * previous_error);
        ok = false;
      }
      previous_error = error;
    }
  }
  return ok ? 0 : 1;
}
