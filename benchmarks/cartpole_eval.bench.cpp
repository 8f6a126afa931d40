// SPDX-License-Identifier: MIT
// Evaluation cost of the transcribed cart-pole NLP: constraints, Jacobian and Hessian of the
// Lagrangian, for Radau IIA K = 1..5 and N = 50, 200, at a fixed perturbed point.
//
//   ./build/benchmarks/bench_cartpole_eval --benchmark_min_time=0.2

#include <benchmark/benchmark.h>

#include <random>

#include "../examples/cartpole/cartpole_model.hpp"

namespace {

struct Fixture {
  collo::nlp::SparseNlp nlp;
  Eigen::VectorXd x, lambda, out;
  Fixture(int K, int N)
      : nlp(cartpole::make_swing_up(collo::radau_iia(K), N).transcribe()),
        x(nlp.initial_guess()),
        lambda(nlp.constraints()) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (int i = 0; i < x.size(); ++i) x[i] += 0.1 * unit(rng);
    for (int i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
  }
};

void set_counters(benchmark::State& state, const Fixture& f) {
  state.counters["variables"] = f.nlp.variables();
  state.counters["constraints"] = f.nlp.constraints();
  state.counters["jac_nnz"] = f.nlp.jacobian_pattern().size();
  state.counters["hess_nnz"] = f.nlp.hessian_pattern().size();
  state.counters["per_point_ns"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * state.range(1) * state.range(0),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Constraints(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  f.out.resize(f.nlp.constraints());
  for (auto _ : state) {
    f.nlp.constraint_values(f.x.data(), f.out.data());
    benchmark::DoNotOptimize(f.out.data());
  }
  set_counters(state, f);
}

void BM_Jacobian(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  f.out.resize(f.nlp.jacobian_pattern().size());
  for (auto _ : state) {
    f.nlp.jacobian_values(f.x.data(), f.out.data());
    benchmark::DoNotOptimize(f.out.data());
  }
  set_counters(state, f);
}

void BM_Hessian(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  f.out.resize(f.nlp.hessian_pattern().size());
  for (auto _ : state) {
    f.nlp.hessian_values(f.x.data(), 1.0, f.lambda.data(), f.out.data());
    benchmark::DoNotOptimize(f.out.data());
  }
  set_counters(state, f);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"K", "N"});
  for (int K = 1; K <= 5; ++K)
    for (int N : {50, 200}) b->Args({K, N});
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK(BM_Constraints)->Apply(sizes);
BENCHMARK(BM_Jacobian)->Apply(sizes);
BENCHMARK(BM_Hessian)->Apply(sizes);
