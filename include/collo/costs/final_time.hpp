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
#include "collo/transcription/mesh.hpp"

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
    const Mesh& mesh = problem.mesh();
    std::vector<int> vars;
    std::vector<double> coef;
    double constant = 0;
    for (int n = 0; n < problem.intervals(); ++n) {
      const int tv = mesh.time_variable_of(n);
      if (tv < 0) {
        constant += weight_ * mesh.scale(n);
      } else if (mesh.kind() == Mesh::Kind::variable) {
        vars.push_back(problem.layout().time(tv));
        coef.push_back(weight_ * mesh.scale(n));
      }
    }
    if (mesh.kind() == Mesh::Kind::free_final_time) {
      vars.push_back(problem.layout().time(0));
      coef.push_back(weight_);
    }
    problem.add_component(std::make_shared<nlp::LinearCost>(vars, coef, constant),
                          "final-time cost");
  }

 private:
  double weight_;
};

}  // namespace collo
