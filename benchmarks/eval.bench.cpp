// SPDX-License-Identifier: MIT
// Evaluation cost of the transcribed NLPs of the small examples: constraints, Jacobian and
// Hessian of the Lagrangian at a fixed perturbed point (the initial guess + up to 0.1, random
// multipliers), for Radau IIA K = 1..5 (K = 1 is backward Euler):
//   cart-pole         N = 50, 100, 200, 400
//   cart-pendulum n   n = 1, 2, 3 rods, N = 50, 200
// Counters: variables, constraints, jac_nnz, hess_nnz, points (N K) and per_point (the time
// divided by N K; seconds in the JSON). Baleka II is in baleka.bench.cpp, its own translation
// unit (it compiles slowly).
//
//   ./build/benchmarks/bench_eval --benchmark_min_time=0.2
//   ./build/benchmarks/bench_eval --benchmark_filter='^eval/cartpole/radau2/'

#include "../examples/cartpendulum/cartpendulum_model.hpp"
#include "../examples/cartpole/cartpole_model.hpp"
#include "bench_support.hpp"

namespace {

template <int n>
void register_cartpendulum() {
  for (int K = 1; K <= 5; ++K)
    for (int N : {50, 200})
      collo_bench::register_eval(
          "cartpendulum" + std::to_string(n), "radau" + std::to_string(K), N, K,
          [K, N] {
            return collo::transcribe_nlp(cartpendulum::make_swing_up<n>(collo::radau_iia(K), N));
          },
          true);
}

const bool registered = [] {
  for (int K = 1; K <= 5; ++K)
    for (int N : {50, 100, 200, 400})
      collo_bench::register_eval(
          "cartpole", "radau" + std::to_string(K), N, K,
          [K, N] { return collo::transcribe_nlp(cartpole::make_swing_up(collo::radau_iia(K), N)); },
          true);
  register_cartpendulum<1>();
  register_cartpendulum<2>();
  register_cartpendulum<3>();
  return true;
}();

}  // namespace
