// SPDX-License-Identifier: MIT
#pragma once
// Options for the NLopt backend (small problems; see docs/architecture.md for where it stops
// being practical: it works on a dense m x n constraint Jacobian).

#include <string>

namespace collo {

struct NloptOptions {
  enum class Algorithm {
    slsqp,   ///< NLOPT_LD_SLSQP: sequential quadratic programming, equality + inequality
    auglag,  ///< NLOPT_AUGLAG with an LD_LBFGS subsolver: augmented Lagrangian
  };
  Algorithm algorithm = Algorithm::slsqp;
  double constraint_tolerance = 1e-8;  ///< per-row tolerance, and the feasibility test afterwards
  double ftol_rel = 1e-10;             ///< relative objective change that stops the search
  double xtol_rel = 1e-10;             ///< relative step that stops the search
  int max_evaluations = 20000;         ///< objective evaluations (NLopt's iteration measure)
  double max_seconds = 0;              ///< 0: no limit
};

}  // namespace collo
