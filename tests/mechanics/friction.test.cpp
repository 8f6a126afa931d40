// SPDX-License-Identifier: MIT
// Joint friction (mechanics/terms.hpp, friction<I>): against the exact Coulomb + viscous law
// away from zero speed, within its stated smoothing bound everywhere, with AD derivatives that
// match differences, and in a Lagrangian system's bias.

#include <catch2/catch.hpp>
#include <cmath>
#include <collo/mechanics/lagrangian_system.hpp>
#include <collo/mechanics/terms.hpp>

#include "../support/local_function_check.hpp"

namespace {

/// A rotor of inertia 0.2 kg m^2 on its own axis with friction: M qdd + c tanh(qd / w) + b qd = 0.
struct FrictionRotor {
  static constexpr int nq = 1, nu = 0, nf = 0;
  double coulomb = 1.0, viscous = 1.2, smoothing = 0.05;
  auto terms() const {
    using namespace collo::mechanics;
    return std::tuple{body<0>(
                          0.0, 0.2,
                          [](const auto& c, auto& pose) {
                            pose.position << 0.0 * c[0], 0.0 * c[0];
                            pose.angle = c[0];
                          },
                          9.81),
                      friction<0>(coulomb, viscous, smoothing)};
  }
};

double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

TEST_CASE("Joint friction is Coulomb plus viscous, smoothed within its bound",
          "[mechanics][friction]") {
  const double c = 1.0, b = 1.2, w = 0.05;
  const auto f = collo::mechanics::friction<0>(c, b, w);
  for (double rate = -5.0; rate <= 5.0; rate += 0.01) {
    const std::array<double, 1> z{rate};
    collo::Vector<double, 1> out;
    f(z, 0.0, out);
    const double exact = c * sign(rate) + b * rate;
    CAPTURE(rate);
    // The stated bound: within 2 c exp(-2 |qd| / w) of the exact law.
    CHECK(std::abs(out[0] - exact) <= 2 * c * std::exp(-2 * std::abs(rate) / w) + 1e-15);
    if (std::abs(rate) >= 3.9 * w) CHECK(std::abs(out[0] - exact) <= 1e-3 * c);
  }
  // Odd in the rate; zero at rest.
  collo::Vector<double, 1> at_rest;
  f(std::array<double, 1>{0.0}, 0.0, at_rest);
  CHECK(at_rest[0] == 0.0);
}

TEST_CASE("Joint friction's AD derivatives match differences", "[mechanics][friction]") {
  const auto f = collo::mechanics::friction<0>(1.0, 1.2, 0.05);
  for (double rate : {-0.2, -0.01, 0.0, 0.03, 0.4}) {
    const auto pieces = collo_test::check_local_function<1, 1>(f, {rate}, 0.0, {0.7});
    // d/dqd = c / w sech^2(qd / w) + b, worked by hand.
    const double sech = 1 / std::cosh(rate / 0.05);
    CHECK(pieces.jacobian[0] == Approx(1.0 / 0.05 * sech * sech + 1.2).epsilon(1e-12));
  }
}

TEST_CASE("A rotor's bias holds its friction", "[mechanics][friction]") {
  const FrictionRotor rotor;
  const collo::mechanics::LagrangianSystem<FrictionRotor> system(rotor);
  const collo::Vector<double, 0> none;
  for (double rate : {-3.0, -0.02, 0.0, 0.5, 2.0}) {
    const collo::Vector<double, 1> q(0.3), qd(rate);
    CHECK(system.bias(q, qd, none, none)[0] ==
          Approx(std::tanh(rate / 0.05) + 1.2 * rate).margin(1e-14));
    CHECK(system.mass_matrix(q)(0, 0) == Approx(0.2));
  }
}
