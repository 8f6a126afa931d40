// SPDX-License-Identifier: MIT
// Whole solves of the small examples: integrator (bwe, radau2, radau3, radau5) x solver (Ipopt
// with the exact Hessian, Ipopt with L-BFGS, NLopt SLSQP where practical) x N (25 .. 400), on the
// cart-pole and the cart-pendulum with n = 1, 2, 3 rods, each from the example's own guess.
//
// Counters (bench_support.hpp, run_solve): solver_iterations, objective, solve_s (wall time of the
// solver call), eval_s (the part in collo's callbacks), s_per_iter, eval_s_per_iter, eval_share.
// Cart-pole also reports its accuracy against a converged reference, radau5 at N = 400
// (--collo_reference_nodes) warm-started from radau5 at N = 200 so that it lies in the basin the
// sweep finds (from a cold start the lifted form at radau5 N = 400 lands in another local minimum,
// J = 57.94; the differential form, the default, does not):
//   objective_error       J - J_ref
//   final_state_error     max |x(T) - x_goal| when the solution's control drives the continuous
//                         model open loop (RK4); reference_final_state_error is the reference's
// A solve that does not end with the solver's optimal status is a benchmark error.
// solve/cartpole_lifted/... and solve/cartpole_differential/... are the cart-pole in each
// transcription of its first-order dynamics (transcription/formulation.hpp).
//
//   ./build/benchmarks/bench_solve --benchmark_filter='^solve/cartpole/radau3/'
//   --collo_lbfgs_max_seconds=S   CPU limit of an L-BFGS solve (default 60)
//   --collo_nlopt_max_seconds=S   time limit of an NLopt solve (default 120)
//   --collo_reference_nodes=N     N of the reference (default 400)

#include <collo/solvers/ipopt.hpp>
#include <optional>
#ifdef COLLO_HAS_NLOPT
#include <collo/solvers/nlopt.hpp>
#endif

#include "../examples/cartpendulum/cartpendulum_model.hpp"
#include "../examples/cartpole/cartpole_model.hpp"
#include "bench_support.hpp"

namespace {

constexpr int kNodes[] = {25, 50, 100, 200, 400};
constexpr const char* kIntegrators[] = {"bwe", "radau2", "radau3", "radau5"};

enum class Solver { ipopt, ipopt_lbfgs, nlopt_slsqp };

const char* name_of(Solver s) {
  switch (s) {
    case Solver::ipopt:
      return "ipopt";
    case Solver::ipopt_lbfgs:
      return "ipopt-lbfgs";
    case Solver::nlopt_slsqp:
      return "nlopt-slsqp";
  }
  return "?";
}

// SLSQP works on a dense Jacobian and a dense QP (docs/architecture.md): measured, bwe at N = 25
// takes 2-11 s for up to 260 variables, radau2 at N = 25 (354-454 variables) 20-85 s.
bool nlopt_practical(int links, const std::string& integrator, int N) {
  return N == 25 && integrator == "bwe" && links <= 2;
}

template <class Problem>
collo::Solution solve_with(const Problem& problem, Solver solver) {
  if (solver == Solver::nlopt_slsqp) {
#ifdef COLLO_HAS_NLOPT
    collo::NloptOptions o;
    o.max_seconds = collo_bench::options().nlopt_max_seconds;
    return collo::solve(problem, o);
#else
    throw collo::Error("this build has no NLopt backend");
#endif
  }
  collo::IpoptOptions o;
  if (solver == Solver::ipopt_lbfgs) {
    o.exact_hessian = false;
    o.max_cpu_time = collo_bench::options().lbfgs_max_seconds;
  }
  return collo::solve(problem, o);
}

// --- cart-pole accuracy ----------------------------------------------------------------------

const Eigen::Vector4d kGoal(1.0, M_PI, 0.0, 0.0);  // cartpole::SwingUpTask's final state

/// The state at T when the solution's control drives the continuous cart-pole open loop. In each
/// interval the control is the polynomial through its K collocation-point values (what the
/// collocation equations assume; constant for backward Euler), integrated by RK4 with steps that
/// end on the mesh nodes.
Eigen::Vector4d replay(const collo::Solution& s) {
  const cartpole::CartPole model;
  const int N = s.intervals, K = s.stages;
  const int substeps = std::max(8, 8000 / N);
  Eigen::Vector4d x = s.x.row(0).transpose();
  for (int n = 0; n < N; ++n) {
    const int first = n * K;
    const auto control = [&](double t) {
      double u = 0;
      for (int j = 1; j <= K; ++j) {
        double basis = 1;
        for (int m = 1; m <= K; ++m)
          if (m != j) basis *= (t - s.t[first + m]) / (s.t[first + j] - s.t[first + m]);
        u += basis * s.u(first + j, 0);
      }
      return u;
    };
    const auto f = [&](const Eigen::Vector4d& state, double t) {
      collo::Vector<double, 1> u;
      u[0] = control(t);
      collo::Vector<double, 4> xdot;
      model.dynamics(collo::Vector<double, 4>(state), u, xdot);
      return Eigen::Vector4d(xdot);
    };
    const double t0 = s.t[first], h = (s.t[first + K] - t0) / substeps;
    for (int i = 0; i < substeps; ++i) {
      const double t = t0 + i * h;
      const Eigen::Vector4d k1 = f(x, t), k2 = f(x + 0.5 * h * k1, t + 0.5 * h),
                            k3 = f(x + 0.5 * h * k2, t + 0.5 * h), k4 = f(x + h * k3, t + h);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  return x;
}

double final_state_error(const collo::Solution& s) {
  return (replay(s) - kGoal).cwiseAbs().maxCoeff();
}

struct Reference {
  collo::Solution solution;
  double final_state_error = 0;
};

/// radau5 at --collo_reference_nodes, warm-started from radau5 at half as many intervals;
/// solved once per process. Throws collo::Error if either solve fails.
const Reference& reference() {
  static std::optional<Reference> ref;
  static std::string error;
  if (!ref && error.empty()) {
    const int N = collo_bench::options().reference_nodes;
    const collo::ButcherTableau radau5 = collo::radau_iia(5);
    const collo::Solution coarse =
        collo::solve(cartpole::make_swing_up(radau5, std::max(1, N / 2)), collo::IpoptOptions{});
    if (!coarse.success()) {
      error = "reference warm start (radau5, N = " + std::to_string(N / 2) +
              ") failed: " + collo_bench::describe(coarse);
    } else {
      auto problem = cartpole::make_swing_up(radau5, N);
      problem.set_guess(coarse);
      collo::Solution fine = collo::solve(problem, collo::IpoptOptions{});
      if (!fine.success())
        error = "reference (radau5, N = " + std::to_string(N) +
                ") failed: " + collo_bench::describe(fine);
      else
        ref = Reference{fine, final_state_error(fine)};
    }
  }
  if (!ref) throw collo::Error(error);
  return *ref;
}

// --- registration ----------------------------------------------------------------------------

struct Case {
  std::string name, integrator;
  int N = 0;
  Solver solver = Solver::ipopt;
  bool accuracy = false;  ///< cart-pole: the counters against the reference
};

template <class Make>
void run_case(benchmark::State& state, const Case& c, const Make& make) {
  const Reference* ref = nullptr;
  if (c.accuracy) {
    try {
      ref = &reference();
    } catch (const std::exception& e) {
      collo_bench::fail(state, c.name, e.what());
      return;
    }
  }
  const collo::ButcherTableau tableau = collo::integrator_from_name(c.integrator);
  const auto accuracy = [ref](benchmark::State& st, const collo::Solution& s) {
    if (!ref) return;
    st.counters["objective_error"] = s.objective - ref->solution.objective;
    st.counters["final_state_error"] = final_state_error(s);
    st.counters["reference_objective"] = ref->solution.objective;
    st.counters["reference_final_state_error"] = ref->final_state_error;
    st.counters["reference_N"] = ref->solution.intervals;
  };
  collo_bench::run_solve(
      state, c.name, [&] { return solve_with(make(tableau, c.N), c.solver); }, accuracy);
}

/// solve/<model>/<integrator>/N:<N>/<solver> for every integrator, N and practical solver.
/// `make(tableau, N)` builds the problem.
template <class Make>
void register_solves(const std::string& model, int links, Make make, bool accuracy) {
  for (const char* integrator : kIntegrators)
    for (int N : kNodes)
      for (Solver solver : {Solver::ipopt, Solver::ipopt_lbfgs, Solver::nlopt_slsqp}) {
        if (solver == Solver::nlopt_slsqp) {
#ifndef COLLO_HAS_NLOPT
          continue;
#endif
          if (!nlopt_practical(links, integrator, N)) continue;
        }
        const Case c{
            "solve/" + model + "/" + integrator + "/N:" + std::to_string(N) + "/" + name_of(solver),
            integrator, N, solver, accuracy};
        benchmark::RegisterBenchmark(c.name.c_str(), [c, make](benchmark::State& state) {
          run_case(state, c, make);
        })->Unit(benchmark::kMillisecond);
      }
}

template <int n>
void register_cartpendulum() {
  register_solves(
      "cartpendulum" + std::to_string(n), n,
      [](const collo::ButcherTableau& tableau, int N) {
        return cartpendulum::make_swing_up<n>(tableau, N);
      },
      false);
}

const bool registered = [] {
  register_solves(
      "cartpole", 1,
      [](const collo::ButcherTableau& tableau, int N) {
        return cartpole::make_swing_up(tableau, N);
      },
      true);
  // The two transcriptions of the cart-pole's first-order dynamics (transcription/formulation.hpp),
  // named explicitly whatever the default is; no accuracy counters (the same optima as above).
  for (const collo::Formulation formulation :
       {collo::Formulation::lifted, collo::Formulation::differential})
    register_solves(
        std::string("cartpole_") + collo::to_string(formulation), 1,
        [formulation](const collo::ButcherTableau& tableau, int N) {
          return cartpole::make_swing_up(tableau, N, {}, formulation);
        },
        false);
  register_cartpendulum<1>();
  register_cartpendulum<2>();
  register_cartpendulum<3>();
  return true;
}();

}  // namespace
