// SPDX-License-Identifier: MIT
// The Baleka II problem of section 5.1 (baleka_problem.hpp): its bounds, constraints and costs.

#include "baleka_problem.hpp"

namespace baleka {

namespace detail {
namespace {

using collo::Reads;
using namespace collo::var;

void add_leg_constraints(Problem& problem, const Kinematics& k, const LegIndex& leg, int t_ul,
                         int t_ur, bool closure_at_start) {
  const Parameters& p = k.p;
  const double inf = std::numeric_limits<double>::infinity();
  // Closed chain (eq. 27): CP_right - CP_left = 0, at every point.
  problem.add_path_constraint(
      collo::reads(q(XB), q(YB), q(leg.ul), q(leg.ll), q(leg.ur), q(leg.lr)),
      [k](const auto& xb, const auto& yb, const auto& ul, const auto& ll, const auto& ur,
          const auto& lr) {
        using S = std::decay_t<decltype(xb)>;
        const Kinematics::Vector2<S> gap =
            k.ankle_right(xb, yb, ur, lr) - k.ankle_left(xb, yb, ul, ll);
        return gap;
      },
      Eigen::Vector2d::Zero().eval(), Eigen::Vector2d::Zero().eval(),
      closure_at_start ? collo::NodeRange::all() : collo::NodeRange::from(1));
  // Knee angles within [10, 170] deg.
  problem.add_path_constraint(
      collo::reads(q(leg.ul), q(leg.ll), q(leg.ur), q(leg.lr)),
      [k](const auto& ul, const auto& ll, const auto& ur, const auto& lr) {
        using S = std::decay_t<decltype(ul)>;
        return Kinematics::Vector2<S>(k.knee_left_angle(ul, ll), k.knee_right_angle(ur, lr));
      },
      Eigen::Vector2d::Constant(p.knee_min).eval(), Eigen::Vector2d::Constant(p.knee_max).eval());
  // Foot below body (eq. 28).
  problem.add_path_constraint(
      collo::reads(q(XB), q(YB), q(leg.ur), q(leg.lr), q(leg.deflection)),
      [k](const auto& xb, const auto& yb, const auto& ur, const auto& lr, const auto& d) {
        using S = std::decay_t<decltype(xb)>;
        return S(k.foot(xb, yb, ur, lr, d)[1] - yb);
      },
      -inf, 0.0);
  // Motor line (eqs. 20-22). With a negative slope, T <= slope w + T_stall binds only for w >= 0
  // and T >= slope w - T_stall only for w < 0 (|T| <= 30 < T_stall covers the other sides), so
  // both hold as smooth linear inequalities everywhere.
  const double slope = p.torque_speed_slope(), stall = p.stall_torque() - p.plan_torque_headroom;
  for (const std::pair<int, int>& motor : {std::pair{t_ul, leg.ul}, std::pair{t_ur, leg.ur}})
    problem.add_path_constraint(
        collo::reads(u(motor.first), qd(motor.second)),
        [slope](const auto& torque, const auto& rate) { return torque - slope * rate; }, -stall,
        stall);
}

/// The downward speed of a leg's foot, over [q, qd] of its five coordinates.
Reads<10> foot_speed_reads(const LegIndex& leg) {
  return collo::reads(q(XB), q(YB), q(leg.ur), q(leg.lr), q(leg.deflection), qd(XB), qd(YB),
                      qd(leg.ur), qd(leg.lr), qd(leg.deflection));
}
}  // namespace
}  // namespace detail

Problem make_problem(const Model& model, const ProblemOptions& o) {
  COLLO_CHECK(o.nodes >= 1, "N is " << o.nodes << " (expected N >= 1)");
  COLLO_CHECK(std::isfinite(o.duration) && o.duration > 0,
              "TT is " << o.duration << " s (expected > 0)");
  const collo::Mesh mesh =
      o.fixed_steps ? collo::Mesh::fixed(o.nodes, o.duration)
                    : collo::Mesh::variable(o.nodes, o.duration, o.h_min, o.h_max, o.h_guess);
  Problem problem(Policy(model), o.tableau, mesh, o.formulation);
  const Parameters& p = model.parameters();
  const Kinematics& k = model.kinematics();

  // Boom model range (appendix A's pitch arcsine; x_b is an arc length, unbounded), deflections.
  using namespace collo::var;
  problem.bound(q(YB), p.boom_pivot_height - p.boom_valid_fraction * p.boom_radius_y,
                p.boom_pivot_height + p.boom_valid_fraction * p.boom_radius_y);
  for (const LegIndex& leg : {kLegA, kLegB})
    problem.bound(q(leg.deflection), -p.max_deflection, p.max_deflection);
  const double torque = p.torque_limit - p.plan_torque_headroom;
  problem.bound_controls(collo::Vector<double, Model::nu>::Constant(-torque),
                         collo::Vector<double, Model::nu>::Constant(torque));
  for (int i : {LAMBDA_AX, LAMBDA_AY, LAMBDA_BX, LAMBDA_BY})
    problem.bound(f(i), -p.max_force(), p.max_force());

  detail::add_leg_constraints(problem, k, kLegA, T_ULA, T_URA, o.closure_at_start);
  detail::add_leg_constraints(problem, k, kLegB, T_ULB, T_URB, o.closure_at_start);

  collo::contact::Options contact;
  contact.friction = p.friction - p.plan_friction_margin;
  contact.max_force = p.max_force();
  COLLO_CHECK(
      std::isfinite(o.complementarity_bound) && o.complementarity_bound > 0,
      "complementarity bound GP_max is " << o.complementarity_bound << " (expected > 0, finite)");
  contact.max_penalty = o.complementarity_bound;
  if (o.schedule_a)
    collo::contact::add_scheduled_contact(problem, contact, foot_a(model), *o.schedule_a);
  else
    collo::contact::add_complementarity(problem, contact, foot_a(model));
  if (o.schedule_b)
    collo::contact::add_scheduled_contact(problem, contact, foot_b(model), *o.schedule_b);
  else
    collo::contact::add_complementarity(problem, contact, foot_b(model));

  o.touchdown.check();
  if (std::isfinite(o.touchdown.max_grf_rate))
    for (int grf : {GRF_A, GRF_B}) collo::add_rate_limit(problem, f(grf), o.touchdown.max_grf_rate);
  if (std::isfinite(o.touchdown.max_foot_speed)) {
    COLLO_CHECK(o.schedule_a && o.schedule_b,
                "a touchdown foot-speed limit needs both feet's contact orders (complementarity "
                "has no known touchdown)");
    const std::pair<const LegIndex*, const collo::contact::Schedule*> feet[2] = {
        {&kLegA, &*o.schedule_a}, {&kLegB, &*o.schedule_b}};
    for (const auto& [leg_ptr, schedule] : feet) {
      const LegIndex leg = *leg_ptr;
      // foot_vertical_speed indexes q and qd by coordinate: place the reads there.
      const auto foot_speed = [k, leg](const auto&... values) {
        const std::array z{values...};
        using S = typename decltype(z)::value_type;
        std::array<S, Model::nq> qs{}, rates{};
        const int coordinates[5] = {XB, YB, leg.ur, leg.lr, leg.deflection};
        for (int i = 0; i < 5; ++i) {
          qs[coordinates[i]] = z[i];
          rates[coordinates[i]] = z[5 + i];
        }
        return S(k.foot_vertical_speed(leg, qs, rates));
      };
      for (int n = 2; n <= o.nodes; ++n)
        if ((*schedule)[n] && !(*schedule)[n - 1])
          problem.add_path_constraint(
              detail::foot_speed_reads(leg), foot_speed, -o.touchdown.max_foot_speed,
              std::numeric_limits<double>::infinity(), collo::NodeRange::only(n - 1));
    }
  }

  // One torque per node, as the dissertation's model indexes T by node: J_T at the node points
  // then counts every torque. With a torque per collocation point, the points inside an interval
  // would be free of cost, and the solver uses them (an impulse at the first collocation point
  // and no torque at the nodes), which also leaves Ipopt crawling on a singular reduced Hessian.
  collo::piecewise_constant_controls(problem);
  if (o.cost == Cost::penalty_and_torque) {
    const double scale = 1.0 / (p.gravity * p.total_mass());
    problem.add_cost(collo::IntegralCost(
        collo::reads(u(0), u(1), u(2), u(3)),
        [scale](const auto& u0, const auto& u1, const auto& u2, const auto& u3) {
          return scale * (u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3);
        },
        collo::Quadrature::node_points));
  }
  return problem;
}

}  // namespace baleka
