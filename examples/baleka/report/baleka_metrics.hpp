// SPDX-License-Identifier: MIT
#pragma once
// What the dissertation's tables 5-8 report about a solution, the contact order read off it, and
// the best-solution categories A-H of section 5.3 with a selection rule.
//
//   baleka::Metrics m = baleka::metrics_of(model, solution);
//   std::size_t best = baleka::select(rows, baleka::Selection::parse("weighted:A=1,B=1,D=1,G=1"));

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "baleka_problem.hpp"
#include "baleka_selection.hpp"

namespace baleka {

struct Metrics {
  double final_time = 0;    ///< t[N] [s]
  double torque_cost = 0;   ///< J_T (eq. 30)
  double penalty_cost = 0;  ///< J_GP (eq. 29, at every collocation point as the problem has it)
  double peak_torque = 0;   ///< T_P: the torque of largest magnitude, with its sign [N m]
  double max_knee_deg = 0;  ///< Theta_MKA [deg]
  double peak_grf_y = 0;    ///< largest GRF_y of either foot [N]
  double min_speed = 0, max_speed = 0;  ///< range of the body's forward speed [m/s]
  int nodes = 0;                        ///< N
  bool flight = false;                  ///< some node has both feet off the ground (a run)
  /// Touchdown (docs/baleka.md, "Touchdown forces"), over the stances of stances_of():
  double peak_grf_window = 0;      ///< largest GRF_y averaged over 10 ms [N]
  double max_impulse = 0;          ///< largest vertical impulse of one stance [N s]
  double max_touchdown_speed = 0;  ///< largest downward foot speed at a touchdown [m/s]
};

/// One stance of one foot: consecutive collocation points with GRF_y above 1 N. Each point k of
/// interval n stands for a slot of length b_j h_n of the interval (Radau IIA's weights, in point
/// order), so GRF_y is read as piecewise constant and its integral is the integrator's own
/// quadrature.
struct Stance {
  int foot = 0;               ///< 0: A, 1: B
  double start = 0, end = 0;  ///< slot start of the first point, slot end of the last [s]
  double impulse = 0;         ///< integral of GRF_y [N s]
  double peak = 0;            ///< largest GRF_y at a point [N]
  double peak_window = 0;     ///< largest mean of GRF_y over the window [N]
  /// Downward foot speed at the last point before the stance [m/s]; NaN for a stance that
  /// begins at the horizon's start (it landed before it).
  double touchdown_speed = std::numeric_limits<double>::quiet_NaN();
};

namespace detail {
/// Largest mean of a piecewise-constant f (value[i] on [breaks[i], breaks[i + 1]), 0 outside)
/// over a window of length w: the mean is piecewise linear in the window's start, so its
/// maximum has the window's start or end at a break.
inline double max_window_mean(const std::vector<double>& breaks, const std::vector<double>& value,
                              double w) {
  const auto integral_to = [&](double s) {  // integral of f from breaks[0] to s
    double sum = 0;
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (s <= breaks[i]) break;
      sum += value[i] * (std::min(s, breaks[i + 1]) - breaks[i]);
    }
    return sum;
  };
  double best = 0;
  for (double b : breaks)
    for (double start : {b, b - w})
      best = std::max(best, integral_to(start + w) - integral_to(start));
  return best / w;
}
}  // namespace detail

/// Foot positions (PF_x, PF_y) of legs A and B at every point of a solution.
inline Eigen::MatrixXd foot_positions(const Model& model, const collo::Solution& s) {
  const Kinematics& k = model.kinematics();
  Eigen::MatrixXd feet(s.x.rows(), 4);
  for (int i = 0; i < s.x.rows(); ++i) {
    const Eigen::VectorXd q = s.x.row(i).head(12).transpose();
    feet.block<1, 2>(i, 0) =
        k.foot(q[XB], q[YB], q[kLegA.ur], q[kLegA.lr], q[kLegA.deflection]).transpose();
    feet.block<1, 2>(i, 2) =
        k.foot(q[XB], q[YB], q[kLegB.ur], q[kLegB.lr], q[kLegB.deflection]).transpose();
  }
  return feet;
}

/// Vertical foot speeds (PF_yA', PF_yB') at every point of a solution [m/s].
inline Eigen::MatrixXd foot_vertical_speeds(const Model& model, const collo::Solution& s) {
  const Kinematics& k = model.kinematics();
  Eigen::MatrixXd v(s.x.rows(), 2);
  for (int i = 0; i < s.x.rows(); ++i) {
    const Eigen::VectorXd x = s.x.row(i).transpose();
    v(i, 0) = k.foot_vertical_speed(kLegA, x.head(Model::nq), x.tail(Model::nq));
    v(i, 1) = k.foot_vertical_speed(kLegB, x.head(Model::nq), x.tail(Model::nq));
  }
  return v;
}

/// The stances of both feet in a Radau IIA solution (K = 1 is Backward Euler), with their
/// impulse, peak, `window`-averaged peak [s] and touchdown speed.
inline std::vector<Stance> stances_of(const Model& model, const collo::Solution& s,
                                      double window = 0.01) {
  COLLO_CHECK(window > 0, "stance window is " << window << " s (expected > 0)");
  const int N = s.intervals, K = s.stages;
  const Eigen::VectorXd b = collo::radau_iia(K).b;
  const Eigen::MatrixXd f = s.forces(), speed = foot_vertical_speeds(model, s);
  // Slot of every point k >= 1: [slot_start[k], slot_start[k] + slot[k]).
  std::vector<double> slot_start(s.t.size(), 0.0), slot(s.t.size(), 0.0);
  for (int n = 0; n < N; ++n) {
    const double t0 = s.t[n * K], h = s.t[(n + 1) * K] - t0;
    double at = t0;
    for (int j = 1; j <= K; ++j) {
      slot_start[n * K + j] = at;
      slot[n * K + j] = b[j - 1] * h;
      at += b[j - 1] * h;
    }
  }
  std::vector<Stance> stances;
  for (int foot = 0; foot < 2; ++foot) {
    const int column = foot == 0 ? GRF_A : GRF_B;
    for (int k = 1; k < s.t.size();) {
      if (f(k, column) <= 1.0) {
        ++k;
        continue;
      }
      Stance st;
      st.foot = foot;
      st.start = slot_start[k];
      std::vector<double> breaks{slot_start[k]}, values;
      if (k > 1) st.touchdown_speed = -speed(k - 1, foot);
      for (; k < s.t.size() && f(k, column) > 1.0; ++k) {
        st.impulse += f(k, column) * slot[k];
        st.peak = std::max(st.peak, f(k, column));
        values.push_back(f(k, column));
        breaks.push_back(slot_start[k] + slot[k]);
      }
      st.end = breaks.back();
      st.peak_window = detail::max_window_mean(breaks, values, window);
      stances.push_back(st);
    }
  }
  return stances;
}

/// Contact of one foot per node 1..N of a solution: on the ground (within 1 mm) or pushed
/// (GRF_y above 1 N) at the node's last collocation point.
inline collo::contact::Schedule contact_of(const Model& model, const collo::Solution& s, int leg) {
  const int N = s.intervals, K = s.stages;
  const Eigen::MatrixXd feet = foot_positions(model, s), f = s.forces();
  collo::contact::Schedule c(N + 1, false);
  for (int n = 1; n <= N; ++n) {
    const int k = n * K;
    c[n] = feet(k, 2 * leg + 1) < 1e-3 || f(k, leg == 0 ? GRF_A : GRF_B) > 1.0;
  }
  return c;
}

/// A schedule for `nodes` nodes from one for another N: node m takes the contact of the node
/// holding the same fraction of the horizon (its midpoint).
inline collo::contact::Schedule transfer_schedule(const collo::contact::Schedule& from, int nodes) {
  COLLO_CHECK(from.size() >= 2 && nodes >= 1,
              "cannot transfer a schedule of " << from.size() << " entries to N = " << nodes);
  const int N = static_cast<int>(from.size()) - 1;
  collo::contact::Schedule to(nodes + 1, false);
  for (int m = 1; m <= nodes; ++m) {
    const double middle = (m - 0.5) / nodes;
    to[m] = from[std::clamp(static_cast<int>(std::ceil(middle * N)), 1, N)];
  }
  return to;
}

/// `s` without one-node flickers: a run of one node strictly inside 2..N-1 (a flight node
/// between two stance nodes, or a stance node between two flight nodes) takes its neighbours'
/// value. A complementarity solution read node by node (contact_of) flickers where the foot
/// skims the ground, and as constraints a one-node flight inside a stance (or the reverse) makes
/// the gait needlessly hard: at 1.5 m/s table 4's setup 4 gave "#.####...", whose Radau-2 gait
/// ended Infeasible_Problem_Detected (docs/baleka.md, "The contact-order search").
inline collo::contact::Schedule without_flicker(collo::contact::Schedule s) {
  const int N = static_cast<int>(s.size()) - 1;
  for (int n = 2; n < N; ++n)
    if (s[n - 1] == s[n + 1] && s[n] != s[n - 1]) s[n] = s[n - 1];
  return s;
}

/// The order with each foot's contact at n = 1 made to continue the other foot's at N: the
/// leg-swap periodicity (eq. 35) makes foot A's state at n = 1 foot B's at N and the reverse, so
/// a foot in stance at N is the other foot in stance at n = 1. An order read off a BWE solution
/// can miss that node (the foot lands a hair above 1 mm, with no force), and the Radau-2 gait of
/// "A .####..., B ...#####" must then hold foot A above the ground at n = 1 while foot B, with
/// the same angles, stands on it at N. Only stances are added: a foot in flight at N leaves the
/// other's first node as it is.
inline void make_leg_swap_consistent(collo::contact::Schedule& a, collo::contact::Schedule& b) {
  COLLO_CHECK(a.size() == b.size() && a.size() >= 2, "contact orders of "
                                                         << a.size() - 1 << " and " << b.size() - 1
                                                         << " nodes (expected the same N >= 1)");
  const std::size_t N = a.size() - 1;
  const bool a_last = a[N], b_last = b[N];
  if (b_last) a[1] = true;
  if (a_last) b[1] = true;
}

/// "AAAA....BB" style: one character per node, '#' in contact, '.' in flight.
inline std::string schedule_string(const collo::contact::Schedule& s) {
  std::string out;
  for (std::size_t n = 1; n < s.size(); ++n) out += s[n] ? '#' : '.';
  return out;
}

inline Metrics metrics_of(const Model& model, const collo::Solution& s) {
  COLLO_CHECK(s.t.size() >= 2 && s.x.cols() == Problem::nx,
              "metrics need a Baleka II solution (got " << s.x.cols() << " states)");
  const Parameters& p = model.parameters();
  const Kinematics& k = model.kinematics();
  const int N = s.intervals, K = s.stages;
  Metrics m;
  m.nodes = N;
  m.final_time = s.final_time();
  const Eigen::MatrixXd f = s.forces(), a = s.auxiliary();
  constexpr double gp_max = 1e-6;
  m.min_speed = m.max_speed = s.value(collo::var::qd(XB), 0);
  for (int i = 0; i < s.t.size(); ++i) {
    m.min_speed = std::min(m.min_speed, s.value(collo::var::qd(XB), i));
    m.max_speed = std::max(m.max_speed, s.value(collo::var::qd(XB), i));
    for (const LegIndex& leg : {kLegA, kLegB}) {
      const double knees[2] = {k.knee_left_angle(s.x(i, leg.ul), s.x(i, leg.ll)),
                               k.knee_right_angle(s.x(i, leg.ur), s.x(i, leg.lr))};
      for (double knee : knees)
        m.max_knee_deg = std::max(m.max_knee_deg, knee * 180 / std::numbers::pi);
    }
    if (i == 0) continue;
    for (int j = 0; j < Model::nu; ++j)
      if (std::abs(s.u(i, j)) > std::abs(m.peak_torque)) m.peak_torque = s.u(i, j);
    m.peak_grf_y = std::max({m.peak_grf_y, f(i, GRF_A), f(i, GRF_B)});
  }
  for (int n = 1; n <= N; ++n) {
    const int kn = n * K;
    const double h = s.t[kn] - s.t[(n - 1) * K];
    m.torque_cost += h * s.u.row(kn).squaredNorm() / (p.gravity * p.total_mass());
    for (int point = kn - K + 1; point <= kn; ++point)
      for (const auto& slacks : {SlacksA::all(), SlacksB::all()})
        for (int j = 2; j < 6; ++j) m.penalty_cost += 1e3 * gp_max * s.value(slacks[j], point);
  }
  const collo::contact::Schedule ca = contact_of(model, s, 0), cb = contact_of(model, s, 1);
  for (int n = 1; n <= N; ++n) m.flight = m.flight || (!ca[n] && !cb[n]);
  for (const Stance& st : stances_of(model, s)) {
    m.peak_grf_window = std::max(m.peak_grf_window, st.peak_window);
    m.max_impulse = std::max(m.max_impulse, st.impulse);
    if (std::isfinite(st.touchdown_speed))
      m.max_touchdown_speed = std::max(m.max_touchdown_speed, st.touchdown_speed);
  }
  return m;
}

/// A drop's touchdown (the low drop of 5.2.2): both feet land together.
struct Impact {
  double touchdown_time = 0;   ///< [s], the last flight point's time plus its height over speed
  double peak_grf_y = 0;       ///< largest GRF_y of one foot at a point [N]
  double peak_grf_y_10ms = 0;  ///< largest 10 ms mean of one foot's GRF_y [N]
  double impulse = 0;          ///< both feet's vertical impulse over their first stance [N s]
  double impact_seconds =
      0;  ///< from the last flight point to the end of the first stance interval
  double body_speed_before = 0, body_speed_after = 0;  ///< Y_b' there [m/s]
};

/// The first touchdown of a solution in which both feet land (throws if a foot never does).
inline Impact impact_of(const Model& model, const collo::Solution& s) {
  const std::vector<Stance> stances = stances_of(model, s);
  const Eigen::MatrixXd feet = foot_positions(model, s), speed = foot_vertical_speeds(model, s);
  const int K = s.stages;
  Impact im;
  bool landed[2] = {false, false};
  int first_contact = std::numeric_limits<int>::max();
  for (const Stance& st : stances) {
    if (landed[st.foot]) continue;
    landed[st.foot] = true;
    im.peak_grf_y = std::max(im.peak_grf_y, st.peak);
    im.peak_grf_y_10ms = std::max(im.peak_grf_y_10ms, st.peak_window);
    im.impulse += st.impulse;
    for (int k = 1; k < s.t.size(); ++k)
      if (s.t[k] > st.start) {
        first_contact = std::min(first_contact, k);
        break;
      }
  }
  COLLO_CHECK(landed[0] && landed[1],
              "impact: foot " << (landed[0] ? "B" : "A") << " never touches the ground");
  const int before = first_contact - 1;
  const int after = ((first_contact - 1) / K + 1) * K;  // end of the first contact interval
  const double height = feet(before, 1), down = -speed(before, 0);
  im.touchdown_time = s.t[before] + (down > 0 ? height / down : 0.0);
  im.impact_seconds = s.t[after] - s.t[before];
  im.body_speed_before = s.value(collo::var::qd(YB), before);
  im.body_speed_after = s.value(collo::var::qd(YB), after);
  return im;
}

// ------------------------------------------------------------------------- best solution
/// The categories of 5.3: A least time, B least J_T, C least J_GP, D least |T_P|, E least
/// maximum knee angle, F least peak GRF_y (averaged over 10 ms: a one-point peak is a touchdown
/// impulse whose height depends on the step, docs/baleka.md), G least speed variation, H most
/// nodes.
inline double category_value(const Metrics& m, char category) {
  switch (category) {
    case 'A':
      return m.final_time;
    case 'B':
      return m.torque_cost;
    case 'C':
      return m.penalty_cost;
    case 'D':
      return std::abs(m.peak_torque);
    case 'E':
      return m.max_knee_deg;
    case 'F':
      return m.peak_grf_window;
    case 'G':
      return m.max_speed - m.min_speed;
    case 'H':
      return -m.nodes;
  }
  check_category(category);  // throws: not A-H
  return 0;
}

/// Index of the best row (lowest weighted rank sum; ties to the earlier row). Rank 1 is best in
/// a category; equal values share a rank.
inline std::size_t select(const std::vector<Metrics>& rows, const Selection& rule,
                          std::string* reason = nullptr) {
  COLLO_CHECK(!rows.empty(), "no solutions to select from");
  std::vector<double> score(rows.size(), 0.0);
  for (const auto& [category, weight] : rule.weights)
    for (std::size_t i = 0; i < rows.size(); ++i) {
      int rank = 1;
      for (const Metrics& other : rows)
        if (category_value(other, category) <
            category_value(rows[i], category) -
                1e-6 * (1 + std::abs(category_value(rows[i], category))))
          ++rank;
      score[i] += weight * rank;
    }
  const std::size_t best =
      static_cast<std::size_t>(std::min_element(score.begin(), score.end()) - score.begin());
  if (reason) {
    std::ostringstream out;
    out << "row " << best + 1 << " has the lowest score " << score[best] << " of "
        << rule.describe();
    *reason = out.str();
  }
  return best;
}

inline std::string table_header() {
  return "  #   t[N] (s)    J_T      J_GP      T_P (N m)  MKA (deg)  GRF_y (N)  10 ms (N)  "
         "Xb' (m/s)     N   gait";
}
inline std::string table_row(int index, const Metrics& m) {
  char line[220];
  std::snprintf(line, sizeof line,
                "%3d   %7.3f  %7.3f  %9.2e  %9.2f  %9.2f  %9.2f  %9.2f  %5.2f-%-5.2f  %4d   %s",
                index, m.final_time, m.torque_cost, m.penalty_cost, m.peak_torque, m.max_knee_deg,
                m.peak_grf_y, m.peak_grf_window, m.min_speed, m.max_speed, m.nodes,
                m.flight ? "run" : "walk");
  return line;
}

}  // namespace baleka
