// SPDX-License-Identifier: MIT
#pragma once
// Solving a Baleka II problem: the Ipopt settings, the barrier update per problem, and the
// dissertation's two-stage warm start (5.1.5) that every task, gait and transition uses: stage 1
// with J_GP only (or no cost), then J_GP + J_T from its last point.
//
//   baleka::TwoStage stages{.ipopt = baleka::ipopt_options(), .barrier =
//   baleka::Barrier::monotone}; baleka::StagedResult r = baleka::solve_two_stage([&](baleka::Cost
//   c) { return make(c); }, stages);

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <collo/isolation/wire.hpp>
#include <collo/solvers/ipopt.hpp>
#include <collo/solvers/isolated.hpp>

#include "baleka_problem.hpp"

namespace baleka {

/// The largest mesh a Baleka problem accepts: ten times the search's N = 100 (a Radau-2 gait at
/// N = 1000 is already about 10^5 variables).
inline constexpr int kMaxNodes = 1000;

/// The longest TT a Baleka problem accepts [s].
inline constexpr double kMaxDuration = 10;

/// A problem's mesh and touchdown options, checked before any work; `nodes` and `duration` are
/// the options' names as the program's user typed them (e.g. "--accel-nodes").
inline void check_problem_options(const ProblemOptions& o, const std::string& nodes,
                                  const std::string& duration, int min_nodes = 2) {
  COLLO_CHECK(o.nodes >= min_nodes && o.nodes <= kMaxNodes,
              nodes << " is " << o.nodes << " (expected N >= " << min_nodes << ", at most "
                    << kMaxNodes << ")");
  // Table 4's longest TT is 1.5 s, the transitions' 1.0 s: ten seconds is far beyond any.
  COLLO_CHECK(
      std::isfinite(o.duration) && o.duration > 0 && o.duration <= kMaxDuration,
      duration << " is " << o.duration << " s (expected TT > 0, at most " << kMaxDuration << " s)");
  if (!o.fixed_steps) {
    COLLO_CHECK(
        std::isfinite(o.h_min) && o.h_min > 0 && std::isfinite(o.h_max) && o.h_min <= o.h_max,
        "--h-max is " << o.h_max << " with h_min " << o.h_min
                      << " (expected 0 < h_min <= h_max, finite)");
    COLLO_CHECK(std::isfinite(o.h_guess) && o.h_guess > 0,
                "--h-guess is " << o.h_guess
                                << " (expected > 0, finite; it is clipped into [h_min, h_max])");
  }
  COLLO_CHECK(o.touchdown.max_foot_speed > 0,
              "--touchdown-speed is " << o.touchdown.max_foot_speed << " m/s (expected > 0)");
  COLLO_CHECK(o.touchdown.max_grf_rate > 0,
              "--grf-rate is " << o.touchdown.max_grf_rate << " N/s (expected > 0)");
  COLLO_CHECK(!std::isfinite(o.touchdown.max_foot_speed) || (o.schedule_a && o.schedule_b),
              "--touchdown-speed needs both feet's contact orders (complementarity has no known "
              "touchdown; e.g. gait --schedule dissertation)");
  for (const auto* s : {&o.schedule_a, &o.schedule_b})
    if (*s)
      COLLO_CHECK(static_cast<int>((*s)->size()) == o.nodes + 1,
                  "contact schedule has " << (*s)->size()
                                          << " entries (expected N + 1 = " << o.nodes + 1 << ")");
}

/// An Ipopt iteration limit and print level given as options.
inline void check_ipopt_limits(int max_iterations, int print_level) {
  COLLO_CHECK(max_iterations >= 1, "--max-iter is " << max_iterations << " (expected >= 1)");
  COLLO_CHECK(print_level >= 0 && print_level <= 12,
              "--print-level is " << print_level << " (expected 0 .. 12, Ipopt's levels)");
}

/// Ipopt settings for Baleka: the dissertation's 1e-6 tolerance. The barrier strategy is chosen
/// per problem by with_barrier() unless the caller sets "mu_strategy" here.
inline collo::IpoptOptions ipopt_options(int max_iterations = 1000, int print_level = 0) {
  collo::IpoptOptions o;
  o.tol = 1e-6;
  o.max_iter = max_iterations;
  o.print_level = print_level;
  return o;
}

/// Ipopt's barrier-parameter update, chosen per problem by measurement (docs/benchmarks.md):
/// - adaptive (collo's IpoptOptions: adaptive mu, mu-based bound multipliers, with Ipopt's own
///   obj-constr-filter safeguard in place of collo's never-monotone-mode): a gait with a known
///   contact order (smooth constraints) converges in 37, 45 and 36 iterations at 0.5, 1.5 and
///   4.0 m/s, against 221, 75 and 160 with the monotone update, at the same optima; without the
///   safeguard, one of the pipeline's seeded restarts at 1.5 m/s ran to 1000 iterations, with it
///   that restart took 50;
/// - adaptive_filter (the same with constant multipliers, Ipopt's): with complementarity
///   (contact order unknown) the monotone update stalls, and the BWE order stage at 1.5 m/s took
///   290 iterations with this against 407 with collo's default; the tasks too;
/// - monotone (Ipopt's defaults): the transitions' two stages (the acceleration's first stage
///   ended Infeasible_Problem_Detected after 807 iterations with adaptive_filter).
enum class Barrier { monotone, adaptive_filter, adaptive };

/// `o` with that barrier update. A caller's own "mu_strategy" in o.string_options (--ipopt) still
/// wins: Ipopt gets the string options last.
inline collo::IpoptOptions with_barrier(collo::IpoptOptions o, Barrier barrier) {
  switch (barrier) {
    case Barrier::monotone:
      o.mu_strategy = "monotone";
      o.bound_mult_init_method = "constant";
      break;
    case Barrier::adaptive_filter:
      o.mu_strategy = "adaptive";
      o.adaptive_mu_globalization = "obj-constr-filter";
      o.bound_mult_init_method = "constant";
      break;
    case Barrier::adaptive:
      o.mu_strategy = "adaptive";
      o.adaptive_mu_globalization = "obj-constr-filter";
      break;
  }
  return o;
}

/// How the complementarity of eqs. 23-26 is solved when no contact order is given.
enum class Mpcc {
  /// One solve at the dissertation's GP_max = 1e-6 with the penalty rho sum GP (eq. 29).
  penalty,
  /// A relaxation homotopy (Scholtes' scheme, with eq. 29's penalty kept): the products are
  /// bounded by eps (GP <= eps, cost rho * eps * sum gp), eps driven down to 1e-6 over
  /// warm-started solves, each with its own iteration budget.
  homotopy,
};

inline const char* to_string(Mpcc m) { return m == Mpcc::penalty ? "penalty" : "homotopy"; }

/// The relaxation homotopy's schedule: the bounds eps of its steps, the last one the problem's
/// own GP_max, and each intermediate step's iteration budget (the last step has the caller's).
/// Budgets are iterations, not seconds, so that a result never depends on how busy the machine
/// is (docs/baleka.md, "The contact-order search").
struct Homotopy {
  std::vector<double> bounds = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
  int step_max_iterations = 150;

  void check() const {
    COLLO_CHECK(!bounds.empty(), "homotopy has no steps (expected bounds eps_1 > ... > eps_m > 0)");
    for (std::size_t i = 0; i < bounds.size(); ++i)
      COLLO_CHECK(
          std::isfinite(bounds[i]) && bounds[i] > 0 && (i == 0 || bounds[i] < bounds[i - 1]),
          "homotopy bound " << i + 1 << " is " << bounds[i]
                            << " (expected finite, > 0 and below the one before)");
    COLLO_CHECK(step_max_iterations >= 1,
                "homotopy step budget is " << step_max_iterations << " iterations (expected >= 1)");
  }
};

/// The two stages of a solve (5.1.5). For a stage that was not run, `penalty` is skipped_stage().
struct StagedResult {
  collo::Solution penalty;  ///< stage 1: J_GP only (a transition's feasibility stage: no cost)
  collo::Solution final;    ///< stage 2: J_GP + J_T, warm-started from stage 1
};

}  // namespace baleka

/// A StagedResult through a child process's pipe (collo::run_isolated).
template <>
struct collo::wire::Codec<baleka::StagedResult> {
  static void write(Writer& w, const baleka::StagedResult& r) {
    w.put(r.penalty);
    w.put(r.final);
  }
  static void read(Reader& in, baleka::StagedResult& r) {
    in.get(r.penalty);
    in.get(r.final);
  }
};

namespace baleka {

/// The Solution of a stage that was not run.
inline collo::Solution skipped_stage() {
  collo::Solution s;
  s.status = collo::SolveStatus::success;
  s.solver_status = "skipped";
  s.message = "contact order given: J_GP = 0, no penalty stage";
  return s;
}

/// One Ipopt solve, in a child process if `isolated` (collo/solvers/isolated.hpp).
inline collo::Solution solve_stage(const Problem& p, const collo::IpoptOptions& options,
                                   bool isolated) {
  return isolated ? collo::solve_isolated(p, options) : collo::solve(p, options);
}

/// How solve_two_stage() runs its stages.
struct TwoStage {
  collo::IpoptOptions ipopt = ipopt_options();  ///< both stages
  /// Stage 2's own settings (the gait's --ipopt2), else `ipopt`.
  std::optional<collo::IpoptOptions> second_stage{};
  Barrier barrier = Barrier::adaptive_filter;  ///< both stages (with_barrier)
  /// false: no stage 1 (a known contact order, J_GP = 0: it would only look for a feasible
  /// point, which stage 2 does anyway).
  bool penalty_stage = true;
  /// Stage 1's iteration limit, if below ipopt's: it only has to come near the feasible set.
  std::optional<int> first_stage_max_iterations{};
  bool isolated = false;  ///< each solve in a child process (MUMPS is not thread-safe)
  /// The start of the first stage that is run, instead of the problem's own guess.
  const collo::Solution* guess = nullptr;
  /// Stage 1 as a relaxation homotopy (make(Cost::penalty, eps) for each of its bounds) instead
  /// of one solve; stage 2 is then started from its last step.
  std::optional<Homotopy> homotopy{};
};

/// The relaxation homotopy (Homotopy): make(eps) for each bound in turn, each solve started
/// from the one before (the first from `guess`, else the problem's own). A step that stops at
/// its budget still hands on its last point; the result is the last step's, with the iterations
/// and times of all of them and each step's outcome in `message`.
template <class MakeAtBound>
collo::Solution solve_homotopy(MakeAtBound make, const collo::IpoptOptions& ipopt,
                               const Homotopy& h, const collo::Solution* guess, bool isolated) {
  h.check();
  collo::Solution last;
  int iterations = 0;
  double seconds = 0, eval_seconds = 0;
  std::string steps;
  for (std::size_t i = 0; i < h.bounds.size(); ++i) {
    Problem p = make(h.bounds[i]);
    if (last.primal.size() > 0)
      p.set_guess(last);
    else if (guess)
      p.set_guess(*guess);
    collo::IpoptOptions step = ipopt;
    if (i + 1 < h.bounds.size()) step.max_iter = std::min(step.max_iter, h.step_max_iterations);
    collo::Solution s = solve_stage(p, step, isolated);
    iterations += s.iterations;
    seconds += s.solve_seconds;
    eval_seconds += s.eval_seconds;
    char line[160];
    std::snprintf(line, sizeof line, "%seps %.0e: %s, %d iterations", steps.empty() ? "" : "; ",
                  h.bounds[i], s.solver_status.c_str(), s.iterations);
    steps += line;
    // A step without a point (an evaluation error at its start) ends the homotopy.
    if (s.primal.size() == 0) {
      last = std::move(s);
      break;
    }
    last = std::move(s);
  }
  last.iterations = iterations;
  last.solve_seconds = seconds;
  last.eval_seconds = eval_seconds;
  last.message = "homotopy " + steps + (last.message.empty() ? "" : " (" + last.message + ")");
  return last;
}

/// The two-stage solve: `make(Cost::penalty)` from the guess, then `make(Cost::penalty_and_torque)`
/// from stage 1's last point (whether or not it converged; from the guess if it has none).
template <class MakeProblem>
StagedResult solve_two_stage(MakeProblem make, const TwoStage& s) {
  const collo::IpoptOptions first = with_barrier(s.ipopt, s.barrier);
  const collo::IpoptOptions second = with_barrier(s.second_stage.value_or(s.ipopt), s.barrier);
  StagedResult r;
  Problem torque = make(Cost::penalty_and_torque);
  if (!s.penalty_stage) {
    r.penalty = skipped_stage();
    if (s.guess) torque.set_guess(*s.guess);
    r.final = solve_stage(torque, second, s.isolated);
    return r;
  }
  collo::IpoptOptions limited = first;
  if (s.first_stage_max_iterations)
    limited.max_iter = std::min(limited.max_iter, *s.first_stage_max_iterations);
  if (s.homotopy) {
    if constexpr (std::is_invocable_r_v<Problem, MakeProblem, Cost, std::optional<double>>)
      r.penalty = solve_homotopy(
          [&](double eps) { return make(Cost::penalty, std::optional<double>(eps)); }, limited,
          *s.homotopy, s.guess, s.isolated);
    else
      COLLO_CHECK(false, "a homotopy needs a problem maker that takes the bound eps");
  } else {
    Problem penalty = make(Cost::penalty);
    if (s.guess) penalty.set_guess(*s.guess);
    r.penalty = solve_stage(penalty, limited, s.isolated);
  }
  // The primal point only: stage 2 adds J_T to the objective, so stage 1's multipliers belong to
  // another problem (with them the 1.5 m/s acceleration's and deceleration's stage 2 took 186 and
  // 338 iterations instead of 59 and 56; docs/benchmarks.md, "Dual warm starts").
  if (r.penalty.primal.size() > 0)
    torque.set_guess(r.penalty.primal);
  else if (s.guess)
    torque.set_guess(*s.guess);
  r.final = solve_stage(torque, second, s.isolated);
  return r;
}

}  // namespace baleka
