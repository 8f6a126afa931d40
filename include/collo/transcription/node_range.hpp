// SPDX-License-Identifier: MIT
#pragma once
// A range of mesh nodes in the dissertation's numbering: node 0 is the initial point, node m
// (m = 1..N) holds the K collocation points of interval m-1.
// Tutorial: docs/tutorial.md, step 6.

#include <limits>

namespace collo {

/// Nodes first..last (inclusive) in the dissertation's numbering (see the opening comment).
struct NodeRange {
  int first = 0;                               ///< the first node
  int last = std::numeric_limits<int>::max();  ///< inclusive; clamped to N

  /// Every node.
  static NodeRange all() { return {}; }
  /// Node `node` alone.
  static NodeRange only(int node) { return {node, node}; }
  /// Node `node` and every later one.
  static NodeRange from(int node) { return {node, std::numeric_limits<int>::max()}; }
};

}  // namespace collo
