// SPDX-License-Identifier: MIT
#pragma once
// What a problem's user said, kept as said: bounds and fixes by point-vector entry and node
// range (in call order; a later one replaces an earlier one where they overlap), the guess as
// given, and the components. Transcription (transcription.hpp) turns it into an NLP.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <source_location>
#include <string>
#include <vector>

#include "collo/error.hpp"
#include "collo/nlp/component.hpp"
#include "collo/nlp/linear.hpp"
#include "collo/nlp/sparse_nlp.hpp"
#include "collo/solution.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/node_range.hpp"

namespace collo {

/// lower <= entry <= upper at the points of `nodes` (point 0 left out when collocation_only), or
/// at `point` alone when point >= 0. `entry` is a position in the point vector [x, w].
struct BoundRecord {
  int entry = 0;                       ///< the position in [x, w]
  NodeRange nodes = NodeRange::all();  ///< where, when point < 0
  bool collocation_only = false;       ///< leave point 0 out (stage variables do not exist there)
  int point = -1;                      ///< one point instead of a node range
  double lower = -std::numeric_limits<double>::infinity();  ///< the lower bound
  double upper = std::numeric_limits<double>::infinity();   ///< the upper bound
};

/// The initial guess as the user gave it. A guess built from the bounds (linear, or a solution
/// on another mesh) is clipped by the bounds given before it (`bounds_before`).
struct GuessRecord {
  /// none: from the bounds' midpoints; linear: between two states; primal: an NLP vector of this
  /// problem; solution: an earlier solution's trajectories, interpolated onto this grid
  enum class Kind { none, linear, primal, solution };
  Kind kind = Kind::none;                   ///< which of the four
  Eigen::VectorXd start;                    ///< linear: the first state
  Eigen::VectorXd end;                      ///< linear: the last state
  Eigen::VectorXd primal;                   ///< primal: the vector
  std::shared_ptr<const Solution> earlier;  ///< solution: the earlier solution
  std::size_t bounds_before = 0;            ///< how many bound records preceded the guess
  nlp::Duals duals;  ///< primal from an earlier solution: its multipliers (used if the rows match)

  /// Between two states.
  static GuessRecord linear(Eigen::VectorXd x_start, Eigen::VectorXd x_end) {
    GuessRecord g;
    g.kind = Kind::linear;
    g.start = std::move(x_start);
    g.end = std::move(x_end);
    return g;
  }
  /// An NLP vector, with the multipliers that go with it (if any).
  static GuessRecord vector(Eigen::VectorXd z, nlp::Duals multipliers = {}) {
    GuessRecord g;
    g.kind = Kind::primal;
    g.primal = std::move(z);
    g.duals = std::move(multipliers);
    return g;
  }
  /// An earlier solution's trajectories.
  static GuessRecord trajectories(const Solution& solution) {
    GuessRecord g;
    g.kind = Kind::solution;
    g.earlier = std::make_shared<const Solution>(solution);
    return g;
  }
};

/// Everything a problem describes beyond its policy, grid and formulation.
struct ProblemDescription {
  std::vector<BoundRecord> bounds;  ///< bounds and fixes, in call order
  double final_time_lower = -std::numeric_limits<double>::infinity();  ///< free final time: T >=
  double final_time_upper = std::numeric_limits<double>::infinity();   ///< free final time: T <=
  GuessRecord guess;                                                   ///< the initial guess
  std::vector<std::shared_ptr<const nlp::Component>> components;       ///< constraints and costs
  std::vector<std::string> labels;        ///< one per component, for reports ("path constraint 2")
  std::map<std::string, int> kind_count;  ///< components so far, by kind

  /// Adds a component labelled "<kind> <count>".
  void add(std::shared_ptr<const nlp::Component> component, const std::string& kind,
           const std::source_location& where) {
    COLLO_CHECK_AT(where, component != nullptr, kind << ": the component is null");
    components.push_back(std::move(component));
    labels.push_back(kind + " " + std::to_string(++kind_count[kind]));
  }

  /// lower <= t_N <= upper on `grid`: checked on a fixed mesh, a bound on T with a free final
  /// time, one linear row on the steps of a variable mesh.
  void bound_final_time(const Grid& grid, double lower, double upper,
                        const std::source_location& where) {
    COLLO_CHECK_AT(
        where, !std::isnan(lower) && !std::isnan(upper) && lower <= upper,
        "final-time bounds are [" << lower << ", " << upper << "] (expected lower <= upper)");
    COLLO_CHECK_AT(where, lower < std::numeric_limits<double>::infinity() && upper > 0,
                   "final-time bounds are [" << lower << ", " << upper
                                             << "], which no finite horizon t_N > 0 satisfies");
    const LinearForm T = grid.final_time();
    switch (grid.mesh().kind()) {
      case Mesh::Kind::fixed:
        COLLO_CHECK_AT(where, T.constant >= lower - 1e-12 && T.constant <= upper + 1e-12,
                       "the fixed mesh lasts "
                           << T.constant << " s, outside the final-time bounds [" << lower << ", "
                           << upper << "]");
        return;
      case Mesh::Kind::free_final_time:
        final_time_lower = std::max(final_time_lower, lower);
        final_time_upper = std::min(final_time_upper, upper);
        return;
      case Mesh::Kind::variable:
        add(std::make_shared<nlp::LinearConstraint>(T.variables, T.coefficients, lower, upper),
            "final-time bound", where);
        return;
    }
  }
};

}  // namespace collo
