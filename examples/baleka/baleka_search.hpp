// SPDX-License-Identifier: MIT
#pragma once
// The gait candidates of 5.3.1: the contact-order search with Backward Euler over table 4's
// setups, each order transferred to the Radau-2 gait of algorithms 1-3 and judged by it, and the
// seeded restarts around a solved gait.

#include <collo/multistart.hpp>
#include <functional>
#include <mutex>

#include "baleka_gait.hpp"
#include "baleka_metrics.hpp"
#include "baleka_report.hpp"

namespace baleka {

/// Progress lines ("search 2/5: bwe N = 100, TT 0.6 s: Solve_Succeeded in 12.3 s").
using Progress = std::function<void(const std::string&)>;

struct Candidate {
  std::string label;
  GaitOptions options;  ///< of the gait in result.final
  /// For a search candidate, result.penalty is the BWE solution that gave the contact order.
  StagedResult result;
  Metrics metrics;  ///< of result.final
  bool ok() const { return result.final.success(); }
};

inline Candidate run_candidate(std::string label, const GaitOptions& o,
                               const collo::IpoptOptions& ipopt,
                               const collo::Solution* guess = nullptr) {
  Candidate c{std::move(label), o, solve_gait(o, ipopt, guess), {}};
  if (c.result.final.primal.size() > 0 && c.result.final.t.size() > 1)
    c.metrics = metrics_of(detail::gait_model(o), c.result.final);
  return c;
}

/// One search setup. Stage 1 (J_GP, Backward Euler with the setup's TT and knee limit) has no
/// contact order: the complementarity of eqs. 23-26 finds one. Stage 2 (J_T) is the Radau-2 gait
/// of algorithms 1-3's setup (`radau`) with that order transferred to its N, so the metrics that
/// rank the setups are those of the gait that is used. Two second stages that keep the search's
/// BWE mesh did not converge on the 1.5 m/s setups: with complementarity it crawled
/// (Maximum_Iterations_Exceeded at 500 iterations), with the order as smooth constraints it ran
/// 1000 iterations (150 s) without converging (docs/baleka.md).
inline Candidate search_candidate(std::string label, const GaitOptions& o, GaitOptions radau,
                                  const collo::IpoptOptions& search_ipopt,
                                  const collo::IpoptOptions& ipopt) {
  const Model model = detail::gait_model(o);
  Candidate c{std::move(label), o, {}, {}};
  const collo::Solution& search = c.result.penalty;
  c.result.penalty = solve_stage(make_gait(model, o, Cost::penalty),
                                 with_barrier(search_ipopt, Barrier::adaptive), o.isolated);
  if (!search.success()) {
    // No order to transfer: the Radau-2 gait is not run (reported as such, not as a copy of the
    // BWE stage, whose time would then count twice).
    c.result.final.status = search.status;
    c.result.final.solver_status = "not_run";
    c.result.final.message = "the BWE stage ended with " + search.solver_status;
    return c;
  }
  radau.problem.schedule_a = transfer_schedule(contact_of(model, search, 0), radau.problem.nodes);
  radau.problem.schedule_b = transfer_schedule(contact_of(model, search, 1), radau.problem.nodes);
  radau.isolated = o.isolated;
  c.options = radau;
  c.result.final = solve_gait(radau, ipopt).final;
  if (c.result.final.success()) c.metrics = metrics_of(detail::gait_model(radau), c.result.final);
  return c;
}

/// Contact-order search (3.3, 5.3.1): Backward Euler, N nodes (100), h in [0.5, 1.0], no contact
/// order, over table 4's setups, `threads` at a time (then each solve runs in its own process,
/// as MUMPS is not thread-safe). The candidates come back in table 4's order.
inline std::vector<Candidate> search_contact_order(double speed, int nodes, int radau_nodes,
                                                   const collo::IpoptOptions& search_ipopt,
                                                   const collo::IpoptOptions& ipopt,
                                                   const Progress& progress, int threads = 1,
                                                   const Parameters& parameters = {},
                                                   const TouchdownLimits& touchdown = {}) {
  const std::vector<SearchSetup> setups = table4_setups(speed);
  const int count = static_cast<int>(setups.size());
  std::mutex progress_mutex;
  auto results = collo::run_restarts(count, 0, threads, [&](int i, std::uint64_t) {
    GaitOptions o = gait_setup(speed, nodes, setups[i]);
    o.parameters = parameters;
    o.isolated = threads > 1;
    char label[128];
    std::snprintf(label, sizeof label,
                  "search %d/%d: bwe N = %d, TT %.2f s, knees <= %.0f deg, then radau2 N = %d",
                  i + 1, count, nodes, o.problem.duration, o.knee_max_deg, radau_nodes);
    GaitOptions radau = gait_setup(speed, radau_nodes);
    radau.parameters = parameters;
    radau.problem.touchdown = touchdown;
    Candidate c = search_candidate(label, o, radau, search_ipopt, ipopt);
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(std::string(label) + ": " + stage_summary(c.result));
    }
    return c;
  });
  std::vector<Candidate> out;
  for (auto& r : results) {
    if (r.value) {
      out.push_back(std::move(*r.value));
      continue;
    }
    Candidate failed;
    failed.label = "search " + std::to_string(r.index + 1) + ": " + r.error;
    failed.result.final.status = collo::SolveStatus::error;
    failed.result.final.solver_status = "error";
    failed.result.final.message = r.error;
    if (progress) progress(failed.label);
    out.push_back(std::move(failed));
  }
  return out;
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

}  // namespace baleka
