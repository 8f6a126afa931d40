// SPDX-License-Identifier: MIT
#pragma once
// What the collo benchmarks share: the --collo_* options, failure reporting (a solver that does
// not succeed is a benchmark error, and the program exits non-zero), the evaluation benchmarks of
// one transcribed NLP and the counters of a whole solve.
//
// Benchmark names are paths, parsed by scripts/benchmarks_report.py:
//   eval/<model>/<integrator>/N:<N>/<constraints|jacobian|hessian|jacobian_and_hessian>
//   solve/<model>/<integrator>/N:<N>/<ipopt|ipopt-lbfgs|nlopt-slsqp>
//   baleka_gait/<integrator>/N:<N>/<ipopt|ipopt-lbfgs>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <collo/collo.hpp>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace collo_bench {

struct Options {
  int reference_nodes = 400;              ///< N of the cart-pole reference solve (radau5)
  double lbfgs_max_seconds = 60;          ///< Ipopt max_cpu_time of an L-BFGS cart solve
  double nlopt_max_seconds = 120;         ///< NLopt max time of a cart solve
  double baleka_lbfgs_max_seconds = 900;  ///< Ipopt max_cpu_time of the L-BFGS Baleka gait
};

inline Options& options() {
  static Options o;
  return o;
}

/// Removes the --collo_NAME=VALUE arguments from argv (before benchmark::Initialize sees them).
/// Returns false, with a message, on an unknown --collo_ option or a bad value.
inline bool parse_options(int& argc, char** argv) {
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--collo_", 0) != 0) {
      argv[kept++] = argv[i];
      continue;
    }
    const auto eq = arg.find('=');
    const std::string name = arg.substr(0, eq),
                      value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !(number > 0)) {
      std::fprintf(stderr, "error: %s needs a positive number (%s)\n", name.c_str(), arg.c_str());
      return false;
    }
    Options& o = options();
    if (name == "--collo_reference_nodes")
      o.reference_nodes = std::max(2, static_cast<int>(number));
    else if (name == "--collo_lbfgs_max_seconds")
      o.lbfgs_max_seconds = number;
    else if (name == "--collo_nlopt_max_seconds")
      o.nlopt_max_seconds = number;
    else if (name == "--collo_baleka_lbfgs_max_seconds")
      o.baleka_lbfgs_max_seconds = number;
    else {
      std::fprintf(stderr,
                   "error: unknown option %s (expected --collo_reference_nodes, "
                   "--collo_lbfgs_max_seconds, --collo_nlopt_max_seconds or "
                   "--collo_baleka_lbfgs_max_seconds)\n",
                   arg.c_str());
      return false;
    }
  }
  argc = kept;
  argv[argc] = nullptr;
  return true;
}

/// Names of the benchmarks that reported an error, for the exit status of main().
inline std::vector<std::string>& failures() {
  static std::vector<std::string> names;
  return names;
}

/// Reports the benchmark as failed (Google Benchmark's error_occurred, the message in the JSON);
/// the caller must leave the benchmark loop.
inline void fail(benchmark::State& state, const std::string& name, const std::string& why) {
  failures().push_back(name + ": " + why);
  state.SkipWithError(why.c_str());
}

// --- evaluation ------------------------------------------------------------------------------

/// A transcribed NLP and the point its functions are evaluated at.
struct EvalPoint {
  collo::nlp::SparseNlp nlp;
  /// Two points a hair apart, taken in turn, so that no call reuses what the one before it
  /// kept for the same point (the dynamics share each body's motion between the Jacobian and
  /// the Hessian at one point).
  std::array<Eigen::VectorXd, 2> x;
  Eigen::VectorXd lambda;
  double transcribe_seconds = 0;
};

/// The NLP of `key`, transcribed once: the three functions of one NLP are registered one after
/// the other, and Google Benchmark calls each function several times while it sizes the loop.
/// Only the latest NLP is kept (a Baleka NLP is tens of MB).
inline EvalPoint& eval_point(const std::string& key,
                             const std::function<collo::nlp::SparseNlp()>& make, bool perturb) {
  static std::string cached_key;
  static std::unique_ptr<EvalPoint> cached;
  if (cached && cached_key == key) return *cached;
  cached.reset();
  const auto start = std::chrono::steady_clock::now();
  collo::nlp::SparseNlp nlp = make();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  cached = std::make_unique<EvalPoint>(EvalPoint{std::move(nlp), {}, {}, seconds});
  cached_key = key;
  EvalPoint& p = *cached;
  p.x[0] = p.nlp.initial_guess();
  p.lambda.resize(p.nlp.constraints());
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(-1, 1);
  if (perturb)
    for (int i = 0; i < p.x[0].size(); ++i) p.x[0][i] += 0.1 * unit(rng);
  p.x[1] = p.x[0];
  for (int i = 0; i < p.x[1].size(); ++i) p.x[1][i] += 1e-9 * (1 + std::abs(p.x[1][i]));
  for (int i = 0; i < p.lambda.size(); ++i) p.lambda[i] = unit(rng);
  return p;
}

/// Registers eval/<model>/<integrator>/N:<N>/{constraints,jacobian,hessian,jacobian_and_hessian}
/// for the NLP that `make` transcribes, evaluated at its initial guess (perturbed by up to 0.1 if
/// `perturb`) and random multipliers. jacobian_and_hessian is what Ipopt asks for at each
/// iterate: the Jacobian, then the Hessian at the same point. `points` = N K collocation points,
/// for the per-point counter.
inline void register_eval(const std::string& model, const std::string& integrator, int N, int K,
                          std::function<collo::nlp::SparseNlp()> make, bool perturb) {
  const std::string key = "eval/" + model + "/" + integrator + "/N:" + std::to_string(N);
  enum class Function { constraints, jacobian, hessian, jacobian_and_hessian };
  for (const auto& [name, function] :
       {std::pair{"constraints", Function::constraints}, std::pair{"jacobian", Function::jacobian},
        std::pair{"hessian", Function::hessian},
        std::pair{"jacobian_and_hessian", Function::jacobian_and_hessian}}) {
    const Function f = function;
    const std::string full_name = key + "/" + name;
    benchmark::RegisterBenchmark(full_name.c_str(), [full_name, key, make, perturb, f, N,
                                                     K](benchmark::State& state) {
      EvalPoint* p = nullptr;
      try {
        p = &eval_point(key, make, perturb);
      } catch (const std::exception& e) {
        fail(state, full_name, std::string("transcription failed: ") + e.what());
        return;
      }
      collo::nlp::SparseNlp& nlp = p->nlp;
      Eigen::VectorXd out(f == Function::constraints ? nlp.constraints()
                          : f == Function::jacobian  ? nlp.jacobian_pattern().size()
                                                     : nlp.hessian_pattern().size());
      Eigen::VectorXd jacobian(nlp.jacobian_pattern().size());
      int turn = 0;
      for (auto _ : state) {
        const double* x = p->x[turn].data();
        turn = 1 - turn;
        if (f == Function::constraints) {
          nlp.constraint_values(x, out.data());
        } else if (f == Function::jacobian) {
          nlp.jacobian_values(x, out.data());
        } else if (f == Function::hessian) {
          nlp.hessian_values(x, 1.0, p->lambda.data(), out.data());
        } else {
          nlp.jacobian_values(x, jacobian.data());
          nlp.hessian_values(x, 1.0, p->lambda.data(), out.data());
          benchmark::DoNotOptimize(jacobian.data());
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
      }
      if (!out.allFinite()) {
        fail(state, full_name, "non-finite values at the evaluation point");
        return;
      }
      const int points = N * K;
      state.counters["N"] = N;
      state.counters["K"] = K;
      state.counters["points"] = points;
      state.counters["variables"] = nlp.variables();
      state.counters["constraints"] = nlp.constraints();
      state.counters["jac_nnz"] = nlp.jacobian_pattern().size();
      state.counters["hess_nnz"] = nlp.hessian_pattern().size();
      state.counters["transcribe_s"] = p->transcribe_seconds;
      state.counters["per_point"] =
          benchmark::Counter(static_cast<double>(state.iterations()) * points,
                             benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    })->Unit(benchmark::kMicrosecond);
  }
}

// --- whole solves ----------------------------------------------------------------------------

/// "Maximum_Iterations_Exceeded (iteration_limit) after 3000 iterations, 12.3 s solve, 1.2 s in
/// collo, objective 58.8": everything a failed run's JSON would otherwise lose (Google Benchmark
/// drops the counters of an errored run).
inline std::string describe(const collo::Solution& s) {
  std::ostringstream out;
  out << s.solver << " ended with " << s.solver_status << " (" << collo::to_string(s.status)
      << ") after " << s.iterations << " iterations, " << s.solve_seconds << " s solve, "
      << s.eval_seconds << " s in collo, objective " << s.objective;
  if (!s.message.empty()) out << "; " << s.message;
  return out.str();
}

/// Runs `solve` in the benchmark loop (transcription included in Google Benchmark's own time);
/// the counters are the solver's: solver_iterations, objective, wall time of the solver call
/// (solve_s), the part in collo's callbacks (eval_s), and both per iteration. Any unsuccessful
/// solve fails the benchmark. `extra` adds counters from the last solution (accuracy).
inline void run_solve(
    benchmark::State& state, const std::string& name, const std::function<collo::Solution()>& solve,
    const std::function<void(benchmark::State&, const collo::Solution&)>& extra = {}) {
  collo::Solution last;
  double solve_seconds = 0, eval_seconds = 0, hessian_seconds = 0;
  int runs = 0;
  for (auto _ : state) {
    try {
      last = solve();
    } catch (const std::exception& e) {
      fail(state, name, std::string("exception: ") + e.what());
      break;
    }
    if (!last.success()) {
      fail(state, name, describe(last));
      break;
    }
    solve_seconds += last.solve_seconds;
    eval_seconds += last.eval_seconds;
    hessian_seconds += last.evaluations.hessian_seconds;
    ++runs;
  }
  if (state.error_occurred() || runs == 0) return;
  const double iterations = std::max(last.iterations, 1);
  solve_seconds /= runs;
  eval_seconds /= runs;
  hessian_seconds /= runs;
  state.counters["N"] = last.intervals;
  state.counters["K"] = last.stages;
  state.counters["variables"] = last.variables;
  state.counters["constraints"] = last.constraints;
  state.counters["solver_iterations"] = last.iterations;
  state.counters["objective"] = last.objective;
  state.counters["violation"] = last.constraint_violation;
  state.counters["solve_s"] = solve_seconds;
  state.counters["eval_s"] = eval_seconds;
  state.counters["hessian_s"] = hessian_seconds;
  state.counters["s_per_iter"] = solve_seconds / iterations;
  state.counters["eval_s_per_iter"] = eval_seconds / iterations;
  state.counters["eval_share"] = solve_seconds > 0 ? eval_seconds / solve_seconds : 0.0;
  state.counters["final_time"] = last.final_time();
  state.SetLabel(last.solver_status);
  if (extra) extra(state, last);
}

}  // namespace collo_bench
