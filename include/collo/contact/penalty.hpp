// SPDX-License-Identifier: MIT
#pragma once
// A compliant (penalty) ground: the contact force is a smooth function of the contact point's
// height and velocity, a spring-damper in the normal direction and a regularised Coulomb friction
// along the ground, so the NLP has no complementarity at all.
//
//   d     = eps ln(1 + exp(-PF_y / eps))          penetration, a smooth max(0, -PF_y)
//   GRF_y = k d + c d' ,  d' = -V_y s(-PF_y / eps) (s the logistic function: dd/dt)
//   GRF_x = -mu GRF_y tanh(V_x / v_slip)
//
// The penetration d is the model's own variable (a block, Penetration<S>), so it can be bounded
// and read back from a solution by handle; the forces are the policy's f, applied through J^T as
// for complementarity.hpp. The price of the smoothness: feet sink by m g / k in stance and slide
// at speeds below v_slip.
//
//   collo::OptimalControlProblem<Model, contact::Penetration<0>> problem(...);
//   auto foot = collo::contact::penalty_point<0, X, Y>(foot_position, {GRF_Y, GRF_X});
//   collo::contact::add_penalty_contact(problem, {.stiffness = 2e4}, foot);
//
// This header uses only the problem's public interface (handles, blocks, add_path_constraint):
// a contact model is added without touching the central classes.

#include <array>
#include <cmath>
#include <limits>
#include <source_location>
#include <utility>

#include "collo/ad/jet.hpp"
#include "collo/ad/seeding.hpp"
#include "collo/contact/point_label.hpp"
#include "collo/error.hpp"
#include "collo/model/policy.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/variables.hpp"

namespace collo::contact {

/// Contact point S's penetration d [m], a block the problem declares.
template <int S>
struct Penetration {
  static constexpr int width = 1;  ///< one variable per point
  /// its name, "penetration<S>", in the NLP's descriptions
  static constexpr auto label = detail::point_label<S>("penetration");
  static constexpr const char* name = label.text;  ///< the name as a C string
  static constexpr Variable depth() {
    return var::in<Penetration>(0);
  }  ///< the penetration depth variable
};

/// The compliant ground's parameters.
struct PenaltyOptions {
  double stiffness = 2e4;    ///< k [N/m]
  double damping = 200.0;    ///< c [N s/m]
  double friction = 0.8;     ///< mu
  double slip_speed = 0.01;  ///< v_slip [m/s]: friction reaches tanh(1) = 76 % of mu GRF_y
  double smoothing = 1e-4;   ///< eps [m]: the penetration's rounding near the ground
};

/// Where a penalty contact point's force is in the policy's f.
struct PenaltyForces {
  ///@{
  /// Indices into the policy's forces f.
  int grf_y, grf_x;
  ///@}
};

/// Contact point S at position(q_I...) [m] (y up, ground at y = 0).
template <int S, class PositionFn, int... I>
struct PenaltyPoint {
  static constexpr int m = sizeof...(I);  ///< number of coordinates the point depends on
  /// the penetration variable of this point, which the problem declares
  using Block = Penetration<S>;
  PositionFn position;  ///< position(c, p): c = Vector<T, m> of q_I..., p = Vector<T, 2>
  PenaltyForces force;  ///< where its ground reaction force is in f
  static constexpr std::array<int, m> coordinates() { return {I...}; }  ///< the coordinates I...
};

template <int S, int... I, class PositionFn>
PenaltyPoint<S, PositionFn, I...> penalty_point(PositionFn position, PenaltyForces force) {
  return {std::move(position), force};
}

namespace detail {

/// The rows d - eps ln(1 + exp(-PF_y/eps)) = 0, GRF_y - k d - c d' = 0 and
/// GRF_x + mu GRF_y tanh(V_x / v_slip) = 0 over [q, qd, d, GRF_y, GRF_x].
/// Where each read sits in PenaltyRows' inputs z, for a point of m coordinates.
template <int m>
struct PenaltyInput {
  static constexpr int q = 0, qd = m;  ///< the first of the point's coordinates and rates
  static constexpr int depth = 2 * m, grf_y = 2 * m + 1, grf_x = 2 * m + 2;  ///< d, GRF_y, GRF_x
};

template <class Contact>
struct PenaltyRows {
  static constexpr int m = Contact::m;
  using In = PenaltyInput<m>;
  Contact c;
  PenaltyOptions o;

  template <class... T>
  auto operator()(const T&... values) const {
    using std::exp;
    using std::log1p;
    using std::tanh;
    const std::array z{values...};
    using S = typename decltype(z)::value_type;
    const Vector<Jet<S, 1>, m> q =
        seed_along<S, m>([&](int i) { return z[i]; }, [&](int i) { return z[m + i]; });
    Vector<Jet<S, 1>, 2> p;
    c.position(q, p);  // .a the position, .v[0] the velocity
    const S& depth = z[In::depth];
    const S& grf_y = z[In::grf_y];
    const S& grf_x = z[In::grf_x];
    // softplus(b) = ln(1 + e^b) and its derivative, the logistic function, written so that
    // neither overflows far from the ground.
    const S below = -p[1].a / o.smoothing;
    const bool under = value(below) > 0;
    const S e = exp(under ? S(-below) : below);  // e^-|b| <= 1
    const S softplus = under ? S(below + log1p(e)) : S(log1p(e));
    const S logistic = under ? S(1.0 / (1.0 + e)) : S(e / (1.0 + e));
    const S depth_rate = -p[1].v[0] * logistic;
    Vector<S, 3> g;
    g[0] = depth - o.smoothing * softplus;
    g[1] = grf_y - o.stiffness * depth - o.damping * depth_rate;
    g[2] = grf_x + o.friction * grf_y * tanh(p[0].v[0] / o.slip_speed);
    return g;
  }
};

}  // namespace detail

/// Adds the penalty ground for one contact point at every collocation point of `nodes`.
template <class Problem, class Contact>
void add_penalty_contact(Problem& problem, const PenaltyOptions& options, const Contact& c,
                         NodeRange nodes = NodeRange::all(),
                         std::source_location where = std::source_location::current()) {
  static_assert(Problem::template has_block<typename Contact::Block>,
                "collo: declare the contact point's penetration as a block of the problem: "
                "OptimalControlProblem<Policy, collo::contact::Penetration<0>, ...>");
  COLLO_CHECK_AT(where,
                 options.stiffness > 0 && options.damping >= 0 && options.friction >= 0 &&
                     options.slip_speed > 0 && options.smoothing > 0,
                 "penalty contact needs stiffness, slip_speed and smoothing > 0 and damping, "
                 "friction >= 0 (got "
                     << options.stiffness << ", " << options.slip_speed << ", " << options.smoothing
                     << ", " << options.damping << ", " << options.friction << ")");
  constexpr auto coords = Contact::coordinates();
  using In = detail::PenaltyInput<Contact::m>;
  std::array<Variable, 2 * Contact::m + 3> read{};
  for (int i = 0; i < Contact::m; ++i) {
    read[In::q + i] = var::q(coords[i]);
    read[In::qd + i] = var::qd(coords[i]);
  }
  read[In::depth] = Contact::Block::depth();
  read[In::grf_y] = var::f(c.force.grf_y);
  read[In::grf_x] = var::f(c.force.grf_x);
  problem.bound(Contact::Block::depth(), 0.0, std::numeric_limits<double>::infinity(), nodes,
                where);
  problem.add_path_constraint(reads(read), detail::PenaltyRows<Contact>{c, options},
                              Vector<double, 3>::Zero(), Vector<double, 3>::Zero(), nodes, where);
}

}  // namespace collo::contact
