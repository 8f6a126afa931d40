// SPDX-License-Identifier: MIT
// Baleka II: the evaluation cost of the steady half-gait NLP and whole gait solves.
//
// The NLP is `baleka gait --speed 1.5 --schedule dissertation` (baleka_gait.hpp): 1.5 m/s, the
// dissertation's contact order as smooth scheduled contact, J_GP + J_T, variable steps, the
// kinematic default guess. With the order given the gait is one Ipopt solve (no penalty stage).
//
//   eval/baleka/radauK/N:50/{constraints,jacobian,hessian}   K = 1..5 (radau1 = bwe), at the guess
//   eval/baleka/radau1/N:100/...                              the bwe gait's NLP
//   baleka_gait/bwe/N:100/ipopt                               about a minute each: one iteration,
//   baleka_gait/radau2/N:50/ipopt                             run on their own by
//   baleka_gait/radau2/N:50/ipopt-lbfgs                       scripts/benchmarks.sh
//
// The gait solves use the CLI's settings (baleka::ipopt_options(): tol 1e-6; solve_gait's barrier
// strategy) with Ipopt's own 3000-iteration limit instead of the CLI's 1000, which guards the
// pipeline: the benchmark measures how long a solve takes to converge (the BWE N = 100 gait needed
// 1151 iterations on 2026-12-15). The L-BFGS one also gets --collo_baleka_lbfgs_max_seconds
// (default 900) of CPU time. A solve that does not reach Solve_Succeeded is a benchmark error.
//
//   ./build/benchmarks/bench_baleka --benchmark_filter='^eval/'
//   ./build/benchmarks/bench_baleka --benchmark_filter='^baleka_gait/radau2/N:50/ipopt$'

#include "../examples/baleka/recipes/baleka_gait.hpp"
#include "bench_support.hpp"

namespace {

// As `baleka gait` sets it up (baleka.cpp): TT and the body-height bound of the speed class.
baleka::GaitOptions gait_options(const collo::ButcherTableau& tableau, int N) {
  baleka::GaitOptions o;
  o.speed = 1.5;
  o.problem.tableau = tableau;
  o.problem.nodes = N;
  const baleka::GaitOptions setup = baleka::gait_setup(o.speed, N);
  o.problem.duration = setup.problem.duration;
  o.min_body_height = setup.min_body_height;
  baleka::use_dissertation_order(o, baleka::speed_class(o.speed));
  return o;
}

void register_eval(int K, int N) {
  collo_bench::register_eval(
      "baleka", "radau" + std::to_string(K), N, K,
      [K, N] {
        const baleka::GaitOptions o = gait_options(collo::radau_iia(K), N);
        return collo::transcribe_nlp(
            baleka::make_gait(baleka::detail::gait_model(o), o, baleka::Cost::penalty_and_torque));
      },
      false);
}

void register_gait(const std::string& integrator, int N, bool exact_hessian) {
  const std::string name = "baleka_gait/" + integrator + "/N:" + std::to_string(N) + "/" +
                           (exact_hessian ? "ipopt" : "ipopt-lbfgs");
  benchmark::RegisterBenchmark(
      name.c_str(),
      [name, integrator, N, exact_hessian](benchmark::State& state) {
        const baleka::GaitOptions o = gait_options(collo::integrator_from_name(integrator), N);
        collo::IpoptOptions ipopt = baleka::ipopt_options(3000);
        if (!exact_hessian) {
          ipopt.exact_hessian = false;
          ipopt.max_cpu_time = collo_bench::options().baleka_lbfgs_max_seconds;
        }
        collo_bench::run_solve(state, name, [&] { return baleka::solve_gait(o, ipopt).final; });
      })
      ->Iterations(1)
      ->Unit(benchmark::kSecond);
}

const bool registered = [] {
  for (int K = 1; K <= 5; ++K) register_eval(K, 50);
  register_eval(1, 100);
  register_gait("bwe", 100, true);
  register_gait("radau2", 50, true);
  register_gait("radau2", 50, false);
  return true;
}();

}  // namespace
