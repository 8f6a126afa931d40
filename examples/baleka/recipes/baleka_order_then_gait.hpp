// SPDX-License-Identifier: MIT
#pragma once
// The recipe that turns a search setup into a gait (5.3.1): the order stage (J_GP without a
// contact order, eqs. 23-26, by the options' MPCC strategy: the BWE through-contact homotopy by
// default), the order it found transferred to the Radau-2 gait's mesh, then that gait solved
// with the order fixed. `baleka gait --schedule search`, the pipeline's search and the studies
// of `baleka sweep` all run it.
//
//   baleka::OrderThenGait r = baleka::solve_order_then_gait(bwe, radau, order_ipopt, ipopt);
//   if (r.result.final.success()) use(*r.gait, r.result.final);

#include <optional>
#include <string>

#include "baleka_gait.hpp"
#include "baleka_metrics.hpp"

namespace baleka {

/// The Radau-2 gait `radau` with a contact order found by a search: the order (read off a
/// solution on another mesh) on the gait's N without one-node flickers and consistent with the
/// leg swap (make_leg_swap_consistent), and at n = 1 the conditions the order was found under,
/// the BWE stage's (5.3.1: x_b, the flight feet's deflections zero, PF_x <= 0.05 m), without the
/// generic rule's 3 cm clearance of a foot in flight there. That clearance is algorithm 2's for
/// its swing foot in mid-stride; a searched order's foot in flight at n = 1 has often just
/// lifted off or is about to land. With the two changes, 45 of 47 searched orders' gaits solve
/// at 1.5 m/s (seeds 0-9), against 22 before (docs/baleka.md, "A searched order's start").
inline GaitOptions with_searched_order(GaitOptions radau, const collo::contact::Schedule& a,
                                       const collo::contact::Schedule& b) {
  collo::contact::Schedule sa = without_flicker(transfer_schedule(a, radau.problem.nodes));
  collo::contact::Schedule sb = without_flicker(transfer_schedule(b, radau.problem.nodes));
  make_leg_swap_consistent(sa, sb);
  radau.problem.schedule_a = std::move(sa);
  radau.problem.schedule_b = std::move(sb);
  radau.start.reset();
  radau.clearances.clear();
  radau.flight_clearance = 0.0;
  return radau;
}

/// The Radau-2 gait of a search setup with the contact order its BWE stage found.
inline GaitOptions transferred(const GaitOptions& o, GaitOptions radau,
                               const collo::Solution& search) {
  const Model model = detail::gait_model(o);
  radau = with_searched_order(std::move(radau), contact_of(model, search, 0),
                              contact_of(model, search, 1));
  radau.isolated = o.isolated;
  return radau;
}

/// The stage that finds a contact order: J_GP (or J_GP + J_T) without one (eqs. 23-26), by the
/// options' MPCC strategy (the relaxation homotopy, or one penalty solve), from `guess` or the
/// kinematic guess.
inline collo::Solution solve_order_stage(const GaitOptions& o, const collo::IpoptOptions& ipopt,
                                         const collo::Solution* guess = nullptr,
                                         Cost cost = Cost::penalty) {
  const Model model = detail::gait_model(o);
  const collo::IpoptOptions adaptive = with_barrier(ipopt, Barrier::adaptive_filter);
  if (o.mpcc == Mpcc::homotopy)
    return solve_homotopy([&](double eps) { return make_gait(model, o, cost, eps); }, adaptive,
                          o.homotopy, guess, o.isolated);
  Problem p = make_gait(model, o, cost);
  if (guess) p.set_guess(*guess);
  return solve_stage(p, adaptive, o.isolated);
}

/// What the recipe gives: result.penalty is the order stage's solution and result.final the
/// Radau-2 gait's (not run when the order stage failed); `gait` the options of that gait, with
/// the transferred order, when the order stage solved.
struct OrderThenGait {
  StagedResult result;
  std::optional<GaitOptions> gait;
};

/// The order stage `order_stage` (from `guess` or the kinematic guess, with `order_cost`) and,
/// when it solved, the Radau-2 gait `radau` with its order. Two second stages that keep the
/// order stage's BWE mesh did not converge on the 1.5 m/s setups: with complementarity it crawled
/// (Maximum_Iterations_Exceeded at 500 iterations), with the order as smooth constraints it ran
/// 1000 iterations (150 s) without converging (docs/baleka.md).
inline OrderThenGait solve_order_then_gait(const GaitOptions& order_stage, const GaitOptions& radau,
                                           const collo::IpoptOptions& order_ipopt,
                                           const collo::IpoptOptions& ipopt,
                                           const collo::Solution* guess = nullptr,
                                           Cost order_cost = Cost::penalty) {
  OrderThenGait r;
  r.result.penalty = solve_order_stage(order_stage, order_ipopt, guess, order_cost);
  if (!r.result.penalty.success()) {
    // No order to transfer: the Radau-2 gait is not run (reported as such, not as a copy of the
    // order stage, whose time would then count twice).
    r.result.final.status = r.result.penalty.status;
    r.result.final.solver_status = "not_run";
    r.result.final.message = "the BWE stage ended with " + r.result.penalty.solver_status;
    return r;
  }
  r.gait = transferred(order_stage, radau, r.result.penalty);
  r.result.final = solve_gait(*r.gait, ipopt).final;
  return r;
}

}  // namespace baleka
