// SPDX-License-Identifier: MIT
#pragma once
// collo::Trajectory: a time-stamped state and control history, detached from the solver (one or
// several phases, possibly stitched and resampled), and its CSV writer.
//
//   collo::Trajectory stance = collo::from_solution(solution, "stance");
//   collo::write_csv(stance, "out/stance.csv");  // atomic: a temporary name, then renamed
//
// Rows are points in time, as in collo::Solution. The stage variables of a Solution (qdd, forces,
// auxiliary) are not carried over. For a Radau solution, row 0 of `u` repeats row 1 (see
// solution.hpp).
// Tutorial: docs/tutorial.md, step 7.

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <source_location>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "collo/atomic_file.hpp"
#include "collo/error.hpp"
#include "collo/solution.hpp"

namespace collo {

/// A trajectory of one or more phases: times, states, controls, and the phase of each row.
struct Trajectory {
  Eigen::VectorXd t;                       ///< time of every row [s]
  Eigen::MatrixXd x;                       ///< states, one row per time
  Eigen::MatrixXd u;                       ///< controls, one row per time (may have 0 columns)
  std::vector<std::string> phase_names;    ///< every phase, in time order
  std::vector<int> phase_of_row;           ///< index into phase_names of every row
  std::vector<std::string> state_names;    ///< optional: empty, or one per state column
  std::vector<std::string> control_names;  ///< optional: empty, or one per control column

  /// The number of rows (times).
  int rows() const { return static_cast<int>(t.size()); }
  /// The number of state columns.
  int states() const { return static_cast<int>(x.cols()); }
  /// The number of control columns.
  int controls() const { return static_cast<int>(u.cols()); }
  /// The first time (0 when empty).
  double start_time() const { return t.size() ? t[0] : 0.0; }
  /// The last time (0 when empty).
  double final_time() const { return t.size() ? t[t.size() - 1] : 0.0; }
  /// The states of the last row.
  Eigen::VectorXd final_state() const { return x.row(x.rows() - 1).transpose(); }

  /// Name of a state column: state_names[i] if given, otherwise "x<i>".
  std::string state_name(int i) const {
    return state_names.empty() ? default_name('x', i) : state_names[i];
  }
  /// Name of a control column: control_names[i] if given, otherwise "u" followed by i.
  std::string control_name(int i) const {
    return control_names.empty() ? default_name('u', i) : control_names[i];
  }

 private:
  // Streamed, not "x" + std::to_string(i): GCC 12 warns falsely (-Wrestrict) on the latter.
  static std::string default_name(char prefix, int i) {
    std::ostringstream name;
    name << prefix << i;
    return name.str();
  }
};

/// Throws collo::Error, prefixed with `what`, unless the sizes of `trajectory` agree with each
/// other and it has at least one row.
inline void check_trajectory(const Trajectory& trajectory, std::string_view what = "trajectory",
                             std::source_location where = std::source_location::current()) {
  const long n = trajectory.t.size();
  COLLO_CHECK_AT(where, n >= 1, what << " has no rows (expected at least 1)");
  COLLO_CHECK_AT(
      where, trajectory.x.rows() == n,
      what << ": x has " << trajectory.x.rows() << " rows (expected " << n << ", one per time)");
  COLLO_CHECK_AT(
      where, trajectory.u.rows() == n,
      what << ": u has " << trajectory.u.rows() << " rows (expected " << n << ", one per time)");
  COLLO_CHECK_AT(where, static_cast<long>(trajectory.phase_of_row.size()) == n,
                 what << ": phase_of_row has size " << trajectory.phase_of_row.size()
                      << " (expected " << n << ", one per time)");
  COLLO_CHECK_AT(where, !trajectory.phase_names.empty(),
                 what << " has no phase_names (expected at least 1)");
  const int phases = static_cast<int>(trajectory.phase_names.size());
  for (long k = 0; k < n; ++k) {
    const int p = trajectory.phase_of_row[k];
    COLLO_CHECK_AT(
        where, p >= 0 && p < phases,
        what << ": phase_of_row[" << k << "] is " << p << " (expected 0 .. " << phases - 1 << ")");
  }
  COLLO_CHECK_AT(where,
                 trajectory.state_names.empty() ||
                     static_cast<long>(trajectory.state_names.size()) == trajectory.x.cols(),
                 what << ": state_names has size " << trajectory.state_names.size()
                      << " (expected 0 or " << trajectory.x.cols() << ")");
  COLLO_CHECK_AT(where,
                 trajectory.control_names.empty() ||
                     static_cast<long>(trajectory.control_names.size()) == trajectory.u.cols(),
                 what << ": control_names has size " << trajectory.control_names.size()
                      << " (expected 0 or " << trajectory.u.cols() << ")");
}

/// The grid trajectory of `solution` as a single phase named `phase_name`. Does not look at the
/// solve status: check solution.success() first if it matters.
inline Trajectory from_solution(const Solution& solution, std::string phase_name,
                                std::vector<std::string> state_names = {},
                                std::vector<std::string> control_names = {},
                                std::source_location where = std::source_location::current()) {
  const long n = solution.t.size();
  COLLO_CHECK_AT(where, n >= 1, "solution has no time points (expected at least 1)");
  COLLO_CHECK_AT(
      where, solution.x.rows() == n,
      "solution.x has " << solution.x.rows() << " rows (expected " << n << ", one per time)");
  Trajectory out;
  out.t = solution.t;
  out.x = solution.x;
  // A problem without controls may leave u empty instead of n x 0.
  out.u = solution.u.cols() == 0 ? Eigen::MatrixXd(n, 0) : solution.u;
  out.phase_names = {std::move(phase_name)};
  out.phase_of_row.assign(n, 0);
  out.state_names = std::move(state_names);
  out.control_names = std::move(control_names);
  check_trajectory(out, "solution", where);
  return out;
}

namespace detail {
inline void check_csv_name(const std::string& name, std::string_view what,
                           const std::source_location& where) {
  COLLO_CHECK_AT(where, name.find_first_of(",\"\r\n") == std::string::npos,
                 what << " '" << name << "' contains a comma, quote or line break (expected none)");
}
}  // namespace detail

/// Writes t, phase (its name), the states and the controls with a header row. Column names are
/// state_names/control_names if given, else the trajectory's own, else x0.., u0... Atomic: writes
/// `path`.tmp and renames it; on failure the temporary file is removed and collo::Error thrown.
inline void write_csv(const Trajectory& trajectory, const std::string& path,
                      const std::vector<std::string>& state_names = {},
                      const std::vector<std::string>& control_names = {},
                      std::source_location where = std::source_location::current()) {
  check_trajectory(trajectory, "trajectory", where);
  COLLO_CHECK_AT(
      where, state_names.empty() || static_cast<long>(state_names.size()) == trajectory.x.cols(),
      "state_names has size " << state_names.size() << " (expected " << trajectory.x.cols() << ")");
  COLLO_CHECK_AT(
      where,
      control_names.empty() || static_cast<long>(control_names.size()) == trajectory.u.cols(),
      "control_names has size " << control_names.size() << " (expected " << trajectory.u.cols()
                                << ")");
  std::vector<std::string> header{"t", "phase"};
  for (int i = 0; i < trajectory.states(); ++i)
    header.push_back(state_names.empty() ? trajectory.state_name(i) : state_names[i]);
  for (int i = 0; i < trajectory.controls(); ++i)
    header.push_back(control_names.empty() ? trajectory.control_name(i) : control_names[i]);
  for (const std::string& name : header) detail::check_csv_name(name, "column name", where);
  for (const std::string& name : trajectory.phase_names)
    detail::check_csv_name(name, "phase name", where);

  write_atomically(
      path,
      [&](std::ostream& out) {
        out.precision(17);
        for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << header[i];
        out << '\n';
        for (int k = 0; k < trajectory.rows(); ++k) {
          out << trajectory.t[k] << ',' << trajectory.phase_names[trajectory.phase_of_row[k]];
          for (int i = 0; i < trajectory.states(); ++i) out << ',' << trajectory.x(k, i);
          for (int i = 0; i < trajectory.controls(); ++i) out << ',' << trajectory.u(k, i);
          out << '\n';
        }
      },
      where);
}

}  // namespace collo
