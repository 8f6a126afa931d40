// SPDX-License-Identifier: MIT
#pragma once
// The collocation grid: intervals, points and nodes, and each step and the horizon t_N as linear
// forms in the NLP's time variables. Everything that needs a step length or the horizon asks the
// grid; nothing else knows how a mesh kind maps intervals to time variables.
//
//   const collo::Grid& grid = problem.grid();
//   for (int n = 0; n < grid.intervals(); ++n) {
//     const collo::Step h = grid.step(n);   // h_n = h.scale * z[h.variable], or h.scale
//     ...
//   }
//   collo::LinearForm T = grid.final_time();  // t_N = T.constant + sum_i T.coefficients[i] z[..]
//
// Points are numbered k = 0 .. N K (layout.hpp): k = 0 is node 0, point p (1..K) of interval n
// is n K + p and belongs to node n + 1.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <source_location>
#include <vector>

#include "collo/error.hpp"
#include "collo/integrators/butcher_tableau.hpp"
#include "collo/transcription/mesh.hpp"
#include "collo/transcription/node_range.hpp"

namespace collo {

/// A time span scale * v: v is the NLP variable `variable`, or the constant 1 when variable < 0
/// (a fixed mesh).
struct Step {
  double scale = 0.0;  ///< the span per unit of the time variable
  int variable = -1;   ///< the NLP index of the time variable, or -1 for none
  /// The span at NLP vector z.
  double value(const double* z) const { return variable >= 0 ? scale * z[variable] : scale; }
};

/// constant + sum_i coefficients[i] z[variables[i]]: a linear function of NLP variables, each
/// named once.
struct LinearForm {
  double constant = 0.0;             ///< the part without variables
  std::vector<int> variables;        ///< NLP indices, each once
  std::vector<double> coefficients;  ///< one per variable
  /// Adds c z[variable] (merged with an earlier term of the same variable).
  void add(int variable, double c) {
    const auto it = std::find(variables.begin(), variables.end(), variable);
    if (it != variables.end()) {
      coefficients[it - variables.begin()] += c;
      return;
    }
    variables.push_back(variable);
    coefficients.push_back(c);
  }
  /// Adds c times a step.
  void add(const Step& step, double c) {
    if (step.variable < 0)
      constant += c * step.scale;
    else
      add(step.variable, c * step.scale);
  }
  /// The form's value at NLP vector z.
  double value(const double* z) const {
    double v = constant;
    for (std::size_t i = 0; i < variables.size(); ++i) v += coefficients[i] * z[variables[i]];
    return v;
  }
};

/// The collocation grid of a mesh and a tableau (see the opening comment).
class Grid {
 public:
  /// The grid of `mesh` with `tableau`'s points; the time variables are the NLP variables from
  /// `first_time_variable` on (one per interval on a variable mesh, one on a free final time).
  Grid(Mesh mesh, ButcherTableau tableau, int first_time_variable)
      : mesh_(std::move(mesh)), tableau_(std::move(tableau)), first_time_(first_time_variable) {}

  /// The mesh.
  const Mesh& mesh() const { return mesh_; }
  /// The integrator's tableau.
  const ButcherTableau& tableau() const { return tableau_; }
  /// N.
  int intervals() const { return mesh_.intervals(); }
  /// K.
  int stages() const { return tableau_.stages; }
  /// N K + 1.
  int points() const { return intervals() * stages() + 1; }
  /// The last point, N K.
  int last_point() const { return points() - 1; }
  /// Point p of interval n (p = 0 is the interval's start, p = K its end).
  int point(int interval, int p) const { return interval * stages() + p; }
  /// The node (dissertation numbering) a point belongs to.
  int node_of(int point) const { return point == 0 ? 0 : (point - 1) / stages() + 1; }
  /// The size of the NLP vector (the time variables come last).
  int nlp_variables() const { return first_time_ + mesh_.time_variables(); }
  /// The interval a collocation point (1..N K) lies in.
  int interval_of(int point) const { return (point - 1) / stages(); }

  /// h_n, the length of interval n.
  Step step(int interval) const { return {mesh_.scale(interval), time_variable(interval)}; }
  /// The time from collocation point p - 1 to point p of interval n (p = 1..K; c_0 = 0).
  Step substep(int interval, int p) const {
    const double fraction = tableau_.c[p - 1] - (p == 1 ? 0.0 : tableau_.c[p - 2]);
    return {mesh_.scale(interval) * fraction, time_variable(interval)};
  }
  /// t_N = sum_n h_n.
  LinearForm final_time() const {
    LinearForm T;
    for (int n = 0; n < intervals(); ++n) T.add(step(n), 1.0);
    return T;
  }

  /// The time of every point at NLP vector z.
  Eigen::VectorXd times(const double* z) const {
    Eigen::VectorXd t(points());
    t[0] = 0;
    double start = 0;
    for (int n = 0; n < intervals(); ++n) {
      const double h = step(n).value(z);
      for (int p = 1; p <= stages(); ++p) t[point(n, p)] = start + tableau_.c[p - 1] * h;
      start += h;
    }
    return t;
  }
  /// The time of every point with every time variable at the mesh's guess.
  Eigen::VectorXd nominal_times() const {
    Eigen::VectorXd t(points());
    t[0] = 0;
    double start = 0;
    for (int n = 0; n < intervals(); ++n) {
      const Step s = step(n);
      const double h = s.variable >= 0 ? s.scale * mesh_.time_guess() : s.scale;
      for (int p = 1; p <= stages(); ++p) t[point(n, p)] = start + tableau_.c[p - 1] * h;
      start += h;
    }
    return t;
  }

  /// Calls f(k) for every point k of the nodes in `nodes` (skipping point 0 when
  /// collocation_only); an empty or invalid range is an error at `where`.
  template <class F>
  void for_points(NodeRange nodes, bool collocation_only, const std::source_location& where,
                  F f) const {
    const int last = std::min(nodes.last, intervals());
    COLLO_CHECK_AT(where, nodes.first >= 0 && nodes.first <= last,
                   "node range [" << nodes.first << ", " << nodes.last
                                  << "] is empty or invalid (expected 0 <= first <= last, nodes 0.."
                                  << intervals() << ")");
    const int first_point =
        nodes.first == 0 ? (collocation_only ? 1 : 0) : point(nodes.first - 1, 1);
    const int last_point_in = last == 0 ? 0 : point(last - 1, stages());
    for (int k = first_point; k <= last_point_in; ++k) f(k);
  }

 private:
  // The NLP index of interval n's time variable, or -1 on a fixed mesh.
  int time_variable(int n) const {
    switch (mesh_.kind()) {
      case Mesh::Kind::fixed:
        return -1;
      case Mesh::Kind::variable:
        return first_time_ + n;
      case Mesh::Kind::free_final_time:
        return first_time_;
    }
    return -1;
  }

  Mesh mesh_;
  ButcherTableau tableau_;
  int first_time_;
};

}  // namespace collo
