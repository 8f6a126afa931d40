// SPDX-License-Identifier: MIT
#pragma once
// A guess written by handle on its own time samples, for problem.set_guess(), which interpolates
// it onto the problem's grid:
//
//   collo::Solution g = collo::trajectory_guess<Problem>(Eigen::VectorXd::LinSpaced(201, 0, T));
//   for (int i = 0; i < g.t.size(); ++i) g.at(var::q(XB), i) = speed * g.t[i];
//   problem.set_guess(g);

#include <Eigen/Core>
#include <cmath>
#include <source_location>

#include "collo/error.hpp"
#include "collo/solution.hpp"

namespace collo {

/// Every state and stage variable of Problem zero at the increasing times t (at least two).
template <class Problem>
Solution trajectory_guess(const Eigen::VectorXd& t,
                          std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, t.size() >= 2,
                 "a trajectory guess has " << t.size() << " samples (expected >= 2)");
  for (int k = 1; k < t.size(); ++k)
    COLLO_CHECK_AT(where, std::isfinite(t[k]) && t[k] > t[k - 1],
                   "trajectory guess times are not increasing at sample " << k);
  Solution g;
  g.t = t;
  g.x = Eigen::MatrixXd::Zero(t.size(), Problem::nx);
  g.stage = Eigen::MatrixXd::Zero(t.size(), Problem::nw);
  g.point_map = Problem::Handles::point_map();
  return g;
}

}  // namespace collo
