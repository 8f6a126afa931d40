// SPDX-License-Identifier: MIT
#pragma once
// The steady-state half gait of the dissertation's section 5.3.1: average body speed (eq. 34),
// leg-swap periodicity (eq. 35), torque transition (eq. 36), the initial conditions at n = 1 and,
// optionally, a contact order per foot (algorithms 1-3).
//
//   baleka::GaitOptions o;               // 1.5 m/s, TT 0.7 s, knees <= 160 deg, Radau-2, N 50
//   o.contact_a = baleka::schedule_between(o.nodes, 0.0, 0.75);
//   o.contact_b = baleka::schedule_between(o.nodes, 0.9, 1.0);
//   baleka::GaitResult r = baleka::solve_gait(o, baleka::ipopt_options());

#include <optional>
#include <string>

#include "baleka_pose.hpp"
#include "baleka_solve.hpp"

namespace baleka {

struct GaitOptions {
  double speed = 1.5;            ///< desired average body speed X_bDes [m/s] (eq. 34)
  double duration = 0.7;         ///< TT [s]: the horizon is TT * sum(h), h in [h_min, h_max]
  double knee_max_deg = 160.0;   ///< maximum knee angle [deg] (table 4, algorithms 1-3)
  double min_body_height = 0.25; ///< Y_b lower bound [m] (algorithms 2-3)
  double start_foot_x = 0.05;    ///< PF_x of both feet at n = 1 is at most this [m]
  double flight_clearance = 0.03; ///< PF_y at n = 1 of a foot scheduled in flight there [m]
  int transition_nodes = 5;      ///< i = 1..this in eq. 36
  int nodes = 50;
  collo::ButcherTableau tableau = collo::radau_iia(2);
  double h_min = 0.5, h_max = 1.2;
  std::optional<collo::contact::Schedule> contact_a, contact_b;  ///< entries 1..N
};

/// A contact schedule for N nodes: in contact for n in [first, last) * N ... as the
/// dissertation's "if n < 0.75 N" conditions read (fractions of N).
inline collo::contact::Schedule schedule_between(int nodes, double first, double last) {
  collo::contact::Schedule s(nodes + 1, false);
  for (int n = 1; n <= nodes; ++n) s[n] = n >= first * nodes && n < last * nodes;
  if (last >= 1.0) s[nodes] = true;
  return s;
}

/// The leg-swap map of eq. 35 plus the body's own periodic states (y_b and the body velocities):
/// pairs (first-point state, last-point state). x_b and the deflections are excluded.
inline std::vector<std::pair<int, int>> leg_swap_periodicity() {
  std::vector<std::pair<int, int>> pairs;
  const int nq = Model::nq;
  const LegIndex a = kLegA, b = kLegB;
  const std::pair<int, int> legs[4] = {{a.ul, b.ul}, {a.ll, b.ll}, {a.ur, b.ur}, {a.lr, b.lr}};
  for (const auto& [ia, ib] : legs)
    for (int offset : {0, nq}) {
      pairs.emplace_back(ia + offset, ib + offset);
      pairs.emplace_back(ib + offset, ia + offset);
    }
  pairs.emplace_back(YB, YB);
  pairs.emplace_back(nq + XB, nq + XB);
  pairs.emplace_back(nq + YB, nq + YB);
  return pairs;
}

/// The state vector with legs A and B swapped (x_b and deflections kept): the second half of
/// the gait cycle from the first.
inline Eigen::VectorXd swap_legs(const Eigen::VectorXd& x) {
  Eigen::VectorXd y = x;
  for (const auto& [first, last] : leg_swap_periodicity()) y[first] = x[last];
  return y;
}

namespace detail {
inline Model gait_model(const GaitOptions& o) {
  Parameters p;
  p.knee_max = o.knee_max_deg * std::numbers::pi / 180.0;
  return Model(p);
}

inline void check_gait_options(const GaitOptions& o) {
  COLLO_CHECK(std::isfinite(o.speed) && o.speed >= 0,
              "gait speed is " << o.speed << " m/s (expected >= 0)");
  COLLO_CHECK(o.nodes >= 2, "gait N is " << o.nodes << " (expected N >= 2)");
  COLLO_CHECK(o.transition_nodes >= 0,
              "torque transition nodes is " << o.transition_nodes << " (expected >= 0)");
  for (const auto* s : {&o.contact_a, &o.contact_b})
    if (*s)
      COLLO_CHECK(static_cast<int>((*s)->size()) == o.nodes + 1,
                  "contact schedule has " << (*s)->size() << " entries (expected N + 1 = "
                                          << o.nodes + 1 << ")");
}

/// A standing pose at (x_b, y_b) with both feet under the hips, moving at `speed`.
inline Eigen::VectorXd moving_pose(const Kinematics& k, double xb, double yb, double speed) {
  Eigen::VectorXd x = rest_state(k, xb, yb, xb, 0.0);
  x[Model::nq + XB] = speed;
  return x;
}
}  // namespace detail

/// The half-gait problem with the given cost.
inline Problem make_gait(const Model& model, const GaitOptions& o, Cost cost) {
  detail::check_gait_options(o);
  ProblemOptions po;
  po.tableau = o.tableau;
  po.nodes = o.nodes;
  po.duration = o.duration;
  po.h_min = o.h_min;
  po.h_max = o.h_max;
  po.cost = cost;
  Problem problem = make_problem(model, po);
  const Kinematics k = model.kinematics();
  const Parameters& p = model.parameters();
  using PI = collo::PointIndex<Policy>;
  const double inf = std::numeric_limits<double>::infinity();
  constexpr int nq = Model::nq;

  problem.add_average_rate(XB, o.speed);
  problem.add_periodicity(leg_swap_periodicity());
  // Eq. 36: T_A[n = i] = T_B[N - i - 1] and T_B[n = i] = T_A[N - i - 1], i = 1..5, kept to
  // i < N - i - 1 so that no pair links a node with itself.
  const int N = o.nodes;
  constexpr int kStageU = PI::u(0) - 2 * nq;  // controls' position among the stage variables
  for (int i = 1; i <= o.transition_nodes && i < N - i - 1; ++i) {
    problem.link_stage_variables(i, kStageU + T_ULA, N - i - 1, kStageU + T_ULB);
    problem.link_stage_variables(i, kStageU + T_URA, N - i - 1, kStageU + T_URB);
    problem.link_stage_variables(i, kStageU + T_ULB, N - i - 1, kStageU + T_ULA);
    problem.link_stage_variables(i, kStageU + T_URB, N - i - 1, kStageU + T_URA);
  }

  // Initial conditions at n = 1 (5.3.1): x_b = 0, feet x <= 0.05 m; deflections and their rates
  // zero for every foot that is not scheduled in contact there (all feet without a schedule).
  problem.fix_initial_state(XB, 0.0);
  const std::optional<collo::contact::Schedule>* schedules[2] = {&o.contact_a, &o.contact_b};
  const LegIndex legs[2] = {kLegA, kLegB};
  for (int l = 0; l < 2; ++l) {
    const LegIndex leg = legs[l];
    const bool starts_in_contact = *schedules[l] && (**schedules[l])[1];
    if (!starts_in_contact) {
      problem.fix_initial_state(leg.deflection, 0.0);
      problem.fix_initial_state(nq + leg.deflection, 0.0);
    }
    const double clearance = *schedules[l] && !starts_in_contact ? o.flight_clearance : -inf;
    problem.add_path_constraint<2>(
        [k, leg](const auto& pt, auto& g) {
          const auto& q = pt.q;
          g = k.foot(q[XB], q[YB], q[leg.ur], q[leg.lr], q[leg.deflection]);
        },
        Eigen::Vector2d(-inf, clearance), Eigen::Vector2d(o.start_foot_x, inf),
        std::array<int, 5>{PI::q(XB), PI::q(YB), PI::q(leg.ur), PI::q(leg.lr),
                           PI::q(leg.deflection)},
        collo::NodeRange::only(0));
  }
  problem.bound_state(YB, o.min_body_height, p.boom_pivot_height + p.boom_valid_fraction * p.boom_radius_y);

  if (o.contact_a) collo::contact::impose_schedule(problem, foot_a(model), *o.contact_a);
  if (o.contact_b) collo::contact::impose_schedule(problem, foot_b(model), *o.contact_b);

  // Default guess: standing at 0.35 m, moving at the desired speed, carried forward by
  // speed * TT.
  const Eigen::VectorXd start = detail::moving_pose(k, 0.0, 0.35, o.speed);
  const Eigen::VectorXd end = detail::moving_pose(k, o.speed * o.duration, 0.35, o.speed);
  problem.guess_linear(start, end);
  return problem;
}

struct GaitResult {
  collo::Solution penalty;  ///< stage 1: J_GP only
  collo::Solution final;    ///< stage 2: J_GP + J_T
};

/// Two-stage solve (5.1.5) from the default guess, or from `guess` if given.
inline GaitResult solve_gait(const GaitOptions& o, const collo::IpoptOptions& ipopt,
                             const collo::Solution* guess = nullptr) {
  const Model model = detail::gait_model(o);
  GaitResult r;
  Problem first = make_gait(model, o, Cost::penalty);
  if (guess) first.set_guess(*guess);
  r.penalty = collo::solve(first, ipopt);
  Problem second = make_gait(model, o, Cost::penalty_and_torque);
  if (r.penalty.primal.size() > 0) second.set_guess(r.penalty);
  r.final = collo::solve(second, ipopt);
  return r;
}

}  // namespace baleka
