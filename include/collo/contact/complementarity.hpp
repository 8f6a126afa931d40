// SPDX-License-Identifier: MIT
#pragma once
// Through-contact by relaxed complementarity (the Baleka II dissertation, section 5.1.4,
// eqs. 23-26), without a fixed contact order.
//
// Per contact point, with foot height PF_y and horizontal velocity V_x = d/dt PF_x:
//
//   GRF_y, GRF_x+, GRF_x- >= 0,  GRF_x = GRF_x+ - GRF_x-                        (23)
//   V_x = V+ - V-,  V+, V- >= 0                                                (24)
//   mu GRF_y - GRF_x+ - GRF_x- >= 0                                            (25)
//   PF_y GRF_y <= GP_contact,  (V+ + V-)(mu GRF_y - GRF_x+ - GRF_x-) <= GP_friction,
//   V+ GRF_x+ <= GP_slip+,     V- GRF_x- <= GP_slip-,     0 <= GP <= GP_max     (26)
//   PF_y >= 0
//
// and the cost rho * sum GP (eq. 29) over every collocation point, where the products of eq. 26
// are relaxed: eq. 29 sums the node points only, which leaves an interior point's GP free of
// cost for Radau-K, K >= 2 (Options::penalty_at_every_point = false restores that; Backward
// Euler's points are its nodes, so both agree there). The penalty variables are stored
// scaled, gp = GP / GP_max in [0, 1], and V+, V- are bounded by a slip-speed limit: both keep the
// NLP well scaled for an interior-point solver (an unscaled GP in [0, 1e-6] with weight 1e3 sat at
// the barrier's centre of its tiny box and stalled Ipopt); the mathematics is unchanged. The forces
// are variables of the policy's f (the policy applies them through J^T, e.g.
// mechanics::point_force); V+, V- and the four GP are the contact model's own: a block
// Slacks<S> per contact point S, which the problem declares. A contact point names its
// coordinates, a position function of them and where its forces are in f, so any policy
// reuses this:
//
//   collo::OptimalControlProblem<Model, contact::Slacks<0>, contact::Slacks<1>> problem(...);
//   auto foot = collo::contact::point<0, XB, YB, UR, LR, D>(foot_position, forces);
//   collo::contact::add_complementarity(problem, options, foot);
//
// A known contact order replaces all of this with smooth constraints (add_scheduled_contact: in
// contact PF_y = 0, no slip and the friction cone; in flight GRF = 0), which is how a contact
// order found by one solve is handed to another (dissertation 3.3, 5.3.1).
//
// WARNINGS
// 1. The complementarity products are nonconvex: give the solver a guess with the feet above
//    ground and zero forces, and expect local solutions.
// Tutorial: docs/tutorial.md, step 6.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <source_location>
#include <vector>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/jet.hpp"
#include "collo/ad/seeding.hpp"
#include "collo/ad/vector.hpp"
#include "collo/contact/point_label.hpp"
#include "collo/costs/sum.hpp"
#include "collo/error.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/variables.hpp"

namespace collo::contact {

/// Where a contact point's ground reaction force is in the policy's forces f.
struct Forces {
  ///@{
  /// Indices into the policy's forces f.
  int grf_y, grf_x_pos, grf_x_neg;
  ///@}
};

/// The contact model's own variables at contact point S, a block the problem declares:
/// V+, V- (eq. 24) and GP_contact, GP_friction, GP_slip+, GP_slip- (eq. 26) as GP / GP_max.
template <int S>
struct Slacks {
  static constexpr int width = 6;  ///< six variables per point
  /// its name, "slacks<S>", in the NLP's row and variable descriptions
  static constexpr auto label = detail::point_label<S>("slacks");
  static constexpr const char* name = label.text;  ///< the name as a C string
  static constexpr Variable v_pos() {
    return var::in<Slacks>(0);
  }  ///< V+, the positive part of the point's horizontal speed (eq. 24)
  static constexpr Variable v_neg() {
    return var::in<Slacks>(1);
  }  ///< V-, the negative part of the point's horizontal speed (eq. 24)
  static constexpr Variable gp_contact() {
    return var::in<Slacks>(2);
  }  ///< GP_contact / GP_max, bound of PF_y GRF_y (eq. 26)
  static constexpr Variable gp_friction() {
    return var::in<Slacks>(3);
  }  ///< GP_friction / GP_max, bound of the friction product (eq. 26)
  static constexpr Variable gp_slip_pos() {
    return var::in<Slacks>(4);
  }  ///< GP_slip+ / GP_max, bound of V+ GRF_x+ (eq. 26)
  static constexpr Variable gp_slip_neg() {
    return var::in<Slacks>(5);
  }  ///< GP_slip- / GP_max, bound of V- GRF_x- (eq. 26)
  /// All six, in layout order.
  static constexpr std::array<Variable, 6> all() {
    return {v_pos(), v_neg(), gp_contact(), gp_friction(), gp_slip_pos(), gp_slip_neg()};
  }
};

/// Contact point S whose world position [m] (y up, ground at y = 0) depends on coordinates I...
template <int S, class PositionFn, int... I>
struct Point {
  static constexpr int m = sizeof...(I);  ///< number of coordinates the point depends on
  using Block = Slacks<S>;  ///< the slack variables of this point, which the problem declares
  PositionFn position;      ///< position(c, p): c = Vector<S, m> of q_I..., p = Vector<S, 2>
  Forces force;             ///< where its ground reaction force is in f
  static constexpr std::array<int, m> coordinates() { return {I...}; }  ///< the coordinates I...
  /// The handles of GRF_y, GRF_x+ and GRF_x-.
  std::array<Variable, 3> force_variables() const {
    return {var::f(force.grf_y), var::f(force.grf_x_pos), var::f(force.grf_x_neg)};
  }
};

template <int S, int... I, class PositionFn>
Point<S, PositionFn, I...> point(PositionFn position, Forces force) {
  return {std::move(position), force};
}

/// The contact model's parameters (the dissertation's values by default).
struct Options {
  double friction = 0.8;        ///< mu (dissertation: 0.8)
  double max_penalty = 1e-6;    ///< GP upper bound (dissertation: 1e-6)
  double penalty_weight = 1e3;  ///< rho (dissertation: 1e3)
  double max_force = std::numeric_limits<double>::infinity();  ///< GRF bound (eq. 19)
  double max_slip_speed = 20.0;  ///< bound on V+, V- [m/s] (keeps them bounded in flight)
  /// true: J_GP sums GP at every collocation point, where eq. 26 relaxes the products; false:
  /// at the interval ends only, as eq. 29 is printed.
  bool penalty_at_every_point = true;
};

/// A per-node contact order: in_contact[node] for nodes 1..N (index 0 unused).
using Schedule = std::vector<bool>;

namespace detail {

/// Position and horizontal velocity of a contact point from z = [q, qd, ...] (its reads).
template <class Contact, class Z, class T>
void kinematics(const Contact& c, const Z& z, T& px, T& py, T& vx) {
  constexpr int m = Contact::m;
  const Vector<Jet<T, 1>, m> q =
      seed_along<T, m>([&](int i) { return z[i]; }, [&](int i) { return z[m + i]; });
  Vector<Jet<T, 1>, 2> p;
  c.position(q, p);
  px = p[0].a;
  py = p[1].a;
  vx = p[0].v[0];
}

/// The point's position along its velocity, p(q + qd t), over HessianJet<m> in q, from
/// z = [q, qd, ...]: .a is the position with its q-gradient and q-Hessian, .v[0] the velocity
/// J(q) qd with its q-derivatives. The velocity is linear in qd with d/dqd = J, so these are all
/// the second derivatives a contact row has in q and qd.
template <class Contact, std::size_t W>
Vector<Jet<HessianJet<Contact::m>, 1>, 2> position_along_velocity(const Contact& c,
                                                                  const std::array<double, W>& z) {
  constexpr int m = Contact::m;
  Vector<Jet<HessianJet<m>, 1>, 2> p;
  c.position(seed_hessian_along<m>(z, z.data() + m), p);
  return p;
}

/// Adds the q q block of wy PF_y + wx V_x and the qd q block of wx V_x to h, packed as
/// HessianJet<W> packs it for W inputs [q, qd, ...], from p = position_along_velocity().
template <int m, std::size_t P, class PJ>
void add_position_velocity_hessian(const PJ& p, double wy, double wx, std::array<double, P>& h) {
  constexpr auto at = HessianJet<2 * m>::index;  // the same packing for every width
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j)
      h[at(i, j)] += wy * p[1].a.hessian(i, j) + wx * p[0].v[0].hessian(i, j);
  // d2 V_x / dqd_i dq_j = d2 PF_x / dq_i dq_j.
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) h[at(m + i, j)] += wx * p[0].a.hessian(i, j);
}

/// Where each read of complementarity_reads() sits in a contact row's inputs z, for a point of
/// m coordinates: [q, qd, GRF_y, GRF_x+, GRF_x-, V+, V-, GP_contact, GP_friction, GP_slip+,
/// GP_slip-]. StanceRows read the prefix up to GRF_x-.
template <int m>
struct ContactInput {
  static constexpr int q = 0, qd = m;  ///< the first of the point's coordinates and rates
  static constexpr int grf_y = 2 * m, grf_x_pos = grf_y + 1, grf_x_neg = grf_y + 2;  ///< forces
  static constexpr int slip_pos = grf_y + 3, slip_neg = grf_y + 4;                   ///< V+, V-
  static constexpr int gp_contact = grf_y + 5, gp_friction = grf_y + 6;  ///< eq. 26's slacks
  static constexpr int gp_slip_pos = grf_y + 7, gp_slip_neg = grf_y + 8;
  static constexpr int complementarity_count = grf_y + 9;  ///< ComplementarityRows' width
  static constexpr int stance_count = grf_y + 3;           ///< StanceRows' width
};

/// The rows of eqs. 24-26 and the ground for one contact point, over the reads of
/// complementarity_reads() (ContactInput).
template <class Contact>
struct ComplementarityRows {
  static constexpr int m = Contact::m;
  using In = ContactInput<m>;
  static constexpr int W = In::complementarity_count, M = 7;
  Contact c;
  double mu, gp_max;

  template <class... T>
  auto operator()(const T&... values) const {
    const std::array z{values...};
    using S = typename decltype(z)::value_type;
    S px, py, vx;
    kinematics(c, z, px, py, vx);
    const S &fy = z[In::grf_y], &fp = z[In::grf_x_pos], &fn = z[In::grf_x_neg];
    const S &vp = z[In::slip_pos], &vn = z[In::slip_neg];
    const S cone = mu * fy - fp - fn;
    Vector<S, M> g;
    g[0] = vx - (vp - vn);                                  // (24)
    g[1] = cone;                                            // (25) >= 0
    g[2] = py * fy - gp_max * z[In::gp_contact];            // (26) <= 0
    g[3] = (vp + vn) * cone - gp_max * z[In::gp_friction];  // (26) <= 0
    g[4] = vp * fp - gp_max * z[In::gp_slip_pos];           // (26) <= 0
    g[5] = vn * fn - gp_max * z[In::gp_slip_neg];           // (26) <= 0
    g[6] = py;                                              // above ground
    return g;
  }

  /// The Hessian of sum_r w_r g_r with HessianJet<m> in q instead of HessianJet<2m + 9>: the
  /// forces, slip speeds and penalties enter at most bilinearly.
  void weighted_hessian(const std::array<double, W>& z, double, const std::array<double, M>& w,
                        std::array<double, W*(W + 1) / 2>& h) const {
    h.fill(0.0);
    const auto p = position_along_velocity(c, z);
    constexpr int fy = In::grf_y, fp = In::grf_x_pos, fn = In::grf_x_neg;
    constexpr int vp = In::slip_pos, vn = In::slip_neg;
    constexpr auto at = HessianJet<W>::index;
    add_position_velocity_hessian<m>(p, w[2] * z[fy] + w[6], w[0], h);
    for (int j = 0; j < m; ++j) h[at(fy, j)] += w[2] * p[1].a.g[j];  // PF_y GRF_y
    // (V+ + V-)(mu GRF_y - GRF_x+ - GRF_x-), V+ GRF_x+, V- GRF_x-
    for (int v : {vp, vn}) {
      h[at(v, fy)] += w[3] * mu;
      h[at(v, fp)] -= w[3];
      h[at(v, fn)] -= w[3];
    }
    h[at(vp, fp)] += w[4];
    h[at(vn, fn)] += w[5];
  }
};

/// In contact (add_scheduled_contact): PF_y = 0, V_x = 0 and the friction cone (25), over
/// [q, qd, GRF_y, GRF_x+, GRF_x-].
template <class Contact>
struct StanceRows {
  static constexpr int m = Contact::m;
  using In = ContactInput<m>;
  static constexpr int W = In::stance_count, M = 3;
  Contact c;
  double mu;

  template <class... T>
  auto operator()(const T&... values) const {
    const std::array z{values...};
    using S = typename decltype(z)::value_type;
    S px, py, vx;
    kinematics(c, z, px, py, vx);
    Vector<S, M> g;
    g[0] = py;
    g[1] = vx;
    g[2] = mu * z[In::grf_y] - z[In::grf_x_pos] - z[In::grf_x_neg];
    return g;
  }

  /// The Hessian of sum_r w_r g_r with HessianJet<m> in q instead of HessianJet<2m + 3>.
  void weighted_hessian(const std::array<double, W>& z, double, const std::array<double, M>& w,
                        std::array<double, W*(W + 1) / 2>& h) const {
    h.fill(0.0);
    add_position_velocity_hessian<m>(position_along_velocity(c, z), w[0], w[1], h);
  }
};

/// [q, qd] of the contact point's coordinates.
template <class Contact>
Reads<2 * Contact::m> kinematic_reads() {
  constexpr auto coords = Contact::coordinates();
  Reads<2 * Contact::m> r{};
  for (int i = 0; i < Contact::m; ++i) {
    r.variables[i] = var::q(coords[i]);
    r.variables[Contact::m + i] = var::qd(coords[i]);
  }
  return r;
}

/// [q, qd, GRF_y, GRF_x+, GRF_x-, V+, V-, GP_contact, GP_friction, GP_slip+, GP_slip-].
template <class Contact>
Reads<2 * Contact::m + 9> complementarity_reads(const Contact& c) {
  return kinematic_reads<Contact>() + reads(c.force_variables()) + reads(Contact::Block::all());
}

template <class Problem, class Contact>
void check_declares_block() {
  static_assert(Problem::template has_block<typename Contact::Block>,
                "collo: declare the contact point's slacks as a block of the problem: "
                "OptimalControlProblem<Policy, collo::contact::Slacks<0>, ...>");
}

}  // namespace detail

/// Adds eqs. 23-26, the ground, the bounds and the penalty cost for one contact point.
template <class Problem, class Contact>
void add_complementarity(Problem& problem, const Options& options, const Contact& c,
                         std::source_location where = std::source_location::current()) {
  detail::check_declares_block<Problem, Contact>();
  using Block = typename Contact::Block;
  const double inf = std::numeric_limits<double>::infinity();
  for (const Variable& f : c.force_variables())
    problem.bound(f, 0.0, options.max_force, NodeRange::all(), where);
  COLLO_CHECK_AT(where,
                 options.max_penalty > 0 && options.max_slip_speed > 0 && options.friction > 0,
                 "contact options need max_penalty, max_slip_speed and friction > 0 (got "
                     << options.max_penalty << ", " << options.max_slip_speed << ", "
                     << options.friction << ")");
  for (const Variable& v : {Block::v_pos(), Block::v_neg()})
    problem.bound(v, 0.0, options.max_slip_speed, NodeRange::all(), where);
  for (const Variable& gp :
       {Block::gp_contact(), Block::gp_friction(), Block::gp_slip_pos(), Block::gp_slip_neg()})
    problem.bound(gp, 0.0, 1.0, NodeRange::all(), where);

  const detail::ComplementarityRows<Contact> rows{c, options.friction, options.max_penalty};
  Vector<double, 7> lower, upper;
  lower << 0, 0, -inf, -inf, -inf, -inf, 0;
  upper << 0, inf, 0, 0, 0, 0, inf;
  problem.add_path_constraint(detail::complementarity_reads(c), rows, lower, upper,
                              NodeRange::all(), where);

  problem.add_cost(SumCost(
      reads(Block::gp_contact(), Block::gp_friction(), Block::gp_slip_pos(), Block::gp_slip_neg()),
      [](const auto& contact, const auto& friction, const auto& slip_pos, const auto& slip_neg) {
        return contact + friction + slip_pos + slip_neg;
      },
      options.penalty_weight * options.max_penalty,
      /*interval_ends_only=*/!options.penalty_at_every_point, where));
}

/// A known contact order, without complementarity: per node 1..N, in contact the point is on
/// the ground and does not slip (PF_y = 0, V_x = 0) with its force in the friction cone (25); in
/// flight it is above ground with no force. Given the order, the products of eq. 26 are all zero
/// already, and keeping them makes every one of them degenerate (an active product whose
/// gradient is parallel to PF_y = 0 or GRF = 0), which stalls interior-point solvers; this is the
/// smooth problem they leave. The slip speeds and penalties are fixed at zero (J_GP = 0).
template <class Problem, class Contact>
void add_scheduled_contact(Problem& problem, const Options& options, const Contact& c,
                           const Schedule& in_contact,
                           std::source_location where = std::source_location::current()) {
  detail::check_declares_block<Problem, Contact>();
  const int N = problem.grid().intervals();
  COLLO_CHECK_AT(where, static_cast<int>(in_contact.size()) == N + 1,
                 "contact schedule has " << in_contact.size() << " entries (expected N + 1 = "
                                         << N + 1 << ", entry 0 unused)");
  COLLO_CHECK_AT(where, options.friction > 0,
                 "contact friction is " << options.friction << " (expected > 0)");
  const double inf = std::numeric_limits<double>::infinity();
  for (const Variable& f : c.force_variables())
    problem.bound(f, 0.0, options.max_force, NodeRange::all(), where);
  for (const Variable& v : Contact::Block::all())
    problem.bound(v, 0.0, 0.0, NodeRange::all(), where);

  constexpr int m = Contact::m;
  constexpr auto coords = Contact::coordinates();
  const auto stance_reads = detail::kinematic_reads<Contact>() + reads(c.force_variables());
  std::array<Variable, m> coordinates{};
  for (int i = 0; i < m; ++i) coordinates[i] = var::q(coords[i]);

  const detail::StanceRows<Contact> stance{c, options.friction};
  auto height = [c](const auto&... coordinate) {
    const std::array q_values{coordinate...};
    using T = typename decltype(q_values)::value_type;
    Vector<T, m> q;
    for (int i = 0; i < m; ++i) q[i] = q_values[i];
    Vector<T, 2> p;
    c.position(q, p);
    return T(p[1]);
  };
  // One constraint block per run of equal nodes.
  for (int first = 1; first <= N;) {
    int last = first;
    while (last + 1 <= N && in_contact[last + 1] == in_contact[first]) ++last;
    const NodeRange run{first, last};
    if (in_contact[first]) {
      problem.add_path_constraint(stance_reads, stance, Vector<double, 3>(0.0, 0.0, 0.0),
                                  Vector<double, 3>(0.0, 0.0, inf), run, where);
    } else {
      for (const Variable& f : c.force_variables()) problem.bound(f, 0.0, 0.0, run, where);
      problem.add_path_constraint(reads(coordinates), height, 0.0, inf, run, where);
    }
    first = last + 1;
  }
}

}  // namespace collo::contact
