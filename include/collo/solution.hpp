// SPDX-License-Identifier: MIT
#pragma once
// The result of a solve: the solver's own status (never a silent success), counts, timings, and
// every trajectory on the collocation grid.
//
//   collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
//   if (!s.success()) throw std::runtime_error("solve failed: " + s.solver_status);
//   s.write_csv("out/traj.csv");  // atomic: written to a temporary name, then renamed
//
// Rows of the trajectory matrices are points k = 0 .. N*K (see transcription/layout.hpp).
// WARNINGS
// 1. Radau IIA has no collocation point at an interval's start, so the stage variables (controls,
//    accelerations, forces) do not exist at t = 0; row 0 of `u` and `stage` repeats row 1 (the
//    first collocation point) so that a controller has a command at t = 0.
// Tutorial: docs/tutorial.md, steps 1 and 8.

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <source_location>
#include <sstream>
#include <string>
#include <vector>

#include "collo/atomic_file.hpp"
#include "collo/error.hpp"
#include "collo/nlp/sparse_nlp.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

enum class SolveStatus {
  success,          ///< converged to the requested tolerance
  acceptable,       ///< converged to the solver's "acceptable" tolerance only
  infeasible,       ///< the solver found (or ended at) an infeasible point
  iteration_limit,  ///< stopped at the iteration or evaluation limit
  time_limit,       ///< stopped at the time limit
  numerical_error,  ///< failed: restoration failure, tiny steps, invalid numbers, divergence
  invalid_problem,  ///< the solver rejected the problem or an option
  error,            ///< anything else (exceptions, memory)
};

inline const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::success:
      return "success";
    case SolveStatus::acceptable:
      return "acceptable";
    case SolveStatus::infeasible:
      return "infeasible";
    case SolveStatus::iteration_limit:
      return "iteration_limit";
    case SolveStatus::time_limit:
      return "time_limit";
    case SolveStatus::numerical_error:
      return "numerical_error";
    case SolveStatus::invalid_problem:
      return "invalid_problem";
    case SolveStatus::error:
      return "error";
  }
  return "error";
}

/// What a solver adapter returns about the NLP itself.
struct NlpResult {
  SolveStatus status = SolveStatus::error;  ///< collo's classification of how the solve ended
  std::string solver;                       ///< "ipopt", "nlopt-slsqp", ...
  std::string solver_status;                ///< the solver's own name, e.g. "Solve_Succeeded"
  std::string message;                      ///< extra detail on a failure (empty otherwise)
  int iterations = 0;                       ///< solver iterations
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< the objective at `primal`
  double solve_seconds = 0;                 ///< wall time of the solver call [s]
  Eigen::VectorXd primal;                   ///< the solver's final point, the whole NLP vector
  Eigen::VectorXd constraint_multipliers;   ///< the constraint rows' multipliers at `primal`
  Eigen::VectorXd bound_multipliers_lower;  ///< the lower bounds' multipliers z_L at `primal`
  Eigen::VectorXd bound_multipliers_upper;  ///< the upper bounds' multipliers z_U at `primal`
};

/// Largest violation of the constraint rows and variable bounds at x (0 if feasible).
inline double constraint_violation(const nlp::SparseNlp& nlp, const Eigen::VectorXd& x) {
  double worst = 0;
  Eigen::VectorXd g(nlp.constraints());
  nlp.constraint_values(x.data(), g.data());
  for (int i = 0; i < g.size(); ++i)
    worst = std::max({worst, nlp.constraint_lower()[i] - g[i], g[i] - nlp.constraint_upper()[i]});
  for (int i = 0; i < x.size(); ++i)
    worst = std::max({worst, nlp.variable_lower()[i] - x[i], x[i] - nlp.variable_upper()[i]});
  if (!std::isfinite(worst)) return std::numeric_limits<double>::infinity();
  return worst;
}

/// Where the largest violation at x is: "dynamics, row 40 of 1200: 3.2 above its upper bound 0"
/// or "variable 17: 0.5 below its lower bound 1"; empty if x is feasible to `tolerance`.
inline std::string describe_worst_violation(const nlp::SparseNlp& nlp, const Eigen::VectorXd& x,
                                            double tolerance = 0.0) {
  Eigen::VectorXd g(nlp.constraints());
  nlp.constraint_values(x.data(), g.data());
  double worst = tolerance;
  std::ostringstream out;
  const auto consider = [&](double value, double lower, double upper, auto&& name) {
    const double below = lower - value, above = value - upper;
    const double v =
        std::isnan(value) ? std::numeric_limits<double>::infinity() : std::max(below, above);
    if (!(v > worst)) return;
    worst = v;
    out.str("");
    out << name() << ": " << value;
    if (below >= above)
      out << ", " << below << " below its lower bound " << lower;
    else
      out << ", " << above << " above its upper bound " << upper;
  };
  for (int i = 0; i < g.size(); ++i)
    consider(g[i], nlp.constraint_lower()[i], nlp.constraint_upper()[i],
             [&] { return nlp.describe_row(i); });
  for (int i = 0; i < x.size(); ++i)
    consider(x[i], nlp.variable_lower()[i], nlp.variable_upper()[i],
             [&] { return nlp.describe_variable(i); });
  return out.str();
}

/// Where each handle's values are among a solution's columns [x, stage]: plain data (the
/// transcription that decoded the solution fills it), so it crosses a pipe with the solution.
struct PointMap {
  std::vector<std::vector<int>> parts;          ///< by Part (x .. a): the column of index i
  std::vector<std::string> block_names;         ///< the blocks' names (VariableBlock::name)
  std::vector<std::vector<int>> block_columns;  ///< by block: the column of entry i
  /// False for a solution no transcription decoded.
  bool empty() const { return parts.empty(); }
  /// The column of v in [x, stage]; an error names v if this solution has no such variable.
  int column(const Variable& v) const {
    COLLO_CHECK(!empty(), "this solution was not decoded by a transcription, so it cannot read "
                              << v.describe());
    const std::vector<int>* columns = nullptr;
    if (v.part == Part::block) {
      for (std::size_t b = 0; b < block_names.size(); ++b)
        if (v.block_name && block_names[b] == v.block_name) columns = &block_columns[b];
    } else if (static_cast<std::size_t>(v.part) < parts.size()) {
      columns = &parts[static_cast<std::size_t>(v.part)];
    }
    COLLO_CHECK(columns != nullptr && v.index >= 0 && v.index < static_cast<int>(columns->size()) &&
                    (*columns)[v.index] >= 0,
                "this solution has no variable " << v.describe());
    return (*columns)[v.index];
  }
};

/// The result of collo::solve: the status, counts and timings, and every trajectory on the
/// collocation grid (see the opening comment).
struct Solution {
  SolveStatus status = SolveStatus::error;  ///< collo's classification of how the solve ended;
                                            ///< success() is `success` only
  std::string solver;                       ///< the back-end, "ipopt", "nlopt-slsqp", ...
  std::string solver_status;                ///< the solver's own status name
  std::string message;                      ///< extra detail on a failure (empty otherwise)
  int iterations = 0;                       ///< solver iterations
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< the objective at the solution
  /// the largest violation of a row or bound at the
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  ///< solution (0 if feasible)
  std::string worst_violation;       ///< where the largest violation is (empty when within 1e-6)
  double solve_seconds = 0;          ///< wall time of the whole solver call
  double eval_seconds = 0;           ///< part of it spent in collo's callbacks
  nlp::EvaluationStats evaluations;  ///< time and calls of each evaluation callback
  int variables = 0;                 ///< the NLP's number of variables
  int constraints = 0;               ///< the NLP's number of constraint rows

  int intervals = 0;  ///< N
  int stages = 0;     ///< K
  int nq = 0;         ///< second-order policies: coordinates (0 for first order)
  ///@{
  /// The policy's numbers of controls, forces and auxiliary variables.
  int nu = 0, nf = 0, na = 0;
  ///@}
  Eigen::VectorXd t;       ///< time of every point [s] (dim N*K+1)
  Eigen::MatrixXd x;       ///< states, one row per point (dim N*K+1 x nx)
  Eigen::MatrixXd stage;   ///< stage variables w (see PointLayout), row 0 repeats row 1
  Eigen::MatrixXd u;       ///< controls, row 0 repeats row 1
  std::vector<int> node;   ///< dissertation node number of each point
  Eigen::VectorXd primal;  ///< the raw NLP vector, for warm starts
  /// The multipliers at `primal` (empty if the solver gives none), for dual warm starts: a
  /// later problem's set_guess(solution) passes them on when its layout is the same.
  nlp::Duals multipliers;
  /// Where each handle's values are in [x, stage] (set by the transcription that decoded it).
  PointMap point_map;

  /// True only for a solve that converged to the requested tolerance.
  bool success() const { return status == SolveStatus::success; }
  /// The time of the last point [s] (T).
  double final_time() const { return t.size() ? t[t.size() - 1] : 0.0; }

  /// One variable at every point, by handle (var::u(0), var::f(GRF_A), var::in<Block>(i)).
  Eigen::VectorXd values(const Variable& v) const {
    const int e = point_map.column(v);
    return e < x.cols() ? Eigen::VectorXd(x.col(e)) : Eigen::VectorXd(stage.col(e - x.cols()));
  }
  /// Every variable of a part (count of them), one column each, by handle.
  Eigen::MatrixXd part(Part which, int count) const {
    Eigen::MatrixXd out(x.rows(), count);
    for (int i = 0; i < count; ++i) out.col(i) = values(Variable{which, i});
    return out;
  }
  /// One variable at point k, by handle.
  double value(const Variable& v, int k) const {
    const int e = point_map.column(v);
    return e < x.cols() ? x(k, e) : stage(k, e - x.cols());
  }
  /// One variable at point k, by handle, to write (a guess built by handle: trajectory_guess()).
  double& at(const Variable& v, int k) {
    const int e = point_map.column(v);
    return e < x.cols() ? x(k, e) : stage(k, e - x.cols());
  }

  /// Second-order parts (empty for a first-order policy).
  Eigen::MatrixXd q() const { return part(Part::q, nq); }
  /// The rates qd, one row per point (second-order policies).
  Eigen::MatrixXd qd() const { return part(Part::qd, nq); }
  /// The accelerations qdd, one row per point; row 0 repeats row 1.
  Eigen::MatrixXd qdd() const { return part(Part::qdd, nq); }
  /// The forces f, one row per point; row 0 repeats row 1.
  Eigen::MatrixXd forces() const { return part(Part::f, nf); }
  /// The auxiliary variables, one row per point (row 0 repeats row 1): the policy's a, then
  /// every block's entries (na of them, all that follows the forces in a stage row).
  Eigen::MatrixXd auxiliary() const {
    std::vector<int> columns;
    if (na > 0) {
      COLLO_CHECK(!point_map.empty(),
                  "this solution was not decoded by a transcription, so it cannot read a[0]");
      columns = point_map.parts[static_cast<int>(Part::a)];
      for (const std::vector<int>& block : point_map.block_columns)
        columns.insert(columns.end(), block.begin(), block.end());
    }
    Eigen::MatrixXd out(x.rows(), na);
    for (int i = 0; i < na && i < static_cast<int>(columns.size()); ++i)
      out.col(i) = columns[i] < x.cols() ? Eigen::VectorXd(x.col(columns[i]))
                                         : Eigen::VectorXd(stage.col(columns[i] - x.cols()));
    return out;
  }

  /// Writes t, node, x, u (and qdd, f for second-order policies) with a header row. Column names
  /// default to x0.., u0..; pass state_names/control_names to name them. Atomic.
  void write_csv(const std::string& path, const std::vector<std::string>& state_names = {},
                 const std::vector<std::string>& control_names = {},
                 std::source_location where = std::source_location::current()) const {
    COLLO_CHECK_AT(
        where, state_names.empty() || static_cast<int>(state_names.size()) == x.cols(),
        "state_names has size " << state_names.size() << " (expected " << x.cols() << ")");
    COLLO_CHECK_AT(
        where, control_names.empty() || static_cast<int>(control_names.size()) == u.cols(),
        "control_names has size " << control_names.size() << " (expected " << u.cols() << ")");
    write_atomically(
        path,
        [&](std::ostream& out) {
          out.precision(17);
          out << "t,node";
          for (int i = 0; i < x.cols(); ++i) {
            if (state_names.empty())
              out << ",x" << i;
            else
              out << ',' << state_names[i];
          }
          for (int i = 0; i < u.cols(); ++i) {
            if (control_names.empty())
              out << ",u" << i;
            else
              out << ',' << control_names[i];
          }
          for (int i = 0; i < nq; ++i) out << ",qdd" << i;
          for (int i = 0; i < nf; ++i) out << ",f" << i;
          for (int i = 0; i < na; ++i) out << ",a" << i;
          out << '\n';
          const Eigen::MatrixXd accel = qdd(), f = forces(), aux = auxiliary();
          for (int k = 0; k < t.size(); ++k) {
            out << t[k] << ',' << node[k];
            for (int i = 0; i < x.cols(); ++i) out << ',' << x(k, i);
            for (int i = 0; i < u.cols(); ++i) out << ',' << u(k, i);
            for (int i = 0; i < accel.cols(); ++i) out << ',' << accel(k, i);
            for (int i = 0; i < f.cols(); ++i) out << ',' << f(k, i);
            for (int i = 0; i < aux.cols(); ++i) out << ',' << aux(k, i);
            out << '\n';
          }
        },
        where);
  }
};

}  // namespace collo
