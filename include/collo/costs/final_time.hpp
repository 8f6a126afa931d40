// SPDX-License-Identifier: MIT
#pragma once
// FinalTime: weight * t_N, the horizon (on a fixed mesh a constant, on a variable mesh the
// weighted sum of the steps, with a free final time weight * T).
// Tutorial: docs/tutorial.md, step 2.

#include <cmath>
#include <memory>
#include <vector>

#include "collo/error.hpp"
#include "collo/nlp/linear.hpp"
#include "collo/transcription/grid.hpp"

namespace collo {

/// The cost weight * t_N (see the opening comment).
class FinalTime {
 public:
  /// weight: finite.
  explicit FinalTime(double weight = 1.0) : weight_(weight) {
    COLLO_CHECK(std::isfinite(weight),
                "final-time cost weight is " << weight << " (expected finite)");
  }

  /// Adds the cost to `problem` (called by OptimalControlProblem::add_cost).
  template <class Problem>
  void attach(Problem& problem) const {
    LinearForm T = problem.grid().final_time();
    for (double& c : T.coefficients) c *= weight_;
    problem.add_component(
        std::make_shared<nlp::LinearCost>(T.variables, T.coefficients, weight_ * T.constant),
        "final-time cost");
  }

 private:
  double weight_;
};

}  // namespace collo
