// SPDX-License-Identifier: MIT
#pragma once
// OptimalControlProblem: a dynamics policy, an integrator and a mesh, plus bounds, constraints
// and costs, transcribed into a sparse NLP by direct collocation.
//
//   collo::OptimalControlProblem problem(CartPole{}, collo::RadauIIA<3>{}, collo::Mesh::fixed(30,
//   2)); problem.fix_initial_state(x0); problem.fix_final_state(xT);
//   problem.bound(collo::var::u(0), -20.0, 20.0);
//   problem.add_cost(collo::ControlEffort(1.0));
//   collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
//
// Variables are named by handles (variables.hpp: var::q(i), var::u(i), var::in<Block>(i)), never
// by their offsets. Components that own variables (a contact model's slacks) declare them as
// blocks, template arguments after the policy: OptimalControlProblem<Policy, Block...>.
//
// The problem is a description; transcribe() (transcription.hpp) builds the NLP (patterns,
// scatter positions) once, and every evaluation afterwards only reads and writes its buffers.
// A component of one's own (a constraint or cost kind collo does not have) is an nlp::Component
// given to add_component(); variable(handle, point) gives the NLP index of each variable it reads.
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
#include "collo/nlp/sparse_nlp.hpp"
#include "collo/solution.hpp"
#include "collo/transcription/defects.hpp"
#include "collo/transcription/differential_defects.hpp"
#include "collo/transcription/dynamics_rows.hpp"
#include "collo/transcription/formulation.hpp"
#include "collo/transcription/forward_dynamics_defects.hpp"
#include "collo/transcription/layout.hpp"
#include "collo/transcription/mesh.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/point_function.hpp"
#include "collo/transcription/point_layout.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

namespace detail {
template <class Z>
using ScalarOf = typename std::decay_t<Z>::Scalar;

/// A vector type whose size is N, or known only at run time (then checked there).
template <class D, int N>
concept SizedFor = D::ColsAtCompileTime == 1 &&
                   (D::SizeAtCompileTime == Eigen::Dynamic || D::SizeAtCompileTime == N);
}  // namespace detail

namespace detail {
template <class B, class... Blocks>
constexpr int block_offset_of() {
  int offset = 0;
  bool found = false;
  ((found = found || std::is_same_v<B, Blocks>, offset += found ? 0 : Blocks::width), ...);
  return found ? offset : -1;
}
}  // namespace detail

/// An optimal control problem: the policy, the integrator's tableau, the mesh, and every
/// bound, constraint, cost and guess, by handle (see the opening comment; docs/tutorial.md).
/// Blocks... are variable blocks components own (e.g. contact::Slacks<S>).
template <class Policy, VariableBlock... Blocks>
class OptimalControlProblem {
  static_assert(DynamicsPolicy<Policy>, COLLO_POLICY_REQUIREMENTS);

 public:
  using Layout = PointLayout<Policy, (0 + ... + Blocks::width)>;  ///< the layout of one point
  static constexpr int nx = Layout::nx;                           ///< states per point
  static constexpr int nu = Layout::nu;                           ///< controls
  /// entries of a collocation point's stage block (with the blocks), as PointLayout orders them;
  /// the differential formulation holds nx fewer in the NLP vector (its xdot, computed from f),
  /// or nq fewer for a second-order policy (its qdd, from the forward dynamics)
  static constexpr int nw = Layout::nw;
  static constexpr int nf = Layout::nf;  ///< forces (second-order policies)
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
        tableau_(std::move(tableau)),
        mesh_(std::move(mesh)),
        formulation_(formulation) {
    COLLO_CHECK_AT(where,
                   formulation == Formulation::lifted || formulation == Formulation::differential,
                   "formulation " << static_cast<int>(formulation)
                                  << " is not a collo::Formulation (expected lifted or "
                                     "differential)");
    layout_.nx = nx;
    // The leading entries of the stage block the differential form does not hold: xdot (nx) of
    // a first-order policy, qdd (nq) of a second-order one.
    layout_.derived_rates = formulation == Formulation::differential ? kDerivedRates : 0;
    layout_.nw = nw - layout_.derived_rates;
    layout_.stages = tableau_.stages;
    layout_.intervals = mesh_.intervals();
    layout_.time_count = mesh_.time_variables();
    const int n = layout_.variables();
    lower_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
    upper_ = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
    for (int i = 0; i < layout_.time_count; ++i) {
      lower_[layout_.time(i)] = mesh_.time_lower();
      upper_[layout_.time(i)] = mesh_.time_upper();
    }
  }

  /// The problem on `mesh` with integrator I's tableau (RadauIIA<K>{}, BackwardEuler{}).
  template <Integrator I>
  OptimalControlProblem(Policy policy, I, Mesh mesh,
                        Formulation formulation = default_formulation<Policy>,
                        std::source_location where = std::source_location::current())
      : OptimalControlProblem(std::move(policy), I::tableau(), std::move(mesh), formulation,
                              where) {}

  /// The dynamics policy.
  const Policy& policy() const { return policy_; }
  /// The integrator's tableau.
  const ButcherTableau& tableau() const { return tableau_; }
  /// The mesh.
  const Mesh& mesh() const { return mesh_; }
  /// How the dynamics enter the NLP (formulation.hpp).
  Formulation formulation() const { return formulation_; }
  /// Where each variable is in the NLP vector.
  const VariableLayout& layout() const { return layout_; }
  /// N.
  int intervals() const { return layout_.intervals; }
  /// K.
  int stages() const { return layout_.stages; }

  // ---------------------------------------------------------------- bounds
  /// Bounds on the states at every point of the given nodes.
  template <class L, class U>
  requires detail::SizedFor<L, nx> && detail::SizedFor<U, nx>
  void bound_states(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                    NodeRange nodes = NodeRange::all(),
                    std::source_location where = std::source_location::current()) {
    check_bounds(lower, upper, nx, "state bounds", where);
    for_points(where, nodes, false, [&](int k) { set_block(layout_.state(k, 0), lower, upper); });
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
    for_points(where, nodes, e >= nx, [&](int k) { set_one(point_variable(k, e), lower, upper); });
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
    check_bounds(lower, upper, nu, "control bounds", where);
    for_points(where, nodes, true,
               [&](int k) { set_block(layout_.stage_entry(k, Layout::u_offset), lower, upper); });
  }
  /// Second-order policies: bounds on the accelerations qdd.
  template <class L, class U>
  requires Layout::second_order && detail::SizedFor<L, Layout::nq> &&
      detail::SizedFor<U, Layout::nq>
  void bound_accelerations(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                           NodeRange nodes = NodeRange::all(),
                           std::source_location where = std::source_location::current()) {
    check_bounds(lower, upper, Layout::nq, "acceleration bounds", where);
    COLLO_CHECK_AT(where, layout_.derived_rates == 0,
                   "bound_accelerations: the differential formulation does not hold qdd as "
                   "variables (it is the forward dynamics M(q)^-1 (-r(q, qd, 0, u, f))); to bound "
                   "it, construct the problem with collo::Formulation::lifted");
    for_points(where, nodes, true, [&](int k) { set_block(layout_.stage(k, 0), lower, upper); });
  }
  /// Second-order policies: bounds on the force variables f.
  template <class L, class U>
  requires Layout::second_order && detail::SizedFor<L, nf> && detail::SizedFor<U, nf>
  void bound_forces(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                    NodeRange nodes = NodeRange::all(),
                    std::source_location where = std::source_location::current()) {
    check_bounds(lower, upper, nf, "force bounds", where);
    for_points(where, nodes, true,
               [&](int k) { set_block(layout_.stage_entry(k, Layout::f_offset), lower, upper); });
  }
  /// Second-order policies: bounds on the auxiliary variables a.
  template <class L, class U>
  requires Layout::second_order && detail::SizedFor<L, Layout::policy_na> &&
      detail::SizedFor<U, Layout::policy_na>
  void bound_auxiliary(const Eigen::MatrixBase<L>& lower, const Eigen::MatrixBase<U>& upper,
                       NodeRange nodes = NodeRange::all(),
                       std::source_location where = std::source_location::current()) {
    check_bounds(lower, upper, Layout::policy_na, "auxiliary bounds", where);
    for_points(where, nodes, true,
               [&](int k) { set_block(layout_.stage_entry(k, Layout::a_offset), lower, upper); });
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
    check_bounds(lower, upper, nx, "final state bounds", where);
    set_block(layout_.state(layout_.points() - 1, 0), lower, upper);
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
  /// Fixes one state at the initial (final) point.
  void fix_initial(Variable state, double value,
                   std::source_location where = std::source_location::current()) {
    fix_at_point(0, state, value, where);
  }
  /// Fixes one state at the final point.
  void fix_final(Variable state, double value,
                 std::source_location where = std::source_location::current()) {
    fix_at_point(layout_.points() - 1, state, value, where);
  }

  // ------------------------------------------------------------ constraints
  /// lower <= g(point) <= upper at every collocation point of `nodes`;
  /// g is called as g(const View<T>& point, Vector<T, M>& out), the whole point (Layout::View).
  template <int M, class G>
  void add_path_constraint(G g, const Vector<double, M>& lower, const Vector<double, M>& upper,
                           NodeRange nodes = NodeRange::all(),
                           std::source_location where = std::source_location::current()) {
    check_bounds(lower, upper, M, "path constraint bounds", where);
    ReadsFunction<G> local{std::move(g), slot_table(all_point_variables())};
    auto set = std::make_shared<nlp::AdBlockSet<nx + nw, M, ReadsFunction<G>>>(std::move(local),
                                                                               lower, upper);
    for_points(where, nodes, true, [&](int k) { set->add(point_inputs(k)); });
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
    const Vector<double, M> lo = as_rows<M>(lower), hi = as_rows<M>(upper);
    check_bounds(lo, hi, M, "path constraint bounds", where);
    const std::array<int, N> at = positions(reads, "path constraint", where);
    using F = detail::PointFunction<N, M, G>;
    auto set =
        std::make_shared<nlp::AdBlockSet<static_cast<int>(N), M, F>>(F{std::move(g)}, lo, hi);
    // A constraint on states alone also holds at the initial point (node 0).
    const bool states_only = std::all_of(at.begin(), at.end(), [](int e) { return e < nx; });
    for_points(where, nodes, !states_only, [&](int k) { set->add(inputs_at(at, k)); });
    add_component(set, "path constraint");
  }

  /// lower <= g(reads...) <= upper at the final point only, for a g of states only (as above).
  template <std::size_t N, class G, class B>
  requires detail::CallableWithReads<G, N>
  void add_final_constraint(const Reads<N>& reads, G g, const B& lower, const B& upper,
                            std::source_location where = std::source_location::current()) {
    constexpr int M = detail::rows_of<B>();
    const Vector<double, M> lo = as_rows<M>(lower), hi = as_rows<M>(upper);
    check_bounds(lo, hi, M, "final constraint bounds", where);
    const std::array<int, N> at = positions(reads, "final constraint", where);
    for (std::size_t i = 0; i < N; ++i)
      COLLO_CHECK_AT(
          where, at[i] < nx,
          "final constraint reads " << reads.variables[i].describe() << " (expected a state)");
    using F = detail::PointFunction<N, M, G>;
    auto set =
        std::make_shared<nlp::AdBlockSet<static_cast<int>(N), M, F>>(F{std::move(g)}, lo, hi);
    set->add(inputs_at(at, layout_.points() - 1));
    add_component(set, "final constraint");
  }

  /// lower <= b(x_0, x_N) <= upper; b is called as b(const Vector<T, nx>& x0, xN, Vector<T, M>&).
  template <int M, class B>
  void add_boundary_constraint(B b, const Vector<double, M>& lower, const Vector<double, M>& upper,
                               std::source_location where = std::source_location::current()) {
    check_bounds(lower, upper, M, "boundary constraint bounds", where);
    auto local = [b = std::move(b)](const auto& z, double, auto& out) {
      using T = detail::ScalarOf<decltype(z)>;
      const Vector<T, nx> x0 = z.template head<nx>(), xN = z.template tail<nx>();
      b(x0, xN, out);
    };
    auto set = std::make_shared<nlp::AdBlockSet<2 * nx, M, decltype(local)>>(local, lower, upper);
    nlp::BlockInputs<2 * nx> in;
    for (int i = 0; i < nx; ++i) {
      in.variable[i] = layout_.state(0, i);
      in.variable[nx + i] = layout_.state(layout_.points() - 1, i);
    }
    set->add(in);
    add_component(set, "boundary constraint");
  }

  // ------------------------------------------------- linear coupling constraints
  /// The NLP index of variable v at point k (0..N*K; stage variables exist from point 1).
  int variable(Variable v, int point,
               std::source_location where = std::source_location::current()) const {
    COLLO_CHECK_AT(
        where, point >= 0 && point < layout_.points(),
        "point " << point << " is out of range (expected 0.." << layout_.points() - 1 << ")");
    const int e = stored_position(v, where);
    COLLO_CHECK_AT(where, e < nx || point > 0,
                   "point 0 has no stage variables (Radau IIA has no "
                   "collocation point at t = 0); asked for "
                       << v.describe());
    return point_variable(point, e);
  }
  /// The NLP indices of the reads at point k.
  template <std::size_t N>
  std::array<int, N> variables(const Reads<N>& reads, int point,
                               std::source_location where = std::source_location::current()) const {
    std::array<int, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = variable(reads.variables[i], point, where);
    return out;
  }

  /// The position of v in the point vector [x, w] (the blocks' entries after the policy's).
  static int position(Variable v, std::source_location where = std::source_location::current()) {
    if (v.part != Part::block) {
      try {
        return Layout::position(v);
      } catch (const Error& e) {
        throw Error(e.reason(), where);
      }
    }
    int offset = -1, width = 0;
    ((v.block == &detail::block_identity<Blocks>
          ? (offset = detail::block_offset_of<Blocks, Blocks...>(), width = Blocks::width)
          : 0),
     ...);
    COLLO_CHECK_AT(where, offset >= 0,
                   v.describe() << " names a block this problem does not declare "
                                   "(declare it as OptimalControlProblem<Policy, Block>)");
    COLLO_CHECK_AT(where, v.index >= 0 && v.index < width,
                   v.describe() << " is out of range (expected 0.." << width - 1 << ")");
    return nx + Layout::block_offset + offset + v.index;
  }

  /// lower <= sum_i c_i z[v_i] + c_T t_N <= upper: one linear row on NLP variables (see
  /// variable_index) and, if final_time_coefficient != 0, the horizon t_N.
  void add_linear_constraint(std::vector<int> variables, std::vector<double> coefficients,
                             double lower, double upper, double final_time_coefficient = 0.0,
                             std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(where, variables.size() == coefficients.size(),
                   "linear constraint has " << variables.size() << " variables and "
                                            << coefficients.size()
                                            << " coefficients (expected equal)");
    COLLO_CHECK_AT(where, !std::isnan(lower) && !std::isnan(upper) && lower <= upper,
                   "linear constraint bounds are [" << lower << ", " << upper
                                                    << "] (expected lower <= upper)");
    for (int v : variables)
      COLLO_CHECK_AT(where, v >= 0 && v < layout_.variables(),
                     "linear constraint names NLP variable " << v << " (expected 0.."
                                                             << layout_.variables() - 1 << ")");
    for (double c : coefficients)
      COLLO_CHECK_AT(where, std::isfinite(c),
                     "linear constraint coefficient " << c << " is not finite");
    if (final_time_coefficient != 0.0) {
      // t_N = v * sum_n scale(n) for one time variable, sum_n scale(n) v_n for per-step ones.
      double constant = 0;
      for (int n = 0; n < intervals(); ++n) {
        const int tv = mesh_.time_variable_of(n);
        if (tv < 0) {
          constant += final_time_coefficient * mesh_.scale(n);
          continue;
        }
        const int var = layout_.time(tv);
        auto it = std::find(variables.begin(), variables.end(), var);
        if (it == variables.end()) {
          variables.push_back(var);
          coefficients.push_back(final_time_coefficient * mesh_.scale(n));
        } else {
          coefficients[it - variables.begin()] += final_time_coefficient * mesh_.scale(n);
        }
      }
      lower -= constant;
      upper -= constant;
    }
    for (std::size_t i = 0; i < variables.size(); ++i)
      for (std::size_t j = i + 1; j < variables.size(); ++j)
        COLLO_CHECK_AT(where, variables[i] != variables[j],
                       "linear constraint names NLP variable " << variables[i] << " twice");
    add_component(std::make_shared<nlp::LinearConstraint>(std::move(variables),
                                                          std::move(coefficients), lower, upper),
                  "linear constraint");
  }

  /// Periodicity with a coordinate map: x_0[first] = x_N[last] for every pair. A symmetric gait
  /// solved over half a cycle maps each leg's states to the other leg's (the dissertation's
  /// eq. 35); the identity pair (i, i) is plain periodicity.
  void add_periodicity(const std::vector<std::pair<Variable, Variable>>& first_last,
                       std::source_location where = std::source_location::current()) {
    const int last_point = layout_.points() - 1;
    for (const auto& [first, last] : first_last) {
      for (const Variable& v : {first, last})
        COLLO_CHECK_AT(where, position(v, where) < nx,
                       "periodicity: " << v.describe() << " is not a state");
      add_linear_constraint({variable(first, 0, where), variable(last, last_point, where)},
                            {1.0, -1.0}, 0.0, 0.0, 0.0, where);
    }
  }

  /// Average rate of a state over the horizon: (x_N[i] - x_0[i]) / t_N in [lower, upper], held
  /// as the linear row x_N[i] - x_0[i] - rate t_N (the dissertation's eq. 34 for the body's
  /// average speed). Needs lower == upper or t_N > 0 (always true here).
  void add_average_rate(Variable state, double rate,
                        std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(where, position(state, where) < nx,
                   "average rate: " << state.describe() << " is not a state");
    COLLO_CHECK_AT(where, std::isfinite(rate), "average rate is " << rate << " (expected finite)");
    add_linear_constraint({variable(state, layout_.points() - 1, where), variable(state, 0, where)},
                          {1.0, -1.0}, 0.0, 0.0, -rate, where);
  }

  /// Controls held constant over each interval (one value per node, as when a model indexes its
  /// inputs by node only): u at every collocation point equals u at the interval's end. A cost
  /// or constraint evaluated at node points then sees every control value there is.
  void piecewise_constant_controls(std::source_location where = std::source_location::current()) {
    for (int n = 0; n < intervals(); ++n)
      for (int p = 1; p < stages(); ++p)
        for (int i = 0; i < nu; ++i)
          add_linear_constraint(
              {layout_.stage_entry(layout_.point(n, p), Layout::u_offset + i),
               layout_.stage_entry(layout_.point(n, stages()), Layout::u_offset + i)},
              {1.0, -1.0}, 0.0, 0.0, 0.0, where);
  }

  /// Stage variable `a` at every collocation point of node `node_a` equals stage variable `b` at
  /// the same collocation point of node `node_b` (nodes 1..N). The dissertation's torque
  /// transition (eq. 36) is a list of these.
  void link(Variable a, int node_a, Variable b, int node_b,
            std::source_location where = std::source_location::current()) {
    for (int node : {node_a, node_b})
      COLLO_CHECK_AT(
          where, node >= 1 && node <= intervals(),
          "link: node " << node << " is out of range (expected 1.." << intervals() << ")");
    for (const Variable& v : {a, b})
      COLLO_CHECK_AT(where, position(v, where) >= nx,
                     "link: " << v.describe() << " is a state (expected a stage variable)");
    for (int p = 1; p <= stages(); ++p)
      add_linear_constraint({variable(a, layout_.point(node_a - 1, p), where),
                             variable(b, layout_.point(node_b - 1, p), where)},
                            {1.0, -1.0}, 0.0, 0.0, 0.0, where);
  }

  // ------------------------------------------------------------------ costs
  /// Adds a cost term (collo/costs/: ControlEffort, IntegralCost, SumCost, TerminalCost,
  /// FinalTime, or one's own): any object with term.attach(problem), which adds components.
  template <class Term>
  void add_cost(const Term& term) requires requires(OptimalControlProblem& p) {
    term.attach(p);
  }
  { term.attach(*this); }

  /// lower <= t_N <= upper. On a variable mesh this is one linear row on the steps (so the steps
  /// can still move, but the horizon is pinned); with a free final time it bounds T.
  void bound_final_time(double lower, double upper,
                        std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(
        where, !std::isnan(lower) && !std::isnan(upper) && lower <= upper,
        "final-time bounds are [" << lower << ", " << upper << "] (expected lower <= upper)");
    COLLO_CHECK_AT(where, lower < std::numeric_limits<double>::infinity() && upper > 0,
                   "final-time bounds are [" << lower << ", " << upper
                                             << "], which no finite horizon t_N > 0 satisfies");
    if (mesh_.kind() == Mesh::Kind::fixed) {
      double T = 0;
      for (int n = 0; n < intervals(); ++n) T += mesh_.scale(n);
      COLLO_CHECK_AT(where, T >= lower - 1e-12 && T <= upper + 1e-12,
                     "the fixed mesh lasts " << T << " s, outside the final-time bounds [" << lower
                                             << ", " << upper << "]");
      return;
    }
    if (mesh_.kind() == Mesh::Kind::free_final_time) {
      lower_[layout_.time(0)] = std::max(lower_[layout_.time(0)], lower);
      upper_[layout_.time(0)] = std::min(upper_[layout_.time(0)], upper);
      return;
    }
    std::vector<int> vars;
    std::vector<double> coef;
    for (int n = 0; n < intervals(); ++n) {
      vars.push_back(layout_.time(mesh_.time_variable_of(n)));
      coef.push_back(mesh_.scale(n));
    }
    add_component(std::make_shared<nlp::LinearConstraint>(vars, coef, lower, upper),
                  "final-time bound");
  }

  // ---------------------------------------------------------- initial guess
  /// Linear interpolation in time between two states; stage variables at the slope (first
  /// order) or zero, clipped into their bounds.
  void guess_linear(const Eigen::VectorXd& x_start, const Eigen::VectorXd& x_end,
                    std::source_location where = std::source_location::current()) {
    COLLO_CHECK_SIZE_AT(where, x_start.size(), nx, "initial-guess start state");
    COLLO_CHECK_SIZE_AT(where, x_end.size(), nx, "initial-guess end state");
    check_finite(x_start, "initial-guess start state", where);
    check_finite(x_end, "initial-guess end state", where);
    guess_ = make_linear_guess(x_start, x_end);
  }
  /// The whole NLP vector (for example Solution::primal of an earlier solve of this problem).
  void set_guess(const Eigen::VectorXd& primal,
                 std::source_location where = std::source_location::current()) {
    COLLO_CHECK_SIZE_AT(where, primal.size(), layout_.variables(), "initial guess");
    check_finite(primal, "initial guess", where);
    guess_ = primal;
  }
  /// Warm start from an earlier solution: its NLP vector if the layout matches, otherwise its
  /// trajectories interpolated linearly in normalised time onto this mesh.
  void set_guess(const Solution& earlier,
                 std::source_location where = std::source_location::current()) {
    if (earlier.primal.size() == layout_.variables() && earlier.intervals == intervals() &&
        earlier.stages == stages()) {
      set_guess(earlier.primal, where);
      return;
    }
    COLLO_CHECK_AT(
        where, earlier.x.cols() == nx && earlier.stage.cols() == nw && earlier.t.size() >= 2,
        "warm-start solution has " << earlier.x.cols() << " states and " << earlier.stage.cols()
                                   << " stage variables (expected " << nx << " and " << nw << ")");
    Eigen::VectorXd z =
        make_linear_guess(earlier.x.row(0).transpose(), earlier.x.bottomRows(1).transpose());
    const Eigen::VectorXd times = nominal_times();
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
    guess_ = z;
  }
  /// True once a guess has been set.
  bool has_guess() const { return guess_.size() > 0; }

  // ------------------------------------------------------------- extension
  /// Adds a component of one's own (a kind of constraint or cost collo does not have): an
  /// nlp::Component whose variables are NLP indices from variable(handle, point). The problem
  /// keeps it as a description; each transcription clones it. `kind` labels its rows in reports.
  void add_component(std::shared_ptr<const nlp::Component> component, const std::string& kind,
                     std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(where, component != nullptr, kind << ": the component is null");
    components_.push_back(std::move(component));
    labels_.push_back(kind + " " + std::to_string(++component_count_[kind]));
  }

  // ---------------------------------------------------------- transcription
  /// The sparse NLP alone, ready for a solver (collo::transcribe(problem) gives it together with
  /// the decoding of its answers, transcription.hpp). Validates bounds and guess and probes the
  /// policy. Defined outside the class, so not inline: an explicit instantiation of the class in
  /// one source file and an `extern template` declaration elsewhere compile a model's derivatives
  /// once (docs/architecture.md, "Compile time").
  nlp::SparseNlp transcribe() const;

  /// Times of every point for an NLP vector z.
  Eigen::VectorXd times_of(const Eigen::VectorXd& z) const {
    return point_times(layout_, mesh_, tableau_, z);
  }

  /// Lower bounds of every NLP variable.
  const Eigen::VectorXd& variable_lower() const { return lower_; }
  /// Upper bounds of every NLP variable.
  const Eigen::VectorXd& variable_upper() const { return upper_; }

 private:
  // A function of the point variables a constraint declares, as an AD block calls it: z holds
  // them in the order of the declaration. It forwards g's own weighted_hessian, if g has one.
  template <class G>
  struct ReadsFunction {
    G g;
    std::array<int, nx + nw> slots;
    template <class Z, class Out>
    void operator()(const Z& z, double, Out& out) const {
      g(Layout::view(z.data(), slots.data()), out);
    }
    template <std::size_t W, std::size_t M, std::size_t P>
    void weighted_hessian(const std::array<double, W>& z, double, const std::array<double, M>& w,
                          std::array<double, P>& h) const requires requires(const G& f) {
      f.weighted_hessian(z, w, h);
    }
    { g.weighted_hessian(z, w, h); }
  };

  template <std::size_t N>
  std::array<int, N> positions(const Reads<N>& reads, const char* what,
                               const std::source_location& where) const {
    std::array<int, N> at{};
    for (std::size_t i = 0; i < N; ++i) {
      at[i] = stored_position(reads.variables[i], where);
      for (std::size_t j = 0; j < i; ++j)
        COLLO_CHECK_AT(where, at[j] != at[i],
                       what << " reads " << reads.variables[i].describe() << " twice");
    }
    return at;
  }
  template <std::size_t N>
  nlp::BlockInputs<static_cast<int>(N)> inputs_at(const std::array<int, N>& at, int k) const {
    nlp::BlockInputs<static_cast<int>(N)> in;
    for (std::size_t i = 0; i < N; ++i) in.variable[i] = point_variable(k, at[i]);
    return in;
  }
  template <int M, class B>
  static Vector<double, M> as_rows(const B& b) {
    if constexpr (std::is_arithmetic_v<B>)
      return Vector<double, M>::Constant(static_cast<double>(b));
    else
      return b;
  }

  // A NaN here is a constraint reading a variable it did not declare (those hold NaN) or a model
  // that is not finite at the guess; either way Ipopt would stop with Invalid_Number_Detected.
  void check_finite_at_guess(const nlp::SparseNlp& nlp) const {
    Eigen::VectorXd g(nlp.constraints());
    nlp.constraint_values(nlp.initial_guess().data(), g.data());
    for (int i = 0; i < g.size(); ++i)
      COLLO_CHECK(std::isfinite(g[i]), nlp.describe_row(i)
                                           << " is " << g[i]
                                           << " at the initial guess (a constraint that reads a "
                                              "variable it did not declare, or not finite there)");
    const double f = nlp.objective(nlp.initial_guess().data());
    COLLO_CHECK(std::isfinite(f), "the objective is " << f << " at the initial guess");
  }

  // The problem's own components, then finalize() and the check at the guess (after the
  // defects and dynamics rows of transcribe()).
  void add_components(nlp::SparseNlp& nlp) const;

  // A member template, so that an explicit instantiation of the class does not instantiate this
  // whole-point fallback (the width of every point variable) for a termwise policy.
  template <class P = Policy>
  std::unique_ptr<nlp::Component> dynamics_component(const VariableLayout& layout) const {
    auto local = [policy = policy_](const auto& z, double, auto& out) {
      using T = detail::ScalarOf<decltype(z)>;
      Layout::template residual<T>(policy, z, out);
    };
    // The residual never reads the auxiliary variables: leave them out of its width.
    constexpr int W = nx + nw - Layout::na;
    using Set = nlp::AdBlockSet<W, Layout::nr, decltype(local)>;
    auto set = std::make_unique<Set>(local, Vector<double, Layout::nr>::Zero(),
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

  static std::array<int, nx + nw> all_point_variables() {
    std::array<int, nx + nw> all{};
    for (int i = 0; i < nx + nw; ++i) all[i] = i;
    return all;
  }
  template <std::size_t R>
  static std::array<int, nx + nw> slot_table(const std::array<int, R>& reads) {
    std::array<int, nx + nw> slots;
    slots.fill(-1);
    for (int i = 0; i < static_cast<int>(R); ++i) {
      COLLO_CHECK(reads[i] >= 0 && reads[i] < nx + nw, "a constraint or cost reads point variable "
                                                           << reads[i] << " (expected 0.."
                                                           << nx + nw - 1 << ")");
      COLLO_CHECK(slots[reads[i]] < 0,
                  "a constraint or cost declares point variable " << reads[i] << " twice");
      slots[reads[i]] = i;
    }
    return slots;
  }

  // The NLP index of entry e of point k's vector [x, w], or -1 for an entry the NLP vector does
  // not hold (xdot in the differential formulation).
  int point_variable(int k, int e) const {
    return e < nx ? layout_.state(k, e) : layout_.stage_entry(k, e - nx);
  }

  // position(v), for a v the NLP vector holds: var::rate(i) of a first-order policy in the
  // differential formulation is f_i(x, u), not a variable, and var::qdd(i) (or var::rate of a
  // qd) of a second-order one is the forward dynamics.
  int stored_position(const Variable& v, const std::source_location& where) const {
    const int e = position(v, where);
    if constexpr (Layout::second_order)
      COLLO_CHECK_AT(where, e < nx || e - nx >= layout_.derived_rates,
                     v.describe() << " is the acceleration qdd_" << e - nx
                                  << ", which the differential formulation does not hold as a "
                                     "variable (it is the forward dynamics M(q)^-1 (-r(q, qd, 0, "
                                     "u, f))); to bound, fix or read it, construct the problem "
                                     "with collo::Formulation::lifted");
    COLLO_CHECK_AT(where, e < nx || e - nx >= layout_.derived_rates,
                   v.describe() << " is the derivative of state " << e - nx
                                << ", which the differential formulation does not hold as a "
                                   "variable (it is f(x, u)); to bound, fix or read it, "
                                   "construct the problem with collo::Formulation::lifted");
    return e;
  }

  nlp::BlockInputs<nx + nw> point_inputs(int k) const {
    nlp::BlockInputs<nx + nw> in;
    for (int i = 0; i < nx; ++i) in.variable[i] = layout_.state(k, i);
    for (int i = 0; i < nw; ++i) {
      // An entry the NLP vector does not hold reads as NaN (a whole-point view never exposes it).
      in.variable[nx + i] = layout_.stage_entry(k, i);
      in.constant[nx + i] = std::numeric_limits<double>::quiet_NaN();
    }
    return in;
  }

  template <class F>
  void for_points(const std::source_location& where, NodeRange nodes, bool collocation_only,
                  F f) const {
    const int last = std::min(nodes.last, intervals());
    COLLO_CHECK_AT(where, nodes.first >= 0 && nodes.first <= last,
                   "node range [" << nodes.first << ", " << nodes.last
                                  << "] is empty or invalid (expected 0 <= first <= last, nodes 0.."
                                  << intervals() << ")");
    for (int k = 0; k < layout_.points(); ++k) {
      const int node = layout_.node_of(k);
      if (node < nodes.first || node > last) continue;
      if (collocation_only && k == 0) continue;
      f(k);
    }
  }

  void set_one(int var, double lower, double upper) {
    lower_[var] = lower;
    upper_[var] = upper;
  }

  void set_block(int first, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    lower_.segment(first, lower.size()) = lower;
    upper_.segment(first, upper.size()) = upper;
  }

  void fix_at_point(int point, Variable state, double value, const std::source_location& where) {
    const int e = position(state, where);
    COLLO_CHECK_AT(where, e < nx,
                   "fix_initial or fix_final: " << state.describe() << " is not a state");
    COLLO_CHECK_AT(
        where, std::isfinite(value),
        "fixed value of " << state.describe() << " is " << value << " (expected finite)");
    set_one(point_variable(point, e), value, value);
  }

  static void check_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int size,
                           const char* what, const std::source_location& where) {
    COLLO_CHECK_SIZE_AT(where, lower.size(), size, what << " (lower)");
    COLLO_CHECK_SIZE_AT(where, upper.size(), size, what << " (upper)");
    for (int i = 0; i < size; ++i) {
      COLLO_CHECK_AT(where, !std::isnan(lower[i]) && !std::isnan(upper[i]),
                     what << ": component " << i << " is NaN (expected a number or +-infinity)");
      COLLO_CHECK_AT(where, lower[i] <= upper[i],
                     what << ": component " << i << " has lower bound " << lower[i]
                          << " above upper bound " << upper[i]);
      COLLO_CHECK_AT(where,
                     lower[i] < std::numeric_limits<double>::infinity() &&
                         upper[i] > -std::numeric_limits<double>::infinity(),
                     what << ": component " << i << " has bounds [" << lower[i] << ", " << upper[i]
                          << "] that no finite value satisfies");
    }
  }

  static void check_finite(const Eigen::VectorXd& v, const char* what,
                           const std::source_location& where) {
    for (int i = 0; i < v.size(); ++i)
      COLLO_CHECK_AT(where, std::isfinite(v[i]),
                     what << ": entry " << i << " is " << v[i] << " (expected a finite value)");
  }

  double clip(int var, double value) const { return std::clamp(value, lower_[var], upper_[var]); }

  // A point of a state block: the fixed value if fixed, else the midpoint of finite bounds, else
  // the finite bound, else 0.
  Eigen::VectorXd endpoint_guess(int point) const {
    Eigen::VectorXd x(nx);
    for (int i = 0; i < nx; ++i) {
      const double lo = lower_[layout_.state(point, i)], hi = upper_[layout_.state(point, i)];
      x[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi)
             : std::isfinite(lo)                    ? lo
             : std::isfinite(hi)                    ? hi
                                                    : 0.0;
    }
    return x;
  }

  Eigen::VectorXd nominal_times() const {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(layout_.variables());
    for (int i = 0; i < layout_.time_count; ++i) z[layout_.time(i)] = mesh_.time_guess();
    return times_of(z);
  }

  Eigen::VectorXd default_guess() const {
    return make_linear_guess(endpoint_guess(0), endpoint_guess(layout_.points() - 1));
  }

  Eigen::VectorXd make_linear_guess(const Eigen::VectorXd& x_start,
                                    const Eigen::VectorXd& x_end) const {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(layout_.variables());
    for (int i = 0; i < layout_.time_count; ++i)
      z[layout_.time(i)] = clip(layout_.time(i), mesh_.time_guess());
    const Eigen::VectorXd t = times_of(z);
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

  // Evaluates the policy once at the guess with NaN-filled outputs, so "forgot to write r[3]" or
  // a model that is not finite at the start is reported clearly rather than as a solver failure.
  void probe_policy(const Eigen::VectorXd& z) const {
    for (int i = 0; i < layout_.variables(); ++i) {
      COLLO_CHECK(!std::isnan(lower_[i]) && !std::isnan(upper_[i]),
                  "variable " << i << " has a NaN bound");
      COLLO_CHECK(std::isfinite(z[i]),
                  "initial guess: entry " << i << " is " << z[i] << " (expected a finite value)");
    }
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

  static constexpr int kDerivedRates = [] {
    if constexpr (Layout::second_order)
      return Layout::nq;
    else
      return nx;
  }();

  Policy policy_;
  ButcherTableau tableau_;
  Mesh mesh_;
  Formulation formulation_;
  VariableLayout layout_;
  Eigen::VectorXd lower_, upper_, guess_;
  // Descriptions only: transcribe() clones them, so each NLP owns its scatter positions.
  std::vector<std::shared_ptr<const nlp::Component>> components_;
  std::vector<std::string> labels_;
  std::map<std::string, int> component_count_;
};

template <class Policy, VariableBlock... Blocks>
nlp::SparseNlp OptimalControlProblem<Policy, Blocks...>::transcribe() const {
  nlp::SparseNlp nlp(layout_.variables());
  for (int i = 0; i < layout_.variables(); ++i) {
    nlp.variable_lower()[i] = std::max(lower_[i], -nlp::SparseNlp::kInfinity);
    nlp.variable_upper()[i] = std::min(upper_[i], nlp::SparseNlp::kInfinity);
  }
  nlp.initial_guess() = has_guess() ? guess_ : default_guess();
  probe_policy(nlp.initial_guess());

  if constexpr (!Layout::second_order) {
    if (formulation_ == Formulation::differential) {
      nlp.add(std::make_unique<detail::DifferentialDefects<Policy>>(
                  policy_, layout_, tableau_, mesh_,
                  [this](int point, int i) {
                    return layout_.stage_entry(point, Layout::u_offset + i);
                  }),
              "collocation defects");
      add_components(nlp);
      return nlp;
    }
  } else {
    if (formulation_ == Formulation::differential) {
      // z = (q, qd, u, f) at a collocation point: q and qd are its states. qdd's derivatives
      // come from the lifted form's residual rows, on a layout of one point.
      const VariableLayout one = detail::residual_point_layout(nx, nw);
      detail::ResidualOracle residual(residual_rows(one), one, Layout::nq, nu, nf);
      nlp.add(std::make_unique<detail::ForwardDynamicsDefects<Policy>>(
                  policy_, layout_, tableau_, mesh_,
                  [this](int point, int c) {
                    return c < nx ? layout_.state(point, c)
                                  : layout_.stage_entry(point, Layout::u_offset + c - nx);
                  },
                  std::move(residual)),
              "collocation defects");
      add_components(nlp);
      return nlp;
    }
  }
  nlp.add(std::make_unique<detail::CollocationDefects>(
              layout_, tableau_, mesh_,
              [this](int point, int i) {
                const auto src = Layout::derivative_of_state(i);
                return src.block == PointBlock::state ? layout_.state(point, src.offset)
                                                      : layout_.stage(point, src.offset);
              }),
          "collocation defects");
  nlp.add(residual_rows(layout_), "dynamics");
  add_components(nlp);
  return nlp;
}

template <class Policy, VariableBlock... Blocks>
void OptimalControlProblem<Policy, Blocks...>::add_components(nlp::SparseNlp& nlp) const {
  for (std::size_t i = 0; i < components_.size(); ++i) nlp.add(components_[i]->clone(), labels_[i]);
  nlp.finalize();
  check_finite_at_guess(nlp);
}

template <class Policy, Integrator I>
OptimalControlProblem(Policy, I, Mesh) -> OptimalControlProblem<Policy>;
template <class Policy>
OptimalControlProblem(Policy, ButcherTableau, Mesh) -> OptimalControlProblem<Policy>;
template <class Policy, Integrator I>
OptimalControlProblem(Policy, I, Mesh, Formulation) -> OptimalControlProblem<Policy>;
template <class Policy>
OptimalControlProblem(Policy, ButcherTableau, Mesh, Formulation) -> OptimalControlProblem<Policy>;

}  // namespace collo
