// SPDX-License-Identifier: MIT
#pragma once
// The steady-state half gait of the dissertation's section 5.3.1: average body speed (eq. 34),
// leg-swap periodicity (eq. 35), torque transition (eq. 36), the initial conditions at n = 1 and,
// optionally, a contact order per foot (algorithms 1-3).
//
//   baleka::GaitOptions o;               // 1.5 m/s, TT 0.7 s, knees <= 160 deg, Radau-2, N 50
//   o.problem.schedule_a = baleka::schedule_between(o.problem.nodes, 0.0, 0.75);
//   o.problem.schedule_b = baleka::schedule_between(o.problem.nodes, 0.9, 1.0);
//   baleka::StagedResult r = baleka::solve_gait(o, baleka::ipopt_options());

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "baleka_guess.hpp"
#include "baleka_solve.hpp"
#include "baleka_speed_class.hpp"

namespace baleka {

/// The largest n of eq. 36 accepted for N nodes. Node i is linked with node N - i - 1, and
/// i < N - i - 1 keeps the pairs apart: (N - 2) / 2. The dissertation's 5 is accepted on any mesh
/// (make_gait keeps it to i < N - i - 1 on a small one); a larger n must fit the mesh, or it would
/// be cut silently (at N = 50, n = 100 became 24 and ran to Ipopt's iteration limit).
inline constexpr int kDissertationTransitionNodes = 5;
struct GaitOptions {
  /// Integrator, mesh (N, TT: the horizon is TT * sum(h), h in [h_min, h_max]), contact order per
  /// foot (entries 1..N; none: complementarity) and touchdown limits. The cost and the closure at
  /// the start are the gait's (make_gait). The default guess's steps are h_guess: the solved gaits
  /// end near t[N] = 0.5-0.55 TT, but a guess at h = 0.55 made the 0.5 m/s walk infeasible for
  /// Ipopt where h = 1 solves it (92 iterations; 1.5 m/s: 76 at 0.55, 83 at 1).
  ProblemOptions problem{.duration = 0.7};
  double speed = 1.5;             ///< desired average body speed X_bDes [m/s] (eq. 34)
  double knee_max_deg = 160.0;    ///< maximum knee angle [deg] (table 4, algorithms 1-3)
  double min_body_height = 0.25;  ///< Y_b lower bound [m] (algorithms 2-3)
  double start_foot_x = 0.05;     ///< PF_x of both feet at n = 1 is at most this [m]
  /// PF_y at n = 1 of a foot scheduled in flight there [m] (0 for a searched order:
  /// with_searched_order).
  double flight_clearance = 0.03;
  int transition_nodes = kDissertationTransitionNodes;  ///< i = 1..this in eq. 36
  /// Also hold y_b and the body's velocities periodic. Eq. 35 as written pairs only the legs'
  /// states, but a half gait that ends lower or slower than it began does not repeat; off only
  /// to compare with the dissertation.
  bool periodic_body = true;
  /// Solve in a child process (collo/solvers/isolated.hpp), so that several gaits can be solved
  /// at once: Debian's MUMPS is not thread-safe.
  bool isolated = false;
  /// Without a contact order: stage 1 (J_GP) as the relaxation homotopy, or as one solve at
  /// GP_max = 1e-6 (the dissertation's penalty form).
  Mpcc mpcc = Mpcc::homotopy;
  Homotopy homotopy{};
  /// The robot (its knee_max is replaced by knee_max_deg).
  Parameters parameters{};
  /// Conditions at n = 1 as one of algorithms 1-3 states them (use_dissertation_order()).
  /// Without them, the generic rule: every foot not scheduled in contact at n = 1 has zero
  /// deflection, and one scheduled in flight there is at least flight_clearance high (5.3.1's BWE
  /// setup).
  std::optional<StartConditions> start;
  std::vector<Clearance> clearances;

  /// Every option checked before any work (make_gait() and solve_gait() call it first), with
  /// the `baleka gait` option's name in the message (docs/input-checks.md).
  void check() const;
};

inline int max_transition_nodes(int nodes) {
  return std::max(kDissertationTransitionNodes, (nodes - 2) / 2);
}

inline void GaitOptions::check() const {
  check_speed(speed, "--speed");
  check_problem_options(problem, "--nodes", "--duration");
  const int N = problem.nodes;
  COLLO_CHECK(
      transition_nodes >= 0 && transition_nodes <= max_transition_nodes(N),
      "--transition-nodes is "
          << transition_nodes << " (expected 0 .. " << max_transition_nodes(N) << " for --nodes "
          << N << ": eq. 36 links node i with N - i - 1 for i < N - i - 1, i.e. up to (N - 2) / 2"
          << ", or the dissertation's 5 on a smaller mesh)");
  const double knee_min_deg = parameters.knee_min * 180 / std::numbers::pi;
  COLLO_CHECK(std::isfinite(knee_max_deg) && knee_max_deg > knee_min_deg && knee_max_deg <= 180,
              "--knee-max is " << knee_max_deg << " deg (expected above the knee minimum "
                               << knee_min_deg << " deg and at most 180 deg)");
  const double boom_top =
      parameters.boom_pivot_height + parameters.boom_valid_fraction * parameters.boom_radius_y;
  COLLO_CHECK(std::isfinite(min_body_height) && min_body_height < boom_top,
              "gait body-height bound is " << min_body_height << " m (expected below the boom's "
                                           << boom_top << " m)");
  COLLO_CHECK(std::isfinite(start_foot_x) && std::isfinite(flight_clearance),
              "gait start_foot_x " << start_foot_x << " m, flight_clearance " << flight_clearance
                                   << " m (expected finite)");
  for (const Clearance& c : clearances)
    COLLO_CHECK((c.foot == 0 || c.foot == 1) && c.first >= 0 && c.first <= c.last && c.last <= 1 &&
                    std::isfinite(c.height),
                "clearance of foot " << c.foot << " over (" << c.first << ", " << c.last
                                     << ") N at " << c.height
                                     << " m (expected foot 0 or 1, 0 <= first <= last <= 1, a "
                                        "finite height)");
  homotopy.check();
  parameters.validate();
}

/// The leg-swap map of eq. 35 plus the body's own periodic states (y_b and the body velocities):
/// pairs (first-point state, last-point state). x_b and the deflections are excluded.
inline std::vector<std::pair<collo::Variable, collo::Variable>> leg_swap_periodicity(
    bool periodic_body = true) {
  using namespace collo::var;
  std::vector<std::pair<collo::Variable, collo::Variable>> pairs;
  const LegIndex a = kLegA, b = kLegB;
  const std::pair<int, int> legs[4] = {{a.ul, b.ul}, {a.ll, b.ll}, {a.ur, b.ur}, {a.lr, b.lr}};
  for (const auto& [ia, ib] : legs)
    for (const auto part : {q, qd}) {
      pairs.emplace_back(part(ia), part(ib));
      pairs.emplace_back(part(ib), part(ia));
    }
  if (!periodic_body) return pairs;
  pairs.emplace_back(q(YB), q(YB));
  pairs.emplace_back(qd(XB), qd(XB));
  pairs.emplace_back(qd(YB), qd(YB));
  return pairs;
}

/// The state vector with legs A and B swapped (x_b and deflections kept): the second half of
/// the gait cycle from the first.
inline Eigen::VectorXd swap_legs(const Eigen::VectorXd& x) {
  Eigen::VectorXd y = x;
  for (const auto& [first, last] : leg_swap_periodicity())
    y[Problem::position(first)] = x[Problem::position(last)];
  return y;
}

/// The robot with its knee limit replaced by `knee_max_deg` (a gait's or transition's).
inline Model model_with_knee_max(Parameters p, double knee_max_deg) {
  p.knee_max = knee_max_deg * std::numbers::pi / 180.0;
  return Model(p);
}

namespace detail {
inline Model gait_model(const GaitOptions& o) {
  return model_with_knee_max(o.parameters, o.knee_max_deg);
}

}  // namespace detail

/// A gait's setup for `speed` and N: with no search setup, the Radau-2 gait of algorithms 1-3
/// (h in [0.5, 1.2], knees <= 160 deg, the speed class's TT and body-height bound); with one of
/// table 4's, the Backward Euler solve of the contact-order search (3.3: h in [0.5, 1.0], the
/// setup's TT and knee limit). No contact order is set (use_dissertation_order() sets one).
inline GaitOptions gait_setup(double speed, int nodes,
                              const std::optional<SearchSetup>& search = std::nullopt) {
  GaitOptions o;
  o.speed = speed;
  o.problem.nodes = nodes;
  o.problem.h_min = 0.5;
  if (search) {
    o.problem.tableau = collo::radau_iia(1);
    o.problem.h_max = 1.0;
    o.problem.duration = search->duration;
    o.knee_max_deg = search->knee_max_deg;
    return o;
  }
  const ClassRules& rules = rules_of(speed_class(speed));
  o.problem.tableau = collo::radau_iia(2);
  o.problem.h_max = 1.2;
  o.knee_max_deg = 160;
  o.problem.duration = rules.duration;
  o.min_body_height = rules.min_body_height;
  return o;
}

/// Algorithms 1-3 for a speed class (baleka_speed_class.hpp): the class's contact order, and at
/// n = 1 the deflection and foot height conditions the algorithm states.
inline void use_dissertation_order(GaitOptions& o, SpeedClass c) {
  const ContactOrder order = contact_order(c, o.problem.nodes);
  o.problem.schedule_a = order.a;
  o.problem.schedule_b = order.b;
  const ClassConditions conditions = conditions_of(c);
  o.start = conditions.start;
  o.clearances = conditions.clearances;
}

/// The kinematic initial guess of the half gait (baleka_guess.hpp): without a contact order,
/// the stances of the speed class's (algorithms 1-3).
inline collo::Solution kinematic_guess(const Model& model, const GaitOptions& o) {
  const ContactOrder pattern = contact_order(speed_class(o.speed), o.problem.nodes);
  const collo::contact::Schedule& sa = o.problem.schedule_a ? *o.problem.schedule_a : pattern.a;
  const collo::contact::Schedule& sb = o.problem.schedule_b ? *o.problem.schedule_b : pattern.b;
  const collo::contact::Schedule* schedules[2] = {&sa, &sb};
  const double horizon =
      o.problem.duration * std::clamp(o.problem.h_guess, o.problem.h_min, o.problem.h_max);
  const double distance = o.speed * horizon;
  constexpr int kSamples = kGuessSamples;
  const double mean_height = std::max(0.33, o.min_body_height + 0.05);
  const Eigen::VectorXd height =
      detail::ballistic_height(sa, sb, horizon, model.parameters().gravity, mean_height, kSamples);
  const std::vector<std::pair<double, double>> stances[2] = {detail::cycle_stances(sa, sb),
                                                             detail::cycle_stances(sb, sa)};
  collo::Solution g = guess_from_paths(
      model, horizon,
      [&](double s) {
        const int i = std::clamp(static_cast<int>(std::lround(s * kSamples)), 0, kSamples);
        return Eigen::Vector2d(distance * s, height[i]);
      },
      [&](int leg, double s) {
        const std::optional<Eigen::Vector2d> periodic =
            detail::periodic_foot_path(stances[leg], s, distance);
        return periodic ? *periodic : detail::foot_path(*schedules[leg], s, distance);
      },
      schedules);
  for (int grf : {GRF_A, GRF_B})
    for (int i = 0; i < g.t.size(); ++i) g.at(collo::var::f(grf), i) *= support_scale(sa, sb);
  return g;
}

/// The half-gait problem with the given cost; without a contact order, its products bounded by
/// `complementarity_bound` (eq. 26's GP_max) instead of the options' own.
inline Problem make_gait(const Model& model, const GaitOptions& o, Cost cost,
                         std::optional<double> complementarity_bound = std::nullopt) {
  o.check();
  ProblemOptions po = o.problem;
  po.cost = cost;
  if (complementarity_bound) po.complementarity_bound = *complementarity_bound;
  po.closure_at_start = false;
  Problem problem = make_problem(model, po);
  const Kinematics k = model.kinematics();
  const Parameters& p = model.parameters();
  using namespace collo::var;
  const double inf = std::numeric_limits<double>::infinity();

  collo::add_average_rate(problem, q(XB), o.speed);
  collo::add_periodicity(problem, leg_swap_periodicity(o.periodic_body));
  // Eq. 36: T_A[n = i] = T_B[N - i - 1] and T_B[n = i] = T_A[N - i - 1], i = 1..5, kept to
  // i < N - i - 1 so that no pair links a node with itself.
  const int N = o.problem.nodes;
  for (int i = 1; i <= o.transition_nodes && i < N - i - 1; ++i) {
    collo::link(problem, u(T_ULA), i, u(T_ULB), N - i - 1);
    collo::link(problem, u(T_URA), i, u(T_URB), N - i - 1);
    collo::link(problem, u(T_ULB), i, u(T_ULA), N - i - 1);
    collo::link(problem, u(T_URB), i, u(T_URA), N - i - 1);
  }

  // Initial conditions at n = 1 (5.3.1): x_b = 0, feet x <= 0.05 m; the deflections and foot
  // heights of o.start, or of the generic rule (see GaitOptions::start).
  problem.fix_initial(q(XB), 0.0);
  const std::optional<collo::contact::Schedule>* schedules[2] = {&o.problem.schedule_a,
                                                                 &o.problem.schedule_b};
  const LegIndex legs[2] = {kLegA, kLegB};
  const auto foot = [k](const auto& xb, const auto& yb, const auto& ur, const auto& lr,
                        const auto& d) {
    using S = std::decay_t<decltype(xb)>;
    const Kinematics::Vector2<S> position = k.foot(xb, yb, ur, lr, d);
    return position;
  };
  const auto foot_reads = [](const LegIndex& leg) {
    return collo::reads(q(XB), q(YB), q(leg.ur), q(leg.lr), q(leg.deflection));
  };
  for (int l = 0; l < 2; ++l) {
    const LegIndex leg = legs[l];
    const bool starts_in_contact = *schedules[l] && (**schedules[l])[1];
    const bool zero_deflection = o.start ? o.start->zero_deflection[l] : !starts_in_contact;
    if (zero_deflection) {
      problem.fix_initial(q(leg.deflection), 0.0);
      problem.fix_initial(qd(leg.deflection), 0.0);
    }
    const double clearance = o.start                               ? o.start->min_height[l]
                             : *schedules[l] && !starts_in_contact ? o.flight_clearance
                                                                   : -inf;
    problem.add_path_constraint(foot_reads(leg), foot, Eigen::Vector2d(-inf, clearance),
                                Eigen::Vector2d(o.start_foot_x, inf), collo::NodeRange::only(0));
  }
  for (const Clearance& c : o.clearances) {
    // Nodes strictly inside (first N, last N), as the algorithms' "n > 0.45 N and n < 0.65 N".
    const int first = static_cast<int>(std::floor(c.first * N)) + 1;
    const int last = static_cast<int>(std::ceil(c.last * N)) - 1;
    if (first > last) continue;
    problem.add_path_constraint(foot_reads(legs[c.foot]), foot, Eigen::Vector2d(-inf, c.height),
                                Eigen::Vector2d(inf, inf), collo::NodeRange{first, last});
  }
  problem.bound(q(YB), o.min_body_height,
                p.boom_pivot_height + p.boom_valid_fraction * p.boom_radius_y);

  problem.set_guess(kinematic_guess(model, o));
  return problem;
}

inline StagedResult solve_gait(const GaitOptions& o, const collo::IpoptOptions& ipopt,
                               const collo::Solution* guess = nullptr,
                               const collo::IpoptOptions* second_stage = nullptr);

namespace detail {

/// The iterations and times of a continuation's solves, reported as one solve's: added up,
/// and written into the final stage of the result (less what its first stage reports).
struct SolveTally {
  int iterations = 0;
  double seconds = 0, eval_seconds = 0;
  void add(const StagedResult& r) {
    iterations += r.penalty.iterations + r.final.iterations;
    seconds += r.penalty.solve_seconds + r.final.solve_seconds;
    eval_seconds += r.penalty.eval_seconds + r.final.eval_seconds;
  }
  void report_in(StagedResult& r) const {
    r.final.iterations = iterations - r.penalty.iterations;
    r.final.solve_seconds = seconds - r.penalty.solve_seconds;
    r.final.eval_seconds = eval_seconds - r.penalty.eval_seconds;
  }
};

/// The smallest step of the friction continuation, as a share of the motors' friction.
inline constexpr double kSmallestFrictionStep = 1.0 / 32;

/// A gait planned with the motors' friction (Parameters::plan_motor_friction), its contact
/// order given and no guess, by continuation: first without friction, then the friction raised
/// in steps of a quarter, each solve warm-started from the last; a step that fails is halved and
/// retried from the last solved gait, down to 1/32. From the kinematic guess Ipopt found no such
/// gait at 2.0-4.0 m/s (1000 iterations each); at 1.5 m/s this reaches the same J_T (2.2042) in
/// 189 iterations instead of 695 (docs/baleka.md, "Motor friction"). Iterations and times are
/// the whole continuation's; a failure's message says how much of the friction was reached.
inline StagedResult solve_gait_by_friction_continuation(const GaitOptions& o,
                                                        const collo::IpoptOptions& ipopt,
                                                        const collo::IpoptOptions* second_stage) {
  const auto at_scale = [&](double scale) {
    GaitOptions g = o;
    g.parameters.motor_coulomb_friction *= scale;
    g.parameters.motor_viscous_friction *= scale;
    g.parameters.plan_motor_friction = scale > 0;
    return g;
  };
  SolveTally tally;
  StagedResult solved = solve_gait(at_scale(0.0), ipopt, nullptr, second_stage);
  tally.add(solved);
  double reached = 0, step = 0.25, tried = 0;
  StagedResult last = solved;
  while (solved.final.success() && reached < 1.0) {
    const double next = tried = std::min(1.0, reached + step);
    last = solve_gait(at_scale(next), ipopt, &solved.final, second_stage);
    tally.add(last);
    if (last.final.success()) {
      solved = last;
      reached = next;
    } else if ((step /= 2) < kSmallestFrictionStep) {
      break;
    }
  }
  StagedResult r = reached >= 1.0 ? solved : last;
  tally.report_in(r);
  if (reached < 1.0) {
    std::ostringstream m;
    m << "the motors' friction continuation stopped at " << reached << " of the friction";
    if (tried > 0)
      m << " (the smallest step on, to " << tried << ", ended " << last.final.solver_status << ")";
    else
      m << " (the frictionless gait ended " << last.final.solver_status << ")";
    if (!r.final.message.empty()) m << "; " << r.final.message;
    r.final.message = m.str();
  }
  return r;
}

/// How many times looser than asked the touchdown limits' continuation starts.
inline constexpr double kTouchdownLimitStart = 8;

/// A gait with touchdown limits (TouchdownLimits), its contact order given and no guess, by
/// continuation: first without the limits, then with them 8, 4, 2 times looser than asked and
/// at last as asked, each solve warm-started from the last; a step that fails is taken again
/// with the square root of its ratio, down to a ratio of 1.05. From the kinematic guess neither
/// limit solved at 4.0 m/s (docs/baleka.md, "Touchdown"). Iterations and times are the whole
/// continuation's; a failure's message says how far it came.
inline StagedResult solve_gait_by_touchdown_continuation(const GaitOptions& o,
                                                         const collo::IpoptOptions& ipopt,
                                                         const collo::IpoptOptions* second_stage) {
  const TouchdownLimits asked = o.problem.touchdown;
  const auto loosened = [&](double factor) {
    GaitOptions g = o;
    g.problem.touchdown.max_foot_speed = asked.max_foot_speed * factor;
    g.problem.touchdown.max_grf_rate = asked.max_grf_rate * factor;
    return g;
  };
  GaitOptions free = o;
  free.problem.touchdown = TouchdownLimits{};
  SolveTally tally;
  StagedResult solved = solve_gait(free, ipopt, nullptr, second_stage);
  tally.add(solved);
  double reached = std::numeric_limits<double>::infinity(), ratio = 2, tried = 0;
  StagedResult last = solved;
  while (solved.final.success() && reached > 1.0) {
    const double next = tried =
        std::isinf(reached) ? kTouchdownLimitStart : std::max(1.0, reached / ratio);
    last = solve_gait(loosened(next), ipopt, &solved.final, second_stage);
    tally.add(last);
    if (last.final.success()) {
      solved = last;
      reached = next;
    } else if (std::isinf(reached) || (ratio = std::sqrt(ratio)) < 1.05) {
      break;
    }
  }
  StagedResult r = reached <= 1.0 ? solved : last;
  tally.report_in(r);
  if (reached > 1.0) {
    std::ostringstream m;
    m << "the touchdown limits' continuation stopped at ";
    if (std::isinf(reached))
      m << "no limit";
    else
      m << reached << " times the limits asked";
    if (!solved.final.success())
      m << " (the gait without them ended " << solved.final.solver_status << ")";
    else
      m << " (the next step, " << tried << " times, ended " << last.final.solver_status << ")";
    if (!r.final.message.empty()) m << "; " << r.final.message;
    r.final.message = m.str();
  }
  return r;
}

}  // namespace detail

/// The half gait's two-stage solve (5.1.5) from the default guess, or from `guess` if given.
/// With both contact orders given there are no penalties (J_GP = 0), so one stage, with the
/// adaptive barrier (collo's default); without, the complementarity's penalty stage first
/// (Barrier::adaptive_filter). A gait with touchdown limits or the motors' friction, its order
/// given and no guess, is found by continuation: the limits first
/// (detail::solve_gait_by_touchdown_continuation), the friction within it
/// (detail::solve_gait_by_friction_continuation).
inline StagedResult solve_gait(const GaitOptions& o, const collo::IpoptOptions& ipopt,
                               const collo::Solution* guess,
                               const collo::IpoptOptions* second_stage) {
  o.check();
  const Model model = detail::gait_model(o);
  const bool order_given = o.problem.schedule_a && o.problem.schedule_b;
  if (o.problem.touchdown.any() && order_given && !guess)
    return detail::solve_gait_by_touchdown_continuation(o, ipopt, second_stage);
  if (o.parameters.plan_motor_friction && order_given && !guess &&
      (o.parameters.motor_coulomb_friction > 0 || o.parameters.motor_viscous_friction > 0))
    return detail::solve_gait_by_friction_continuation(o, ipopt, second_stage);
  TwoStage stages{.ipopt = ipopt,
                  .barrier = order_given ? Barrier::adaptive : Barrier::adaptive_filter,
                  .penalty_stage = !order_given,
                  .isolated = o.isolated,
                  .guess = guess};
  if (second_stage) stages.second_stage = *second_stage;
  if (!order_given && o.mpcc == Mpcc::homotopy) stages.homotopy = o.homotopy;
  return solve_two_stage(
      [&](Cost cost, std::optional<double> bound = std::nullopt) {
        return make_gait(model, o, cost, bound);
      },
      stages);
}

}  // namespace baleka
