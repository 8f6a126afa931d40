// SPDX-License-Identifier: MIT
#pragma once
// The transitions of 5.3.2-5.3.3: the acceleration from standby to a gait's initial state and the
// deceleration from its final state back to rest, each with its contact order given and solved
// in two stages (a feasible point, then J_T).

#include <algorithm>
#include <array>
#include <string>

#include "baleka_gait.hpp"
#include "baleka_guess.hpp"
#include "baleka_solve.hpp"
#include "baleka_speed_class.hpp"

namespace baleka {

/// The states a stitch (eq. 32) leaves out of its match: x_b, the deflections and their rates;
/// x_b alone when `deflections` are matched.
inline std::vector<int> unmatched_states(bool deflections = false) {
  constexpr int nq = Model::nq;
  if (deflections) return {XB};
  return {XB, kLegA.deflection, kLegB.deflection, nq + kLegA.deflection, nq + kLegB.deflection};
}

/// Final (or initial) state bounds that hold `target` within a relative `relaxation` (10 % in
/// 5.3.2), with at least `floor` of slack, except the unmatched states: x_b and the rates free,
/// the deflections within the soles' +-`max_deflection` (these bounds replace the problem's own
/// at that point, so an unmatched deflection must keep its physical range).
inline std::pair<Eigen::VectorXd, Eigen::VectorXd> relaxed_match(const Eigen::VectorXd& target,
                                                                 double relaxation, double floor,
                                                                 bool match_deflections,
                                                                 double max_deflection) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(target.size(), -inf);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(target.size(), inf);
  const std::vector<int> skip = unmatched_states(match_deflections);
  for (int i = 0; i < target.size(); ++i) {
    if (std::find(skip.begin(), skip.end(), i) != skip.end()) continue;
    const double slack = std::max(floor, relaxation * std::abs(target[i]));
    lo[i] = target[i] - slack;
    hi[i] = target[i] + slack;
  }
  for (const LegIndex& leg : {kLegA, kLegB}) {  // matched or not, within the soles' range
    lo[leg.deflection] = std::max(lo[leg.deflection], -max_deflection);
    hi[leg.deflection] = std::min(hi[leg.deflection], max_deflection);
  }
  return {lo, hi};
}

struct TransitionOptions {
  /// N, TT and the touchdown limits; Radau-2 by default. Both feet's contact orders and the cost
  /// are the transition's (accelerate, decelerate).
  ProblemOptions problem{.nodes = 50, .duration = 0.6};
  /// Relative slack of the state match at the junction with the gait. 5.3.2 allows 10 %; the
  /// stitched plan then jumps by up to that share where the transition meets the gait, which
  /// the robot cannot follow (docs/baleka.md, "The junctions"). 0: matched to within `floor`.
  double relaxation = 0;
  double floor = 0.005;  ///< absolute slack of the match [m, rad, m/s, rad/s]
  /// Deceleration only: match the soles' deflections and their rates too. Eq. 32 leaves them
  /// free, and then the 4.0 m/s deceleration started with a sole deflecting at 819 m/s, a kick
  /// from nowhere that the plan rode and the robot could not.
  bool match_deflections = true;
  /// |T| within 30 N m less this in the transition [N m]; the larger of it and
  /// parameters.plan_torque_headroom counts.
  double torque_headroom = 0;
  double knee_max_deg = 160;
  /// Acceleration only: single-leg stances (A, B, A, ...; the last is B's) between the push-off
  /// and the end, for gaits too fast to reach in one push. 0: push, flight, land.
  int strides = 0;
  /// Iteration limit of the first stage, which only has to come near the feasible set: J_T
  /// starts from its last point whether or not it converged. At 1.5 m/s the acceleration's first
  /// stage ran to 1000 iterations (61 s) without converging, and J_T then reached 0.857728 in
  /// 36; stopped at 50, 150 or 300 iterations, J_T reached the same 0.857728 in 53, 54 and 41.
  int feasibility_max_iterations = 150;
  /// Deceleration only: the feet at least this far apart along the walking direction at the end
  /// [m], 7.1's "deceleration with the largest leg separation" (a wider base to stop on); 0: no
  /// bound, as 5.3.3.
  double final_foot_spread = 0;
  /// The robot (its knee_max is replaced by knee_max_deg).
  Parameters parameters{};

  /// Every option checked before any work (accelerate() and decelerate() call it first).
  /// `which` is "accel" or "decel": the messages name --accel-nodes, --decel-duration, ... as
  /// the program's user typed them (docs/input-checks.md).
  void check(const std::string& which) const;
};

/// The largest final_foot_spread: two legs of 0.5 m at most reach 1 m apart.
inline constexpr double kMaxFootSpread = 1.0;

/// The acceleration's push-off: both feet on the ground for the first 30 % of the nodes.
inline int push_off_nodes(int nodes) { return static_cast<int>(0.3 * nodes); }

/// The most single-leg strides acceleration_order() can place after the push-off of N nodes:
/// each of the 2 s + 1 flights and stances needs a node.
inline int max_acceleration_strides(int nodes) {
  return std::max(0, (nodes - push_off_nodes(nodes) - 1) / 2);
}

inline void TransitionOptions::check(const std::string& which) const {
  const bool acceleration = which == "accel";
  // A transition's contact order is always given (accelerate() and decelerate() set it), so a
  // touchdown speed limit is checked as on a problem with one: before, the pipeline refused
  // --touchdown-speed for every transition.
  ProblemOptions with_order = problem;
  for (auto* s : {&with_order.schedule_a, &with_order.schedule_b})
    if (!*s && problem.nodes >= 0) *s = collo::contact::Schedule(problem.nodes + 1, false);
  // The acceleration needs a push-off node: 0.3 N >= 1.
  check_problem_options(with_order, "--" + which + "-nodes", "--" + which + "-duration",
                        acceleration ? 4 : 2);
  if (acceleration)
    COLLO_CHECK(strides >= 0 && strides <= max_acceleration_strides(problem.nodes),
                "--accel-strides is "
                    << strides << " (expected 0 .. " << max_acceleration_strides(problem.nodes)
                    << " for --accel-nodes " << problem.nodes
                    << ": each flight and stance after the 30 % push-off needs a node)");
  COLLO_CHECK(feasibility_max_iterations >= 1,
              "--feasibility-iter is "
                  << feasibility_max_iterations << " (the transition's feasibility stage limit is "
                  << feasibility_max_iterations << " iterations; expected >= 1)");
  COLLO_CHECK(std::isfinite(final_foot_spread) && final_foot_spread >= 0 &&
                  final_foot_spread <= kMaxFootSpread && (final_foot_spread == 0 || !acceleration),
              "--decel-foot-spread is " << final_foot_spread << " m (expected 0 .. "
                                        << kMaxFootSpread
                                        << " m, the legs' reach, and only for a deceleration)");
  COLLO_CHECK(std::isfinite(relaxation) && relaxation >= 0 && relaxation <= 1,
              "--" << which << "-relaxation is " << relaxation
                   << " (expected 0 .. 1: the share of each state the junction may differ by)");
  COLLO_CHECK(std::isfinite(torque_headroom) && torque_headroom >= 0 &&
                  torque_headroom < parameters.torque_limit,
              "--" << which << "-torque-headroom is " << torque_headroom << " N m (expected 0 .. "
                   << parameters.torque_limit << " N m, below the torque limit)");
  COLLO_CHECK(std::isfinite(floor) && floor >= 0 && floor <= 1,
              "--match-floor is " << floor
                                  << " (expected 0 .. 1: the junction's absolute slack for states "
                                     "near zero)");
  const double knee_min_deg = parameters.knee_min * 180 / std::numbers::pi;
  COLLO_CHECK(std::isfinite(knee_max_deg) && knee_max_deg > knee_min_deg && knee_max_deg <= 180,
              which << " knee maximum is " << knee_max_deg << " deg (expected above "
                    << knee_min_deg << " deg and at most 180 deg)");
  parameters.validate();
}

/// Standby (6.4): body at (0, 0.35) m, feet on the ground under the hips, at rest.
inline Eigen::VectorXd standby_state(const Model& model) {
  return rest_state(model.kinematics(), 0.0, 0.35, 0.0, 0.0);
}

namespace detail {
inline Model transition_model(const TransitionOptions& t) {
  Parameters p = t.parameters;
  p.plan_torque_headroom = std::max(p.plan_torque_headroom, t.torque_headroom);
  return model_with_knee_max(p, t.knee_max_deg);
}

/// The transition's problem options, with (yet empty) contact orders for both feet.
inline ProblemOptions transition_problem(const TransitionOptions& t) {
  const int N = t.problem.nodes;
  const double TT = t.problem.duration;
  COLLO_CHECK(N >= 2 && TT > 0 && t.relaxation >= 0 && t.floor >= 0,
              "transition options: N " << N << ", TT " << TT << " s, relaxation " << t.relaxation
                                       << ", floor " << t.floor
                                       << " (expected N >= 2, TT > 0, relaxation and floor >= 0)");
  ProblemOptions po = t.problem;
  po.schedule_a = collo::contact::Schedule(N + 1, false);
  po.schedule_b = collo::contact::Schedule(N + 1, false);
  return po;
}

/// World foot positions of a state.
inline std::array<Eigen::Vector2d, 2> feet_of(const Model& model, const Eigen::VectorXd& x) {
  const Kinematics& k = model.kinematics();
  std::array<Eigen::Vector2d, 2> f;
  int l = 0;
  for (const LegIndex& leg : {kLegA, kLegB})
    f[l++] = k.foot(x[XB], x[YB], x[leg.ur], x[leg.lr], x[leg.deflection]);
  return f;
}

/// A transition guess: the body moves linearly from `from` to `to`; a foot stands still during
/// each stance (at its start position in a stance from n = 1, at its end position in one to
/// n = N, under the body's mid-stance position otherwise) and moves on a 5 cm arc in between, from
/// its start position or to its end position when a flight begins or ends the transition.
inline collo::Solution transition_guess(const Model& model, double T, const Eigen::VectorXd& from,
                                        const Eigen::VectorXd& to,
                                        const collo::contact::Schedule* schedules[2]) {
  const std::array<Eigen::Vector2d, 2> f0 = feet_of(model, from), f1 = feet_of(model, to);
  const int N = static_cast<int>(schedules[0]->size()) - 1;
  const auto body = [&](double s) {
    return Eigen::Vector2d((1 - s) * from[XB] + s * to[XB], (1 - s) * from[YB] + s * to[YB]);
  };
  // Anchors of each foot: (first s, last s, position) of its stances, plus its start and end
  // positions as zero-length anchors where a flight begins or ends the transition.
  struct Anchor {
    double first, last;
    Eigen::Vector2d at;
  };
  std::array<std::vector<Anchor>, 2> anchors;
  for (int l = 0; l < 2; ++l) {
    const collo::contact::Schedule& c = *schedules[l];
    std::vector<Anchor>& a = anchors[l];
    for (int n = 1; n <= N; ++n) {
      if (!c[n]) continue;
      const double first = static_cast<double>(n - 1) / N, last = static_cast<double>(n) / N;
      if (!a.empty() && a.back().last >= first - 1e-12)
        a.back().last = last;
      else
        a.push_back({first, last, Eigen::Vector2d::Zero()});
    }
    for (Anchor& st : a) {
      if (st.first == 0.0)
        st.at = f0[l];
      else if (st.last >= 1.0)
        st.at = f1[l];
      else
        st.at = Eigen::Vector2d(body(0.5 * (st.first + st.last)).x(), 0.0);
    }
    if (a.empty() || a.front().first > 0.0) a.insert(a.begin(), {0.0, 0.0, f0[l]});
    if (a.back().last < 1.0) a.push_back({1.0, 1.0, f1[l]});
  }
  return guess_from_paths(
      model, T, body,
      [&](int l, double s) {
        const std::vector<Anchor>& a = anchors[l];
        for (const Anchor& st : a)
          if (s >= st.first && s <= st.last) return st.at;
        std::size_t next = 1;
        while (next < a.size() && a[next].first < s) ++next;
        const Anchor& p = a[next - 1];
        const Anchor& q = a[std::min(next, a.size() - 1)];
        const double phase =
            q.first > p.last ? std::clamp((s - p.last) / (q.first - p.last), 0.0, 1.0) : 1.0;
        Eigen::Vector2d at = (1 - phase) * p.at + phase * q.at;
        at.y() += 0.05 * std::sin(std::numbers::pi * phase);
        return at;
      },
      schedules);
}

// A transition (acceleration or deceleration) with its contact order given, so J_GP = 0, in two
// stages with the monotone barrier: a feasible point first (no cost), then J_T from it. In one
// stage from the guess Ipopt stopped at 400 iterations on the 1.5 m/s deceleration and took 378
// on the acceleration (adaptive barrier); docs/baleka.md has the two-stage counts.
template <class MakeProblem>
StagedResult solve_transition(MakeProblem make, const collo::Solution& guess,
                              const TransitionOptions& t, const collo::IpoptOptions& ipopt) {
  COLLO_CHECK(t.feasibility_max_iterations >= 1, "the transition's feasibility stage limit is "
                                                     << t.feasibility_max_iterations
                                                     << " iterations (expected >= 1)");
  // J_T starts from the feasibility stage's last point even when that stage did not converge:
  // at 1.5 m/s an acceleration whose first stage ended Infeasible_Problem_Detected (adaptive
  // barrier, 807 iterations) converged from there in 36.
  return solve_two_stage(make, {.ipopt = ipopt,
                                .barrier = Barrier::monotone,
                                .first_stage_max_iterations = t.feasibility_max_iterations,
                                .guess = &guess});
}
}  // namespace detail

/// The acceleration's TT, strides and GRF rate limit by speed class (rules_of(),
/// baleka_speed_class.hpp).
inline TransitionOptions acceleration_setup(double speed) {
  const ClassRules& rules = rules_of(speed_class(speed));
  TransitionOptions t;
  t.problem.duration = rules.acceleration_duration;
  t.strides = rules.acceleration_strides;
  t.problem.touchdown.max_grf_rate = rules.acceleration_grf_rate;
  t.torque_headroom = rules.acceleration_torque_headroom;
  return t;
}

/// The deceleration's TT and GRF rate limit by speed class (rules_of()).
inline TransitionOptions deceleration_setup(double speed) {
  const ClassRules& rules = rules_of(speed_class(speed));
  TransitionOptions t;
  t.problem.duration = rules.deceleration_duration;
  t.problem.touchdown.max_grf_rate = rules.deceleration_grf_rate;
  return t;
}

/// How a half gait begins, which is how an acceleration into it must end: each foot's contact at
/// n = 1 and, for a foot in flight there, how many nodes before n = 1 it lifted off (0: not in
/// the acceleration's landing phase).
struct GaitEntry {
  bool a_in_contact = false, b_in_contact = false;
  int a_lifted_nodes_ago = 0, b_lifted_nodes_ago = 0;
};

/// The entry of a half gait with contact order (a, b). A gait that begins with both feet in the
/// air ("A ....####, B ####." at 1.5 m/s) is entered from the stance of the foot that lifted off
/// last: under the leg swap (eq. 35) foot A at n = 1 is foot B at N, so when B's last stance ends
/// k nodes before N (k <= 0.3 N), foot A lifted off k nodes before the gait began, and the
/// reverse. A gait with a foot down at n = 1 is entered with that foot down, as before.
inline GaitEntry gait_entry(const collo::contact::Schedule& a, const collo::contact::Schedule& b) {
  COLLO_CHECK(a.size() == b.size() && a.size() >= 2, "contact orders of "
                                                         << a.size() - 1 << " and " << b.size() - 1
                                                         << " nodes (expected the same N >= 1)");
  const int N = static_cast<int>(a.size()) - 1;
  GaitEntry entry{a[1], b[1]};
  if (a[1] || b[1]) return entry;
  const auto lifted = [N](const collo::contact::Schedule& other) {
    int k = 0;
    while (k < N && !other[N - k]) ++k;
    return k >= 1 && k < N && k <= 0.3 * N ? k : 0;
  };
  const int ka = lifted(b), kb = lifted(a);
  if (ka > 0 && (kb == 0 || ka <= kb))
    entry.a_lifted_nodes_ago = ka;
  else if (kb > 0)
    entry.b_lifted_nodes_ago = kb;
  return entry;
}

/// The acceleration's contact order: both feet push off for the first 30 % of the nodes. Without
/// strides both are then in flight to 70 % and each foot takes the gait's contact state at n = 1;
/// a foot that lifted off k nodes before the gait began (GaitEntry) lands at 70 % too and lifts
/// off k nodes before the end, else a gait that begins in the air would ask for a flight from
/// 30 % to the end (0.42 s at 1.5 m/s: every such acceleration failed, docs/baleka.md).
/// With s strides the nodes after the push-off are split into 2 s + 1 equal parts, flight and
/// single-leg stances alternating (the last stance B's), and the feet end in flight.
inline std::array<collo::contact::Schedule, 2> acceleration_order(int nodes, int strides,
                                                                  const GaitEntry& entry) {
  COLLO_CHECK(strides >= 0, "acceleration strides is " << strides << " (expected >= 0)");
  std::array<collo::contact::Schedule, 2> order{collo::contact::Schedule(nodes + 1, false),
                                                collo::contact::Schedule(nodes + 1, false)};
  const int push = push_off_nodes(nodes), rest = nodes - push;
  for (int n = 1; n <= nodes; ++n) {
    if (n <= push) {
      order[0][n] = order[1][n] = true;
    } else if (strides == 0) {
      const bool land = n > 0.7 * nodes;
      const auto down = [&](bool in_contact, int lifted_nodes_ago) {
        return land && (in_contact || (lifted_nodes_ago > 0 && n <= nodes - lifted_nodes_ago));
      };
      order[0][n] = down(entry.a_in_contact, entry.a_lifted_nodes_ago);
      order[1][n] = down(entry.b_in_contact, entry.b_lifted_nodes_ago);
    } else {
      const int part = (n - push - 1) * (2 * strides + 1) / rest;  // equal parts of the rest
      if (part % 2 == 1) {
        const int stance = part / 2;  // 0 .. strides - 1; the last one is B's
        order[(strides - 1 - stance) % 2 == 0 ? 1 : 0][n] = true;
      }
    }
  }
  return order;
}

/// acceleration_order() into a gait entered with each foot's contact at n = 1 and no lift-off.
inline std::array<collo::contact::Schedule, 2> acceleration_order(int nodes, int strides,
                                                                  bool a_starts_in_contact,
                                                                  bool b_starts_in_contact) {
  return acceleration_order(nodes, strides, GaitEntry{a_starts_in_contact, b_starts_in_contact});
}

/// Acceleration (5.3.2): from standby to the gait's initial state (within `relaxation` and
/// `floor`, x_b and deflections free), Radau-2, with acceleration_order()'s contact order.
inline StagedResult accelerate(const Eigen::VectorXd& gait_start, const GaitEntry& entry,
                               const TransitionOptions& t, const collo::IpoptOptions& ipopt) {
  t.check("accel");
  const Model model = detail::transition_model(t);
  const int N = t.problem.nodes;
  ProblemOptions po = detail::transition_problem(t);
  const auto order = acceleration_order(N, t.strides, entry);
  po.schedule_a = order[0];
  po.schedule_b = order[1];
  const Eigen::VectorXd x0 = standby_state(model);
  const auto [lo, hi] =
      relaxed_match(gait_start, t.relaxation, t.floor, false, t.parameters.max_deflection);
  Eigen::VectorXd end = gait_start;
  end[XB] =
      std::max(0.05, gait_start[Problem::position(collo::var::qd(XB))] * t.problem.duration * 0.5);
  const collo::contact::Schedule* schedules[2] = {&*po.schedule_a, &*po.schedule_b};
  const collo::Solution guess =
      detail::transition_guess(model, t.problem.duration, x0, end, schedules);
  return detail::solve_transition(
      [&](Cost cost) {
        po.cost = cost;
        Problem problem = make_problem(model, po);
        problem.fix_initial_state(x0);
        problem.bound_final_state(lo, hi);
        return problem;
      },
      guess, t, ipopt);
}

/// accelerate() into a gait entered with each foot's contact at n = 1 and no lift-off.
inline StagedResult accelerate(const Eigen::VectorXd& gait_start, bool a_starts_in_contact,
                               bool b_starts_in_contact, const TransitionOptions& t,
                               const collo::IpoptOptions& ipopt) {
  return accelerate(gait_start, GaitEntry{a_starts_in_contact, b_starts_in_contact}, t, ipopt);
}

/// Deceleration (5.3.3): from the gait's final state (within `relaxation` and `floor`, x_b
/// free and starting at 0, the deflections matched unless `match_deflections` is off) to rest,
/// every velocity zero over the last 20 % of the nodes except the body's forward speed, which may
/// not be negative. Contact order: a foot on the ground at the gait's end stays down, one in flight
/// lands at 30 % of the nodes.
inline StagedResult decelerate(const Eigen::VectorXd& gait_end, bool a_ends_in_contact,
                               bool b_ends_in_contact, const TransitionOptions& t,
                               const collo::IpoptOptions& ipopt) {
  t.check("decel");
  const Model model = detail::transition_model(t);
  const int N = t.problem.nodes;
  constexpr int nq = Model::nq;
  ProblemOptions po = detail::transition_problem(t);
  for (int n = 1; n <= N; ++n) {
    (*po.schedule_a)[n] = a_ends_in_contact || n > 0.3 * N;
    (*po.schedule_b)[n] = b_ends_in_contact || n > 0.3 * N;
  }
  Eigen::VectorXd start = gait_end;
  start[XB] = 0.0;
  auto [lo, hi] =
      relaxed_match(start, t.relaxation, t.floor, t.match_deflections, t.parameters.max_deflection);
  lo[XB] = hi[XB] = 0.0;
  const Eigen::VectorXd rest = standby_state(model);
  Eigen::VectorXd end = rest;
  end[XB] = std::max(0.05, 0.5 * gait_end[nq + XB] * t.problem.duration);
  const collo::contact::Schedule* schedules[2] = {&*po.schedule_a, &*po.schedule_b};
  const collo::Solution guess =
      detail::transition_guess(model, t.problem.duration, start, end, schedules);
  return detail::solve_transition(
      [&](Cost cost) {
        po.cost = cost;
        Problem problem = make_problem(model, po);
        problem.bound_initial_state(lo, hi);
        const collo::NodeRange last_fifth = collo::NodeRange::from(static_cast<int>(0.8 * N) + 1);
        const double inf = std::numeric_limits<double>::infinity();
        for (int i = 0; i < nq; ++i)
          problem.bound(collo::var::qd(i), 0.0, i == XB ? inf : 0.0, last_fifth);
        if (t.final_foot_spread > 0) {
          // (PF_xA - PF_xB)^2 >= spread^2: either foot may be the front one.
          using collo::var::q;
          const Kinematics k = model.kinematics();
          problem.add_path_constraint(
              collo::reads(q(XB), q(YB), q(kLegA.ur), q(kLegA.lr), q(kLegA.deflection), q(kLegB.ur),
                           q(kLegB.lr), q(kLegB.deflection)),
              [k](const auto& xb, const auto& yb, const auto& ura, const auto& lra, const auto& da,
                  const auto& urb, const auto& lrb, const auto& db) {
                const auto dx = k.foot(xb, yb, ura, lra, da).x() - k.foot(xb, yb, urb, lrb, db).x();
                return dx * dx;
              },
              t.final_foot_spread * t.final_foot_spread, inf, collo::NodeRange::only(N));
        }
        return problem;
      },
      guess, t, ipopt);
}

}  // namespace baleka
