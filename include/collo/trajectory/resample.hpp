// SPDX-License-Identifier: MIT
#pragma once
// Resampling a trajectory to a fixed rate, e.g. the 1000 Hz of a motor controller: positions by a
// not-a-knot cubic spline, velocities linearly, controls by zero-order hold.
//
//   const collo::ResampleSpec spec = collo::ResampleSpec::second_order(nq);  // controls: hold
//   collo::Trajectory command = collo::resample(walk, 1000.0, spec);
//   collo::write_csv(command, "out/command_1khz.csv");
//
// Samples are at t0 + i / rate_hz, i = 0, 1, ..., up to and including the last time of the
// trajectory (within 1e-12 s). The source times must be strictly increasing (stitch() already
// merges the duplicate rows at junctions).
//
// Zero-order hold: a sample at time s in [t_k, t_k+1) takes row k (the value at the left end of
// the interval it falls in); a sample at a knot, within 1e-12 s, takes that knot's row, and the
// last sample the last row. The phase of a sample follows the same rule.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <source_location>
#include <utility>
#include <vector>

#include "collo/error.hpp"
#include "collo/trajectory/trajectory.hpp"

namespace collo {

enum class Interpolation {
  cubic_spline,  ///< not-a-knot cubic spline through the points (positions)
  linear,        ///< piecewise linear (velocities)
  hold,          ///< zero-order hold of the left value (controls)
};

/// How resample() treats every column.
struct ResampleSpec {
  std::vector<Interpolation> states;    ///< one per state column
  std::vector<Interpolation> controls;  ///< one per control column; empty = hold for all

  /// x = [q, qd] of a second-order policy: q by cubic spline, qd linearly, controls held.
  static ResampleSpec second_order(int nq,
                                   std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(where, nq >= 0, "nq is " << nq << " (expected >= 0)");
    ResampleSpec spec;
    spec.states.assign(nq, Interpolation::cubic_spline);
    spec.states.resize(2 * nq, Interpolation::linear);
    return spec;
  }
};

namespace detail {

constexpr double kResampleTimeTolerance = 1e-12;  ///< [s]

inline void check_strictly_increasing(const Eigen::VectorXd& t, const char* what,
                                      const std::source_location& where) {
  for (int k = 0; k < t.size(); ++k) {
    COLLO_CHECK_AT(where, std::isfinite(t[k]),
                   what << "[" << k << "] is " << t[k] << " (expected finite)");
    COLLO_CHECK_AT(where, k == 0 || t[k] > t[k - 1],
                   what << " is not strictly increasing at index " << k << " (" << what << "["
                        << k - 1 << "] = " << t[k - 1] << ", " << what << "[" << k << "] = " << t[k]
                        << ")");
  }
}

/// The interval k in [0, n-2] with t[k] <= time < t[k+1], the end intervals extended outwards.
inline int interval_of(const Eigen::VectorXd& t, double time) {
  const long n = t.size();
  if (n < 2) return 0;
  const long k = std::upper_bound(t.data(), t.data() + n, time) - t.data() - 1;
  return static_cast<int>(std::clamp<long>(k, 0, n - 2));
}

/// The row a zero-order hold takes at `time`: the last knot at or before it (within tolerance).
inline int held_row(const Eigen::VectorXd& t, double time) {
  const long n = t.size();
  const long k =
      std::upper_bound(t.data(), t.data() + n, time + kResampleTimeTolerance) - t.data() - 1;
  return static_cast<int>(std::clamp<long>(k, 0, n - 1));
}

/// Solves A s = r for tridiagonal A: lower[i] = A(i+1, i), diag[i] = A(i, i), upper[i] =
/// A(i, i+1). Gaussian elimination with partial pivoting (as LAPACK's dgtsv), since the not-a-knot
/// end rows are not diagonally dominant.
inline Eigen::VectorXd solve_tridiagonal(const Eigen::VectorXd& lower, const Eigen::VectorXd& diag,
                                         const Eigen::VectorXd& upper, const Eigen::VectorXd& rhs) {
  const int n = static_cast<int>(diag.size());
  // Row i of the triangular factor has entries at columns i, i+1 and (after a swap) i+2.
  Eigen::VectorXd u0(n), u1 = Eigen::VectorXd::Zero(n), u2 = Eigen::VectorXd::Zero(n), r(n);
  // The row being eliminated, at columns i, i+1, i+2.
  double c0 = diag[0], c1 = n > 1 ? upper[0] : 0.0, c2 = 0, cr = rhs[0];
  for (int i = 0; i + 1 < n; ++i) {
    double n0 = lower[i], n1 = diag[i + 1], n2 = i + 2 < n ? upper[i + 1] : 0.0, nr = rhs[i + 1];
    if (std::abs(n0) > std::abs(c0)) {
      std::swap(c0, n0);
      std::swap(c1, n1);
      std::swap(c2, n2);
      std::swap(cr, nr);
    }
    COLLO_CHECK(c0 != 0, "singular tridiagonal system at row " << i);
    const double f = n0 / c0;
    u0[i] = c0;
    u1[i] = c1;
    u2[i] = c2;
    r[i] = cr;
    c0 = n1 - f * c1;
    c1 = n2 - f * c2;
    c2 = 0;
    cr = nr - f * cr;
  }
  COLLO_CHECK(c0 != 0, "singular tridiagonal system at row " << n - 1);
  u0[n - 1] = c0;
  r[n - 1] = cr;
  Eigen::VectorXd s(n);
  for (int i = n - 1; i >= 0; --i) {
    double v = r[i];
    if (i + 1 < n) v -= u1[i] * s[i + 1];
    if (i + 2 < n) v -= u2[i] * s[i + 2];
    s[i] = v / u0[i];
  }
  return s;
}

}  // namespace detail

/// The cubic spline through (t[i], y[i]), t strictly increasing, with not-a-knot ends: the third
/// derivative is continuous at t[1] and t[n-2], so cubics are reproduced exactly. With fewer than
/// four points it is the interpolating polynomial: a parabola (3), a line (2), a constant (1).
/// Outside [t[0], t[n-1]] the end pieces are extended.
class CubicSpline {
 public:
  /// The spline through (t[i], y[i]); throws collo::Error unless t is strictly increasing and
  /// y has its size.
  CubicSpline(Eigen::VectorXd t, Eigen::VectorXd y,
              std::source_location where = std::source_location::current())
      : t_(std::move(t)), y_(std::move(y)) {
    COLLO_CHECK_AT(where, t_.size() >= 1, "CubicSpline has no points (expected at least 1)");
    COLLO_CHECK_SIZE_AT(where, y_.size(), t_.size(), "CubicSpline values y");
    detail::check_strictly_increasing(t_, "t", where);
    const int n = static_cast<int>(t_.size());
    slopes_ = Eigen::VectorXd::Zero(n);
    if (n == 1) return;
    const Eigen::VectorXd h = t_.tail(n - 1) - t_.head(n - 1);
    const Eigen::VectorXd delta = (y_.tail(n - 1) - y_.head(n - 1)).cwiseQuotient(h);
    if (n == 2) {
      slopes_.setConstant(delta[0]);
    } else if (n == 3) {
      // Slopes of the parabola y0 + delta0 (s - t0) + D (s - t0)(s - t1).
      const double D = (delta[1] - delta[0]) / (h[0] + h[1]);
      slopes_ << delta[0] - D * h[0], delta[0] + D * h[0], delta[0] + D * (h[0] + 2 * h[1]);
    } else {
      // Hermite slopes from C2 continuity; first and last rows are the not-a-knot conditions.
      Eigen::VectorXd lower(n - 1), diag(n), upper(n - 1), rhs(n);
      diag[0] = h[1];
      upper[0] = h[0] + h[1];
      rhs[0] = ((h[0] + 2 * upper[0]) * h[1] * delta[0] + h[0] * h[0] * delta[1]) / upper[0];
      for (int i = 1; i < n - 1; ++i) {
        lower[i - 1] = h[i];
        diag[i] = 2 * (h[i - 1] + h[i]);
        upper[i] = h[i - 1];
        rhs[i] = 3 * (h[i] * delta[i - 1] + h[i - 1] * delta[i]);
      }
      const double hl = h[n - 2], hp = h[n - 3];
      lower[n - 2] = hp + hl;
      diag[n - 1] = hp;
      rhs[n - 1] =
          (hl * hl * delta[n - 3] + (2 * lower[n - 2] + hl) * hp * delta[n - 2]) / lower[n - 2];
      slopes_ = detail::solve_tridiagonal(lower, diag, upper, rhs);
    }
  }

  /// The spline's value at `time`.
  double operator()(double time) const {
    if (t_.size() == 1) return y_[0];
    const int k = detail::interval_of(t_, time);
    const double h = t_[k + 1] - t_[k], s = time - t_[k];
    const double delta = (y_[k + 1] - y_[k]) / h, d0 = slopes_[k], d1 = slopes_[k + 1];
    const double c = (3 * delta - 2 * d0 - d1) / h, b = (d0 - 2 * delta + d1) / (h * h);
    return y_[k] + s * (d0 + s * (c + s * b));
  }

  /// dy/dt at the knots.
  const Eigen::VectorXd& slopes() const { return slopes_; }

 private:
  Eigen::VectorXd t_, y_, slopes_;
};

namespace detail {

inline Eigen::VectorXd resample_column(const Eigen::VectorXd& t, const Eigen::VectorXd& y,
                                       const Eigen::VectorXd& times, Interpolation how) {
  Eigen::VectorXd out(times.size());
  const double t_end = t[t.size() - 1];
  switch (how) {
    case Interpolation::cubic_spline: {
      const CubicSpline spline(t, y);
      for (int i = 0; i < times.size(); ++i) out[i] = spline(std::min(times[i], t_end));
      break;
    }
    case Interpolation::linear:
      for (int i = 0; i < times.size(); ++i) {
        if (t.size() == 1) {
          out[i] = y[0];
          continue;
        }
        const double s = std::min(times[i], t_end);
        const int k = interval_of(t, s);
        const double w = (s - t[k]) / (t[k + 1] - t[k]);
        out[i] = (1 - w) * y[k] + w * y[k + 1];
      }
      break;
    case Interpolation::hold:
      for (int i = 0; i < times.size(); ++i) out[i] = y[held_row(t, times[i])];
      break;
  }
  return out;
}

}  // namespace detail

/// `source` sampled at rate_hz (see the top of this file for the sample times and the hold rule).
/// Names and phases are carried over; each sample's phase is the one of the row it holds.
inline Trajectory resample(const Trajectory& source, double rate_hz, const ResampleSpec& spec,
                           std::source_location where = std::source_location::current()) {
  check_trajectory(source, "source", where);
  COLLO_CHECK_AT(where, std::isfinite(rate_hz) && rate_hz > 0,
                 "rate_hz is " << rate_hz << " (expected finite and > 0)");
  COLLO_CHECK_SIZE_AT(where, spec.states.size(), source.states(), "ResampleSpec::states");
  COLLO_CHECK_AT(
      where, spec.controls.empty() || static_cast<int>(spec.controls.size()) == source.controls(),
      "ResampleSpec::controls has size " << spec.controls.size() << " (expected 0 or "
                                         << source.controls() << ")");
  detail::check_strictly_increasing(source.t, "source.t", where);

  const double t0 = source.start_time(), t_end = source.final_time();
  // A rate that would fill memory is refused before any sample is made.
  const double samples = (t_end - t0) * rate_hz + 1;
  COLLO_CHECK_AT(where, samples <= 1e7,
                 "rate_hz " << rate_hz << " over " << t_end - t0 << " s is " << samples
                            << " samples (expected at most 1e7)");
  std::vector<double> times;
  for (long i = 0;; ++i) {
    const double s = t0 + static_cast<double>(i) / rate_hz;
    if (s > t_end + detail::kResampleTimeTolerance) break;
    times.push_back(s);
  }

  Trajectory out;
  out.t = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<long>(times.size()));
  out.x.resize(out.t.size(), source.states());
  out.u.resize(out.t.size(), source.controls());
  for (int i = 0; i < source.states(); ++i)
    out.x.col(i) = detail::resample_column(source.t, source.x.col(i), out.t, spec.states[i]);
  for (int i = 0; i < source.controls(); ++i) {
    const Interpolation how = spec.controls.empty() ? Interpolation::hold : spec.controls[i];
    out.u.col(i) = detail::resample_column(source.t, source.u.col(i), out.t, how);
  }
  out.phase_names = source.phase_names;
  out.phase_of_row.reserve(times.size());
  for (const double s : times)
    out.phase_of_row.push_back(source.phase_of_row[detail::held_row(source.t, s)]);
  out.state_names = source.state_names;
  out.control_names = source.control_names;
  return out;
}

}  // namespace collo
