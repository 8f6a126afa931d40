// SPDX-License-Identifier: MIT
#pragma once
// OptimalControlProblem: a dynamics policy, an integrator and a mesh, plus bounds, constraints
// and costs, transcribed into a sparse NLP by direct collocation.
//
//   collo::OptimalControlProblem problem(CartPole{}, collo::RadauIIA<3>{}, mesh);
//   problem.fix_initial_state(x0);
//   problem.fix_final_state(xT);
//   problem.bound(collo::var::u(0), -20.0, 20.0);
//   problem.add_cost(collo::ControlEffort(1.0));
//   collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
//
// Variables are named by handles (variables.hpp: var::q(i), var::u(i), var::in<Block>(i)), never
// by their offsets. Components that own variables (a contact model's slacks) declare them as
// blocks, template arguments after the policy: OptimalControlProblem<Policy, Block...>.
//
// The problem is a description (description.hpp) and holds nothing of NLP size;
// collo::transcribe(problem) (transcription.hpp) builds the NLP. Couplings between points are
// free functions in collo/constraints/, costs objects in collo/costs/. A component of one's own is
// an nlp::Component given to add_component(); variable(handle, point) gives the NLP index of each
// variable it reads, and grid() (grid.hpp) the steps and the horizon.
//
// WARNINGS
// 1. A later bound call on the same variables replaces the earlier one; it does not intersect.
// 2. Path constraints and integrand costs are evaluated at the collocation points (nodes 1..N),
//    where controls exist; the initial point is constrained by bounds and boundary constraints.
// 3. A callable given to add_path_constraint etc. must be generic over the scalar (`auto`
//    parameters or a member template): it is called with double, Jet and nested Jet. Given
//    reads(h...), it takes the declared values as arguments, in order; without reads, it takes
//    the whole point's view (parts x, u and, for second-order policies, q, qd, qdd, f, a).
// Tutorial: docs/tutorial.md, steps 1, 2 and 5.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <source_location>
#include <string>
#include <type_traits>
#include <vector>

#include "collo/error.hpp"
#include "collo/integrators/integrator.hpp"
#include "collo/integrators/radau_iia.hpp"
#include "collo/model/policy.hpp"
#include "collo/nlp/ad_block_set.hpp"
#include "collo/nlp/linear.hpp"
#include "collo/transcription/bound_checks.hpp"
#include "collo/transcription/description.hpp"
#include "collo/transcription/formulation.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/guess.hpp"
#include "collo/transcription/handle_map.hpp"
#include "collo/transcription/layout.hpp"
#include "collo/transcription/mesh.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/point_function.hpp"
#include "collo/transcription/point_layout.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

template <class Problem>
class Transcription;

/// An optimal control problem: the policy, the grid, and every bound, constraint, cost and
/// guess, by handle (see the opening comment; docs/tutorial.md). Blocks... are variable blocks
/// components own (e.g. contact::Slacks<S>).
template <class Policy, VariableBlock... Blocks>
class OptimalControlProblem {
  static_assert(DynamicsPolicy<Policy>, COLLO_POLICY_REQUIREMENTS);

 public:
  using Layout = PointLayout<Policy, (0 + ... + Blocks::width)>;  ///< the layout of one point
  using PolicyType = Policy;                                      ///< the dynamics policy
  static constexpr int nx = Layout::nx;                           ///< states per point
  static constexpr int nu = Layout::nu;                           ///< controls
  /// stage variables per collocation point with the blocks, in PointLayout order (the
  /// differential formulation derives the leading xdot or qdd ones instead of holding them)
  static constexpr int nw = Layout::nw;
  static constexpr int nf = Layout::nf;                  ///< forces (second-order policies)
  using Handles = detail::HandleMap<Layout, Blocks...>;  ///< handles to positions in [x, w]
  /// A point's values by part.
  template <class T>
  using Point = typename Layout::template Point<T>;

  /// Whether the problem declares block B (a template argument after the policy).
  template <class B>
  static constexpr bool has_block = (std::is_same_v<B, Blocks> || ...);

  /// The problem on `mesh` with the given tableau, transcribed in `formulation`
  /// (formulation.hpp); every variable unbounded.
  OptimalControlProblem(Policy policy, ButcherTableau tableau, Mesh mesh,
                        Formulation formulation = default_formulation<Policy>,
                        std::source_location where = std::source_location::current())
      : policy_(std::move(policy)),
        formulation_(formulation),
        layout_(Handles::layout_of(mesh.intervals(), mesh.time_variables(), tableau.stages,
                                   formulation == Formulation::differential)),
        grid_(std::move(mesh), std::move(tableau), layout_.time(0)) {
    COLLO_CHECK_AT(where,
                   formulation == Formulation::lifted || formulation == Formulation::differential,
                   "formulation " << static_cast<int>(formulation)
                                  << " is not a collo::Formulation (expected lifted or "
                                     "differential)");
  }

  /// The problem on `mesh` with integrator I's tableau (RadauIIA<K>{}, BackwardEuler{}).
  template <Integrator I>
  OptimalControlProblem(Policy policy, I, Mesh mesh,
                        Formulation formulation = default_formulation<Policy>,
                        std::source_location where = std::source_location::current())
      : OptimalControlProblem(std::move(policy), I::tableau(), std::move(mesh), formulation,
                              where) {}

  /// How the dynamics enter the NLP (formulation.hpp).
  Formulation formulation() const { return formulation_; }
  /// The grid: intervals, points, nodes, steps and the horizon as linear forms (grid.hpp).
  const Grid& grid() const { return grid_; }

  // ---------------------------------------------------------------- bounds
  /// Bounds on the states at every point of the given nodes.
  template <class L, class U>
  requires detail::SizedFor<L, nx> && detail::SizedFor<U, nx>
  void bound_states(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                    NodeRange nodes = NodeRange::all(),
                    std::source_location where = std::source_location::current()) {
    detail::check_bounds(lower, upper, nx, "state bounds", where);
    check_nodes(nodes, where);
    for (int i = 0; i < nx; ++i) record({i, nodes, false, -1, lower[i], upper[i]});
  }
  /// Bounds on one variable at every point of the given nodes where it exists (states at every
  /// point, stage variables at the collocation points). A later call replaces an earlier one.
  void bound(Variable v, double lower, double upper, NodeRange nodes = NodeRange::all(),
             std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(where, !std::isnan(lower) && !std::isnan(upper) && lower <= upper,
                   "bounds of " << v.describe() << " are [" << lower << ", " << upper
                                << "] (expected lower <= upper)");
    COLLO_CHECK_AT(where,
                   lower < std::numeric_limits<double>::infinity() &&
                       upper > -std::numeric_limits<double>::infinity(),
                   "bounds of " << v.describe() << " are [" << lower << ", " << upper
                                << "], which no finite value satisfies");
    const int e = stored_position(v, where);
    check_nodes(nodes, where);
    record({e, nodes, e >= nx, -1, lower, upper});
  }
  /// Fixes one variable at every point of the given nodes where it exists.
  void fix(Variable v, double value, NodeRange nodes = NodeRange::all(),
           std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(where, std::isfinite(value),
                   "fixed value of " << v.describe() << " is " << value << " (expected finite)");
    bound(v, value, value, nodes, where);
  }

  /// Bounds on the controls at every collocation point of the given nodes.
  template <class L, class U>
  requires detail::SizedFor<L, nu> && detail::SizedFor<U, nu>
  void bound_controls(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                      NodeRange nodes = NodeRange::all(),
                      std::source_location where = std::source_location::current()) {
    detail::check_bounds(lower, upper, nu, "control bounds", where);
    check_nodes(nodes, where);
    for (int i = 0; i < nu; ++i)
      record({nx + Layout::u_offset + i, nodes, true, -1, lower[i], upper[i]});
  }
  /// Bounds on the states at the initial point.
  template <class L, class U>
  requires detail::SizedFor<L, nx> && detail::SizedFor<U, nx>
  void bound_initial_state(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                           std::source_location where = std::source_location::current()) {
    bound_states(lower, upper, NodeRange::only(0), where);
  }
  /// Bounds on the states at the final point.
  template <class L, class U>
  requires detail::SizedFor<L, nx> && detail::SizedFor<U, nx>
  void bound_final_state(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                         std::source_location where = std::source_location::current()) {
    detail::check_bounds(lower, upper, nx, "final state bounds", where);
    for (int i = 0; i < nx; ++i)
      record({i, NodeRange::all(), false, grid_.last_point(), lower[i], upper[i]});
  }
  /// Fixes every state at the initial point.
  template <class X>
  requires detail::SizedFor<X, nx>
  void fix_initial_state(const Eigen::MatrixBase<X>& x0,
                         std::source_location where = std::source_location::current()) {
    bound_initial_state(x0, x0, where);
  }
  /// Fixes every state at the final point.
  template <class X>
  requires detail::SizedFor<X, nx>
  void fix_final_state(const Eigen::MatrixBase<X>& xN,
                       std::source_location where = std::source_location::current()) {
    bound_final_state(xN, xN, where);
  }
  /// Fixes one state at the initial point.
  void fix_initial(Variable state, double value,
                   std::source_location where = std::source_location::current()) {
    fix_at_point(0, state, value, where);
  }
  /// Fixes one state at the final point.
  void fix_final(Variable state, double value,
                 std::source_location where = std::source_location::current()) {
    fix_at_point(grid_.last_point(), state, value, where);
  }
  /// lower <= t_N <= upper. On a variable mesh this is one linear row on the steps (so the steps
  /// can still move, but the horizon is pinned); with a free final time it bounds T.
  void bound_final_time(double lower, double upper,
                        std::source_location where = std::source_location::current()) {
    description_.bound_final_time(grid_, lower, upper, where);
  }

  // ------------------------------------------------------------ constraints
  /// lower <= g(point) <= upper at every collocation point of `nodes`;
  /// g is called as g(const View<T>& point, Vector<T, M>& out), the whole point (Layout::View).
  template <int M, class G>
  void add_path_constraint(G g, const Vector<double, M>& lower, const Vector<double, M>& upper,
                           NodeRange nodes = NodeRange::all(),
                           std::source_location where = std::source_location::current()) {
    detail::check_bounds(lower, upper, M, "path constraint bounds", where);
    ReadsFunction<G> local{std::move(g), ReadsFunction<G>::every_slot()};
    auto set = std::make_shared<nlp::AdBlockSet<nx + nw, M, ReadsFunction<G>>>(std::move(local),
                                                                               lower, upper);
    grid_.for_points(nodes, true, where, [&](int k) { set->add(point_inputs(k)); });
    add_component(set, "path constraint");
  }

  /// lower <= g(reads...) <= upper at every collocation point of `nodes`, for a g of the declared
  /// reads only (variables.hpp): g(v0, v1, ...) takes their values in order and returns one row
  /// (a scalar; bounds are doubles) or M rows (bounds are Vector<double, M>). It is differentiated
  /// with the width of its reads. A g that reads states only also holds at node 0.
  template <std::size_t N, class G, class B>
  requires detail::CallableWithReads<G, N>
  void add_path_constraint(const Reads<N>& reads, G g, const B& lower, const B& upper,
                           NodeRange nodes = NodeRange::all(),
                           std::source_location where = std::source_location::current()) {
    constexpr int M = detail::rows_of<B>();
    const Vector<double, M> lo = detail::as_rows<M>(lower), hi = detail::as_rows<M>(upper);
    detail::check_bounds(lo, hi, M, "path constraint bounds", where);
    const std::array<int, N> at = positions(reads, "path constraint", where);
    using F = detail::PointFunction<N, M, G>;
    auto set =
        std::make_shared<nlp::AdBlockSet<static_cast<int>(N), M, F>>(F{std::move(g)}, lo, hi);
    // A constraint on states alone also holds at the initial point (node 0).
    const bool states_only = std::all_of(at.begin(), at.end(), [](int e) { return e < nx; });
    grid_.for_points(nodes, !states_only, where, [&](int k) { set->add(inputs_at(at, k)); });
    add_component(set, "path constraint");
  }

  // ------------------------------------------------------------ costs and extension
  /// Adds a cost term (collo/costs/: ControlEffort, IntegralCost, SumCost, TerminalCost,
  /// FinalTime, or one's own): any object with term.attach(problem), which adds components.
  template <class Term>
  void add_cost(const Term& term) requires requires(OptimalControlProblem& p) {
    term.attach(p);
  }
  { term.attach(*this); }

  /// Adds a component of one's own (a kind of constraint or cost collo does not have): an
  /// nlp::Component whose variables are NLP indices from variable(handle, point). The problem
  /// keeps it as a description; each transcription clones it. `kind` labels its rows in reports.
  void add_component(std::shared_ptr<const nlp::Component> component, const std::string& kind,
                     std::source_location where = std::source_location::current()) {
    description_.add(std::move(component), kind, where);
  }

  /// The NLP index of variable v at point k (0..N*K; stage variables exist from point 1).
  int variable(Variable v, int point,
               std::source_location where = std::source_location::current()) const {
    COLLO_CHECK_AT(
        where, point >= 0 && point < grid_.points(),
        "point " << point << " is out of range (expected 0.." << grid_.last_point() << ")");
    const int e = stored_position(v, where);
    COLLO_CHECK_AT(where, e < nx || point > 0,
                   "point 0 has no stage variables (Radau IIA has no "
                   "collocation point at t = 0); asked for "
                       << v.describe());
    return point_variable(point, e);
  }
  /// The NLP indices of the reads at point k.
  template <std::size_t N>
  std::array<int, N> variable(const Reads<N>& reads, int point,
                              std::source_location where = std::source_location::current()) const {
    std::array<int, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = variable(reads.variables[i], point, where);
    return out;
  }

  /// The position of v in the point vector [x, w] (the blocks' entries after the policy's).
  static int position(Variable v, std::source_location where = std::source_location::current()) {
    return Handles::position(v, where);
  }

  // ---------------------------------------------------------- initial guess
  /// Linear interpolation in time between two states; stage variables at the slope (first
  /// order) or zero, clipped into the bounds given so far.
  void guess_linear(const Eigen::VectorXd& x_start, const Eigen::VectorXd& x_end,
                    std::source_location where = std::source_location::current()) {
    COLLO_CHECK_SIZE_AT(where, x_start.size(), nx, "initial-guess start state");
    COLLO_CHECK_SIZE_AT(where, x_end.size(), nx, "initial-guess end state");
    detail::check_finite(x_start, "initial-guess start state", where);
    detail::check_finite(x_end, "initial-guess end state", where);
    guess(GuessRecord::linear(x_start, x_end));
  }
  /// The whole NLP vector (for example Solution::primal of an earlier solve of this problem).
  void set_guess(const Eigen::VectorXd& primal,
                 std::source_location where = std::source_location::current()) {
    COLLO_CHECK_SIZE_AT(where, primal.size(), layout_.variables(), "initial guess");
    detail::check_finite(primal, "initial guess", where);
    guess(GuessRecord::vector(primal));
  }
  /// Warm start from an earlier solution: its NLP vector and multipliers if the layout matches,
  /// otherwise its trajectories interpolated linearly in normalised time onto this grid.
  void set_guess(const Solution& earlier,
                 std::source_location where = std::source_location::current()) {
    if (earlier.primal.size() == layout_.variables() && earlier.intervals == grid_.intervals() &&
        earlier.stages == grid_.stages()) {
      COLLO_CHECK_SIZE_AT(where, earlier.primal.size(), layout_.variables(), "initial guess");
      detail::check_finite(earlier.primal, "initial guess", where);
      guess(GuessRecord::vector(earlier.primal, earlier.multipliers));
      return;
    }
    COLLO_CHECK_AT(
        where, earlier.x.cols() == nx && earlier.stage.cols() == nw && earlier.t.size() >= 2,
        "warm-start solution has " << earlier.x.cols() << " states and " << earlier.stage.cols()
                                   << " stage variables (expected " << nx << " and " << nw << ")");
    guess(GuessRecord::trajectories(earlier));
  }

 private:
  template <class P>
  friend class Transcription;  // reads the description and the layout to build the NLP
  template <class G>
  using ReadsFunction = detail::WholePointFunction<Layout, G>;

  template <std::size_t N>
  std::array<int, N> positions(const Reads<N>& reads, const char* what,
                               const std::source_location& where) const {
    return Handles::stored_positions(reads, layout_.derived_rates, what, where);
  }
  template <std::size_t N>
  nlp::BlockInputs<static_cast<int>(N)> inputs_at(const std::array<int, N>& at, int k) const {
    nlp::BlockInputs<static_cast<int>(N)> in;
    for (std::size_t i = 0; i < N; ++i) in.variable[i] = point_variable(k, at[i]);
    return in;
  }

  // The NLP index of entry e of point k's vector [x, w], or -1 for an entry the NLP vector does
  // not hold (xdot in the differential formulation).
  int point_variable(int k, int e) const {
    return e < nx ? layout_.state(k, e) : layout_.stage_entry(k, e - nx);
  }

  int stored_position(const Variable& v, const std::source_location& where) const {
    return Handles::stored_position(v, layout_.derived_rates, where);
  }

  nlp::BlockInputs<nx + nw> point_inputs(int k) const { return Handles::point_inputs(layout_, k); }

  void check_nodes(NodeRange nodes, const std::source_location& where) const {
    grid_.for_points(nodes, false, where, [](int) {});
  }

  void record(const BoundRecord& r) { description_.bounds.push_back(r); }
  void guess(GuessRecord g) {
    g.bounds_before = description_.bounds.size();
    description_.guess = std::move(g);
  }

  void fix_at_point(int point, Variable state, double value, const std::source_location& where) {
    const int e = position(state, where);
    COLLO_CHECK_AT(where, e < nx,
                   "fix_initial or fix_final: " << state.describe() << " is not a state");
    COLLO_CHECK_AT(
        where, std::isfinite(value),
        "fixed value of " << state.describe() << " is " << value << " (expected finite)");
    record({e, NodeRange::all(), false, point, value, value});
  }

  Policy policy_;
  Formulation formulation_;
  VariableLayout layout_;  // where each variable will be (a few integers, not the NLP)
  Grid grid_;
  ProblemDescription description_;
};

template <class Policy, Integrator I>
OptimalControlProblem(Policy, I, Mesh) -> OptimalControlProblem<Policy>;
template <class Policy>
OptimalControlProblem(Policy, ButcherTableau, Mesh) -> OptimalControlProblem<Policy>;
template <class Policy, Integrator I>
OptimalControlProblem(Policy, I, Mesh, Formulation) -> OptimalControlProblem<Policy>;
template <class Policy>
OptimalControlProblem(Policy, ButcherTableau, Mesh, Formulation) -> OptimalControlProblem<Policy>;

}  // namespace collo
