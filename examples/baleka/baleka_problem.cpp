// SPDX-License-Identifier: MIT
// The Baleka II problem of section 5.1 (baleka_problem.hpp): its bounds, constraints and costs.

#include "baleka_problem.hpp"

namespace baleka {

namespace detail {
namespace {

template <class LegT>
void add_leg_constraints(Problem& problem, const Kinematics& k, const LegT& leg, int t_ul, int t_ur,
                         bool closure_at_start) {
  const Parameters& p = k.p;
  const double inf = std::numeric_limits<double>::infinity();
  // Closed chain (eq. 27): CP_right - CP_left = 0, at every point.
  problem.add_path_constraint<2>(
      [k, leg](const auto& pt, auto& g) {
        const auto& q = pt.q;
        g = k.ankle_right(q[XB], q[YB], q[leg.ur], q[leg.lr]) -
            k.ankle_left(q[XB], q[YB], q[leg.ul], q[leg.ll]);
      },
      Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
      std::array<int, 6>{PI::q(XB), PI::q(YB), PI::q(leg.ul), PI::q(leg.ll), PI::q(leg.ur),
                         PI::q(leg.lr)},
      closure_at_start ? collo::NodeRange::all() : collo::NodeRange::from(1));
  // Knee angles within [10, 170] deg.
  problem.add_path_constraint<2>(
      [k, leg](const auto& pt, auto& g) {
        g[0] = k.knee_left_angle(pt.q[leg.ul], pt.q[leg.ll]);
        g[1] = k.knee_right_angle(pt.q[leg.ur], pt.q[leg.lr]);
      },
      Eigen::Vector2d::Constant(p.knee_min), Eigen::Vector2d::Constant(p.knee_max),
      std::array<int, 4>{PI::q(leg.ul), PI::q(leg.ll), PI::q(leg.ur), PI::q(leg.lr)});
  // Foot below body (eq. 28).
  problem.add_path_constraint<1>(
      [k, leg](const auto& pt, auto& g) {
        const auto& q = pt.q;
        g[0] = k.foot(q[XB], q[YB], q[leg.ur], q[leg.lr], q[leg.deflection])[1] - q[YB];
      },
      collo::Vector<double, 1>(-inf), collo::Vector<double, 1>(0.0),
      std::array<int, 5>{PI::q(XB), PI::q(YB), PI::q(leg.ur), PI::q(leg.lr),
                         PI::q(leg.deflection)});
  // Motor line (eqs. 20-22). With a negative slope, T <= slope w + T_stall binds only for w >= 0
  // and T >= slope w - T_stall only for w < 0 (|T| <= 30 < T_stall covers the other sides), so
  // both hold as smooth linear inequalities everywhere.
  const double slope = p.torque_speed_slope(), stall = p.stall_torque();
  for (const std::pair<int, int>& motor : {std::pair{t_ul, leg.ul}, std::pair{t_ur, leg.ur}}) {
    const int u = motor.first, coordinate = motor.second;
    problem.add_path_constraint<1>(
        [slope, u, coordinate](const auto& pt, auto& g) {
          g[0] = pt.u[u] - slope * pt.qd[coordinate];
        },
        collo::Vector<double, 1>(-stall), collo::Vector<double, 1>(stall),
        std::array<int, 2>{PI::u(u), PI::qd(coordinate)});
  }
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
  Problem problem(Policy(model), o.tableau, mesh);
  const Parameters& p = model.parameters();
  const Kinematics& k = model.kinematics();

  // Boom model range (appendix A's pitch arcsine; x_b is an arc length, unbounded), deflections.
  problem.bound_state(YB, p.boom_pivot_height - p.boom_valid_fraction * p.boom_radius_y,
                      p.boom_pivot_height + p.boom_valid_fraction * p.boom_radius_y);
  for (const LegIndex& leg : {kLegA, kLegB})
    problem.bound_state(leg.deflection, -p.max_deflection, p.max_deflection);
  problem.bound_controls(Eigen::VectorXd::Constant(4, -p.torque_limit),
                         Eigen::VectorXd::Constant(4, p.torque_limit));
  for (int i : {LAMBDA_AX, LAMBDA_AY, LAMBDA_BX, LAMBDA_BY})
    problem.bound_force(i, -p.max_force(), p.max_force());

  detail::add_leg_constraints(problem, k, kLegA, T_ULA, T_URA, o.closure_at_start);
  detail::add_leg_constraints(problem, k, kLegB, T_ULB, T_URB, o.closure_at_start);

  collo::contact::Options contact;
  contact.friction = p.friction;
  contact.max_force = p.max_force();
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
    for (int grf : {GRF_A, GRF_B})
      collo::add_rate_limit(problem, Model::nq + Model::nu + grf, o.touchdown.max_grf_rate);
  if (std::isfinite(o.touchdown.max_foot_speed)) {
    COLLO_CHECK(o.schedule_a && o.schedule_b,
                "a touchdown foot-speed limit needs both feet's contact orders (complementarity "
                "has no known touchdown)");
    const std::pair<const LegIndex*, const collo::contact::Schedule*> feet[2] = {
        {&kLegA, &*o.schedule_a}, {&kLegB, &*o.schedule_b}};
    for (const auto& [leg_ptr, schedule] : feet) {
      const LegIndex leg = *leg_ptr;
      const auto foot_speed = [k, leg](const auto& pt, auto& g) {
        g[0] = k.foot_vertical_speed(leg, pt.q, pt.qd);
      };
      for (int n = 2; n <= o.nodes; ++n)
        if ((*schedule)[n] && !(*schedule)[n - 1])
          problem.add_path_constraint<1>(
              foot_speed, collo::Vector<double, 1>(-o.touchdown.max_foot_speed),
              collo::Vector<double, 1>(std::numeric_limits<double>::infinity()),
              std::array<int, 10>{detail::PI::q(XB), detail::PI::q(YB), detail::PI::q(leg.ur),
                                  detail::PI::q(leg.lr), detail::PI::q(leg.deflection),
                                  detail::PI::qd(XB), detail::PI::qd(YB), detail::PI::qd(leg.ur),
                                  detail::PI::qd(leg.lr), detail::PI::qd(leg.deflection)},
              collo::NodeRange::only(n - 1));
    }
  }

  // One torque per node, as the dissertation's model indexes T by node: J_T at the node points
  // then counts every torque. With a torque per collocation point, the points inside an interval
  // would be free of cost, and the solver uses them (an impulse at the first collocation point
  // and no torque at the nodes), which also leaves Ipopt crawling on a singular reduced Hessian.
  problem.piecewise_constant_controls();
  if (o.cost == Cost::penalty_and_torque) {
    const double scale = 1.0 / (p.gravity * p.total_mass());
    problem.add_integral_cost(
        [scale](const auto& pt) {
          return scale *
                 (pt.u[0] * pt.u[0] + pt.u[1] * pt.u[1] + pt.u[2] * pt.u[2] + pt.u[3] * pt.u[3]);
        },
        std::array<int, 4>{detail::PI::u(0), detail::PI::u(1), detail::PI::u(2), detail::PI::u(3)},
        Problem::Quadrature::node_points);
  }
  return problem;
}

}  // namespace baleka
