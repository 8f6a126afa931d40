// SPDX-License-Identifier: MIT
#pragma once
// Where every decision variable of a transcribed problem lives in the NLP vector.
//
// Points are numbered k = 0 .. N*K: k = 0 is the start of the first interval, and k = n*K + p
// (p = 1..K) is collocation point p of interval n; because Radau IIA has c_K = 1, the last point
// of an interval is the first of the next, so it is stored once. In the dissertation's notation
// point n*K + p is [n+1, p]; "node" m (m = 1..N) is the set of points of interval m-1 and node 0
// is point 0. The NLP vector is
//
//   [x_0] [x_1 w_1] [x_2 w_2] ... [x_{NK} w_{NK}] [time variables]
//
// interleaved per point, so the Jacobian is banded before any reordering.

#include "collo/error.hpp"

namespace collo {

/// Where each decision variable lives in the NLP vector: the states of point 0, then per
/// collocation point its states and stage variables, then the time variables.
struct VariableLayout {
  int nx = 0;          ///< states per point
  int nw = 0;          ///< stage variables per collocation point
  int stages = 1;      ///< K
  int intervals = 1;   ///< N
  int time_count = 0;  ///< time decision variables (0, N or 1)
  /// Leading entries of a point's stage block (PointLayout order) that the NLP vector does not
  /// hold: a first-order policy's xdot in the differential formulation (nx), else 0.
  int derived_rates = 0;

  /// N K + 1 points.
  int points() const { return intervals * stages + 1; }
  /// Point p (1..K) of interval `interval`.
  int point(int interval, int p) const { return interval * stages + p; }
  /// The NLP index of state i at `point`.
  int state(int point, int i) const { return point == 0 ? i : nx + (point - 1) * (nx + nw) + i; }
  /// The NLP index of stage variable i at `point` (point >= 1).
  int stage(int point, int i) const { return nx + (point - 1) * (nx + nw) + nx + i; }
  /// The NLP index of entry i of a collocation point's stage block in PointLayout order (xdot, u,
  /// ... for a first-order policy), or -1 for an entry the NLP vector does not hold.
  int stage_entry(int point, int i) const {
    return i < derived_rates ? -1 : stage(point, i - derived_rates);
  }
  /// The NLP index of time variable `index`.
  int time(int index) const { return nx + (points() - 1) * (nx + nw) + index; }
  /// The NLP vector's size.
  int variables() const { return nx + (points() - 1) * (nx + nw) + time_count; }
  /// The node (dissertation numbering) a point belongs to.
  int node_of(int point) const { return point == 0 ? 0 : (point - 1) / stages + 1; }
};

}  // namespace collo
