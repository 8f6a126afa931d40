// SPDX-License-Identifier: MIT
// Tutorial step 8 (docs/tutorial.md): Ipopt against NLopt, exact Hessian against L-BFGS, and
// reading the solver status.
// The rest-to-rest double integrator: x'' = u from rest at 0 to rest at d = 1 in T = 2 s,
// minimising the integral of u^2. The optimum is u = 6 d / T^2 (1 - 2 t / T), J* = 12 d^2 / T^3
// = 1.5 (the Euler-Lagrange equation u'''' = 0 with the four boundary conditions).

#include <cmath>
#include <collo/collo.hpp>
#include <collo/solvers/ipopt.hpp>
#include <collo/solvers/nlopt.hpp>
#include <cstdio>

struct DoubleIntegrator {
  static constexpr int nx = 2, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, nx>& x, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
  }
};

void report(const char* name, const collo::Solution& s) {
  // status: collo's own classification; solver_status: the solver's word for it.
  std::printf("%-21s %-11s %-28s J = %.6f, %3d iterations\n", name, collo::to_string(s.status),
              s.solver_status.c_str(), s.objective, s.iterations);
}

int main() {
  collo::OptimalControlProblem problem(DoubleIntegrator{}, collo::RadauIIA<3>{},
                                       collo::Mesh::fixed(10, 2.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(1, 0));
  problem.add_cost(collo::ControlEffort(1.0));

  collo::IpoptOptions exact;  // the exact Hessian of the Lagrangian, by AD (the default)
  collo::IpoptOptions lbfgs;
  lbfgs.exact_hessian = false;  // Ipopt's limited-memory quasi-Newton approximation
  collo::NloptOptions slsqp;    // NLopt's SLSQP: dense, for small problems

  const collo::Solution a = collo::solve(problem, exact);
  const collo::Solution b = collo::solve(problem, lbfgs);
  const collo::Solution c = collo::solve(problem, slsqp);
  // |u| <= 0.5 cannot move 1 m in 2 s (bang-bang needs |u| = 1): the status says so, and the
  // worst-violation report names the row the solver could not satisfy.
  collo::OptimalControlProblem weak = problem;
  weak.bound(collo::var::u(0), -0.5, 0.5);
  const collo::Solution d = collo::solve(weak, exact);
  report("ipopt, exact Hessian", a);
  report("ipopt, L-BFGS", b);
  report("nlopt SLSQP", c);
  report("ipopt, |u| <= 0.5", d);
  std::printf("worst violation: %s\n", d.worst_violation.c_str());

  const double optimum = 1.5;
  bool ok = true;
  for (const collo::Solution* s : {&a, &b, &c}) {
    if (!s->success() || std::abs(s->objective - optimum) > 1e-6) {
      std::fprintf(stderr, "step 8: %s ended %s with J = %.9g (expected success, J = 1.5)\n",
                   s->solver.c_str(), s->solver_status.c_str(), s->objective);
      ok = false;
    }
  }
  if (d.status != collo::SolveStatus::infeasible || d.worst_violation.empty()) {
    std::fprintf(stderr, "step 8: |u| <= 0.5 ended %s (expected infeasible, with a report)\n",
                 collo::to_string(d.status));
    ok = false;
  }
  return ok ? 0 : 1;
}
