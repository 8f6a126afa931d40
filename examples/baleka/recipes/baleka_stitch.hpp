// SPDX-License-Identifier: MIT
#pragma once
// The stitched run (eq. 32): acceleration, whole gait cycles (the half gait and its leg swap) and
// deceleration in one trajectory, and the controller's view of it at the export rate (6.3.1).

#include <collo/trajectory/resample.hpp>
#include <collo/trajectory/stitch.hpp>

#include "baleka_csv.hpp"
#include "baleka_transitions.hpp"

namespace baleka {

/// The leg swap as a permutation of the 24 states (deflections swap with their feet) and of the
/// four torques.
inline collo::PhaseTransform leg_swap_transform() {
  collo::PhaseTransform t;
  t.permutation.resize(Problem::nx);
  for (int i = 0; i < Problem::nx; ++i) t.permutation[i] = i;
  const int a[5] = {kLegA.ul, kLegA.ll, kLegA.ur, kLegA.lr, kLegA.deflection};
  const int b[5] = {kLegB.ul, kLegB.ll, kLegB.ur, kLegB.lr, kLegB.deflection};
  for (int j = 0; j < 5; ++j)
    for (int offset : {0, Model::nq}) {
      t.permutation[a[j] + offset] = b[j] + offset;
      t.permutation[b[j] + offset] = a[j] + offset;
    }
  t.control_permutation = {T_ULB, T_URB, T_ULA, T_URA};
  t.shifted_states = {XB};
  return t;
}

/// Acceleration, `cycles` full gait cycles (half gait, then the half gait with the legs swapped)
/// and deceleration in one trajectory (eq. 32): time continuous, x_b carried forward, states
/// matched at every junction within the transitions' relaxation (x_b, deflections excluded).
inline collo::Trajectory stitch_locomotion(const collo::Solution& acceleration,
                                           const collo::Solution& half_gait, int cycles,
                                           const collo::Solution& deceleration, double relaxation,
                                           double floor) {
  COLLO_CHECK(cycles >= 0, "gait cycles is " << cycles << " (expected >= 0)");
  const std::vector<std::string> names = state_names(), torques = torque_names();
  std::vector<collo::Trajectory> phases;
  phases.push_back(collo::from_solution(acceleration, "acceleration", names, torques));
  const collo::Trajectory half = collo::from_solution(half_gait, "gait", names, torques);
  collo::PhaseTransform shift;
  shift.shifted_states = {XB};
  const collo::PhaseTransform swap = leg_swap_transform();
  for (int c = 0; c < cycles; ++c)
    for (int h = 0; h < 2; ++h) {
      collo::Trajectory next =
          collo::apply_transform(half, h == 0 ? shift : swap, phases.back().final_state());
      next.phase_names = {"gait " + std::to_string(c + 1) + (h == 0 ? "a" : "b")};
      phases.push_back(std::move(next));
    }
  collo::Trajectory last = collo::apply_transform(
      collo::from_solution(deceleration, "deceleration", names, torques),
      // After whole cycles the legs are back in the half gait's order at its start state, which
      // periodicity makes the swapped end state: decelerate() starts from swap_legs(end).
      shift, phases.back().final_state());
  phases.push_back(std::move(last));
  collo::StitchOptions options;
  // Ipopt relaxes every bound by bound_relax_factor (1e-8) while it solves, so a transition
  // whose state sits on the match's bound may pass it by that much (5e-3 + 2e-8 at 4.0 m/s).
  constexpr double kSolverSlack = 1e-6;
  options.tolerance = floor + kSolverSlack;
  options.relative_tolerance = relaxation;
  options.skip_states = unmatched_states();
  return collo::stitch(phases, options);
}

/// The controller's view (6.3.1) at `rate_hz`: per motor position (cubic spline), velocity
/// (linear) and feed-forward torque (zero-order hold).
inline collo::Trajectory controller_commands(const collo::Trajectory& stitched, double rate_hz) {
  const collo::Trajectory fine =
      collo::resample(stitched, rate_hz, collo::ResampleSpec::second_order(Model::nq));
  collo::Trajectory out;
  out.t = fine.t;
  const int motors[4] = {kLegA.ul, kLegA.ur, kLegB.ul, kLegB.ur};
  const char* names[4] = {"ULA", "URA", "ULB", "URB"};
  out.x.resize(fine.rows(), 8);
  out.u = fine.u;
  for (int m = 0; m < 4; ++m) {
    out.x.col(2 * m) = fine.x.col(motors[m]);
    out.x.col(2 * m + 1) = fine.x.col(Problem::position(collo::var::qd(motors[m])));
    out.state_names.push_back(std::string("pos_") + names[m]);
    out.state_names.push_back(std::string("vel_") + names[m]);
  }
  out.control_names = {"torque_ULA", "torque_URA", "torque_ULB", "torque_URB"};
  out.phase_names = fine.phase_names;
  out.phase_of_row = fine.phase_of_row;
  return out;
}

}  // namespace baleka
