// SPDX-License-Identifier: MIT
#pragma once
// A Lagrangian test model with every kind of mechanics term, shared by the mechanics tests.

#include <cmath>
#include <collo/mechanics/lagrangian_system.hpp>
#include <tuple>

namespace collo_test {

using std::cos;
using std::sin;

// A two-link arm on a sliding base with every kind of term.
struct Arm {
  static constexpr int nq = 3, nu = 2, nf = 2;
  auto terms() const {
    using namespace collo::mechanics;
    auto tip = [](const auto& c, auto& p) {
      p << c[0] + 0.8 * sin(c[1]) + 0.5 * sin(c[2]), -0.8 * cos(c[1]) - 0.5 * cos(c[2]);
    };
    return std::tuple{
        body<0>(2.0, 0.0,
                [](const auto& c, auto& pose) {
                  pose.position << c[0], 0.0 * c[0];
                  pose.angle = 0.0 * c[0];
                }),
        body<0, 1>(1.0, 0.05,
                   [](const auto& c, auto& pose) {
                     pose.position << c[0] + 0.4 * sin(c[1]), -0.4 * cos(c[1]);
                     pose.angle = c[1];
                   }),
        body<0, 1, 2>(0.7, 0.02,
                      [](const auto& c, auto& pose) {
                        pose.position << c[0] + 0.8 * sin(c[1]) + 0.25 * sin(c[2]),
                            -0.8 * cos(c[1]) - 0.25 * cos(c[2]);
                        pose.angle = c[2];
                      }),
        potential<1, 2>([](const auto& c) { return 3.0 * (c[1] - c[0]) * (c[1] - c[0]); }),
        damping<1>(0.3),
        actuation<0, 0>({1.0}),
        actuation<1, 1, 2>({1.0, -1.0}),
        point_force<0, 1, 0, 1, 2>(tip)};
  }
};

}  // namespace collo_test
