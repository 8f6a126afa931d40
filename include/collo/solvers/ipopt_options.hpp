// SPDX-License-Identifier: MIT
#pragma once
// Options for the Ipopt backend. Every default is written here, next to its reason; nothing is
// set behind the user's back. Anything else Ipopt accepts goes through the three maps.
// Tutorial: docs/tutorial.md, steps 7 and 8.

#include <cmath>
#include <map>
#include <source_location>
#include <string>

#include "collo/error.hpp"

namespace collo {

/// Options of collo's Ipopt back-end (collo::solve(problem, IpoptOptions{...})).
struct IpoptOptions {
  double tol = 1e-8;          ///< Ipopt's own default
  int max_iter = 3000;        ///< Ipopt's own default
  double max_cpu_time = 1e6;  ///< seconds; Ipopt's own default
  int print_level = 0;        ///< silent: a library returns results, it does not print (Ipopt: 5)
  bool exact_hessian = true;  ///< false: hessian_approximation = limited-memory (L-BFGS)
  std::string linear_solver = "mumps";  ///< the one Debian's Ipopt ships
  /// Ipopt's default ("yes") moves its final point back inside the variable bounds, which it
  /// relaxed by bound_relax_factor (1e-8) while solving. With a stiff equality on a variable at
  /// its bound that move alone breaks the equality: Baleka's foot spring (10^4 N/m) at its
  /// deflection bound left dynamics residuals of 1e-4 that Ipopt never saw. collo returns
  /// Ipopt's own last iterate instead, within 1e-8 of the bounds.
  bool honor_original_bounds = false;
  /// MUMPS's working space, in percent above its own estimate (Ipopt's default: 1000). At 1000
  /// the factor's array of a Baleka gait outgrows glibc's mmap threshold (at most 32 MiB), so
  /// every factorisation maps fresh pages and faults them in: 143,000 page faults and 5.4 s for
  /// the 1.5 m/s gait, against 9,400 and 2.7 s at 200 (same iterations, same optimum; see
  /// docs/benchmarks.md). Ipopt raises it itself if MUMPS reports that it ran short (-9).
  int mumps_mem_percent = 200;
  /// MUMPS's scaling of the KKT matrix: 8, simultaneous row and column iterative scaling
  /// (Ipopt's default 77 lets MUMPS choose). With MUMPS's choice the larger collocation systems
  /// are solved inaccurately and Ipopt's iterative refinement makes up for it: on the Radau-5
  /// cart-pole, 110 refinement residuals in the whole solve at N = 400 against 20 at N = 50, so
  /// the back-solves grew like N^1.5 and the time per iteration like N^1.2. Scaled, N = 400
  /// needs 20 as well, and the Baleka gaits take 37/45/36 iterations at 0.5/1.5/4.0 m/s against
  /// 54/50/36 (docs/benchmarks.md, "MUMPS's scaling and ordering").
  int mumps_scaling = 8;
  /// MUMPS's fill-reducing ordering: 2, approximate minimum fill (AMF). With the scaling above,
  /// Ipopt's default 7 (MUMPS chooses) and METIS (5) changed the last bits of the same Radau-5
  /// cart-pole solve from one run to the next, and a Baleka gait's iteration count (45 or 47);
  /// AMF, AMD, PORD and QAMD did not, and AMF was the fastest of AMF, AMD and QAMD here.
  int mumps_pivot_order = 2;
  /// Ipopt's barrier-parameter update. Ipopt's default ("monotone", Fiacco-McCormick) lowers mu
  /// only when the barrier problem is solved; "adaptive" (Nocedal, Waechter and Waltz, 2009)
  /// chooses it at every iteration. With it, the two settings below and the MUMPS settings
  /// above, the Baleka gaits (0.5, 1.5, 4.0 m/s, the dissertation's contact order) take 37, 45
  /// and 36 iterations against 221, 75 and 160 with Ipopt's defaults, and the cart-pole swing-up
  /// 13, 10, 9 and 9 (BWE N = 100, Radau-2 N = 100, Radau-3 N = 100 and 400; CasADi with
  /// Ipopt's defaults: 15, 14, 15, 15), at the same optima (docs/benchmarks.md, "Fewer and
  /// cheaper iterations").
  std::string mu_strategy = "adaptive";
  /// How the adaptive update is safeguarded: "never-monotone-mode" keeps it adaptive; Ipopt's
  /// default, "obj-constr-filter", falls back to monotone steps when progress stalls. The two
  /// took the same iterations on the cart-pole cases above, but with the filter the L-BFGS
  /// cart-pole (BWE, N = 25) stopped at Solved_To_Acceptable_Level; from perturbed starts the
  /// filter is the safer one (the Baleka example uses it for its seeded restarts).
  std::string adaptive_mu_globalization = "never-monotone-mode";
  /// The bound multipliers' first values: "mu-based" (mu / slack, consistent with the barrier
  /// problem at the first iterate) rather than Ipopt's default "constant" (1).
  std::string bound_mult_init_method = "mu-based";
  /// Whether a warm start from an earlier solution of the same layout (set_guess(solution))
  /// passes its multipliers to Ipopt too (warm_start_init_point = yes), not the primal point
  /// alone. On Baleka's contact-order homotopy (`baleka gait --schedule search`, five eps steps
  /// each warm-started from the last) the four warm steps took 109, 156 and 87 iterations at
  /// 0.5, 1.5 and 4.0 m/s from the primal point alone and 27, 24 and 14 with the multipliers
  /// (docs/benchmarks.md, "Dual warm starts"). Ipopt only uses them where the earlier NLP had
  /// the same variables and rows (the multipliers' sizes are checked).
  bool warm_start_duals = true;
  /// With warm_start_duals: how close to a bound Ipopt may start a variable, a slack or a bound
  /// multiplier (its five warm_start_*_push/frac options). Ipopt's defaults (1e-3) move a point
  /// that is already optimal well inside its bounds; at 1e-9 the first warm step of the same
  /// homotopies took 52-55 iterations at 1.5 and 4.0 m/s (the iterate starts too close to the
  /// complementarity products' bounds), at 1e-6 6-9, at 1e-4 9-14.
  double warm_start_push = 1e-6;
  /// With warm_start_duals: the first barrier parameter (0: Ipopt's mu_init, 0.1). With the
  /// adaptive barrier it changed none of the homotopy steps above.
  double warm_start_mu_init = 0;
  std::map<std::string, std::string> string_options;  ///< any other string option of Ipopt, by name
  std::map<std::string, int> integer_options;  ///< any other integer option of Ipopt, by name
  std::map<std::string, double>
      numeric_options;  ///< any other numeric option of Ipopt, by name (e.g. mu_init)

  /// The named fields in Ipopt's ranges, checked before any work (collo::solve and solve_nlp
  /// call it first): Ipopt itself would only end with Invalid_Option, a failed solve.
  void check(std::source_location where = std::source_location::current()) const {
    COLLO_CHECK_AT(where, std::isfinite(tol) && tol > 0,
                   "IpoptOptions::tol is " << tol << " (expected finite and > 0)");
    COLLO_CHECK_AT(where, max_iter >= 0,
                   "IpoptOptions::max_iter is " << max_iter << " (expected >= 0)");
    COLLO_CHECK_AT(where, !std::isnan(max_cpu_time) && max_cpu_time > 0,
                   "IpoptOptions::max_cpu_time is " << max_cpu_time << " s (expected > 0)");
    COLLO_CHECK_AT(where, print_level >= 0 && print_level <= 12,
                   "IpoptOptions::print_level is " << print_level << " (expected 0 .. 12)");
    COLLO_CHECK_AT(
        where, mumps_mem_percent >= 0,
        "IpoptOptions::mumps_mem_percent is " << mumps_mem_percent << " (expected >= 0)");
    COLLO_CHECK_AT(where, (mumps_scaling >= -2 && mumps_scaling <= 8) || mumps_scaling == 77,
                   "IpoptOptions::mumps_scaling is "
                       << mumps_scaling << " (expected -2 .. 8, or 77 for MUMPS's choice)");
    COLLO_CHECK_AT(
        where, mumps_pivot_order >= 0 && mumps_pivot_order <= 7,
        "IpoptOptions::mumps_pivot_order is " << mumps_pivot_order << " (expected 0 .. 7)");
    COLLO_CHECK_AT(where,
                   std::isfinite(warm_start_push) && warm_start_push > 0 && warm_start_push < 0.5,
                   "IpoptOptions::warm_start_push is " << warm_start_push
                                                       << " (expected finite, > 0 and < 0.5)");
    COLLO_CHECK_AT(where, std::isfinite(warm_start_mu_init) && warm_start_mu_init >= 0,
                   "IpoptOptions::warm_start_mu_init is "
                       << warm_start_mu_init << " (expected finite and >= 0; 0: Ipopt's own)");
    COLLO_CHECK_AT(where, !linear_solver.empty(),
                   "IpoptOptions::linear_solver is empty (expected a solver name, e.g. mumps)");
  }
};

}  // namespace collo
