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

#include <algorithm>
#include <optional>
#include <string>

#include <collo/solvers/isolated.hpp>

#include "baleka_pose.hpp"
#include "baleka_solve.hpp"

namespace baleka {

struct GaitOptions {
  double speed = 1.5;              ///< desired average body speed X_bDes [m/s] (eq. 34)
  double duration = 0.7;           ///< TT [s]: the horizon is TT * sum(h), h in [h_min, h_max]
  double knee_max_deg = 160.0;     ///< maximum knee angle [deg] (table 4, algorithms 1-3)
  double min_body_height = 0.25;   ///< Y_b lower bound [m] (algorithms 2-3)
  double start_foot_x = 0.05;      ///< PF_x of both feet at n = 1 is at most this [m]
  double flight_clearance = 0.03;  ///< PF_y at n = 1 of a foot scheduled in flight there [m]
  int transition_nodes = 5;        ///< i = 1..this in eq. 36
  /// Also hold y_b and the body's velocities periodic. Eq. 35 as written pairs only the legs'
  /// states, but a half gait that ends lower or slower than it began does not repeat; off only
  /// to compare with the dissertation.
  bool periodic_body = true;
  int nodes = 50;
  collo::ButcherTableau tableau = collo::radau_iia(2);
  double h_min = 0.5, h_max = 1.2;
  /// Initial steps of the default guess (its horizon is h_guess * TT). The solved gaits end near
  /// t[N] = 0.5-0.55 TT, but a guess at h = 0.55 made the 0.5 m/s walk infeasible for Ipopt
  /// where h = 1 solves it (92 iterations; 1.5 m/s: 76 at 0.55, 83 at 1).
  double h_guess = 1.0;
  std::optional<collo::contact::Schedule> contact_a, contact_b;  ///< entries 1..N
  /// Solve in a child process (collo/solvers/isolated.hpp), so that several gaits can be solved
  /// at once: Debian's MUMPS is not thread-safe.
  bool isolated = false;
  /// The robot (its knee_max is replaced by knee_max_deg).
  Parameters parameters{};
  TouchdownLimits touchdown{};  ///< off by default

  /// Conditions at n = 1 as one of algorithms 1-3 states them (dissertation_order()): whose
  /// deflection and its rate are zero, and how high each foot is at least [m]. Without them, the
  /// generic rule: every foot not scheduled in contact at n = 1 has zero deflection, and one
  /// scheduled in flight there is at least flight_clearance high (5.3.1's BWE setup).
  struct StartConditions {
    std::array<bool, 2> zero_deflection;  ///< feet A, B
    std::array<double, 2> min_height;     ///< PF_y of feet A, B at n = 1 [m]
  };
  std::optional<StartConditions> start;
  /// A foot held at least `height` above the ground at the nodes first * N < n < last * N
  /// (algorithm 3's PF_YB > 0.03 m while foot A is down).
  struct Clearance {
    int foot;  ///< 0: A, 1: B
    double first, last, height;
  };
  std::vector<Clearance> clearances;
};

/// A contact schedule for N nodes: in contact for first * N <= n < last * N, as the
/// dissertation's "if n < 0.75 N" conditions read (fractions of N; last >= 1 includes n = N).
inline collo::contact::Schedule schedule_between(int nodes, double first, double last) {
  collo::contact::Schedule s(nodes + 1, false);
  for (int n = 1; n <= nodes; ++n) s[n] = n >= first * nodes && n < last * nodes;
  if (last >= 1.0 && first < 1.0) s[nodes] = true;  // "n >= 0.9 N" includes n = N
  return s;
}

/// The leg-swap map of eq. 35 plus the body's own periodic states (y_b and the body velocities):
/// pairs (first-point state, last-point state). x_b and the deflections are excluded.
inline std::vector<std::pair<int, int>> leg_swap_periodicity(bool periodic_body = true) {
  std::vector<std::pair<int, int>> pairs;
  const int nq = Model::nq;
  const LegIndex a = kLegA, b = kLegB;
  const std::pair<int, int> legs[4] = {{a.ul, b.ul}, {a.ll, b.ll}, {a.ur, b.ur}, {a.lr, b.lr}};
  for (const auto& [ia, ib] : legs)
    for (int offset : {0, nq}) {
      pairs.emplace_back(ia + offset, ib + offset);
      pairs.emplace_back(ib + offset, ia + offset);
    }
  if (!periodic_body) return pairs;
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
  Parameters p = o.parameters;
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
                  "contact schedule has " << (*s)->size()
                                          << " entries (expected N + 1 = " << o.nodes + 1 << ")");
}

}  // namespace detail

/// The dissertation's speed classes (algorithms 1-3, table 4): a walk below 1 m/s, a run below
/// 2.75 m/s (set up at 1.5 m/s) and a fast run from 2.75 m/s (set up at 4.0 m/s). Each class has
/// its own contact order, TT, body-height bound, search setups and acceleration.
enum class SpeedClass { walk, run, fast_run };
inline constexpr double kRunSpeed = 1.0, kFastRunSpeed = 2.75;

inline SpeedClass speed_class(double speed) {
  return speed < kRunSpeed       ? SpeedClass::walk
         : speed < kFastRunSpeed ? SpeedClass::run
                                 : SpeedClass::fast_run;
}

/// The speed each class was set up at in the dissertation.
inline double class_speed(SpeedClass c) {
  return c == SpeedClass::walk ? 0.5 : c == SpeedClass::run ? 1.5 : 4.0;
}

/// The kinematic initial guess of the half gait (kinematic_guess below) is built on a fine
/// uniform grid over the guessed horizon: the body moves at the desired speed, its height rises
/// and falls as the guessed ground forces would move it (free fall in flight); a foot scheduled in
/// contact stands still on the ground under the body at mid-stance and carries its share of the
/// weight; between stances it moves along an arc 4 cm high, the same path in every half gait up
/// to the leg swap. Leg angles come from the inverse kinematics, rates and accelerations from
/// differences. Without a schedule, the pattern below (algorithms 1-3 by speed) says where the
/// guess puts the stances.
struct GuessPattern {
  collo::contact::Schedule a, b;
};

inline GuessPattern default_pattern(double speed, int nodes) {
  // The dissertation's contact orders (algorithms 1-3) by speed class.
  const SpeedClass c = speed_class(speed);
  if (c == SpeedClass::walk)
    return {schedule_between(nodes, 0.0, 0.9), schedule_between(nodes, 0.65, 1.0)};
  if (c == SpeedClass::run)
    return {schedule_between(nodes, 0.0, 0.75), schedule_between(nodes, 0.9, 1.0)};
  // Algorithm 3 puts foot A down for 0.45 N < n < 0.65 N. With the body's height and velocities
  // periodic that stance cannot carry the weight within the +-0.01 m foot deflection (Ipopt ends
  // infeasible or at its iteration limit; docs/baleka.md): its vertical impulse must equal the
  // weight times the half gait. The dissertation's 4.0 m/s gait has a 271 N peak GRF against the
  // 380 N mean stance force that would need. We widen the stance to 0.35 N <= n < 0.75 N.
  return {schedule_between(nodes, 0.35, 0.75), schedule_between(nodes, 2.0, 2.0)};
}

/// Algorithms 1-3 for a speed class, line by line where the code can follow them
/// (docs/baleka.md, "Algorithms 1-3, line by line"): the class's contact order, and at n = 1
/// the deflection and foot height conditions the algorithm states.
///   1 (walk):     Delta_B = Delta_B' = 0, PF_YB > 0.05 m
///   2 (run):      Delta_B = Delta_B' = 0, PF_YB > 0.03 m
///   3 (fast run): Delta_A = Delta_A' = 0, and PF_YB > 0.03 m for 0.45 N < n < 0.65 N
/// Two departures, both measured on the 4.0 m/s gait (N = 25): algorithm 3 leaves Delta_B free,
/// and the solver then started foot B's sole at Delta_B' = -928 m/s, its momentum carrying half
/// the weight's impulse over the half gait, so Delta_B = Delta_B' = 0 too; and every foot starts
/// on or above the ground (PF_y >= 0 at n = 1; foot B started 13 mm below it).
inline void use_dissertation_order(GaitOptions& o, SpeedClass c) {
  const GuessPattern order = default_pattern(class_speed(c), o.nodes);
  o.contact_a = order.a;
  o.contact_b = order.b;
  o.clearances.clear();
  if (c == SpeedClass::fast_run) {
    o.start = GaitOptions::StartConditions{{true, true}, {0.0, 0.0}};
    o.clearances.push_back({1, 0.45, 0.65, 0.03});
  } else {
    o.start =
        GaitOptions::StartConditions{{false, true}, {0.0, c == SpeedClass::walk ? 0.05 : 0.03}};
  }
}

namespace detail {
// World foot path (x, y) at normalised time s for a foot with per-node contact `in_contact`,
// the body at x_b(s) = distance * s.
inline Eigen::Vector2d foot_path(const collo::contact::Schedule& in_contact, double s,
                                 double distance) {
  const int N = static_cast<int>(in_contact.size()) - 1;
  const auto contact_at = [&](int n) { return n >= 1 && n <= N && in_contact[n]; };
  const int node = std::clamp(static_cast<int>(std::ceil(s * N)), 1, N);
  // Stance intervals [first, last] in nodes.
  std::vector<std::pair<int, int>> stances;
  for (int n = 1; n <= N; ++n)
    if (contact_at(n) && !contact_at(n - 1)) {
      int m = n;
      while (contact_at(m + 1)) ++m;
      stances.emplace_back(n, m);
    }
  const auto stance_x = [&](const std::pair<int, int>& st) {
    const double mid = 0.5 * (st.first - 1 + st.second) / N;
    return distance * mid;
  };
  for (const auto& st : stances)
    if (node >= st.first && node <= st.second) return {stance_x(st), 0.0};
  // In flight: from the previous stance's spot (or behind the body at the start) to the next
  // stance's spot (or ahead of the body at the end).
  constexpr double kReach = 0.15, kLift = 0.04;
  double s0 = 0, x0 = -kReach, s1 = 1, x1 = distance + kReach;
  for (const auto& st : stances) {
    if (st.second < node) {
      s0 = static_cast<double>(st.second) / N;
      x0 = stance_x(st);
    }
    if (st.first > node && s1 == 1) {
      s1 = static_cast<double>(st.first - 1) / N;
      x1 = stance_x(st);
    }
  }
  const double phase = s1 > s0 ? std::clamp((s - s0) / (s1 - s0), 0.0, 1.0) : 0.5;
  return {x0 + phase * (x1 - x0), kLift * std::sin(std::numbers::pi * phase) + 0.01};
}
}  // namespace detail

/// A guess from paths: the body's (x_b, y_b)(s) and each foot's world position (s) for s in
/// [0, 1] over a horizon T, with a foot's weight share where `in_contact(leg, node)`. Leg angles
/// from the inverse kinematics (the foot kept 0.18-0.42 m from the hips, and reachable), rates and
/// accelerations from central differences.
/// Leg angles for a guessed foot position relative to the body: the position itself, or, far
/// ahead or behind where the five-bar cannot reach (a 1.5 s search setup's strides), the nearest
/// reachable one on the way to below the hips.
inline LegAngles reachable_leg_angles(const Kinematics& k, Eigen::Vector2d foot) {
  for (int attempt = 0;; ++attempt) {
    try {
      return leg_inverse_kinematics(k, foot);
    } catch (const collo::Error&) {
      if (attempt == 20) throw;
      foot.x() *= 0.8;
      foot.y() = std::min(foot.y(), -0.18);
    }
  }
}

/// Intervals of the guesses' fine uniform grid.
inline constexpr int kGuessSamples = 200;

template <class Body, class Foot>
collo::Solution guess_from_paths(const Model& model, double T, const Body& body, const Foot& foot,
                                 const collo::contact::Schedule* schedules[2]) {
  const Kinematics& k = model.kinematics();
  const Parameters& p = model.parameters();
  constexpr int nq = Model::nq, M = kGuessSamples;
  const int N = static_cast<int>(schedules[0]->size()) - 1;
  collo::Solution g;
  g.t = Eigen::VectorXd::LinSpaced(M + 1, 0.0, T);
  g.x = Eigen::MatrixXd::Zero(M + 1, 2 * nq);
  g.stage = Eigen::MatrixXd::Zero(M + 1, nq + Model::nu + Model::nf + Model::na);
  const LegIndex legs[2] = {kLegA, kLegB};
  for (int i = 0; i <= M; ++i) {
    const double s = static_cast<double>(i) / M;
    const Eigen::Vector2d b = body(s);
    g.x(i, XB) = b.x();
    g.x(i, YB) = b.y();
    const int node = std::clamp(static_cast<int>(std::ceil(s * N)), 1, N);
    int in_contact = 0;
    for (int l = 0; l < 2; ++l) {
      Eigen::Vector2d rel = foot(l, s) - b;
      const double r = rel.norm();
      rel *= std::clamp(r, 0.18, 0.42) / std::max(r, 1e-9);
      const LegAngles a = reachable_leg_angles(k, rel);
      g.x(i, legs[l].ul) = a.ul;
      g.x(i, legs[l].ll) = a.ll;
      g.x(i, legs[l].ur) = a.ur;
      g.x(i, legs[l].lr) = a.lr;
      in_contact += (*schedules[l])[node] ? 1 : 0;
    }
    for (int l = 0; l < 2; ++l)
      if ((*schedules[l])[node])
        g.stage(i, nq + Model::nu + (l == 0 ? GRF_A : GRF_B)) =
            p.total_mass() * p.gravity / in_contact;
  }
  const double dt = T / M;
  for (int i = 0; i <= M; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(M, i + 1);
    g.x.row(i).tail(nq) = (g.x.row(hi).head(nq) - g.x.row(lo).head(nq)) / ((hi - lo) * dt);
  }
  for (int i = 0; i <= M; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(M, i + 1);
    g.stage.row(i).head(nq) = (g.x.row(hi).tail(nq) - g.x.row(lo).tail(nq)) / ((hi - lo) * dt);
  }
  return g;
}

/// The weight share that the kinematic guess gives to a supporting foot: the weight divided by
/// the number of feet down and by the fraction of the half gait with a foot down.
inline int supported_nodes(const collo::contact::Schedule& a, const collo::contact::Schedule& b) {
  int count = 0;
  for (std::size_t n = 1; n < a.size(); ++n) count += a[n] || b[n] ? 1 : 0;
  return count;
}
inline double support_scale(const collo::contact::Schedule& a, const collo::contact::Schedule& b) {
  const int support = supported_nodes(a, b);
  return support == 0 ? 1.0 : static_cast<double>(a.size() - 1) / support;
}

namespace detail {
// Stance intervals in normalised time of a foot over the previous, this and the next half gait:
// with the legs swapped every half gait, foot A's contact in the halves before and after this
// one is foot B's schedule in this one (and vice versa). Node n covers s in ((n - 1)/N, n/N];
// intervals that touch are merged, so a stance across a half-gait boundary is one stance.
inline std::vector<std::pair<double, double>> cycle_stances(const collo::contact::Schedule& own,
                                                            const collo::contact::Schedule& other) {
  const int N = static_cast<int>(own.size()) - 1;
  std::vector<std::pair<double, double>> stances;
  for (int half = -1; half <= 1; ++half) {
    const collo::contact::Schedule& s = half == 0 ? own : other;
    for (int n = 1; n <= N; ++n) {
      if (!s[n]) continue;
      const double first = half + static_cast<double>(n - 1) / N, last = half + double(n) / N;
      if (!stances.empty() && stances.back().second >= first - 1e-12)
        stances.back().second = last;
      else
        stances.emplace_back(first, last);
    }
  }
  return stances;
}

// World foot path (x, y) at normalised time s, the body at x_b(s) = distance * s: still on the
// ground at the body's mid-stance position during a stance, an arc 4 cm high between stances.
// The path is the same function of time in every half gait up to the leg swap, so the guess
// meets the periodicity of eq. 35. Empty if the foot never touches the ground.
inline std::optional<Eigen::Vector2d> periodic_foot_path(
    const std::vector<std::pair<double, double>>& stances, double s, double distance) {
  if (stances.empty()) return std::nullopt;
  const auto spot = [&](const std::pair<double, double>& st) {
    return distance * 0.5 * (st.first + st.second);
  };
  for (const auto& st : stances)
    if (s >= st.first && s <= st.second) return Eigen::Vector2d(spot(st), 0.0);
  constexpr double kReach = 0.15, kLift = 0.04;
  double s0 = -1, x0 = distance * s0 - kReach, s1 = 2, x1 = distance * s1 + kReach;
  for (const auto& st : stances) {
    if (st.second < s) s0 = st.second, x0 = spot(st);
    if (st.first > s && s1 == 2) s1 = st.first, x1 = spot(st);
  }
  const double phase = std::clamp((s - s0) / (s1 - s0), 0.0, 1.0);
  return Eigen::Vector2d(x0 + phase * (x1 - x0), kLift * std::sin(std::numbers::pi * phase) + 0.01);
}

// Body height over the half gait that the guess's ground forces would produce: the feet in
// contact carry the weight times support_scale() (so that the vertical impulse balances gravity
// over a period), the body falls freely in flight, and the height is periodic with mean
// `mean_height`. Samples at s = i / M.
inline Eigen::VectorXd ballistic_height(const collo::contact::Schedule& a,
                                        const collo::contact::Schedule& b, double T, double gravity,
                                        double mean_height, int M) {
  const int N = static_cast<int>(a.size()) - 1;
  const auto supported = [&](int n) { return a[n] || b[n]; };
  Eigen::VectorXd y = Eigen::VectorXd::Zero(M + 1);
  if (supported_nodes(a, b) == 0) return y.setConstant(mean_height);
  const double lift = gravity * support_scale(a, b);  // upward acceleration while supported
  const double dt = T / M;
  double rate = 0;
  for (int i = 0; i < M; ++i) {
    const double s = (i + 0.5) / M;
    const int node = std::clamp(static_cast<int>(std::ceil(s * N)), 1, N);
    rate += ((supported(node) ? lift : 0.0) - gravity) * dt;
    y[i + 1] = y[i] + rate * dt;
  }
  // Periodic: remove the drift of a zero initial rate, then centre on the mean.
  for (int i = 0; i <= M; ++i) y[i] -= y[M] * i / M;
  return y.array() - y.mean() + mean_height;
}
}  // namespace detail

inline collo::Solution kinematic_guess(const Model& model, const GaitOptions& o) {
  const GuessPattern pattern = default_pattern(o.speed, o.nodes);
  const collo::contact::Schedule& sa = o.contact_a ? *o.contact_a : pattern.a;
  const collo::contact::Schedule& sb = o.contact_b ? *o.contact_b : pattern.b;
  const collo::contact::Schedule* schedules[2] = {&sa, &sb};
  const double horizon = o.duration * std::clamp(o.h_guess, o.h_min, o.h_max);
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
  constexpr int nq = Model::nq;
  for (int grf : {GRF_A, GRF_B}) g.stage.col(nq + Model::nu + grf) *= support_scale(sa, sb);
  return g;
}

/// The half-gait problem with the given cost.
inline Problem make_gait(const Model& model, const GaitOptions& o, Cost cost) {
  detail::check_gait_options(o);
  ProblemOptions po;
  po.tableau = o.tableau;
  po.nodes = o.nodes;
  po.duration = o.duration;
  po.h_min = o.h_min;
  po.h_max = o.h_max;
  po.h_guess = o.h_guess;
  po.cost = cost;
  po.closure_at_start = false;
  po.schedule_a = o.contact_a;
  po.schedule_b = o.contact_b;
  po.touchdown = o.touchdown;
  Problem problem = make_problem(model, po);
  const Kinematics k = model.kinematics();
  const Parameters& p = model.parameters();
  using PI = collo::PointIndex<Policy>;
  const double inf = std::numeric_limits<double>::infinity();
  constexpr int nq = Model::nq;

  problem.add_average_rate(XB, o.speed);
  problem.add_periodicity(leg_swap_periodicity(o.periodic_body));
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

  // Initial conditions at n = 1 (5.3.1): x_b = 0, feet x <= 0.05 m; the deflections and foot
  // heights of o.start, or of the generic rule (see GaitOptions::start).
  problem.fix_initial_state(XB, 0.0);
  const std::optional<collo::contact::Schedule>* schedules[2] = {&o.contact_a, &o.contact_b};
  const LegIndex legs[2] = {kLegA, kLegB};
  const auto foot_of = [k](const LegIndex& leg) {
    return [k, leg](const auto& pt, auto& g) {
      const auto& q = pt.q;
      g = k.foot(q[XB], q[YB], q[leg.ur], q[leg.lr], q[leg.deflection]);
    };
  };
  const auto foot_reads = [](const LegIndex& leg) {
    return std::array<int, 5>{PI::q(XB), PI::q(YB), PI::q(leg.ur), PI::q(leg.lr),
                              PI::q(leg.deflection)};
  };
  for (int l = 0; l < 2; ++l) {
    const LegIndex leg = legs[l];
    const bool starts_in_contact = *schedules[l] && (**schedules[l])[1];
    const bool zero_deflection = o.start ? o.start->zero_deflection[l] : !starts_in_contact;
    if (zero_deflection) {
      problem.fix_initial_state(leg.deflection, 0.0);
      problem.fix_initial_state(nq + leg.deflection, 0.0);
    }
    const double clearance = o.start                               ? o.start->min_height[l]
                             : *schedules[l] && !starts_in_contact ? o.flight_clearance
                                                                   : -inf;
    problem.add_path_constraint<2>(foot_of(leg), Eigen::Vector2d(-inf, clearance),
                                   Eigen::Vector2d(o.start_foot_x, inf), foot_reads(leg),
                                   collo::NodeRange::only(0));
  }
  for (const GaitOptions::Clearance& c : o.clearances) {
    COLLO_CHECK(c.foot == 0 || c.foot == 1, "clearance foot is " << c.foot << " (expected 0 or 1)");
    // Nodes strictly inside (first N, last N), as the algorithms' "n > 0.45 N and n < 0.65 N".
    const int first = static_cast<int>(std::floor(c.first * N)) + 1;
    const int last = static_cast<int>(std::ceil(c.last * N)) - 1;
    if (first > last) continue;
    problem.add_path_constraint<2>(foot_of(legs[c.foot]), Eigen::Vector2d(-inf, c.height),
                                   Eigen::Vector2d(inf, inf), foot_reads(legs[c.foot]),
                                   collo::NodeRange{first, last});
  }
  problem.bound_state(YB, o.min_body_height,
                      p.boom_pivot_height + p.boom_valid_fraction * p.boom_radius_y);

  problem.set_guess(kinematic_guess(model, o));
  return problem;
}

/// The Solution of a stage that was not run.
inline collo::Solution skipped_stage() {
  collo::Solution s;
  s.status = collo::SolveStatus::success;
  s.solver_status = "skipped";
  s.message = "contact order given: J_GP = 0, no penalty stage";
  return s;
}

struct GaitResult {
  collo::Solution penalty;  ///< stage 1: J_GP only
  collo::Solution final;    ///< stage 2: J_GP + J_T
};

/// One Ipopt solve, in a child process if `isolated` (collo/solvers/isolated.hpp).
inline collo::Solution solve_stage(const Problem& p, const collo::IpoptOptions& options,
                                   bool isolated) {
  return isolated ? collo::solve_isolated(p, options) : collo::solve(p, options);
}

/// Two-stage solve (5.1.5) from the default guess, or from `guess` if given.
inline GaitResult solve_gait(const GaitOptions& o, const collo::IpoptOptions& ipopt,
                             const collo::Solution* guess = nullptr,
                             const collo::IpoptOptions* second_stage = nullptr) {
  const Model model = detail::gait_model(o);
  GaitResult r;
  const auto solve = [&](const Problem& p, const collo::IpoptOptions& options) {
    return solve_stage(p, options, o.isolated);
  };
  Problem second = make_gait(model, o, Cost::penalty_and_torque);
  if (o.contact_a && o.contact_b) {
    // With both contact orders given there are no penalties (J_GP = 0): stage 1 would only look
    // for a feasible point, which stage 2 does anyway.
    r.penalty = skipped_stage();
    if (guess) second.set_guess(*guess);
    r.final = solve(second, with_barrier(second_stage ? *second_stage : ipopt, Barrier::monotone));
    return r;
  }
  Problem first = make_gait(model, o, Cost::penalty);
  if (guess) first.set_guess(*guess);
  r.penalty = solve(first, with_barrier(ipopt, Barrier::adaptive));
  if (r.penalty.primal.size() > 0) second.set_guess(r.penalty);
  r.final = solve(second, with_barrier(second_stage ? *second_stage : ipopt, Barrier::adaptive));
  return r;
}

}  // namespace baleka
