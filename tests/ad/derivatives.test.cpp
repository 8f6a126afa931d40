// SPDX-License-Identifier: MIT
// Tests for collo::gradient / collo::jacobian / collo::hessian
// (include/collo/ad/derivatives.hpp).

#include "collo/ad/derivatives.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <type_traits>
#include <utility>

namespace {

// The Rosenbrock function (1 - x)^2 + 100 (y - x^2)^2, generic over the scalar type.
const auto rosenbrock = [](const auto& p) {
  return (1 - p(0)) * (1 - p(0)) + 100 * collo::square(p(1) - p(0) * p(0));
};

double rosenbrock_value(double x, double y) {
  return (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x);
}

// Polar to Cartesian: (r, theta) -> (r cos theta, r sin theta).
const auto polar_to_cartesian = [](const auto& q) {
  using S = typename std::decay_t<decltype(q)>::Scalar;
  using std::cos;
  using std::sin;
  return Eigen::Matrix<S, 2, 1>(q(0) * cos(q(1)), q(0) * sin(q(1)));
};

// A scalar function of three variables with non-trivial mixed second derivatives.
const auto three_variable = [](const auto& p) {
  using std::exp;
  using std::sin;
  return p(0) * p(1) * p(2) + sin(p(0)) * exp(p(2)) + p(1) * p(1) / p(2);
};

// Central difference of the i-th component of the gradient of g along x_j.
template <class G, int N>
double finite_difference(const G& g, const Eigen::Matrix<double, N, 1>& x, int j) {
  const double h = 1e-4 * std::max(1.0, std::abs(x(j)));
  Eigen::Matrix<double, N, 1> plus = x, minus = x;
  plus(j) += h;
  minus(j) -= h;
  return (g(plus) - g(minus)) / (2 * h);
}

}  // namespace

TEST_CASE("gradient of the Rosenbrock function", "[ad][derivatives]") {
  for (const auto& [x, y] : {std::pair{-1.2, 1.0}, std::pair{1.0, 1.0}, std::pair{0.3, -0.4}}) {
    INFO("(x, y) = (" << x << ", " << y << ")");
    const auto result = collo::gradient(rosenbrock, Eigen::Vector2d(x, y));
    STATIC_REQUIRE(std::is_same_v<std::decay_t<decltype(result)>, collo::GradientResult<2>>);
    STATIC_REQUIRE(std::is_same_v<decltype(result.value), double>);
    STATIC_REQUIRE(std::is_same_v<decltype(result.gradient), Eigen::Vector2d>);
    CHECK(result.value == Approx(rosenbrock_value(x, y)).epsilon(1e-14).margin(1e-14));
    CHECK(result.gradient(0) ==
          Approx(-2 * (1 - x) - 400 * x * (y - x * x)).epsilon(1e-13).margin(1e-13));
    CHECK(result.gradient(1) == Approx(200 * (y - x * x)).epsilon(1e-13).margin(1e-13));
  }
}

TEST_CASE("hessian of the Rosenbrock function equals the analytic Hessian", "[ad][derivatives]") {
  for (const auto& [x, y] :
       {std::pair{-1.2, 1.0}, std::pair{1.0, 1.0}, std::pair{0.3, -0.4}, std::pair{2.0, 3.5}}) {
    INFO("(x, y) = (" << x << ", " << y << ")");
    const auto result = collo::hessian(rosenbrock, Eigen::Vector2d(x, y));
    STATIC_REQUIRE(std::is_same_v<std::decay_t<decltype(result)>, collo::HessianResult<2>>);
    STATIC_REQUIRE(std::is_same_v<decltype(result.hessian), Eigen::Matrix2d>);
    CHECK(result.value == Approx(rosenbrock_value(x, y)).epsilon(1e-14).margin(1e-14));
    CHECK(result.gradient(0) ==
          Approx(-2 * (1 - x) - 400 * x * (y - x * x)).epsilon(1e-13).margin(1e-13));
    CHECK(result.gradient(1) == Approx(200 * (y - x * x)).epsilon(1e-13).margin(1e-13));
    CHECK(result.hessian(0, 0) == Approx(1200 * x * x - 400 * y + 2).epsilon(1e-13));
    CHECK(result.hessian(0, 1) == Approx(-400 * x).epsilon(1e-13));
    CHECK(result.hessian(1, 0) == Approx(-400 * x).epsilon(1e-13));
    CHECK(result.hessian(1, 1) == Approx(200.0).epsilon(1e-13));
  }
}

TEST_CASE("hessian of a three-variable function: analytic, symmetric, matches FD of gradient",
          "[ad][derivatives]") {
  const Eigen::Vector3d p(0.4, -1.3, 0.8);
  const auto result = collo::hessian(three_variable, p);
  STATIC_REQUIRE(std::is_same_v<decltype(result.hessian), Eigen::Matrix3d>);

  const double x = p(0), y = p(1), z = p(2);
  const double ez = std::exp(z);
  CHECK(result.value == Approx(x * y * z + std::sin(x) * ez + y * y / z).epsilon(1e-14));
  const Eigen::Vector3d expected_gradient(y * z + std::cos(x) * ez, x * z + 2 * y / z,
                                          x * y + std::sin(x) * ez - y * y / (z * z));
  Eigen::Matrix3d expected_hessian;
  expected_hessian << -std::sin(x) * ez, z, y + std::cos(x) * ez,  //
      z, 2 / z, x - 2 * y / (z * z),                               //
      y + std::cos(x) * ez, x - 2 * y / (z * z), std::sin(x) * ez + 2 * y * y / (z * z * z);
  for (int i = 0; i < 3; ++i) {
    CHECK(result.gradient(i) == Approx(expected_gradient(i)).epsilon(1e-13));
    for (int j = 0; j < 3; ++j) {
      INFO("H(" << i << ", " << j << ")");
      CHECK(result.hessian(i, j) == Approx(expected_hessian(i, j)).epsilon(1e-12));
      CHECK(result.hessian(i, j) == result.hessian(j, i));  // exactly symmetric
    }
  }

  // The gradient agrees with collo::gradient, and the Hessian with finite differences of it.
  const auto first = collo::gradient(three_variable, p);
  CHECK(first.value == result.value);
  for (int i = 0; i < 3; ++i) CHECK(first.gradient(i) == Approx(result.gradient(i)).epsilon(1e-15));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const auto gradient_i = [&](const Eigen::Vector3d& q) {
        return collo::gradient(three_variable, q).gradient(i);
      };
      CHECK(result.hessian(i, j) == Approx(finite_difference(gradient_i, p, j)).epsilon(1e-6));
    }
}

TEST_CASE("jacobian of the polar-to-cartesian map equals the analytic one", "[ad][derivatives]") {
  for (const auto& [r, theta] :
       {std::pair{2.0, 0.3}, std::pair{0.5, 2.0}, std::pair{1.5, -2.5}, std::pair{3.0, -0.7}}) {
    INFO("(r, theta) = (" << r << ", " << theta << ")");
    const auto result = collo::jacobian(polar_to_cartesian, Eigen::Vector2d(r, theta));
    STATIC_REQUIRE(std::is_same_v<std::decay_t<decltype(result)>, collo::JacobianResult<2, 2>>);
    STATIC_REQUIRE(std::is_same_v<decltype(result.value), Eigen::Vector2d>);
    STATIC_REQUIRE(std::is_same_v<decltype(result.jacobian), Eigen::Matrix2d>);
    CHECK(result.value(0) == r * std::cos(theta));
    CHECK(result.value(1) == r * std::sin(theta));
    CHECK(result.jacobian(0, 0) == Approx(std::cos(theta)).epsilon(1e-15));
    CHECK(result.jacobian(0, 1) == Approx(-r * std::sin(theta)).epsilon(1e-15));
    CHECK(result.jacobian(1, 0) == Approx(std::sin(theta)).epsilon(1e-15));
    CHECK(result.jacobian(1, 1) == Approx(r * std::cos(theta)).epsilon(1e-15));
    // Determinant of the polar map is r.
    const Eigen::Matrix2d& jac = result.jacobian;
    CHECK(jac(0, 0) * jac(1, 1) - jac(0, 1) * jac(1, 0) == Approx(r).epsilon(1e-14));
  }
}

TEST_CASE("jacobian with more outputs than inputs, and with a dynamic-size output",
          "[ad][derivatives]") {
  // f(x, y) = (x y, x + y^2, sin(x))   (M = 3, N = 2)
  const auto f = [](const auto& p) {
    using S = typename std::decay_t<decltype(p)>::Scalar;
    using std::sin;
    Eigen::Matrix<S, 3, 1> out;
    out << p(0) * p(1), p(0) + p(1) * p(1), sin(p(0));
    return out;
  };
  const Eigen::Vector2d x(0.6, -1.4);
  const auto fixed = collo::jacobian(f, x);
  STATIC_REQUIRE(std::is_same_v<decltype(fixed.jacobian), Eigen::Matrix<double, 3, 2>>);
  Eigen::Matrix<double, 3, 2> expected;
  expected << x(1), x(0), 1.0, 2 * x(1), std::cos(x(0)), 0.0;
  CHECK(fixed.value(0) == x(0) * x(1));
  CHECK(fixed.value(2) == std::sin(x(0)));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) CHECK(fixed.jacobian(i, j) == Approx(expected(i, j)).margin(1e-15));

  const auto g = [&f](const auto& p) {
    using S = typename std::decay_t<decltype(p)>::Scalar;
    const Eigen::Matrix<S, Eigen::Dynamic, 1> out = f(p);
    return out;
  };
  const auto dynamic = collo::jacobian(g, x);
  STATIC_REQUIRE(
      std::is_same_v<decltype(dynamic.jacobian), Eigen::Matrix<double, Eigen::Dynamic, 2>>);
  REQUIRE(dynamic.jacobian.rows() == 3);
  REQUIRE(dynamic.value.size() == 3);
  CHECK(dynamic.jacobian == fixed.jacobian);
  CHECK(dynamic.value == fixed.value);
}

TEST_CASE("gradient and hessian of a quadratic form returned as a 1x1 expression",
          "[ad][derivatives]") {
  Eigen::Matrix3d a;
  a << 2, -1, 0.5, 0.3, 1, 4, -2, 0, 3;
  const Eigen::Vector3d x(0.7, -1.2, 2.1);
  const auto quadratic = [&a](const auto& p) {
    using S = typename std::decay_t<decltype(p)>::Scalar;
    return p.transpose() * a.cast<S>() * p;  // a 1x1 product expression
  };
  const auto g = collo::gradient(quadratic, x);
  const Eigen::Vector3d expected_gradient = (a + a.transpose()) * x;
  CHECK(g.value == Approx(x.dot(a * x)).epsilon(1e-14));
  for (int i = 0; i < 3; ++i) CHECK(g.gradient(i) == Approx(expected_gradient(i)).epsilon(1e-14));

  const auto h = collo::hessian(quadratic, x);
  const Eigen::Matrix3d expected_hessian = a + a.transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      CHECK(h.hessian(i, j) == Approx(expected_hessian(i, j)).epsilon(1e-14).margin(1e-14));
}

TEST_CASE("gradient accepts x as any fixed-size vector expression", "[ad][derivatives]") {
  const Eigen::Vector4d big(1.0, 2.0, 3.0, 4.0);
  const auto sum_of_squares = [](const auto& p) { return p.squaredNorm(); };
  const auto g = collo::gradient(sum_of_squares, big.head<2>());  // a Block, N = 2
  STATIC_REQUIRE(std::is_same_v<std::decay_t<decltype(g)>, collo::GradientResult<2>>);
  CHECK(g.value == 5.0);
  CHECK(g.gradient == Eigen::Vector2d(2.0, 4.0));
  const auto g1 =
      collo::gradient([](const auto& p) { return exp(p(0)); }, Eigen::Matrix<double, 1, 1>(0.5));
  CHECK(g1.gradient(0) == Approx(std::exp(0.5)).epsilon(1e-15));
}
