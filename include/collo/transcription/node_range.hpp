// SPDX-License-Identifier: MIT
#pragma once
// A range of mesh nodes in the dissertation's numbering: node 0 is the initial point, node m
// (m = 1..N) holds the K collocation points of interval m-1.

#include <limits>

namespace collo {

struct NodeRange {
  int first = 0;
  int last = std::numeric_limits<int>::max();  ///< inclusive; clamped to N

  static NodeRange all() { return {}; }
  static NodeRange only(int node) { return {node, node}; }
  static NodeRange from(int node) { return {node, std::numeric_limits<int>::max()}; }
};

}  // namespace collo
