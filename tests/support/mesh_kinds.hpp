// SPDX-License-Identifier: MIT
#pragma once
// The three kinds of mesh the derivative tests run every problem on.

#include <collo/transcription/mesh.hpp>

namespace collo_test {

/// kind 0: a fixed step; 1: a variable step per interval; 2: a free final time.
inline collo::Mesh mesh_of_kind(int kind, int N, double T) {
  switch (kind) {
    case 0:
      return collo::Mesh::fixed(N, T);
    case 1:
      return collo::Mesh::variable(N, T, 0.5, 1.2);
    default:
      return collo::Mesh::free_final_time(N, T, 0.5 * T, 2 * T);
  }
}

}  // namespace collo_test
