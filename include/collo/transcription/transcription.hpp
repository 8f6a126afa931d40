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
// The transcription owns the layout, the encoding (bounds and guess as NLP vectors, the
// formulation's defects and dynamics rows, the problem's components cloned) and the decoding;
// every evaluation cache lives here, so two transcriptions of one problem share nothing mutable
// and can be evaluated in two threads. collo::solve(problem, options) (solvers/solve.hpp) is
// exactly the three lines above.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "collo/ad/vector.hpp"
#include "collo/model/forward_dynamics.hpp"
#include "collo/nlp/ad_block_set.hpp"
#include "collo/nlp/sparse_nlp.hpp"
#include "collo/solution.hpp"
#include "collo/transcription/defects.hpp"
#include "collo/transcription/differential_defects.hpp"
#include "collo/transcription/dynamics_rows.hpp"
#include "collo/transcription/forward_dynamics_defects.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/layout.hpp"
#include "collo/transcription/problem.hpp"
#include "collo/transcription/variable_names.hpp"

namespace collo {

namespace detail {
/// A policy's dynamics rows at one point as a local function of the point's variables (less the
/// auxiliary ones), as the layout evaluates them: the AD fallback of the lifted form.
template <class Layout, class Policy>
struct ResidualFunction {
  Policy policy;  ///< the dynamics policy
  template <class Z, class Out>
  void operator()(const Z& z, double, Out& out) const {
    Layout::template residual<ScalarOf<Z>>(policy, z, out);
  }
};
}  // namespace detail

/// One NLP's working data for a problem: its layout, the transcribed NLP and its guess, and
/// decode() from a solver's answer to a Solution.
template <class Problem>
class Transcription {
 public:
  using Layout = typename Problem::Layout;  ///< the problem's point layout

  /// Transcribes `problem` (its guess, bounds, constraints and costs) into an NLP. Validates the
  /// guess and probes the policy there. Defined outside the class, so not inline: an explicit
  /// instantiation in one source file and an `extern template` declaration elsewhere compile a
  /// model's derivatives once (docs/architecture.md, "Compile time").
  explicit Transcription(const Problem& problem);

  ///@{
  /// The NLP.
  nlp::SparseNlp& nlp() { return nlp_; }
  const nlp::SparseNlp& nlp() const { return nlp_; }
  ///@}
  /// The NLP alone, moved out (the transcription is spent).
  nlp::SparseNlp release_nlp() && { return std::move(nlp_); }
  /// Where each variable is in the NLP vector.
  const VariableLayout& layout() const { return layout_; }
  /// The grid.
  const Grid& grid() const { return grid_; }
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
    s.multipliers = {result.constraint_multipliers, result.bound_multipliers_lower,
                     result.bound_multipliers_upper};
    if (result.primal.size() != layout_.variables()) return s;
    s.constraint_violation = constraint_violation(nlp_, result.primal);
    s.worst_violation = describe_worst_violation(nlp_, result.primal, 1e-6);
    const int P = layout_.points();
    s.t = grid_.times(result.primal.data());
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
    s.point_map = Problem::Handles::point_map();
    return s;
  }

 private:
  static constexpr int nx = Problem::nx, nw = Problem::nw, nu = Problem::nu, nf = Problem::nf;
  using Policy = typename Problem::PolicyType;

  // Bounds from the mesh and the first `count` bound records (all of them by default).
  void bounds_from(const Problem& problem, std::size_t count, Eigen::VectorXd& lower,
                   Eigen::VectorXd& upper) const;
  Eigen::VectorXd guess_of(const Problem& problem) const;
  Eigen::VectorXd linear_guess(const Eigen::VectorXd& x_start, const Eigen::VectorXd& x_end,
                               const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const;
  Eigen::VectorXd interpolated_guess(const Solution& earlier, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper) const;
  void probe_policy(const Eigen::VectorXd& z) const;
  std::function<std::string(int)> variable_names() const;
  void add_dynamics();
  void check_finite_at_guess() const;

  // A member template, so that an explicit instantiation of the class does not instantiate this
  // whole-point fallback (the width of every point variable) for a termwise policy.
  template <class P = Policy>
  std::unique_ptr<nlp::Component> dynamics_component(const VariableLayout& layout) const {
    // The residual never reads the auxiliary variables: leave them out of its width.
    constexpr int W = nx + nw - Layout::na;
    using Set = nlp::AdBlockSet<W, Layout::nr, detail::ResidualFunction<Layout, Policy>>;
    auto set = std::make_unique<Set>(detail::ResidualFunction<Layout, Policy>{policy_},
                                     Vector<double, Layout::nr>::Zero(),
                                     Vector<double, Layout::nr>::Zero());
    for (int k = 1; k < layout.points(); ++k) {
      nlp::BlockInputs<static_cast<int>(W)> in;
      for (int e = 0; e < W; ++e)
        in.variable[e] = e < nx ? layout.state(k, e) : layout.stage(k, e - nx);
      set->add(in);
    }
    return set;
  }

  // The dynamics rows of the lifted form at every collocation point of `layout` (which holds
  // every stage entry): the policy's own (dynamics_rows.hpp) or AD of the whole residual. The
  // differential form of a second-order policy differentiates its forward dynamics with them.
  std::unique_ptr<nlp::Component> residual_rows(const VariableLayout& layout) const {
    if constexpr (ProvidesDynamicsRows<Policy>)
      return dynamics_rows(policy_, layout);
    else
      return dynamics_component(layout);
  }

  VariableLayout layout_;
  Grid grid_;
  Policy policy_;
  Formulation formulation_;
  nlp::SparseNlp nlp_;
};

template <class Problem>
Transcription<Problem>::Transcription(const Problem& problem)
    : layout_(problem.layout_),
      grid_(problem.grid_),
      policy_(problem.policy_),
      formulation_(problem.formulation_),
      nlp_(layout_.variables()) {
  Eigen::VectorXd lower, upper;
  bounds_from(problem, problem.description_.bounds.size(), lower, upper);
  for (int i = 0; i < layout_.variables(); ++i) {
    nlp_.variable_lower()[i] = std::max(lower[i], -nlp::SparseNlp::kInfinity);
    nlp_.variable_upper()[i] = std::min(upper[i], nlp::SparseNlp::kInfinity);
  }
  nlp_.set_variable_names(variable_names());
  nlp_.initial_guess() = guess_of(problem);
  const GuessRecord& guess = problem.description_.guess;
  probe_policy(nlp_.initial_guess());
  add_dynamics();
  const ProblemDescription& d = problem.description_;
  for (std::size_t i = 0; i < d.components.size(); ++i)
    nlp_.add(d.components[i]->clone(), d.labels[i]);
  nlp_.finalize();
  if (guess.kind == GuessRecord::Kind::primal &&
      guess.duals.fit(nlp_.variables(), nlp_.constraints()))
    nlp_.initial_duals() = guess.duals;
  check_finite_at_guess();
}

template <class Problem>
void Transcription<Problem>::bounds_from(const Problem& problem, std::size_t count,
                                         Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  const int n = layout_.variables();
  lower = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  upper = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  const Mesh& mesh = grid_.mesh();
  const ProblemDescription& d = problem.description_;
  for (int i = 0; i < layout_.time_count; ++i) {
    lower[layout_.time(i)] = mesh.time_lower();
    upper[layout_.time(i)] = mesh.time_upper();
  }
  if (mesh.kind() == Mesh::Kind::free_final_time) {
    lower[layout_.time(0)] = std::max(lower[layout_.time(0)], d.final_time_lower);
    upper[layout_.time(0)] = std::min(upper[layout_.time(0)], d.final_time_upper);
  }
  for (std::size_t r = 0; r < count; ++r) {
    const BoundRecord& b = d.bounds[r];
    auto set = [&](int k) {
      const int var = problem.point_variable(k, b.entry);
      if (var < 0) return;
      lower[var] = b.lower;
      upper[var] = b.upper;
    };
    if (b.point >= 0)
      set(b.point);
    else
      grid_.for_points(b.nodes, b.collocation_only, std::source_location::current(), set);
  }
}

template <class Problem>
Eigen::VectorXd Transcription<Problem>::guess_of(const Problem& problem) const {
  const GuessRecord& g = problem.description_.guess;
  if (g.kind == GuessRecord::Kind::primal) return g.primal;
  Eigen::VectorXd lower, upper;
  bounds_from(
      problem,
      g.kind == GuessRecord::Kind::none ? problem.description_.bounds.size() : g.bounds_before,
      lower, upper);
  if (g.kind == GuessRecord::Kind::linear) return linear_guess(g.start, g.end, lower, upper);
  if (g.kind == GuessRecord::Kind::solution) return interpolated_guess(*g.earlier, lower, upper);
  // From the bounds: at each end the fixed value if fixed, else the midpoint of finite bounds,
  // else the finite bound, else 0.
  auto endpoint = [&](int point) {
    Eigen::VectorXd x(nx);
    for (int i = 0; i < nx; ++i) {
      const double lo = lower[layout_.state(point, i)], hi = upper[layout_.state(point, i)];
      x[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi)
             : std::isfinite(lo)                    ? lo
             : std::isfinite(hi)                    ? hi
                                                    : 0.0;
    }
    return x;
  };
  return linear_guess(endpoint(0), endpoint(grid_.last_point()), lower, upper);
}

template <class Problem>
Eigen::VectorXd Transcription<Problem>::linear_guess(const Eigen::VectorXd& x_start,
                                                     const Eigen::VectorXd& x_end,
                                                     const Eigen::VectorXd& lower,
                                                     const Eigen::VectorXd& upper) const {
  auto clip = [&](int var, double value) { return std::clamp(value, lower[var], upper[var]); };
  Eigen::VectorXd z = Eigen::VectorXd::Zero(layout_.variables());
  for (int i = 0; i < layout_.time_count; ++i)
    z[layout_.time(i)] = clip(layout_.time(i), grid_.mesh().time_guess());
  const Eigen::VectorXd t = grid_.times(z.data());
  const double T = t[t.size() - 1];
  const Eigen::VectorXd slope = (x_end - x_start) / T;
  for (int k = 0; k < layout_.points(); ++k) {
    const double s = t[k] / T;
    for (int i = 0; i < nx; ++i) {
      const int var = layout_.state(k, i);
      z[var] = clip(var, (1 - s) * x_start[i] + s * x_end[i]);
    }
    if (k == 0) continue;
    for (int i = 0; i < layout_.nw; ++i) z[layout_.stage(k, i)] = clip(layout_.stage(k, i), 0.0);
    if constexpr (!Layout::second_order)
      for (int i = 0; i < (layout_.derived_rates == 0 ? nx : 0); ++i)
        z[layout_.stage(k, i)] = clip(layout_.stage(k, i), slope[i]);
  }
  return z;
}

template <class Problem>
Eigen::VectorXd Transcription<Problem>::interpolated_guess(const Solution& earlier,
                                                           const Eigen::VectorXd& lower,
                                                           const Eigen::VectorXd& upper) const {
  Eigen::VectorXd z =
      linear_guess(earlier.x.row(0).transpose(), earlier.x.bottomRows(1).transpose(), lower, upper);
  const Eigen::VectorXd times = grid_.nominal_times();
  const double T0 = earlier.t[0], T1 = earlier.t[earlier.t.size() - 1];
  for (int k = 0; k < layout_.points(); ++k) {
    const double s = times[k] / times[times.size() - 1];
    const double tq = T0 + s * (T1 - T0);
    int j = 0;
    while (j + 2 < earlier.t.size() && earlier.t[j + 1] < tq) ++j;
    const double span = earlier.t[j + 1] - earlier.t[j];
    const double a = span > 0 ? std::clamp((tq - earlier.t[j]) / span, 0.0, 1.0) : 0.0;
    for (int i = 0; i < nx; ++i)
      z[layout_.state(k, i)] = (1 - a) * earlier.x(j, i) + a * earlier.x(j + 1, i);
    if (k > 0)
      for (int i = 0; i < nw; ++i)
        if (const int var = layout_.stage_entry(k, i); var >= 0)
          z[var] = (1 - a) * earlier.stage(j, i) + a * earlier.stage(j + 1, i);
  }
  return z;
}

// "q[3] at node 12, point 2" for an NLP index (variable_names.hpp).
template <class Problem>
std::function<std::string(int)> Transcription<Problem>::variable_names() const {
  return detail::variable_names<Problem>(layout_, grid_);
}

// Evaluates the policy once at the guess with NaN-filled outputs, so "forgot to write r[3]" or
// a model that is not finite at the start is reported clearly rather than as a solver failure.
template <class Problem>
void Transcription<Problem>::probe_policy(const Eigen::VectorXd& z) const {
  for (int i = 0; i < layout_.variables(); ++i)
    COLLO_CHECK(std::isfinite(z[i]), "initial guess: " << nlp_.describe_variable(i) << " is "
                                                       << z[i] << " (expected a finite value)");
  const int k = std::min(1, layout_.points() - 1);
  Vector<double, nx + nw> point;
  for (int i = 0; i < nx; ++i) point[i] = z[layout_.state(k, i)];
  for (int i = 0; i < nw; ++i) {
    const int var = layout_.stage_entry(k, i);
    point[nx + i] = var >= 0 ? z[var] : 0.0;  // the residual xdot - f(x, u) at xdot = 0
  }
  Vector<double, Layout::nr> r =
      Vector<double, Layout::nr>::Constant(std::numeric_limits<double>::quiet_NaN());
  Layout::template residual<double>(policy_, point, r, /*poison=*/true);
  for (int i = 0; i < Layout::nr; ++i)
    COLLO_CHECK(std::isfinite(r[i]),
                "the policy's " << (Layout::second_order ? "residual r" : "dynamics xdot") << "["
                                << i << "] is " << r[i]
                                << " at the initial guess (unwritten, or not finite there)");
}

// The formulation's rows: the defects (and, in the lifted form, the dynamics residual).
template <class Problem>
void Transcription<Problem>::add_dynamics() {
  if constexpr (!Layout::second_order) {
    if (formulation_ == Formulation::differential) {
      nlp_.add(std::make_unique<detail::DifferentialDefects<Policy>>(
                   policy_, layout_, grid_,
                   [this](int point, int i) {
                     return layout_.stage_entry(point, Layout::u_offset + i);
                   }),
               "collocation defects");
      return;
    }
  } else {
    if (formulation_ == Formulation::differential) {
      // z = (q, qd, u, f) at a collocation point: q and qd are its states. qdd's derivatives
      // come from the lifted form's residual rows, on a layout of one point.
      const VariableLayout one = detail::residual_point_layout(nx, nw);
      detail::ResidualOracle residual(residual_rows(one), one, Layout::nq, nu, nf);
      nlp_.add(std::make_unique<detail::ForwardDynamicsDefects<Policy>>(
                   policy_, layout_, grid_,
                   [this](int point, int c) {
                     return c < nx ? layout_.state(point, c)
                                   : layout_.stage_entry(point, Layout::u_offset + c - nx);
                   },
                   std::move(residual)),
               "collocation defects");
      return;
    }
  }
  nlp_.add(std::make_unique<detail::CollocationDefects>(
               layout_, grid_,
               [this](int point, int i) {
                 const auto src = Layout::derivative_of_state(i);
                 return src.block == PointBlock::state ? layout_.state(point, src.offset)
                                                       : layout_.stage(point, src.offset);
               }),
           "collocation defects");
  nlp_.add(residual_rows(layout_), "dynamics");
}

// A NaN here is a constraint reading a variable it did not declare (those hold NaN) or a model
// that is not finite at the guess; either way Ipopt would stop with Invalid_Number_Detected.
template <class Problem>
void Transcription<Problem>::check_finite_at_guess() const {
  Eigen::VectorXd g(nlp_.constraints());
  nlp_.constraint_values(nlp_.initial_guess().data(), g.data());
  for (int i = 0; i < g.size(); ++i)
    COLLO_CHECK(std::isfinite(g[i]), nlp_.describe_row(i)
                                         << " is " << g[i]
                                         << " at the initial guess (a constraint that reads a "
                                            "variable it did not declare, or not finite there)");
  const double f = nlp_.objective(nlp_.initial_guess().data());
  COLLO_CHECK(std::isfinite(f), "the objective is " << f << " at the initial guess");
}

/// The working data of a problem's NLP (see the file comment).
template <class Problem>
Transcription<Problem> transcribe(const Problem& problem) {
  return Transcription<Problem>(problem);
}

/// The NLP of a problem alone (for derivative checks and one's own solver loop).
template <class Problem>
nlp::SparseNlp transcribe_nlp(const Problem& problem) {
  return Transcription<Problem>(problem).release_nlp();
}

}  // namespace collo
