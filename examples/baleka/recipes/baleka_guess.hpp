// SPDX-License-Identifier: MIT
#pragma once
// Initial guesses from paths, for the gaits and the transitions. A guess is built on a fine
// uniform grid over the guessed horizon: the body moves along its path, a foot scheduled in
// contact stands still on the ground and carries its share of the weight, and between stances it
// moves along a low arc. Leg angles come from the inverse kinematics, rates and accelerations
// from differences. The half gait's paths (its body height as the guessed ground forces would
// move it, free fall in flight; foot paths that repeat every half gait up to the leg swap) are
// here too; kinematic_guess() (baleka_gait.hpp) puts them together.

#include <algorithm>
#include <optional>
#include <vector>

#include <collo/collo.hpp>
#include <collo/contact/complementarity.hpp>

#include "baleka_pose.hpp"
#include "baleka_problem.hpp"

namespace baleka {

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
  using collo::var::q, collo::var::qd, collo::var::qdd;
  constexpr int M = kGuessSamples;
  const int N = static_cast<int>(schedules[0]->size()) - 1;
  collo::Solution g = collo::trajectory_guess<Problem>(Eigen::VectorXd::LinSpaced(M + 1, 0.0, T));
  const LegIndex legs[2] = {kLegA, kLegB};
  for (int i = 0; i <= M; ++i) {
    const double s = static_cast<double>(i) / M;
    const Eigen::Vector2d b = body(s);
    g.at(q(XB), i) = b.x();
    g.at(q(YB), i) = b.y();
    const int node = std::clamp(static_cast<int>(std::ceil(s * N)), 1, N);
    int in_contact = 0;
    for (int l = 0; l < 2; ++l) {
      Eigen::Vector2d rel = foot(l, s) - b;
      const double r = rel.norm();
      rel *= std::clamp(r, 0.18, 0.42) / std::max(r, 1e-9);
      const LegAngles a = reachable_leg_angles(k, rel);
      g.at(q(legs[l].ul), i) = a.ul;
      g.at(q(legs[l].ll), i) = a.ll;
      g.at(q(legs[l].ur), i) = a.ur;
      g.at(q(legs[l].lr), i) = a.lr;
      in_contact += (*schedules[l])[node] ? 1 : 0;
    }
    for (int l = 0; l < 2; ++l)
      if ((*schedules[l])[node])
        g.at(collo::var::f(l == 0 ? GRF_A : GRF_B), i) = p.total_mass() * p.gravity / in_contact;
  }
  const double dt = T / M;
  // The rates and accelerations by central differences (one-sided at the ends).
  for (int i = 0; i <= M; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(M, i + 1);
    for (int j = 0; j < Model::nq; ++j)
      g.at(qd(j), i) = (g.value(q(j), hi) - g.value(q(j), lo)) / ((hi - lo) * dt);
  }
  for (int i = 0; i <= M; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(M, i + 1);
    for (int j = 0; j < Model::nq; ++j)
      g.at(qdd(j), i) = (g.value(qd(j), hi) - g.value(qd(j), lo)) / ((hi - lo) * dt);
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

}  // namespace baleka
