// SPDX-License-Identifier: MIT
#pragma once
// Transcription: the working data of one problem's NLP, apart from the problem's description
// (as Pinocchio keeps Model and Data apart).
//
//   collo::OptimalControlProblem problem(...);       // describes: components, bounds, costs
//   collo::Transcription t = collo::transcribe(problem);
//   collo::NlpResult r = collo::solve_nlp(t.nlp(), collo::IpoptOptions{});
//   collo::Solution s = t.decode(r);                  // trajectories on the collocation grid
//
// The transcription owns the layout, the NLP (with its own clones of the problem's components,
// so every evaluation cache lives here) and the guess; two transcriptions of one problem share
// nothing mutable, so they can be evaluated in two threads. collo::solve(problem, options)
// (solvers/solve.hpp) is exactly the three lines above.

#include <algorithm>
#include <type_traits>
#include <utility>

#include "collo/ad/vector.hpp"
#include "collo/model/forward_dynamics.hpp"

#include "collo/nlp/sparse_nlp.hpp"
#include "collo/solution.hpp"
#include "collo/transcription/layout.hpp"
#include "collo/transcription/mesh.hpp"

namespace collo {

/// One NLP's working data for a problem: its layout, the transcribed NLP and its guess, and
/// decode() from a solver's answer to a Solution.
template <class Problem>
class Transcription {
 public:
  using Layout = typename Problem::Layout;  ///< the problem's point layout

  /// Transcribes `problem` (its guess, bounds, constraints and costs) into an NLP.
  explicit Transcription(const Problem& problem)
      : layout_(problem.layout()),
        policy_(problem.policy()),
        mesh_(problem.mesh()),
        tableau_(problem.tableau()),
        nlp_(problem.transcribe()) {}

  ///@{
  /// The NLP.
  nlp::SparseNlp& nlp() { return nlp_; }
  const nlp::SparseNlp& nlp() const { return nlp_; }
  ///@}
  /// Where each variable is in the NLP vector.
  const VariableLayout& layout() const { return layout_; }
  /// The NLP's initial guess.
  const Eigen::VectorXd& guess() const { return nlp_.initial_guess(); }

  /// Turns a solver's answer into trajectories on the collocation grid.
  Solution decode(const NlpResult& result) const {
    constexpr int nx = Layout::nx, nw = Layout::nw;
    Solution s;
    s.status = result.status;
    s.solver = result.solver;
    s.solver_status = result.solver_status;
    s.message = result.message;
    s.iterations = result.iterations;
    s.objective = result.objective;
    s.solve_seconds = result.solve_seconds;
    s.evaluations = nlp_.stats();
    s.eval_seconds = nlp_.stats().total_seconds();
    s.variables = nlp_.variables();
    s.constraints = nlp_.constraints();
    s.intervals = layout_.intervals;
    s.stages = layout_.stages;
    if constexpr (Layout::second_order) s.nq = Layout::nq;
    s.nu = Layout::nu;
    s.nf = Layout::nf;
    s.na = Layout::na;
    s.primal = result.primal;
    if (result.primal.size() != layout_.variables()) return s;
    s.constraint_violation = constraint_violation(nlp_, result.primal);
    s.worst_violation = describe_worst_violation(nlp_, result.primal, 1e-6);
    const int P = layout_.points();
    s.t = point_times(layout_, mesh_, tableau_, result.primal);
    s.x.resize(P, nx);
    s.stage.resize(P, nw);
    s.node.resize(P);
    for (int k = 0; k < P; ++k) {
      s.node[k] = layout_.node_of(k);
      for (int i = 0; i < nx; ++i) s.x(k, i) = result.primal[layout_.state(k, i)];
      const int kw = std::max(k, 1);
      for (int i = 0; i < nw; ++i)
        if (const int var = layout_.stage_entry(kw, i); var >= 0)
          s.stage(k, i) = result.primal[var];
    }
    if constexpr (!Layout::second_order)
      if (layout_.derived_rates > 0)  // the differential formulation: xdot = f(x, u)
        for (int k = 0; k < P; ++k) {
          const Vector<double, nx> x = s.x.row(std::max(k, 1)).transpose();
          const Vector<double, Layout::nu> u =
              s.stage.row(k).segment(Layout::u_offset, Layout::nu).transpose();
          Vector<double, nx> xdot;
          policy_.dynamics(x, u, xdot);
          s.stage.row(k).head(nx) = xdot.transpose();
        }
    if constexpr (Layout::second_order)
      if (layout_.derived_rates > 0)  // the differential formulation: qdd, the forward dynamics
        for (int k = 0; k < P; ++k) {
          constexpr int nq = Layout::nq;
          const Eigen::RowVectorXd x = s.x.row(std::max(k, 1));
          const Vector<double, nq> q = x.head(nq).transpose(), qd = x.tail(nq).transpose();
          const Vector<double, Layout::nu> u =
              s.stage.row(k).segment(Layout::u_offset, Layout::nu).transpose();
          const Vector<double, Layout::nf> f =
              s.stage.row(k).segment(Layout::f_offset, Layout::nf).transpose();
          Vector<double, nq> qdd;
          forward_dynamics<double>(policy_, q, qd, u, f, qdd);
          s.stage.row(k).head(nq) = qdd.transpose();
        }
    s.u = s.stage.middleCols(Layout::u_offset, Layout::nu);
    s.position_of = [](const Variable& v) { return Problem::position(v); };
    return s;
  }

 private:
  VariableLayout layout_;
  std::decay_t<decltype(std::declval<const Problem&>().policy())> policy_;
  Mesh mesh_;
  ButcherTableau tableau_;
  nlp::SparseNlp nlp_;
};

/// The working data of a problem's NLP (see the file comment).
template <class Problem>
Transcription<Problem> transcribe(const Problem& problem) {
  return Transcription<Problem>(problem);
}

}  // namespace collo
