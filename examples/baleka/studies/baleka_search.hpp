// SPDX-License-Identifier: MIT
#pragma once
// The gait candidates of 5.3.1: the contact-order search with Backward Euler over table 4's
// setups, each order transferred to the Radau-2 gait of algorithms 1-3 and judged by it, and the
// seeded restarts around a solved gait.

#include <collo/isolation/process_pool.hpp>
#include <collo/multistart.hpp>
#include <functional>

#include "baleka_metrics.hpp"
#include "baleka_order_then_gait.hpp"
#include "baleka_report.hpp"

namespace baleka {

/// Progress lines ("search 2/2: setup 2 seed 0 (TT 0.60 s, ...): Solve_Succeeded/..., 245+88
/// iterations").
using Progress = std::function<void(const std::string&)>;

struct Candidate {
  std::string label;
  GaitOptions options;  ///< of the gait in result.final
  /// For a search candidate, result.penalty is the BWE solution that gave the contact order.
  StagedResult result;
  Metrics metrics;  ///< of result.final
  bool ok() const { return result.final.success(); }
};

/// The Candidate of a gait whose stages were solved (here or in a child process): its metrics
/// come from result.final when it has a trajectory.
inline Candidate candidate_of(std::string label, const GaitOptions& o, StagedResult result) {
  Candidate c{std::move(label), o, std::move(result), {}};
  if (c.result.final.primal.size() > 0 && c.result.final.t.size() > 1)
    c.metrics = metrics_of(detail::gait_model(o), c.result.final);
  return c;
}

inline Candidate run_candidate(std::string label, const GaitOptions& o,
                               const collo::IpoptOptions& ipopt,
                               const collo::Solution* guess = nullptr) {
  return candidate_of(std::move(label), o, solve_gait(o, ipopt, guess));
}

/// The Candidate of a search setup from its two stages: the Radau-2 gait's options (with the
/// transferred order) when the BWE stage found one, and its metrics when it succeeded.
inline Candidate search_candidate_of(std::string label, const GaitOptions& o,
                                     const GaitOptions& radau, StagedResult r) {
  Candidate c{std::move(label), o, std::move(r), {}};
  if (!c.result.penalty.success()) return c;
  c.options = transferred(o, radau, c.result.penalty);
  if (c.result.final.success())
    c.metrics = metrics_of(detail::gait_model(c.options), c.result.final);
  return c;
}

inline Candidate search_candidate(std::string label, const GaitOptions& o, GaitOptions radau,
                                  const collo::IpoptOptions& search_ipopt,
                                  const collo::IpoptOptions& ipopt) {
  return search_candidate_of(std::move(label), o, radau,
                             solve_order_then_gait(o, radau, search_ipopt, ipopt).result);
}

/// A Candidate for an isolated solve that gave no result (its process crashed, exited or ran
/// past its limit): `what` is printed and recorded.
inline Candidate failed_candidate(std::string label, const GaitOptions& o,
                                  const std::string& cause) {
  Candidate c{std::move(label), o, {}, {}};
  c.result.final.status = collo::SolveStatus::error;
  c.result.final.solver_status = "error";
  c.result.final.message = cause;
  return c;
}

/// Seeded restarts around a solution (5.3.1): each listed state at every point is drawn
/// uniformly within `fraction` of its dissertation range around the solution's value, clipped
/// into that range (x_b in [0, TT v], y_b in [0.25, 0.4], motor angles in [-1.5 pi, 1.5 pi],
/// deflections within their bounds; velocities are not perturbed, as the dissertation found that
/// infeasible). Knee angles follow from the perturbed link angles.
inline collo::Solution perturbed_guess(const collo::Solution& around, const GaitOptions& o,
                                       double fraction, std::uint64_t seed) {
  collo::Solution g = around;
  g.primal.resize(0);  // interpolate, do not copy the NLP vector
  const Parameters& p = o.parameters;
  struct Range {
    int index;
    double lo, hi;
  };
  std::vector<Range> ranges = {{XB, 0.0, std::max(1e-3, o.problem.duration * o.speed)},
                               {YB, 0.25, 0.4}};
  for (const LegIndex& leg : {kLegA, kLegB}) {
    for (int i : {leg.ul, leg.ll, leg.ur, leg.lr})
      ranges.push_back({i, -1.5 * std::numbers::pi, 1.5 * std::numbers::pi});
    ranges.push_back({leg.deflection, -p.max_deflection, p.max_deflection});
  }
  collo::UniformRandom random(seed);
  for (int k = 0; k < g.x.rows(); ++k)
    for (const Range& r : ranges) {
      const double half = 0.5 * fraction * (r.hi - r.lo);
      const double lo = std::max(r.lo, g.x(k, r.index) - half);
      const double hi = std::min(r.hi, g.x(k, r.index) + half);
      if (hi > lo) g.x(k, r.index) = random.uniform(lo, hi);
    }
  return g;
}

/// The stances of a contact order, as fractions [first, last) of the half gait.
inline std::vector<std::pair<double, double>> stance_fractions(const collo::contact::Schedule& s) {
  std::vector<std::pair<double, double>> out;
  const int N = static_cast<int>(s.size()) - 1;
  for (int n = 1; n <= N; ++n)
    if (s[n] && (n == 1 || !s[n - 1])) {
      int last = n;
      while (last + 1 <= N && s[last + 1]) ++last;
      out.emplace_back(static_cast<double>(n) / N, static_cast<double>(last + 1) / N);
    }
  return out;
}

/// The start of a search run: the kinematic guess of `o` (with the speed class's stances), or
/// for a seed above 0, the kinematic guess of stances whose ends are each moved by a uniform draw
/// in [-jitter, jitter] of the half gait (kept in [0, 1], each at least 0.1 long). Each seeded
/// guess is as consistent as the default one (legs by inverse kinematics, eq. 35 met), only
/// its stance timing differs; perturbing every point's states independently instead (by 20 % of
/// their ranges) left setup 1 at 1.5 m/s at its iteration limit for three seeds of three.
inline collo::Solution seeded_guess(const GaitOptions& o, std::uint64_t seed, double jitter) {
  const Model model = detail::gait_model(o);
  if (seed == 0) return kinematic_guess(model, o);
  collo::UniformRandom random(seed);
  const int N = o.problem.nodes;
  const ContactOrder pattern = contact_order(speed_class(o.speed), N);
  GaitOptions seeded = o;
  const auto draw = [&](const collo::contact::Schedule& s) {
    collo::contact::Schedule out(N + 1, false);
    for (auto [first, last] : stance_fractions(s)) {
      first = std::clamp(first + random.uniform(-jitter, jitter), 0.0, 0.9);
      last = std::clamp(last + random.uniform(-jitter, jitter), first + 0.1, 1.0);
      const collo::contact::Schedule stance = schedule_between(N, first, last);
      for (int n = 1; n <= N; ++n) out[n] = out[n] || stance[n];
    }
    return out;
  };
  seeded.problem.schedule_a = draw(pattern.a);
  seeded.problem.schedule_b = draw(pattern.b);
  return kinematic_guess(model, seeded);
}

/// Ipopt's iteration limit of a search run's BWE stage (its last solve): at 1.5 m/s the runs that
/// converge take 178-276 iterations with the homotopy, all steps counted.
inline constexpr int kSearchMaxIterations = 300;

/// What the contact-order search runs: which of table 4's setups, how many seeds each, and
/// their solves' settings. Every limit is an iteration count (docs/baleka.md).
struct SearchOptions {
  double speed = 1.5;
  int nodes = 100;            ///< N of the order stage (Backward Euler)
  int radau_nodes = 50;       ///< N of the Radau-2 gait each order is judged by
  std::vector<int> setups{};  ///< table 4's setups 1..5 to run; empty: all of them
  int seeds = 1;              ///< guesses per setup: seed 0 (the kinematic guess), then 1, 2, ...
  double seed_jitter = 0.1;   ///< stance timing of a seeded guess (seeded_guess)
  Mpcc mpcc = Mpcc::homotopy;
  Homotopy homotopy{};
  Parameters parameters{};
  TouchdownLimits touchdown{};

  /// The setups to run, checked against the speed's table 4.
  std::vector<int> chosen_setups() const {
    const int count = static_cast<int>(table4_setups(speed).size());
    std::vector<int> out = setups;
    if (out.empty())
      for (int i = 1; i <= count; ++i) out.push_back(i);
    for (int i : out)
      COLLO_CHECK(i >= 1 && i <= count, "--search-setups has " << i << " (expected 1 .. " << count
                                                               << ", table 4's setups)");
    return out;
  }
};

/// The BWE order stage of table 4's setup `setup` (1-based) with the search's N, robot and MPCC
/// strategy (gait_setup() has the rest: h in [0.5, 1.0], the setup's TT and knee limit).
inline GaitOptions order_stage_setup(const SearchOptions& s, int setup) {
  GaitOptions o = gait_setup(s.speed, s.nodes, table4_setups(s.speed).at(setup - 1));
  o.parameters = s.parameters;
  o.mpcc = s.mpcc;
  o.homotopy = s.homotopy;
  return o;
}

/// Contact-order search (3.3, 5.3.1): Backward Euler, N nodes (100), h in [0.5, 1.0], no contact
/// order, over the chosen table 4 setups and seeds, each run's two stages in a child process,
/// `isolation.parallel` at a time (MUMPS is not thread-safe, and a run that crashes or hangs
/// takes no other down). The candidates come back in setup order, seeds within a setup.
inline std::vector<Candidate> search_contact_order(const SearchOptions& s,
                                                   const collo::IpoptOptions& search_ipopt,
                                                   const collo::IpoptOptions& ipopt,
                                                   const Progress& progress,
                                                   const collo::IsolationOptions& isolation = {}) {
  const std::vector<int> setups = s.chosen_setups();
  COLLO_CHECK(s.seeds >= 1 && s.seeds <= 1000,
              "--search-seeds is " << s.seeds << " (expected 1 .. 1000)");
  const int count = static_cast<int>(setups.size()) * s.seeds;
  std::vector<GaitOptions> bwe(count), radau(count);
  std::vector<std::uint64_t> seeds(count);
  std::vector<std::string> labels(count);
  for (int i = 0; i < count; ++i) {
    const int setup = setups[i / s.seeds];
    seeds[i] = static_cast<std::uint64_t>(i % s.seeds);
    bwe[i] = order_stage_setup(s, setup);
    radau[i] = gait_setup(s.speed, s.radau_nodes);
    radau[i].parameters = s.parameters;
    radau[i].problem.touchdown = s.touchdown;
    char label[160];
    std::snprintf(label, sizeof label,
                  "search %d/%d: setup %d seed %d (TT %.2f s, knees <= %.0f deg), bwe N = %d (%s), "
                  "then radau2 N = %d",
                  i + 1, count, setup, static_cast<int>(seeds[i]), bwe[i].problem.duration,
                  bwe[i].knee_max_deg, s.nodes, to_string(s.mpcc), s.radau_nodes);
    labels[i] = label;
  }
  std::vector<Candidate> out(count);
  collo::run_isolated(
      count, 0, isolation,
      [&](int i, std::uint64_t) {
        const collo::Solution guess = seeded_guess(bwe[i], seeds[i], s.seed_jitter);
        return solve_order_then_gait(bwe[i], radau[i], search_ipopt, ipopt, &guess).result;
      },
      [&](const collo::IsolatedResult<StagedResult>& r) {
        const int i = r.index;
        if (r.ok()) {
          out[i] = search_candidate_of(labels[i], bwe[i], radau[i], *r.value);
          if (progress) progress(labels[i] + ": " + stage_summary(out[i].result));
        } else {
          out[i] = failed_candidate(labels[i] + ": " + r.error, bwe[i], r.error);
          if (progress) progress(labels[i] + ": failed: " + r.error);
        }
      });
  return out;
}

}  // namespace baleka
