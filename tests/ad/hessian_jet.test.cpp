// SPDX-License-Identifier: MIT
// Tests for collo::HessianJet (include/collo/ad/hessian_jet.hpp): every rule against closed-form
// first and second derivatives, and nested inside a Jet as the Baleka terms use it.

#include "collo/ad/hessian_jet.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace {

using H1 = collo::HessianJet<1>;

struct UnaryCase {
  std::string name;
  std::function<H1(const H1&)> f;
  double x;
  double d1, d2;  // f'(x), f''(x), written out by hand
};

}  // namespace

TEST_CASE("HessianJet: unary rules match closed-form f' and f''", "[ad][hessian_jet]") {
  const double x = 0.37;
  const double s = std::sin(x), c = std::cos(x);
  const std::vector<UnaryCase> cases = {
      {"sin", [](const H1& v) { return sin(v); }, x, c, -s},
      {"cos", [](const H1& v) { return cos(v); }, x, -s, -c},
      {"tan", [](const H1& v) { return tan(v); }, x, 1 / (c * c), 2 * s / (c * c * c)},
      {"asin", [](const H1& v) { return asin(v); }, x, 1 / std::sqrt(1 - x * x),
       x / std::pow(1 - x * x, 1.5)},
      {"acos", [](const H1& v) { return acos(v); }, x, -1 / std::sqrt(1 - x * x),
       -x / std::pow(1 - x * x, 1.5)},
      {"atan", [](const H1& v) { return atan(v); }, x, 1 / (1 + x * x),
       -2 * x / ((1 + x * x) * (1 + x * x))},
      {"sinh", [](const H1& v) { return sinh(v); }, x, std::cosh(x), std::sinh(x)},
      {"cosh", [](const H1& v) { return cosh(v); }, x, std::sinh(x), std::cosh(x)},
      {"tanh", [](const H1& v) { return tanh(v); }, x, 1 / std::pow(std::cosh(x), 2),
       -2 * std::tanh(x) / std::pow(std::cosh(x), 2)},
      {"sqrt", [](const H1& v) { return sqrt(v); }, x, 0.5 / std::sqrt(x),
       -0.25 / std::pow(x, 1.5)},
      {"cbrt", [](const H1& v) { return cbrt(v); }, x, std::pow(x, -2.0 / 3) / 3,
       -2.0 / 9 * std::pow(x, -5.0 / 3)},
      {"square", [](const H1& v) { return square(v); }, x, 2 * x, 2},
      {"exp", [](const H1& v) { return exp(v); }, x, std::exp(x), std::exp(x)},
      {"expm1", [](const H1& v) { return expm1(v); }, x, std::exp(x), std::exp(x)},
      {"log", [](const H1& v) { return log(v); }, x, 1 / x, -1 / (x * x)},
      {"log10", [](const H1& v) { return log10(v); }, x, 1 / (x * std::log(10.0)),
       -1 / (x * x * std::log(10.0))},
      {"log1p", [](const H1& v) { return log1p(v); }, x, 1 / (1 + x), -1 / ((1 + x) * (1 + x))},
      {"pow(x, 2.5)", [](const H1& v) { return pow(v, 2.5); }, x, 2.5 * std::pow(x, 1.5),
       3.75 * std::pow(x, 0.5)},
      {"pow(3, x)", [](const H1& v) { return pow(3.0, v); }, x, std::log(3.0) * std::pow(3, x),
       std::pow(std::log(3.0), 2) * std::pow(3, x)},
      {"1 / x", [](const H1& v) { return 1.0 / v; }, x, -1 / (x * x), 2 / (x * x * x)},
      {"x / x^2", [](const H1& v) { return v / (v * v); }, x, -1 / (x * x), 2 / (x * x * x)},
      {"abs(-x)", [](const H1& v) { return abs(-v); }, x, 1, 0},
      {"2 - 3 x", [](const H1& v) { return 2 - 3 * v; }, x, -3, 0},
  };
  for (const auto& k : cases) {
    INFO(k.name);
    const H1 r = k.f(H1(k.x, 0));
    CHECK(r.g[0] == Approx(k.d1).epsilon(1e-12));
    CHECK(r.h[0] == Approx(k.d2).epsilon(1e-12).margin(1e-14));
  }
}

TEST_CASE("HessianJet: products, quotients and two-argument functions", "[ad][hessian_jet]") {
  using H = collo::HessianJet<2>;
  const double x = 0.8, y = -0.45;
  const H X(x, 0), Y(y, 1);

  SECTION("x y^2 / (1 + x)") {
    const H r = X * Y * Y / (1.0 + X);
    // f = x y^2 / (1 + x): f_xx = -2 y^2 / (1 + x)^3, f_xy = 2 y / (1 + x)^2, f_yy = 2 x / (1 + x).
    CHECK(r.a == Approx(x * y * y / (1 + x)));
    CHECK(r.g[0] == Approx(y * y / ((1 + x) * (1 + x))));
    CHECK(r.g[1] == Approx(2 * x * y / (1 + x)));
    CHECK(r.hessian(0, 0) == Approx(-2 * y * y / std::pow(1 + x, 3)));
    CHECK(r.hessian(1, 0) == Approx(2 * y / std::pow(1 + x, 2)));
    CHECK(r.hessian(0, 1) == Approx(2 * y / std::pow(1 + x, 2)));
    CHECK(r.hessian(1, 1) == Approx(2 * x / (1 + x)));
  }
  SECTION("atan2(y, x)") {
    const H r = atan2(Y, X);
    const double r2 = x * x + y * y;
    CHECK(r.a == Approx(std::atan2(y, x)));
    CHECK(r.g[0] == Approx(-y / r2));
    CHECK(r.g[1] == Approx(x / r2));
    CHECK(r.hessian(0, 0) == Approx(2 * x * y / (r2 * r2)));
    CHECK(r.hessian(1, 0) == Approx((y * y - x * x) / (r2 * r2)));
    CHECK(r.hessian(1, 1) == Approx(-2 * x * y / (r2 * r2)));
  }
  SECTION("hypot(x, y)") {
    const H r = hypot(X, Y);
    const double n = std::hypot(x, y), n3 = n * n * n;
    CHECK(r.g[0] == Approx(x / n));
    CHECK(r.hessian(0, 0) == Approx(y * y / n3));
    CHECK(r.hessian(1, 0) == Approx(-x * y / n3));
    CHECK(r.hessian(1, 1) == Approx(x * x / n3));
  }
  SECTION("pow(x, y + 2)") {
    const H r = pow(X, Y + 2.0);
    const double p = y + 2, l = std::log(x), v = std::pow(x, p);
    CHECK(r.g[0] == Approx(p * std::pow(x, p - 1)));
    CHECK(r.g[1] == Approx(l * v));
    CHECK(r.hessian(0, 0) == Approx(p * (p - 1) * std::pow(x, p - 2)));
    CHECK(r.hessian(1, 0) == Approx(std::pow(x, p - 1) * (1 + p * l)));
    CHECK(r.hessian(1, 1) == Approx(l * l * v));
  }
  SECTION("compound assignment and comparisons look at values") {
    H r = X;
    r *= Y;
    r += 1.0;
    r -= Y;
    r /= 2.0;  // (x y + 1 - y) / 2
    CHECK(r.a == Approx((x * y + 1 - y) / 2));
    CHECK(r.hessian(1, 0) == Approx(0.5));
    CHECK(X > Y);
    CHECK(X == x);
    CHECK_FALSE(collo::isnan(r));
    CHECK(collo::isnan(sqrt(H(-1.0))));
    CHECK(collo::isinf(H(1.0) / H(0.0)));
  }
}

TEST_CASE("HessianJet inside a Jet: a directional second time derivative", "[ad][hessian_jet]") {
  // p(q) = sin(q0) q1 along q(t) = q + qd t + qdd t^2 / 2: d2p/dt2 at t = 0 is
  // a = cos(q0) q1 qdd0 + sin(q0) qdd1 - sin(q0) q1 qd0^2 + 2 cos(q0) qd0 qd1, a function of
  // (q0, q1, qd0, qd1, qdd0, qdd1), whose Hessian entries are written out below.
  using H = collo::HessianJet<6>;
  using J1 = collo::Jet<H, 1>;
  using J2 = collo::Jet<J1, 1>;
  const double q[2] = {0.4, 1.3}, qd[2] = {-0.7, 0.25}, qdd[2] = {1.1, -0.3};
  J2 qt[2];
  for (int i = 0; i < 2; ++i) {
    J1 inner(H(q[i], i));
    inner.v[0] = H(qd[i], 2 + i);
    J2 outer(inner);
    outer.v[0] = J1(H(qd[i], 2 + i));
    outer.v[0].v[0] = H(qdd[i], 4 + i);
    qt[i] = outer;
  }
  const J2 p = sin(qt[0]) * qt[1];
  const H a = p.v[0].v[0];
  const double s = std::sin(q[0]), c = std::cos(q[0]);
  CHECK(a.a ==
        Approx(c * q[1] * qdd[0] + s * qdd[1] - s * q[1] * qd[0] * qd[0] + 2 * c * qd[0] * qd[1]));
  // d2a / dq0^2 = -c q1 qdd0 - s qdd1 + s q1 qd0^2 - 2 c qd0 qd1
  CHECK(a.hessian(0, 0) ==
        Approx(-c * q[1] * qdd[0] - s * qdd[1] + s * q[1] * qd[0] * qd[0] - 2 * c * qd[0] * qd[1]));
  // d2a / (dq0 dq1) = -s qdd0 - c qd0^2
  CHECK(a.hessian(1, 0) == Approx(-s * qdd[0] - c * qd[0] * qd[0]));
  // d2a / dqd0^2 = -2 s q1
  CHECK(a.hessian(2, 2) == Approx(-2 * s * q[1]));
  // d2a / (dqd0 dqd1) = 2 c
  CHECK(a.hessian(3, 2) == Approx(2 * c));
  // d2a / (dq0 dqdd1) = c; a is linear in qdd: d2a / dqdd^2 = 0
  CHECK(a.hessian(5, 0) == Approx(c));
  CHECK(a.hessian(5, 4) == 0.0);
  CHECK(a.hessian(4, 4) == 0.0);
}
