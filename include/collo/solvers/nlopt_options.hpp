// SPDX-License-Identifier: MIT
#pragma once
// Options for the NLopt backend (small problems; see docs/architecture.md for where it stops
// being practical: it works on a dense m x n constraint Jacobian).
// Tutorial: docs/tutorial.md, step 8.

#include <cmath>
#include <source_location>
#include <string>

#include "collo/error.hpp"

namespace collo {

/// Options of collo's NLopt back-end (collo::solve(problem, NloptOptions{...})).
struct NloptOptions {
  /// The NLopt algorithm.
  enum class Algorithm {
    slsqp,   ///< NLOPT_LD_SLSQP: sequential quadratic programming, equality + inequality
    auglag,  ///< NLOPT_AUGLAG with an LD_LBFGS subsolver: augmented Lagrangian
  };
  Algorithm algorithm = Algorithm::slsqp;  ///< SLSQP unless set
  double constraint_tolerance = 1e-8;  ///< per-row tolerance, and the feasibility test afterwards
  double ftol_rel = 1e-10;             ///< relative objective change that stops the search
  double xtol_rel = 1e-10;             ///< relative step that stops the search
  int max_evaluations = 20000;         ///< objective evaluations (NLopt's iteration measure)
  double max_seconds = 0;              ///< 0: no limit

  /// The fields in their ranges, checked before any work (collo::solve and solve_nlp call it).
  void check(std::source_location where = std::source_location::current()) const {
    COLLO_CHECK_AT(where, std::isfinite(constraint_tolerance) && constraint_tolerance > 0,
                   "NloptOptions::constraint_tolerance is " << constraint_tolerance
                                                            << " (expected finite and > 0)");
    COLLO_CHECK_AT(
        where, std::isfinite(ftol_rel) && ftol_rel >= 0 && std::isfinite(xtol_rel) && xtol_rel >= 0,
        "NloptOptions::ftol_rel is " << ftol_rel << ", xtol_rel " << xtol_rel
                                     << " (expected finite and >= 0)");
    COLLO_CHECK_AT(where, max_evaluations >= 1,
                   "NloptOptions::max_evaluations is " << max_evaluations << " (expected >= 1)");
    COLLO_CHECK_AT(where, std::isfinite(max_seconds) && max_seconds >= 0,
                   "NloptOptions::max_seconds is " << max_seconds
                                                   << " (expected finite and >= 0; 0: no limit)");
  }
};

}  // namespace collo
