// SPDX-License-Identifier: MIT
#pragma once
// Joining phases into one trajectory: stitch() concatenates phases in time and checks that the
// states meet at every junction; apply_transform() turns a phase into the next one by relabelling
// (e.g. a stride with the legs swapped) and carrying coordinates forward.
//
//   collo::Trajectory a = collo::from_solution(stride, "stride 1");
//   collo::PhaseTransform swap_legs{.permutation = mirror, .control_permutation = mirror_torques,
//                                   .shifted_states = {0}};  // x_b continues forward
//   collo::Trajectory b = collo::apply_transform(a, swap_legs, a.final_state());
//   b.phase_names = {"stride 2"};
//   collo::Trajectory walk = collo::stitch({a, b}, collo::StitchOptions{});
// Tutorial: docs/tutorial.md, step 7.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <source_location>
#include <string>
#include <utility>
#include <vector>

#include "collo/error.hpp"
#include "collo/trajectory/trajectory.hpp"

namespace collo {

/// How a phase is relabelled to give another one.
struct PhaseTransform {
  /// State i of the result takes state permutation[i] of the source; empty = identity.
  std::vector<int> permutation;
  /// Control i of the result takes control control_permutation[i] of the source; empty =
  /// identity. For swapped legs the torques swap as well.
  std::vector<int> control_permutation;
  /// States (indices of the result) shifted by a constant so that their first value equals the
  /// previous phase's last value, e.g. a forward position carried from stride to stride.
  std::vector<int> shifted_states;
};

namespace detail {
inline void check_permutation(const std::vector<int>& permutation, int size, const char* what,
                              const std::source_location& where) {
  if (permutation.empty()) return;
  COLLO_CHECK_AT(where, static_cast<int>(permutation.size()) == size,
                 what << " has size " << permutation.size() << " (expected " << size << ")");
  std::vector<bool> seen(size, false);
  for (std::size_t i = 0; i < permutation.size(); ++i) {
    const int p = permutation[i];
    COLLO_CHECK_AT(where, p >= 0 && p < size,
                   what << "[" << i << "] is " << p << " (expected 0 .. " << size - 1 << ")");
    COLLO_CHECK_AT(where, !seen[p],
                   what << "[" << i << "] repeats " << p << " (expected a permutation of 0 .. "
                        << size - 1 << ")");
    seen[p] = true;
  }
}

inline Eigen::MatrixXd permute_columns(const Eigen::MatrixXd& m, const std::vector<int>& p) {
  if (p.empty()) return m;
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (std::size_t i = 0; i < p.size(); ++i) out.col(i) = m.col(p[i]);
  return out;
}
}  // namespace detail

/// `source` with its columns permuted, then the shifted states offset to start at
/// previous_end[i]. previous_end (the state at the end of the previous phase, in the result's
/// ordering) is required when shifted_states is not empty. Names and phases stay as they are.
inline Trajectory apply_transform(const Trajectory& source, const PhaseTransform& transform,
                                  const Eigen::VectorXd& previous_end = Eigen::VectorXd(),
                                  std::source_location where = std::source_location::current()) {
  check_trajectory(source, "source", where);
  const int nx = source.states();
  detail::check_permutation(transform.permutation, nx, "PhaseTransform::permutation", where);
  detail::check_permutation(transform.control_permutation, source.controls(),
                            "PhaseTransform::control_permutation", where);
  Trajectory out = source;
  out.x = detail::permute_columns(source.x, transform.permutation);
  out.u = detail::permute_columns(source.u, transform.control_permutation);
  if (transform.shifted_states.empty()) return out;
  COLLO_CHECK_AT(where, previous_end.size() == nx,
                 "previous_end has size " << previous_end.size() << " (expected " << nx
                                          << ", needed by PhaseTransform::shifted_states)");
  std::vector<bool> seen(nx, false);
  for (std::size_t j = 0; j < transform.shifted_states.size(); ++j) {
    const int i = transform.shifted_states[j];
    COLLO_CHECK_AT(where, i >= 0 && i < nx,
                   "PhaseTransform::shifted_states[" << j << "] is " << i << " (expected 0 .. "
                                                     << nx - 1 << ")");
    COLLO_CHECK_AT(where, !seen[i], "PhaseTransform::shifted_states[" << j << "] repeats " << i);
    seen[i] = true;
    out.x.col(i).array() += previous_end[i] - out.x(0, i);
  }
  return out;
}

/// How strictly stitch() checks the junctions.
struct StitchOptions {
  /// States at a junction match when |a - b| <= tolerance + relative_tolerance * max(|a|, |b|).
  double tolerance = 1e-6;
  double relative_tolerance = 0;  ///< e.g. 0.1 to accept 10 % mismatches
  /// States not checked at the junctions (e.g. coordinates excluded from the model).
  std::vector<int> skip_states;
};

/// The phases one after another. Each phase after the first is offset in time so that its first
/// time equals the previous phase's last time, and the two rows at a junction become one: the
/// next phase's first row is kept (so its controls, which hold forward, are the next phase's).
/// Throws collo::Error when the list is empty, a phase has fewer than two rows, the phases differ
/// in their number of states or controls, or the states at a junction do not match.
inline Trajectory stitch(const std::vector<Trajectory>& phases, const StitchOptions& options = {},
                         std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, !phases.empty(), "stitch got no phases (expected at least 1)");
  COLLO_CHECK_AT(where, options.tolerance >= 0 && options.relative_tolerance >= 0,
                 "StitchOptions tolerance " << options.tolerance << ", relative_tolerance "
                                            << options.relative_tolerance << " (expected >= 0)");
  const Trajectory& first = phases.front();
  const int nx = first.states(), nu = first.controls();
  std::vector<bool> skip(nx, false);
  for (std::size_t j = 0; j < options.skip_states.size(); ++j) {
    const int i = options.skip_states[j];
    COLLO_CHECK_AT(
        where, i >= 0 && i < nx,
        "StitchOptions::skip_states[" << j << "] is " << i << " (expected 0 .. " << nx - 1 << ")");
    skip[i] = true;
  }

  Trajectory out;  // names first: the phases' names must agree
  int rows = 0;
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const std::string what = "phases[" + std::to_string(p) + "]";
    check_trajectory(phases[p], what, where);
    COLLO_CHECK_AT(where, phases[p].rows() >= 2,
                   what << " has " << phases[p].rows() << " row (expected at least 2)");
    COLLO_CHECK_AT(
        where, phases[p].states() == nx,
        what << " has " << phases[p].states() << " states (expected " << nx << ", as phases[0])");
    COLLO_CHECK_AT(where, phases[p].controls() == nu,
                   what << " has " << phases[p].controls() << " controls (expected " << nu
                        << ", as phases[0])");
    const auto merge = [&](const std::vector<std::string>& names, std::vector<std::string>& merged,
                           const char* which) {
      if (names.empty()) return;
      COLLO_CHECK_AT(where, merged.empty() || names == merged,
                     what << " has other " << which << " than the phases before it");
      merged = names;
    };
    merge(phases[p].state_names, out.state_names, "state_names");
    merge(phases[p].control_names, out.control_names, "control_names");
    rows += phases[p].rows() - (p ? 1 : 0);
  }

  for (std::size_t p = 1; p < phases.size(); ++p) {
    const Trajectory &prev = phases[p - 1], &next = phases[p];
    int worst = -1;
    double worst_excess = 0, worst_mismatch = 0, worst_allowed = 0;
    for (int i = 0; i < nx; ++i) {
      if (skip[i]) continue;
      const double a = prev.x(prev.rows() - 1, i), b = next.x(0, i);
      const double mismatch = std::abs(a - b);
      const double allowed =
          options.tolerance + options.relative_tolerance * std::max(std::abs(a), std::abs(b));
      double excess = mismatch - allowed;
      if (std::isnan(excess)) excess = std::numeric_limits<double>::infinity();
      if (excess > 0 && (worst < 0 || excess > worst_excess)) {
        worst = i;
        worst_excess = excess;
        worst_mismatch = mismatch;
        worst_allowed = allowed;
      }
    }
    if (worst >= 0) {
      const std::string& from = prev.phase_names[prev.phase_of_row.back()];
      const std::string& to = next.phase_names[next.phase_of_row.front()];
      COLLO_CHECK_AT(where, false,
                     "states do not match at junction "
                         << p << " ('" << from << "' -> '" << to << "'): worst is state " << worst
                         << " (" << out.state_name(worst) << "), " << prev.x(prev.rows() - 1, worst)
                         << " vs " << next.x(0, worst) << ", mismatch " << worst_mismatch
                         << " (expected <= " << worst_allowed << ")");
    }
  }

  out.t.resize(rows);
  out.x.resize(rows, nx);
  out.u.resize(rows, nu);
  out.phase_of_row.reserve(rows);
  int row = 0;
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const Trajectory& phase = phases[p];
    const int n = phase.rows();
    if (p) --row;  // overwrite the previous phase's last row with this phase's first
    const double start = p ? out.t[row] : phase.t[0];
    out.t.segment(row, n) = phase.t.array() + (start - phase.t[0]);
    out.t[row] = start;  // exactly, whatever the rounding of the offset
    out.x.middleRows(row, n) = phase.x;
    out.u.middleRows(row, n) = phase.u;
    if (p) out.phase_of_row.pop_back();
    const int phase_base = static_cast<int>(out.phase_names.size());
    for (int k = 0; k < n; ++k) out.phase_of_row.push_back(phase_base + phase.phase_of_row[k]);
    out.phase_names.insert(out.phase_names.end(), phase.phase_names.begin(),
                           phase.phase_names.end());
    row += n;
  }
  return out;
}

}  // namespace collo
