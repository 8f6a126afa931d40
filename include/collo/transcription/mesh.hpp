// SPDX-License-Identifier: MIT
#pragma once
// The time mesh: N intervals and how long each is.
//
//   Mesh::fixed(N, T)                      N equal steps of T / N
//   Mesh::fixed_steps({h0, h1, ...})       given steps
//   Mesh::variable(N, TT, 0.5, 1.2)        step n is hm * h[n], hm = TT / N, h[n] a decision
//                                          variable in [0.5, 1.2] (dissertation eqs. 12-13)
//   Mesh::free_final_time(N, T0, Tmin, Tmax) equal steps of T / N, T a decision variable
//
// In every kind the length of interval n is `scale[n] * v`, where v is a decision variable
// (variable, free final time) or the constant 1 (fixed). The grid (grid.hpp) relies on only that.
// Tutorial: docs/tutorial.md, steps 1 and 2.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <source_location>
#include <vector>

#include "collo/error.hpp"

namespace collo {

/// The time mesh: N intervals and how long each is (see the opening comment).
class Mesh {
 public:
  /// fixed steps, a variable step per interval, or equal steps of a free final time
  enum class Kind { fixed, variable, free_final_time };

  /// N equal steps of duration / N.
  static Mesh fixed(int intervals, double duration,
                    std::source_location where = std::source_location::current()) {
    check_intervals(intervals, where);
    COLLO_CHECK_AT(where, std::isfinite(duration) && duration > 0,
                   "mesh duration is " << duration << " (expected a finite value > 0)");
    return Mesh(Kind::fixed, std::vector<double>(intervals, duration / intervals), 1.0, 1.0, 1.0);
  }

  /// The given steps, each finite and > 0.
  static Mesh fixed_steps(std::vector<double> steps,
                          std::source_location where = std::source_location::current()) {
    check_intervals(static_cast<int>(steps.size()), where);
    for (std::size_t n = 0; n < steps.size(); ++n)
      COLLO_CHECK_AT(where, std::isfinite(steps[n]) && steps[n] > 0,
                     "mesh step " << n << " is " << steps[n] << " (expected a finite value > 0)");
    return Mesh(Kind::fixed, std::move(steps), 1.0, 1.0, 1.0);
  }

  /// Steps hm * h[n] with hm = nominal_duration / N and h[n] in [h_min, h_max], initially
  /// h_guess (1 unless given; clipped into the bounds).
  static Mesh variable(int intervals, double nominal_duration, double h_min = 0.5,
                       double h_max = 1.2, double h_guess = 1.0,
                       std::source_location where = std::source_location::current()) {
    check_intervals(intervals, where);
    COLLO_CHECK_AT(
        where, std::isfinite(nominal_duration) && nominal_duration > 0,
        "mesh nominal duration TT is " << nominal_duration << " (expected a finite value > 0)");
    COLLO_CHECK_AT(where,
                   std::isfinite(h_min) && std::isfinite(h_max) && h_min > 0 && h_min <= h_max,
                   "mesh step bounds are [" << h_min << ", " << h_max
                                            << "] (expected 0 < h_min <= h_max, finite)");
    COLLO_CHECK_AT(where, std::isfinite(h_guess),
                   "mesh step guess is " << h_guess << " (expected finite)");
    return Mesh(Kind::variable, std::vector<double>(intervals, nominal_duration / intervals), h_min,
                h_max, std::clamp(h_guess, h_min, h_max));
  }

  /// Equal steps T / N with T in [min_duration, max_duration], initially `guess`.
  static Mesh free_final_time(int intervals, double guess, double min_duration, double max_duration,
                              std::source_location where = std::source_location::current()) {
    check_intervals(intervals, where);
    COLLO_CHECK_AT(where,
                   std::isfinite(min_duration) && std::isfinite(max_duration) && min_duration > 0 &&
                       min_duration <= max_duration,
                   "final-time bounds are [" << min_duration << ", " << max_duration
                                             << "] (expected 0 < min <= max, finite)");
    COLLO_CHECK_AT(where, std::isfinite(guess) && guess >= min_duration && guess <= max_duration,
                   "final-time guess is " << guess << " (expected within [" << min_duration << ", "
                                          << max_duration << "])");
    return Mesh(Kind::free_final_time, std::vector<double>(intervals, 1.0 / intervals),
                min_duration, max_duration, guess);
  }

  /// Which of the three kinds this mesh is.
  Kind kind() const { return kind_; }
  /// N.
  int intervals() const { return static_cast<int>(scale_.size()); }
  /// Interval n lasts scale(n) * v, v the time variable (1 for a fixed mesh).
  double scale(int n) const { return scale_[n]; }
  /// Number of time decision variables: 0, N or 1.
  int time_variables() const {
    return kind_ == Kind::fixed ? 0 : kind_ == Kind::variable ? intervals() : 1;
  }
  /// Lower bound of the time variables (h_min, or the final time's minimum).
  double time_lower() const { return lower_; }
  /// Upper bound of the time variables (h_max, or the final time's maximum).
  double time_upper() const { return upper_; }
  /// Initial guess of the time variables.
  double time_guess() const { return guess_; }

 private:
  Mesh(Kind kind, std::vector<double> scale, double lower, double upper, double guess)
      : kind_(kind), scale_(std::move(scale)), lower_(lower), upper_(upper), guess_(guess) {}

  static void check_intervals(int intervals, const std::source_location& where) {
    COLLO_CHECK_AT(where, intervals >= 1,
                   "mesh has " << intervals << " intervals (expected N >= 1)");
  }

  Kind kind_;
  std::vector<double> scale_;
  double lower_, upper_, guess_;
};

}  // namespace collo
