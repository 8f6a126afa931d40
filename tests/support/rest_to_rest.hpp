// SPDX-License-Identifier: MIT
#pragma once
// The rest-to-rest double integrator the solver tests share: x'' = u from rest at 0 to rest at
// `distance` in T = 2 s, minimising the integral of u^2 (optimum 12 d^2 / T^3).

#include <collo/collo.hpp>

#include "test_policies.hpp"

namespace collo_test {

inline collo::OptimalControlProblem<DoubleIntegrator> rest_to_rest(double distance) {
  collo::OptimalControlProblem problem(DoubleIntegrator{}, collo::radau_iia(3),
                                       collo::Mesh::fixed(10, 2.0));
  problem.fix_initial_state(Eigen::Vector2d(0, 0));
  problem.fix_final_state(Eigen::Vector2d(distance, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  return problem;
}

}  // namespace collo_test
