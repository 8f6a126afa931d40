// SPDX-License-Identifier: MIT
#pragma once
// OptimalControlProblem: a dynamics policy, an integrator and a mesh, plus bounds, constraints
// and costs, transcribed into a sparse NLP by direct collocation.
//
//   collo::OptimalControlProblem problem(CartPole{}, collo::RadauIIA<3>{}, collo::Mesh::fixed(30,
//   2)); problem.fix_initial_state(x0); problem.fix_final_state(xT); problem.bound_states(x_min,
//   x_max); problem.bound_controls(u_min, u_max); problem.add_cost(collo::ControlEffort(1.0));
//   collo::Solution s = collo::solve(problem, collo::IpoptOptions{});
//
// The problem is a description; transcribe() builds the NLP (patterns, scatter positions) once and
// every evaluation afterwards only reads and writes preallocated buffers.
//
// WARNINGS
// 1. A later bound call on the same variables replaces the earlier one; it does not intersect.
// 2. Path constraints and integrand costs are evaluated at the collocation points (nodes 1..N),
//    where controls exist; the initial point is constrained by bounds and boundary constraints.
// 3. A callable given to add_path_constraint etc. must be generic over the scalar (an `auto`
//    parameter or a member template): it is called with double, Jet and nested Jet. It receives
//    a PointView (parts x, u and, for second-order policies, q, qd, qdd, f, a), indexed like
//    vectors; entries a constraint did not declare in `reads` read as NaN.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "collo/error.hpp"
#include "collo/integrators/integrator.hpp"
#include "collo/integrators/radau_iia.hpp"
#include "collo/model/policy.hpp"
#include "collo/nlp/ad_block_set.hpp"
#include "collo/nlp/sparse_nlp.hpp"
#include "collo/solution.hpp"
#include "collo/transcription/defects.hpp"
#include "collo/transcription/dynamics_rows.hpp"
#include "collo/transcription/layout.hpp"
#include "collo/transcription/mesh.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/point_layout.hpp"

namespace collo {

namespace detail {
/// A constant cost (final time on a fixed mesh) or a linear one (final time otherwise).
class LinearCost final : public nlp::Component {
 public:
  LinearCost(std::vector<int> variables, std::vector<double> coefficients, double constant)
      : variables_(std::move(variables)),
        coefficients_(std::move(coefficients)),
        constant_(constant) {}
  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<LinearCost>(*this);
  }
  int rows() const override { return 0; }
  bool is_cost() const override { return true; }
  void row_bounds(double*, double*) const override {}
  void structure(int, nlp::JacobianPattern&, nlp::HessianPattern&) override {}
  void values(const double* x, double* f) const override {
    double sum = constant_;
    for (std::size_t i = 0; i < variables_.size(); ++i) sum += coefficients_[i] * x[variables_[i]];
    *f += sum;
  }
  void first_derivatives(const double*, double* grad) override {
    for (std::size_t i = 0; i < variables_.size(); ++i) grad[variables_[i]] += coefficients_[i];
  }
  void add_hessian(const double*, double, const double*, double*) override {}

 private:
  std::vector<int> variables_;
  std::vector<double> coefficients_;
  double constant_;
};

template <class Z>
using ScalarOf = typename std::decay_t<Z>::Scalar;

/// One linear row lower <= sum_i c_i x_i <= upper.
class LinearConstraint final : public nlp::Component {
 public:
  LinearConstraint(std::vector<int> variables, std::vector<double> coefficients, double lower,
                   double upper)
      : variables_(std::move(variables)),
        coefficients_(std::move(coefficients)),
        lower_(lower),
        upper_(upper) {}
  std::unique_ptr<nlp::Component> clone() const override {
    return std::make_unique<LinearConstraint>(*this);
  }
  int rows() const override { return 1; }
  bool is_cost() const override { return false; }
  void row_bounds(double* lower, double* upper) const override {
    *lower = lower_;
    *upper = upper_;
  }
  void structure(int first_row, nlp::JacobianPattern& jacobian, nlp::HessianPattern&) override {
    row_ = first_row;
    start_ = jacobian.size();
    for (int v : variables_) jacobian.add(first_row, v);
  }
  void values(const double* x, double* g) const override {
    double sum = 0;
    for (std::size_t i = 0; i < variables_.size(); ++i) sum += coefficients_[i] * x[variables_[i]];
    g[row_] = sum;
  }
  void first_derivatives(const double*, double* values) override {
    std::copy(coefficients_.begin(), coefficients_.end(), values + start_);
  }
  void add_hessian(const double*, double, const double*, double*) override {}

 private:
  std::vector<int> variables_;
  std::vector<double> coefficients_;
  double lower_, upper_;
  int row_ = 0, start_ = 0;
};
}  // namespace detail

template <class Policy>
class OptimalControlProblem {
  static_assert(DynamicsPolicy<Policy>, COLLO_POLICY_REQUIREMENTS);

 public:
  using Layout = PointLayout<Policy>;
  static constexpr int nx = Layout::nx;
  static constexpr int nu = Layout::nu;
  static constexpr int nw = Layout::nw;
  static constexpr int nf = Layout::nf;
  template <class T>
  using Point = typename Layout::template Point<T>;

  OptimalControlProblem(Policy policy, ButcherTableau tableau, Mesh mesh)
      : policy_(std::move(policy)), tableau_(std::move(tableau)), mesh_(std::move(mesh)) {
    layout_.nx = nx;
    layout_.nw = nw;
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

  template <Integrator I>
  OptimalControlProblem(Policy policy, I, Mesh mesh)
      : OptimalControlProblem(std::move(policy), I::tableau(), std::move(mesh)) {}

  const Policy& policy() const { return policy_; }
  const ButcherTableau& tableau() const { return tableau_; }
  const Mesh& mesh() const { return mesh_; }
  const VariableLayout& layout() const { return layout_; }
  int intervals() const { return layout_.intervals; }
  int stages() const { return layout_.stages; }

  // ---------------------------------------------------------------- bounds
  /// Bounds on the states at every point of the given nodes.
  void bound_states(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                    NodeRange nodes = NodeRange::all()) {
    check_bounds(lower, upper, nx, "state bounds");
    for_points(nodes, false, [&](int k) { set_block(layout_.state(k, 0), lower, upper); });
  }
  /// Bounds on one state component at every point of the given nodes.
  void bound_state(int i, double lower, double upper, NodeRange nodes = NodeRange::all()) {
    check_component(i, nx, "state");
    check_bounds(Eigen::VectorXd::Constant(1, lower), Eigen::VectorXd::Constant(1, upper), 1,
                 "state bound");
    for_points(nodes, false, [&](int k) { set_one(layout_.state(k, i), lower, upper); });
  }
  /// Bounds on one stage variable (PointIndex position minus nx) at the collocation points.
  void bound_stage_variable(int i, double lower, double upper, NodeRange nodes = NodeRange::all()) {
    check_component(i, nw, "stage variable");
    check_bounds(Eigen::VectorXd::Constant(1, lower), Eigen::VectorXd::Constant(1, upper), 1,
                 "stage variable bound");
    for_points(nodes, true, [&](int k) { set_one(layout_.stage(k, i), lower, upper); });
  }
  void bound_control(int i, double lower, double upper, NodeRange nodes = NodeRange::all()) {
    check_component(i, nu, "control");
    bound_stage_variable(Layout::u_offset + i, lower, upper, nodes);
  }
  void bound_force(int i, double lower, double upper,
                   NodeRange nodes = NodeRange::all()) requires Layout::second_order {
    check_component(i, nf, "force");
    bound_stage_variable(Layout::f_offset + i, lower, upper, nodes);
  }
  void bound_auxiliary(int i, double lower, double upper,
                       NodeRange nodes = NodeRange::all()) requires Layout::second_order {
    check_component(i, Layout::na, "auxiliary variable");
    bound_stage_variable(Layout::a_offset + i, lower, upper, nodes);
  }

  /// Bounds on the controls at every collocation point of the given nodes.
  void bound_controls(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                      NodeRange nodes = NodeRange::all()) {
    check_bounds(lower, upper, nu, "control bounds");
    for_points(nodes, true,
               [&](int k) { set_block(layout_.stage(k, Layout::u_offset), lower, upper); });
  }
  /// Second-order policies: bounds on the accelerations qdd.
  void bound_accelerations(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           NodeRange nodes = NodeRange::all()) requires Layout::second_order {
    check_bounds(lower, upper, Layout::nq, "acceleration bounds");
    for_points(nodes, true, [&](int k) { set_block(layout_.stage(k, 0), lower, upper); });
  }
  /// Second-order policies: bounds on the force variables f.
  void bound_forces(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                    NodeRange nodes = NodeRange::all()) requires Layout::second_order {
    check_bounds(lower, upper, nf, "force bounds");
    for_points(nodes, true,
               [&](int k) { set_block(layout_.stage(k, Layout::f_offset), lower, upper); });
  }
  /// Second-order policies: bounds on the auxiliary variables a.
  void bound_auxiliary(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                       NodeRange nodes = NodeRange::all()) requires Layout::second_order {
    check_bounds(lower, upper, Layout::na, "auxiliary bounds");
    for_points(nodes, true,
               [&](int k) { set_block(layout_.stage(k, Layout::a_offset), lower, upper); });
  }
  void bound_initial_state(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    bound_states(lower, upper, NodeRange::only(0));
  }
  void bound_final_state(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    check_bounds(lower, upper, nx, "final state bounds");
    set_block(layout_.state(layout_.points() - 1, 0), lower, upper);
  }
  void fix_initial_state(const Eigen::VectorXd& x0) { bound_initial_state(x0, x0); }
  void fix_final_state(const Eigen::VectorXd& xN) { bound_final_state(xN, xN); }
  /// Fixes one component of the initial (final) state.
  void fix_initial_state(int component, double value) { fix_component(0, component, value); }
  void fix_final_state(int component, double value) {
    fix_component(layout_.points() - 1, component, value);
  }

  // ------------------------------------------------------------ constraints
  /// lower <= g(point) <= upper at every collocation point of `nodes`;
  /// g is called as g(const PointView<T>&, Vector<T, M>&).
  template <int M, class G>
  void add_path_constraint(G g, const Vector<double, M>& lower, const Vector<double, M>& upper,
                           NodeRange nodes = NodeRange::all()) {
    add_path_constraint<M>(std::move(g), lower, upper, all_point_variables(), nodes);
  }

  /// As above, for a g that reads only the point variables `reads` (positions in [x, w], see
  /// PointIndex): it is differentiated with their width W instead of the whole point's. g still
  /// receives a whole Point<T>; the entries it does not declare hold NaN, so reading one shows as
  /// a non-finite value, which transcribe() reports. A g that reads states only is also imposed at
  /// node 0. A g that knows its structure may also provide
  ///   g.weighted_hessian(z, w, h)   z: std::array<double, W> (the reads, in order),
  ///                                 w: std::array<double, M>, h: std::array<double, W (W+1)/2>
  /// writing the Hessian of sum_m w_m g_m packed as HessianJet<W> packs it; it replaces the AD
  /// Hessian, which it must equal (collo::contact's rows do this).
  template <int M, std::size_t W, class G>
  void add_path_constraint(G g, const Vector<double, M>& lower, const Vector<double, M>& upper,
                           const std::array<int, W>& reads, NodeRange nodes = NodeRange::all()) {
    check_bounds(lower, upper, M, "path constraint bounds");
    for (int i = 0; i < static_cast<int>(W); ++i)
      COLLO_CHECK(reads[i] >= 0 && reads[i] < nx + nw, "path constraint reads point variable "
                                                           << reads[i] << " (expected 0.."
                                                           << nx + nw - 1 << ")");
    ReadsFunction<G> local{std::move(g), slot_table(reads)};
    auto set = std::make_shared<nlp::AdBlockSet<static_cast<int>(W), M, ReadsFunction<G>>>(
        std::move(local), lower, upper);
    // A constraint on states alone also holds at the initial point (node 0).
    const bool states_only = std::all_of(reads.begin(), reads.end(), [](int e) { return e < nx; });
    for_points(nodes, !states_only, [&](int k) {
      nlp::BlockInputs<static_cast<int>(W)> in;
      for (int i = 0; i < static_cast<int>(W); ++i) in.variable[i] = point_variable(k, reads[i]);
      set->add(in);
    });
    add_component(set, "path constraint");
  }

  /// lower <= g(point) <= upper at the final point only, for a g that reads only the states
  /// `reads` (positions in x); g receives a whole Point<T> as in add_path_constraint.
  template <int M, std::size_t W, class G>
  void add_final_constraint(G g, const Vector<double, M>& lower, const Vector<double, M>& upper,
                            const std::array<int, W>& reads) {
    check_bounds(lower, upper, M, "final constraint bounds");
    for (int i = 0; i < static_cast<int>(W); ++i)
      COLLO_CHECK(reads[i] >= 0 && reads[i] < nx, "final constraint reads point variable "
                                                      << reads[i] << " (expected a state, 0.."
                                                      << nx - 1 << ")");
    auto local = [g = std::move(g), slots = slot_table(reads)](const auto& z, double, auto& out) {
      g(Layout::view(z.data(), slots.data()), out);
    };
    auto set = std::make_shared<nlp::AdBlockSet<static_cast<int>(W), M, decltype(local)>>(
        local, lower, upper);
    nlp::BlockInputs<static_cast<int>(W)> in;
    for (int i = 0; i < static_cast<int>(W); ++i)
      in.variable[i] = point_variable(layout_.points() - 1, reads[i]);
    set->add(in);
    add_component(set, "final constraint");
  }

  /// lower <= b(x_0, x_N) <= upper; b is called as b(const Vector<T, nx>& x0, xN, Vector<T, M>&).
  template <int M, class B>
  void add_boundary_constraint(B b, const Vector<double, M>& lower,
                               const Vector<double, M>& upper) {
    check_bounds(lower, upper, M, "boundary constraint bounds");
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
  /// NLP index of point variable `e` (a PointIndex position in [x, w]) at point k (0..N*K).
  int variable_index(int point, int e) const {
    COLLO_CHECK(point >= 0 && point < layout_.points(), "point " << point
                                                                 << " is out of range (expected 0.."
                                                                 << layout_.points() - 1 << ")");
    COLLO_CHECK(e >= 0 && e < nx + nw,
                "point variable " << e << " is out of range (expected 0.." << nx + nw - 1 << ")");
    COLLO_CHECK(e < nx || point > 0,
                "point 0 has no stage variables (Radau IIA has no "
                "collocation point at t = 0); asked for point variable "
                    << e);
    return point_variable(point, e);
  }

  /// lower <= sum_i c_i z[v_i] + c_T t_N <= upper: one linear row on NLP variables (see
  /// variable_index) and, if final_time_coefficient != 0, the horizon t_N.
  void add_linear_constraint(std::vector<int> variables, std::vector<double> coefficients,
                             double lower, double upper, double final_time_coefficient = 0.0) {
    COLLO_CHECK(variables.size() == coefficients.size(),
                "linear constraint has " << variables.size() << " variables and "
                                         << coefficients.size()
                                         << " coefficients (expected equal)");
    COLLO_CHECK(!std::isnan(lower) && !std::isnan(upper) && lower <= upper,
                "linear constraint bounds are [" << lower << ", " << upper
                                                 << "] (expected lower <= upper)");
    for (int v : variables)
      COLLO_CHECK(v >= 0 && v < layout_.variables(), "linear constraint names NLP variable "
                                                         << v << " (expected 0.."
                                                         << layout_.variables() - 1 << ")");
    for (double c : coefficients)
      COLLO_CHECK(std::isfinite(c), "linear constraint coefficient " << c << " is not finite");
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
        COLLO_CHECK(variables[i] != variables[j],
                    "linear constraint names NLP variable " << variables[i] << " twice");
    add_component(std::make_shared<detail::LinearConstraint>(std::move(variables),
                                                             std::move(coefficients), lower, upper),
                  "linear constraint");
  }

  /// Periodicity with a coordinate map: x_0[first] = x_N[last] for every pair. A symmetric gait
  /// solved over half a cycle maps each leg's states to the other leg's (the dissertation's
  /// eq. 35); the identity pair (i, i) is plain periodicity.
  void add_periodicity(const std::vector<std::pair<int, int>>& first_last) {
    const int last_point = layout_.points() - 1;
    for (const auto& [first, last] : first_last) {
      check_component(first, nx, "periodicity: state");
      check_component(last, nx, "periodicity: state");
      add_linear_constraint({layout_.state(0, first), layout_.state(last_point, last)}, {1.0, -1.0},
                            0.0, 0.0);
    }
  }

  /// Average rate of a state over the horizon: (x_N[i] - x_0[i]) / t_N in [lower, upper], held
  /// as the linear row x_N[i] - x_0[i] - rate t_N (the dissertation's eq. 34 for the body's
  /// average speed). Needs lower == upper or t_N > 0 (always true here).
  void add_average_rate(int state, double rate) {
    check_component(state, nx, "average rate: state");
    COLLO_CHECK(std::isfinite(rate), "average rate is " << rate << " (expected finite)");
    add_linear_constraint({layout_.state(layout_.points() - 1, state), layout_.state(0, state)},
                          {1.0, -1.0}, 0.0, 0.0, -rate);
  }

  /// Controls held constant over each interval (one value per node, as when a model indexes its
  /// inputs by node only): u at every collocation point equals u at the interval's end. A cost
  /// or constraint evaluated at node points then sees every control value there is.
  void piecewise_constant_controls() {
    for (int n = 0; n < intervals(); ++n)
      for (int p = 1; p < stages(); ++p)
        for (int i = 0; i < nu; ++i)
          add_linear_constraint({layout_.stage(layout_.point(n, p), Layout::u_offset + i),
                                 layout_.stage(layout_.point(n, stages()), Layout::u_offset + i)},
                                {1.0, -1.0}, 0.0, 0.0);
  }

  /// Stage variable `a` at every collocation point of node `node_a` equals stage variable `b` at
  /// the same collocation point of node `node_b` (nodes 1..N; stage positions as for
  /// bound_stage_variable). The dissertation's torque transition (eq. 36) is a list of these.
  void link_stage_variables(int node_a, int a, int node_b, int b) {
    for (int node : {node_a, node_b})
      COLLO_CHECK(node >= 1 && node <= intervals(), "stage link: node "
                                                        << node << " is out of range (expected 1.."
                                                        << intervals() << ")");
    check_component(a, nw, "stage link: stage variable");
    check_component(b, nw, "stage link: stage variable");
    for (int p = 1; p <= stages(); ++p)
      add_linear_constraint({layout_.stage(layout_.point(node_a - 1, p), a),
                             layout_.stage(layout_.point(node_b - 1, p), b)},
                            {1.0, -1.0}, 0.0, 0.0);
  }

  // ------------------------------------------------------------------ costs
  /// Integral over the horizon of L(point) by the integrator's quadrature:
  /// sum_n h_n sum_j b_j L(point(n, j)). L is called as L(const Point<T>&) and returns T.
  enum class Quadrature {
    integrator,   ///< sum_n h_n sum_j b_j L(n, j): the integrator's own quadrature
    node_points,  ///< sum_n h_n L(n, K): interval ends only (the dissertation's eqs. 29-30)
  };

  template <class L>
  void add_integral_cost(L integrand, Quadrature quadrature = Quadrature::integrator) {
    add_integral_cost(std::move(integrand), all_point_variables(), quadrature);
  }

  /// As above, for an integrand that reads only the point variables `reads` (see
  /// add_path_constraint): differentiated with their width, not the whole point's.
  template <class L, std::size_t R>
  void add_integral_cost(L integrand, const std::array<int, R>& reads,
                         Quadrature quadrature = Quadrature::integrator) {
    constexpr int W = static_cast<int>(R) + 1;  // the reads and the step variable
    for (int i = 0; i < static_cast<int>(R); ++i)
      COLLO_CHECK(reads[i] >= 0 && reads[i] < nx + nw, "integral cost reads point variable "
                                                           << reads[i] << " (expected 0.."
                                                           << nx + nw - 1 << ")");
    auto local = [L_ = std::move(integrand), slots = slot_table(reads)](const auto& z,
                                                                        double weight, auto& out) {
      out[0] = weight * z[W - 1] * L_(Layout::view(z.data(), slots.data()));
    };
    auto set = std::make_shared<nlp::AdBlockSet<W, 1, decltype(local)>>(
        nlp::AdBlockSet<W, 1, decltype(local)>::cost(local));
    for (int n = 0; n < intervals(); ++n)
      for (int j = 1; j <= stages(); ++j) {
        if (quadrature == Quadrature::node_points && j != stages()) continue;
        const int k = layout_.point(n, j);
        nlp::BlockInputs<W> in;
        for (int i = 0; i < static_cast<int>(R); ++i) in.variable[i] = point_variable(k, reads[i]);
        const int tv = mesh_.time_variable_of(n);
        in.variable[W - 1] = tv >= 0 ? layout_.time(tv) : -1;
        in.constant[W - 1] = 1.0;
        in.parameter =
            mesh_.scale(n) * (quadrature == Quadrature::node_points ? 1.0 : tableau_.b[j - 1]);
        set->add(in);
      }
    add_component(set, "integral cost");
  }

  /// weight * sum of L(point) over the collocation points (all, or the interval ends only), for a
  /// penalty that is a sum of variables rather than an integral (the dissertation's eq. 29).
  /// L reads only the point variables `reads`, like add_path_constraint.
  template <std::size_t W, class L>
  void add_sum_cost(L term, double weight, const std::array<int, W>& reads,
                    bool interval_ends_only = false) {
    COLLO_CHECK(std::isfinite(weight), "sum cost weight is " << weight << " (expected finite)");
    auto local = [L_ = std::move(term), slots = slot_table(reads)](const auto& z, double w,
                                                                   auto& out) {
      out[0] = w * L_(Layout::view(z.data(), slots.data()));
    };
    auto set = std::make_shared<nlp::AdBlockSet<static_cast<int>(W), 1, decltype(local)>>(
        nlp::AdBlockSet<static_cast<int>(W), 1, decltype(local)>::cost(local));
    for (int k = 1; k < layout_.points(); ++k) {
      if (interval_ends_only && (k - 1) % stages() != stages() - 1) continue;
      nlp::BlockInputs<static_cast<int>(W)> in;
      for (int i = 0; i < static_cast<int>(W); ++i) in.variable[i] = point_variable(k, reads[i]);
      in.parameter = weight;
      set->add(in);
    }
    add_component(set, "sum cost");
  }

  /// phi(x_N), called as phi(const Vector<T, nx>&) returning T.
  template <class Phi>
  void add_terminal_cost(Phi phi) {
    auto local = [phi = std::move(phi)](const auto& z, double, auto& out) { out[0] = phi(z); };
    auto set = std::make_shared<nlp::AdBlockSet<nx, 1, decltype(local)>>(
        nlp::AdBlockSet<nx, 1, decltype(local)>::cost(local));
    nlp::BlockInputs<nx> in;
    for (int i = 0; i < nx; ++i) in.variable[i] = layout_.state(layout_.points() - 1, i);
    set->add(in);
    add_component(set, "terminal cost");
  }

  /// weight * t_N (on a fixed mesh a constant).
  void add_final_time_cost(double weight = 1.0) {
    COLLO_CHECK(std::isfinite(weight),
                "final-time cost weight is " << weight << " (expected finite)");
    std::vector<int> vars;
    std::vector<double> coef;
    double constant = 0;
    for (int n = 0; n < intervals(); ++n) {
      const int tv = mesh_.time_variable_of(n);
      if (tv < 0) {
        constant += weight * mesh_.scale(n);
      } else if (mesh_.kind() == Mesh::Kind::variable) {
        vars.push_back(layout_.time(tv));
        coef.push_back(weight * mesh_.scale(n));
      }
    }
    if (mesh_.kind() == Mesh::Kind::free_final_time) {
      vars.push_back(layout_.time(0));
      coef.push_back(weight);
    }
    add_component(std::make_shared<detail::LinearCost>(vars, coef, constant), "final-time cost");
  }

  /// lower <= t_N <= upper. On a variable mesh this is one linear row on the steps (so the steps
  /// can still move, but the horizon is pinned); with a free final time it bounds T.
  void bound_final_time(double lower, double upper) {
    COLLO_CHECK(
        !std::isnan(lower) && !std::isnan(upper) && lower <= upper,
        "final-time bounds are [" << lower << ", " << upper << "] (expected lower <= upper)");
    if (mesh_.kind() == Mesh::Kind::fixed) {
      double T = 0;
      for (int n = 0; n < intervals(); ++n) T += mesh_.scale(n);
      COLLO_CHECK(T >= lower - 1e-12 && T <= upper + 1e-12,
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
    add_component(std::make_shared<detail::LinearConstraint>(vars, coef, lower, upper),
                  "final-time bound");
  }

  /// A cost term type (collo/costs/) attaches itself: term.attach(problem).
  template <class Term>
  void add_cost(const Term& term) {
    term.attach(*this);
  }

  // ---------------------------------------------------------- initial guess
  /// Linear interpolation in time between two states; stage variables at the slope (first
  /// order) or zero, clipped into their bounds.
  void guess_linear(const Eigen::VectorXd& x_start, const Eigen::VectorXd& x_end) {
    COLLO_CHECK_SIZE(x_start.size(), nx, "initial-guess start state");
    COLLO_CHECK_SIZE(x_end.size(), nx, "initial-guess end state");
    check_finite(x_start, "initial-guess start state");
    check_finite(x_end, "initial-guess end state");
    guess_ = make_linear_guess(x_start, x_end);
  }
  /// The whole NLP vector (for example Solution::primal of an earlier solve of this problem).
  void set_guess(const Eigen::VectorXd& primal) {
    COLLO_CHECK_SIZE(primal.size(), layout_.variables(), "initial guess");
    check_finite(primal, "initial guess");
    guess_ = primal;
  }
  /// Warm start from an earlier solution: its NLP vector if the layout matches, otherwise its
  /// trajectories interpolated linearly in normalised time onto this mesh.
  void set_guess(const Solution& earlier) {
    if (earlier.primal.size() == layout_.variables() && earlier.intervals == intervals() &&
        earlier.stages == stages()) {
      set_guess(earlier.primal);
      return;
    }
    COLLO_CHECK(earlier.x.cols() == nx && earlier.stage.cols() == nw && earlier.t.size() >= 2,
                "warm-start solution has " << earlier.x.cols() << " states and "
                                           << earlier.stage.cols() << " stage variables (expected "
                                           << nx << " and " << nw << ")");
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
          z[layout_.stage(k, i)] = (1 - a) * earlier.stage(j, i) + a * earlier.stage(j + 1, i);
    }
    guess_ = z;
  }
  bool has_guess() const { return guess_.size() > 0; }

  // ---------------------------------------------------------- transcription
  /// The sparse NLP, ready for a solver. Validates bounds and guess and probes the policy.
  /// Defined outside the class, so not inline: an explicit instantiation of the class in one
  /// source file and an `extern template` declaration elsewhere compile a model's derivatives
  /// once (docs/architecture.md, "Compile time").
  nlp::SparseNlp transcribe() const;

  /// Turns a solver's answer into trajectories on the collocation grid.
  Solution make_solution(const nlp::SparseNlp& nlp, const NlpResult& result) const {
    Solution s;
    s.status = result.status;
    s.solver = result.solver;
    s.solver_status = result.solver_status;
    s.message = result.message;
    s.iterations = result.iterations;
    s.objective = result.objective;
    s.solve_seconds = result.solve_seconds;
    s.evaluations = nlp.stats();
    s.eval_seconds = nlp.stats().total_seconds();
    s.variables = nlp.variables();
    s.constraints = nlp.constraints();
    s.intervals = intervals();
    s.stages = stages();
    if constexpr (Layout::second_order) s.nq = Layout::nq;
    s.nu = nu;
    s.nf = nf;
    s.na = Layout::na;
    s.primal = result.primal;
    if (result.primal.size() != layout_.variables()) return s;
    s.constraint_violation = constraint_violation(nlp, result.primal);
    s.worst_violation = describe_worst_violation(nlp, result.primal, 1e-6);
    const int P = layout_.points();
    s.t = times_of(result.primal);
    s.x.resize(P, nx);
    s.stage.resize(P, nw);
    s.node.resize(P);
    for (int k = 0; k < P; ++k) {
      s.node[k] = layout_.node_of(k);
      for (int i = 0; i < nx; ++i) s.x(k, i) = result.primal[layout_.state(k, i)];
      const int kw = std::max(k, 1);
      for (int i = 0; i < nw; ++i) s.stage(k, i) = result.primal[layout_.stage(kw, i)];
    }
    s.u = s.stage.middleCols(Layout::u_offset, nu);
    return s;
  }

  /// Times of every point for an NLP vector z.
  Eigen::VectorXd times_of(const Eigen::VectorXd& z) const {
    Eigen::VectorXd t(layout_.points());
    t[0] = 0;
    double start = 0;
    for (int n = 0; n < intervals(); ++n) {
      const int tv = mesh_.time_variable_of(n);
      const double h = mesh_.scale(n) * (tv >= 0 ? z[layout_.time(tv)] : 1.0);
      for (int p = 1; p <= stages(); ++p) t[layout_.point(n, p)] = start + tableau_.c[p - 1] * h;
      start += h;
    }
    return t;
  }

  const Eigen::VectorXd& variable_lower() const { return lower_; }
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

  template <class Set>
  void add_component(std::shared_ptr<Set> set, const char* kind) {
    components_.push_back(std::move(set));
    labels_.push_back(std::string(kind) + " " + std::to_string(++component_count_[kind]));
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

  // A member template, so that an explicit instantiation of the class does not instantiate this
  // whole-point fallback (the width of every point variable) for a termwise policy.
  template <class P = Policy>
  std::unique_ptr<nlp::Component> dynamics_component() const {
    auto local = [policy = policy_](const auto& z, double, auto& out) {
      using T = detail::ScalarOf<decltype(z)>;
      Layout::template residual<T>(policy, z, out);
    };
    // The residual never reads the auxiliary variables: leave them out of its width.
    constexpr int W = nx + nw - Layout::na;
    using Set = nlp::AdBlockSet<W, Layout::nr, decltype(local)>;
    auto set = std::make_unique<Set>(local, Vector<double, Layout::nr>::Zero(),
                                     Vector<double, Layout::nr>::Zero());
    for (int k = 1; k < layout_.points(); ++k) {
      nlp::BlockInputs<static_cast<int>(W)> in;
      for (int e = 0; e < W; ++e) in.variable[e] = point_variable(k, e);
      set->add(in);
    }
    return set;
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

  int point_variable(int k, int e) const {
    return e < nx ? layout_.state(k, e) : layout_.stage(k, e - nx);
  }

  nlp::BlockInputs<nx + nw> point_inputs(int k) const {
    nlp::BlockInputs<nx + nw> in;
    for (int i = 0; i < nx; ++i) in.variable[i] = layout_.state(k, i);
    for (int i = 0; i < nw; ++i) in.variable[nx + i] = layout_.stage(k, i);
    return in;
  }

  template <class F>
  void for_points(NodeRange nodes, bool collocation_only, F f) const {
    const int last = std::min(nodes.last, intervals());
    COLLO_CHECK(nodes.first >= 0 && nodes.first <= last,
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
  static void check_component(int i, int size, const char* what) {
    COLLO_CHECK(i >= 0 && i < size,
                what << " index " << i << " is out of range (expected 0.." << size - 1 << ")");
  }

  void set_block(int first, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    lower_.segment(first, lower.size()) = lower;
    upper_.segment(first, upper.size()) = upper;
  }

  void fix_component(int point, int component, double value) {
    COLLO_CHECK(
        component >= 0 && component < nx,
        "state component " << component << " is out of range (expected 0.." << nx - 1 << ")");
    COLLO_CHECK(std::isfinite(value),
                "fixed value of state " << component << " is " << value << " (expected finite)");
    lower_[layout_.state(point, component)] = value;
    upper_[layout_.state(point, component)] = value;
  }

  static void check_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int size,
                           const char* what) {
    COLLO_CHECK_SIZE(lower.size(), size, what << " (lower)");
    COLLO_CHECK_SIZE(upper.size(), size, what << " (upper)");
    for (int i = 0; i < size; ++i) {
      COLLO_CHECK(!std::isnan(lower[i]) && !std::isnan(upper[i]),
                  what << ": component " << i << " is NaN (expected a number or +-infinity)");
      COLLO_CHECK(lower[i] <= upper[i], what << ": component " << i << " has lower bound "
                                             << lower[i] << " above upper bound " << upper[i]);
      COLLO_CHECK(lower[i] < std::numeric_limits<double>::infinity() &&
                      upper[i] > -std::numeric_limits<double>::infinity(),
                  what << ": component " << i << " has bounds [" << lower[i] << ", " << upper[i]
                       << "] that no finite value satisfies");
    }
  }

  static void check_finite(const Eigen::VectorXd& v, const char* what) {
    for (int i = 0; i < v.size(); ++i)
      COLLO_CHECK(std::isfinite(v[i]),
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
      for (int i = 0; i < nw; ++i) z[layout_.stage(k, i)] = clip(layout_.stage(k, i), 0.0);
      if constexpr (!Layout::second_order)
        for (int i = 0; i < nx; ++i) z[layout_.stage(k, i)] = clip(layout_.stage(k, i), slope[i]);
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
    for (int i = 0; i < nw; ++i) point[nx + i] = z[layout_.stage(k, i)];
    Vector<double, Layout::nr> r =
        Vector<double, Layout::nr>::Constant(std::numeric_limits<double>::quiet_NaN());
    Layout::template residual<double>(policy_, point, r, /*poison=*/true);
    for (int i = 0; i < Layout::nr; ++i)
      COLLO_CHECK(std::isfinite(r[i]),
                  "the policy's " << (Layout::second_order ? "residual r" : "dynamics xdot") << "["
                                  << i << "] is " << r[i]
                                  << " at the initial guess (unwritten, or not finite there)");
  }

  Policy policy_;
  ButcherTableau tableau_;
  Mesh mesh_;
  VariableLayout layout_;
  Eigen::VectorXd lower_, upper_, guess_;
  // Descriptions only: transcribe() clones them, so each NLP owns its scatter positions.
  std::vector<std::shared_ptr<const nlp::Component>> components_;
  std::vector<std::string> labels_;
  std::map<std::string, int> component_count_;
};

template <class Policy>
nlp::SparseNlp OptimalControlProblem<Policy>::transcribe() const {
  nlp::SparseNlp nlp(layout_.variables());
  for (int i = 0; i < layout_.variables(); ++i) {
    nlp.variable_lower()[i] = std::max(lower_[i], -nlp::SparseNlp::kInfinity);
    nlp.variable_upper()[i] = std::min(upper_[i], nlp::SparseNlp::kInfinity);
  }
  nlp.initial_guess() = has_guess() ? guess_ : default_guess();
  probe_policy(nlp.initial_guess());

  nlp.add(std::make_unique<detail::CollocationDefects>(
              layout_, tableau_, mesh_,
              [this](int point, int i) {
                const auto src = Layout::derivative_of_state(i);
                return src.block == PointBlock::state ? layout_.state(point, src.offset)
                                                      : layout_.stage(point, src.offset);
              }),
          "collocation defects");
  if constexpr (ProvidesDynamicsRows<Policy>)
    nlp.add(dynamics_rows(policy_, layout_), "dynamics");
  else
    nlp.add(dynamics_component(), "dynamics");
  for (std::size_t i = 0; i < components_.size(); ++i) nlp.add(components_[i]->clone(), labels_[i]);
  nlp.finalize();
  check_finite_at_guess(nlp);
  return nlp;
}

template <class Policy, Integrator I>
OptimalControlProblem(Policy, I, Mesh) -> OptimalControlProblem<Policy>;

}  // namespace collo
