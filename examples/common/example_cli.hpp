// SPDX-License-Identifier: MIT
#pragma once
// What every collo example program shares: the --integrator/--nodes/--solver/--out/--json
// options, solving with the chosen backend, and the printed and JSON summaries.
//
// Exit codes: 0 solved; 1 the solver did not reach its optimal status; 2 bad input.

#include <CLI/CLI.hpp>
#include <cmath>
#include <collo/collo.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "file_checks.hpp"

#ifdef COLLO_HAS_IPOPT
#include <collo/solvers/ipopt.hpp>
#endif
#ifdef COLLO_HAS_NLOPT
#include <collo/solvers/nlopt.hpp>
#endif

namespace examples {

constexpr int kExitSolved = 0;
constexpr int kExitSolverFailed = 1;
constexpr int kExitBadInput = 2;

/// The largest mesh a program accepts: the examples' meshes have at most N = 100 intervals, and
/// a Baleka gait at N = 10000 would be about 1.2 million variables (hours, gigabytes).
constexpr int kMaxNodes = 10000;

/// CLI11 validators for numbers: "nan" and "inf" parse as doubles, so a range alone lets them in.
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v))
          return "is " + text + " (expected a finite number)";
        return {};
      },
      "FINITE");
}
inline CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v <= 0)
          return "is " + text + " (expected a finite number > 0)";
        return {};
      },
      "POSITIVE");
}

struct CommonOptions {
  std::string integrator = "radau3";
  int nodes = 30;
  std::string solver = "ipopt";
  std::string out;
  bool json = false;
  int print_level = 0;
  int max_iterations = 3000;
};

// The options one at a time, for a program whose subcommands take some of them with their own
// defaults (the value's) and help (examples/baleka/baleka.cpp).
inline CLI::Option* add_integrator_option(
    CLI::App& app, std::string& integrator,
    const std::string& help = "bwe, or radauK for K = 1..20 (radau1 = bwe)") {
  return app.add_option("--integrator", integrator, help)->capture_default_str();
}
inline CLI::Option* add_nodes_option(
    CLI::App& app, int& nodes, const std::string& help = "number of mesh intervals N (>= 1)") {
  // 0 passes: the mesh refuses it with its own message (a Baleka task reads it as its default).
  return app.add_option("--nodes,-N", nodes, help)->check(CLI::Range(0, kMaxNodes));
}
inline CLI::Option* add_out_option(
    CLI::App& app, std::string& out,
    const std::string& help = "write the trajectory as CSV to this file") {
  return app.add_option("--out", out, help);
}
inline CLI::Option* add_json_flag(
    CLI::App& app, bool& json, const std::string& help = "print one line of JSON with the result") {
  return app.add_flag("--json", json, help);
}
inline CLI::Option* add_max_iter_option(CLI::App& app, int& max_iterations,
                                        const std::string& help = "solver iteration limit") {
  return app.add_option("--max-iter", max_iterations, help)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}
inline CLI::Option* add_print_level_option(
    CLI::App& app, int& print_level,
    const std::string& help = "solver verbosity (Ipopt print_level 0..12)") {
  return app.add_option("--print-level", print_level, help)
      ->capture_default_str()
      ->check(CLI::Range(0, 12));  // Ipopt's levels
}

/// --duration and --distance of a swing-up task (the cart-pole's, the cart-pendulum's): the
/// swing-up time T > 0 and the final cart position d, finite.
template <class SwingUpTask>
void add_swing_up_options(CLI::App& app, SwingUpTask& task) {
  app.add_option("--duration", task.duration, "swing-up time T [s]")
      ->capture_default_str()
      ->check(positive_finite());
  app.add_option("--distance", task.distance, "final cart position d [m]")
      ->capture_default_str()
      ->check(finite_number());
}

inline void add_common_options(CLI::App& app, CommonOptions& o) {
  add_integrator_option(app, o.integrator);
  add_nodes_option(app, o.nodes)->capture_default_str();
  app.add_option("--solver", o.solver, "ipopt (exact Hessian), ipopt-lbfgs, or nlopt (SLSQP)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ipopt", "ipopt-lbfgs", "nlopt"}));
  add_out_option(app, o.out);
  add_json_flag(app, o.json);
  add_max_iter_option(app, o.max_iterations);
  add_print_level_option(app, o.print_level);
}

/// The common options' checks that need more than one value or the file system, before any
/// solve.
inline void check_common_options(const CommonOptions& o) {
  if (!o.out.empty()) check_output_file("--out", o.out);
}

template <class Problem>
collo::Solution solve_with(const Problem& problem, const CommonOptions& o) {
  if (o.solver == "ipopt" || o.solver == "ipopt-lbfgs") {
#ifdef COLLO_HAS_IPOPT
    collo::IpoptOptions options;
    options.exact_hessian = o.solver == "ipopt";
    options.print_level = o.print_level;
    options.max_iter = o.max_iterations;
    return collo::solve(problem, options);
#else
    throw collo::Error("this build has no Ipopt backend (configure with Ipopt installed)");
#endif
  }
#ifdef COLLO_HAS_NLOPT
  collo::NloptOptions options;
  options.max_evaluations = o.max_iterations;
  return collo::solve(problem, options);
#else
  throw collo::Error("this build has no NLopt backend (configure with NLopt installed)");
#endif
}

inline nlohmann::json summary_json(const collo::Solution& s, const CommonOptions& o) {
  nlohmann::json j;
  j["status"] = s.solver_status;
  j["collo_status"] = collo::to_string(s.status);
  j["solver"] = s.solver;
  j["integrator"] = o.integrator;
  j["nodes"] = s.intervals;
  j["iterations"] = s.iterations;
  j["objective"] = s.objective;
  j["constraint_violation"] = s.constraint_violation;
  j["final_time"] = s.final_time();
  j["solve_seconds"] = s.solve_seconds;
  j["eval_seconds"] = s.eval_seconds;
  j["variables"] = s.variables;
  j["constraints"] = s.constraints;
  if (!s.message.empty()) j["message"] = s.message;
  return j;
}

inline void print_summary(const collo::Solution& s, const CommonOptions& o) {
  if (o.json) {
    std::cout << summary_json(s, o).dump() << std::endl;
    return;
  }
  std::printf("status        %s (%s)\n", s.solver_status.c_str(), collo::to_string(s.status));
  if (!s.message.empty()) std::printf("message       %s\n", s.message.c_str());
  std::printf("solver        %s, %s, N = %d\n", s.solver.c_str(), o.integrator.c_str(),
              s.intervals);
  std::printf("iterations    %d\n", s.iterations);
  std::printf("objective     %.10g\n", s.objective);
  std::printf("violation     %.3g\n", s.constraint_violation);
  std::printf("size          %d variables, %d constraints\n", s.variables, s.constraints);
  std::printf("time          %.4f s solve, %.4f s in collo evaluations\n", s.solve_seconds,
              s.eval_seconds);
}

/// Runs `body` and turns collo::Error and CLI errors into a message and exit code 2.
template <class Body>
int guarded_main(Body body) {
  try {
    return body();
  } catch (const collo::Error& e) {
    std::cerr << "error: " << e.what() << '\n';
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << '\n';
  }
  return kExitBadInput;
}

}  // namespace examples
