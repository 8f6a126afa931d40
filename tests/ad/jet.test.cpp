// SPDX-License-Identifier: MIT
// Tests for collo::Jet (include/collo/ad/jet.hpp) and its Eigen integration
// (include/collo/ad/eigen.hpp).
//
// Every math function is checked for: the value (bit-exact against the std:: function), the
// first derivative against the hand-derived formula and against a central finite
// difference, the chain rule with a non-unit seed, and the second derivative (nested Jets)
// against the hand-derived formula and against a finite difference of the Jet first
// derivative.

#include "collo/ad/jet.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <concepts>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>

namespace {

using collo::Jet;
using J1 = Jet<double, 1>;
using J2 = Jet<J1, 1>;
using J3 = Jet<J2, 1>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Fourth-order central difference (-g(x+2h) + 8g(x+h) - 8g(x-h) + g(x-2h)) / (12h).
template <class G>
double central_difference(const G& g, double x) {
  const double h = 1e-3 * std::max(1.0, std::abs(x));
  return (-g(x + 2 * h) + 8 * g(x + h) - 8 * g(x - h) + g(x - 2 * h)) / (12 * h);
}

// A variable at every nesting level: Jet(Jet(...(x, k)..., k), k).
template <class S>
S variable(double x, int k) {
  if constexpr (collo::is_jet_v<S>) {
    return S(variable<typename S::Scalar>(x, k), k);
  } else {
    return static_cast<S>(x);
  }
}

// Checks a univariate function f (generic over double and Jets) against its hand-derived
// first and second derivatives d1, d2 and against finite differences, at every point.
template <class F, class D1, class D2>
void check_unary(const F& f, const D1& d1, const D2& d2, std::initializer_list<double> points) {
  for (const double x : points) {
    INFO("x = " << x);
    const double fx = f(x);

    // Value and first derivative.
    const J1 r1 = f(J1(x, 0));
    CHECK(r1.a == fx);
    CHECK(r1.v[0] == Approx(d1(x)).epsilon(1e-12).margin(1e-14));
    const auto value_of = [&](double t) { return static_cast<double>(f(t)); };
    CHECK(r1.v[0] == Approx(central_difference(value_of, x)).epsilon(1e-7).margin(1e-9));

    // Chain rule with a non-unit seed in a wider Jet: v = f'(x) * seed.
    const Jet<double, 3> r3 = f(Jet<double, 3>(x, Eigen::Vector3d(0.5, -2.0, 0.0)));
    CHECK(r3.a == fx);
    CHECK(r3.v[0] == Approx(0.5 * d1(x)).epsilon(1e-12).margin(1e-14));
    CHECK(r3.v[1] == Approx(-2.0 * d1(x)).epsilon(1e-12).margin(1e-14));
    CHECK(r3.v[2] == 0.0);

    // Second derivative through the nested Jet.
    const J2 r2 = f(variable<J2>(x, 0));
    CHECK(r2.a.a == fx);
    CHECK(r2.a.v[0] == Approx(d1(x)).epsilon(1e-12).margin(1e-14));
    CHECK(r2.v[0].a == Approx(d1(x)).epsilon(1e-12).margin(1e-14));
    CHECK(r2.v[0].v[0] == Approx(d2(x)).epsilon(1e-10).margin(1e-12));
    const auto first_derivative_of = [&](double t) { return f(J1(t, 0)).v[0]; };
    CHECK(r2.v[0].v[0] ==
          Approx(central_difference(first_derivative_of, x)).epsilon(1e-6).margin(1e-8));
  }
}

// Checks a bivariate f(x, y) against its analytic gradient (g(x, y) -> {fx, fy}) and Hessian
// (h(x, y) -> {fxx, fxy, fyy}) and against finite differences.
template <class F, class G, class H>
void check_binary(const F& f, const G& grad, const H& hess,
                  std::initializer_list<std::pair<double, double>> points) {
  using K1 = Jet<double, 2>;
  using K2 = Jet<K1, 2>;
  for (const auto& [x, y] : points) {
    INFO("(x, y) = (" << x << ", " << y << ")");
    const double fxy = f(x, y);
    const auto [gx, gy] = grad(x, y);
    const auto [hxx, hxy, hyy] = hess(x, y);

    const K1 r1 = f(K1(x, 0), K1(y, 1));
    CHECK(r1.a == fxy);
    CHECK(r1.v[0] == Approx(gx).epsilon(1e-12).margin(1e-14));
    CHECK(r1.v[1] == Approx(gy).epsilon(1e-12).margin(1e-14));
    const auto along_x = [&](double t) { return static_cast<double>(f(t, y)); };
    const auto along_y = [&](double t) { return static_cast<double>(f(x, t)); };
    CHECK(r1.v[0] == Approx(central_difference(along_x, x)).epsilon(1e-7).margin(1e-9));
    CHECK(r1.v[1] == Approx(central_difference(along_y, y)).epsilon(1e-7).margin(1e-9));

    const K2 r2 = f(K2(K1(x, 0), 0), K2(K1(y, 1), 1));
    CHECK(r2.a.a == fxy);
    CHECK(r2.a.v[0] == Approx(gx).epsilon(1e-12).margin(1e-14));
    CHECK(r2.a.v[1] == Approx(gy).epsilon(1e-12).margin(1e-14));
    CHECK(r2.v[0].v[0] == Approx(hxx).epsilon(1e-10).margin(1e-12));
    CHECK(r2.v[0].v[1] == Approx(hxy).epsilon(1e-10).margin(1e-12));
    CHECK(r2.v[1].v[0] == Approx(hxy).epsilon(1e-10).margin(1e-12));
    CHECK(r2.v[1].v[1] == Approx(hyy).epsilon(1e-10).margin(1e-12));

    // Finite differences of the Jet gradient.
    const auto dfdx_along_x = [&](double t) { return f(K1(t, 0), K1(y, 1)).v[0]; };
    const auto dfdx_along_y = [&](double t) { return f(K1(x, 0), K1(t, 1)).v[0]; };
    const auto dfdy_along_y = [&](double t) { return f(K1(x, 0), K1(t, 1)).v[1]; };
    CHECK(r2.v[0].v[0] == Approx(central_difference(dfdx_along_x, x)).epsilon(1e-6).margin(1e-8));
    CHECK(r2.v[0].v[1] == Approx(central_difference(dfdx_along_y, y)).epsilon(1e-6).margin(1e-8));
    CHECK(r2.v[1].v[1] == Approx(central_difference(dfdy_along_y, y)).epsilon(1e-6).margin(1e-8));
  }
}

struct Gradient2 {
  double x, y;
};
struct Hessian2 {
  double xx, xy, yy;
};

}  // namespace

// ---------------------------------------------------------------------------------------
// Construction, traits, value()
// ---------------------------------------------------------------------------------------

TEST_CASE("Jet constructors set value and derivative part", "[ad][jet]") {
  using J = Jet<double, 3>;
  const J zero;
  CHECK(zero.a == 0.0);
  CHECK(zero.v == Eigen::Vector3d::Zero());

  const J constant(2.5);
  CHECK(constant.a == 2.5);
  CHECK(constant.v == Eigen::Vector3d::Zero());

  const J seeded(-1.5, 2);
  CHECK(seeded.a == -1.5);
  CHECK(seeded.v == Eigen::Vector3d(0.0, 0.0, 1.0));

  const J explicit_parts(4.0, Eigen::Vector3d(1.0, 2.0, 3.0));
  CHECK(explicit_parts.a == 4.0);
  CHECK(explicit_parts.v == Eigen::Vector3d(1.0, 2.0, 3.0));

  const J from_int = 3;  // implicit from an arithmetic type
  CHECK(from_int.a == 3.0);
  CHECK(from_int.v == Eigen::Vector3d::Zero());
  const J from_float = 0.25f;
  CHECK(from_float.a == 0.25);

  // Nested: T(0.5), T from its value type, and seeding at both levels.
  using N2 = Jet<J, 3>;
  const N2 half = N2(0.5);
  CHECK(half.a.a == 0.5);
  CHECK(half.a.v == Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) CHECK(half.v[i].a == 0.0);
  const N2 from_inner = J(1.0, 1);
  CHECK(from_inner.a.v == Eigen::Vector3d(0.0, 1.0, 0.0));
  for (int i = 0; i < 3; ++i) CHECK(from_inner.v[i].a == 0.0);
  const N2 both(J(2.0, 1), 1);
  CHECK(both.a.a == 2.0);
  CHECK(both.a.v == Eigen::Vector3d(0.0, 1.0, 0.0));
  CHECK(both.v[1].a == 1.0);
  CHECK(both.v[0].a == 0.0);
  CHECK(both.v[1].v == Eigen::Vector3d::Zero());

  const Jet<Jet<Jet<double, 2>, 2>, 2> deep = 7;
  CHECK(collo::value(deep) == 7.0);
}

TEST_CASE("Jet traits and value()", "[ad][jet]") {
  STATIC_REQUIRE_FALSE(collo::is_jet_v<double>);
  STATIC_REQUIRE(collo::is_jet_v<J1>);
  STATIC_REQUIRE(collo::is_jet_v<J3>);
  STATIC_REQUIRE(collo::scalar_depth_v<double> == 0);
  STATIC_REQUIRE(collo::scalar_depth_v<J1> == 1);
  STATIC_REQUIRE(collo::scalar_depth_v<J2> == 2);
  STATIC_REQUIRE(collo::scalar_depth_v<J3> == 3);
  STATIC_REQUIRE(std::is_same_v<collo::inner_scalar_t<J3>, double>);
  STATIC_REQUIRE(std::is_same_v<collo::inner_scalar_t<Jet<float, 2>>, float>);

  STATIC_REQUIRE(collo::value(2.5) == 2.5);  // constexpr for plain numbers
  STATIC_REQUIRE(std::is_same_v<decltype(collo::value(2.5)), double>);
  STATIC_REQUIRE(std::is_same_v<decltype(collo::value(std::declval<J1>())), double>);
  STATIC_REQUIRE(std::is_same_v<decltype(collo::value(std::declval<J3>())), double>);

  CHECK(collo::value(J1(1.25, 0)) == 1.25);
  CHECK(collo::value(variable<J2>(-3.5, 0)) == -3.5);
  CHECK(collo::value(variable<J3>(0.75, 0)) == 0.75);
  CHECK(collo::value(sin(variable<J3>(0.75, 0))) == std::sin(0.75));
}

// ---------------------------------------------------------------------------------------
// Arithmetic with every operand combination at every nesting depth
// ---------------------------------------------------------------------------------------

namespace {

// Result types of every mixed combination (compile-time: an ambiguous or missing overload
// makes the concept false).
// clang-format off
template <class J, class S>
concept MixesWith = requires(const J& j, const S& s, J& m) {
  { j + s } -> std::same_as<J>;
  { s + j } -> std::same_as<J>;
  { j - s } -> std::same_as<J>;
  { s - j } -> std::same_as<J>;
  { j * s } -> std::same_as<J>;
  { s * j } -> std::same_as<J>;
  { j / s } -> std::same_as<J>;
  { s / j } -> std::same_as<J>;
  { j == s } -> std::same_as<bool>;
  { s == j } -> std::same_as<bool>;
  { j != s } -> std::same_as<bool>;
  { s != j } -> std::same_as<bool>;
  { j < s } -> std::same_as<bool>;
  { s < j } -> std::same_as<bool>;
  { j <= s } -> std::same_as<bool>;
  { s <= j } -> std::same_as<bool>;
  { j > s } -> std::same_as<bool>;
  { s > j } -> std::same_as<bool>;
  { j >= s } -> std::same_as<bool>;
  { s >= j } -> std::same_as<bool>;
  { pow(j, s) } -> std::same_as<J>;
  { pow(s, j) } -> std::same_as<J>;
  { atan2(j, s) } -> std::same_as<J>;
  { atan2(s, j) } -> std::same_as<J>;
  { hypot(j, s) } -> std::same_as<J>;
  { hypot(s, j) } -> std::same_as<J>;
  { m += s } -> std::same_as<J&>;
  { m -= s } -> std::same_as<J&>;
  { m *= s } -> std::same_as<J&>;
  { m /= s } -> std::same_as<J&>;
};
// clang-format on

template <class A, class B>
concept Addable = requires(const A& a, const B& b) {
  a + b;
};

// A constant operand of type S with value c, and the expected first and second derivatives
// of each operation at the variable x.
template <class J, class S>
void check_mixed_arithmetic(const S& s, double c) {
  constexpr bool has_second = collo::scalar_depth_v<J> >= 2;
  const double x0 = 2.5;
  const J x = variable<J>(x0, 0);
  const auto d1 = [](const J& r) { return collo::value(r.v[0]); };

  CHECK(collo::value(x + s) == x0 + c);
  CHECK(d1(x + s) == 1.0);
  CHECK(collo::value(s + x) == c + x0);
  CHECK(d1(s + x) == 1.0);
  CHECK(collo::value(x - s) == x0 - c);
  CHECK(d1(x - s) == 1.0);
  CHECK(collo::value(s - x) == c - x0);
  CHECK(d1(s - x) == -1.0);
  CHECK(collo::value(x * s) == x0 * c);
  CHECK(d1(x * s) == c);
  CHECK(collo::value(s * x) == c * x0);
  CHECK(d1(s * x) == c);
  CHECK(collo::value(x / s) == x0 / c);
  CHECK(d1(x / s) == Approx(1.0 / c).epsilon(1e-15));
  CHECK(collo::value(s / x) == c / x0);
  CHECK(d1(s / x) == Approx(-c / (x0 * x0)).epsilon(1e-15));
  if constexpr (has_second) {
    const auto d2 = [](const J& r) { return collo::value(r.v[0].v[0]); };
    CHECK(d2(s / x) == Approx(2.0 * c / (x0 * x0 * x0)).epsilon(1e-14));
    CHECK(d2(x * s) == 0.0);
    CHECK(d2(x * x * s) == Approx(2.0 * c).epsilon(1e-15));
  }

  J y = x;
  y += s;
  CHECK(collo::value(y) == x0 + c);
  CHECK(d1(y) == 1.0);
  y = x;
  y -= s;
  CHECK(collo::value(y) == x0 - c);
  CHECK(d1(y) == 1.0);
  y = x;
  y *= s;
  CHECK(collo::value(y) == x0 * c);
  CHECK(d1(y) == c);
  y = x;
  y /= s;
  CHECK(collo::value(y) == x0 / c);
  CHECK(d1(y) == Approx(1.0 / c).epsilon(1e-15));

  // Comparisons look at values only.
  CHECK(x < s);  // x0 = 2.5 < c for every c used below
  CHECK_FALSE(s < x);
  CHECK(s > x);
  CHECK_FALSE(x > s);
  CHECK(x <= s);
  CHECK_FALSE(s <= x);
  CHECK(s >= x);
  CHECK_FALSE(x >= s);
  CHECK(x != s);
  CHECK_FALSE(x == s);
  const J equal_valued = x - x0 + c;  // value c, derivative 1
  CHECK(equal_valued == s);
  CHECK(s == equal_valued);
  CHECK_FALSE(equal_valued != s);
  CHECK_FALSE(s != equal_valued);
  CHECK(equal_valued <= s);
  CHECK(s <= equal_valued);
  CHECK(equal_valued >= s);
  CHECK(s >= equal_valued);
  CHECK_FALSE(equal_valued < s);
  CHECK_FALSE(s > equal_valued);
}

template <class J>
void check_jet_arithmetic() {
  const double x0 = 2.5, y0 = -0.75;
  const J x = variable<J>(x0, 0);
  const J y = variable<J>(y0, 1);
  const auto dx = [](const J& r) { return collo::value(r.v[0]); };
  const auto dy = [](const J& r) { return collo::value(r.v[1]); };

  CHECK(collo::value(+x) == x0);
  CHECK(dx(+x) == 1.0);
  CHECK(collo::value(-x) == -x0);
  CHECK(dx(-x) == -1.0);
  CHECK(dy(-x) == 0.0);

  CHECK(collo::value(x + y) == x0 + y0);
  CHECK(dx(x + y) == 1.0);
  CHECK(dy(x + y) == 1.0);
  CHECK(collo::value(x - y) == x0 - y0);
  CHECK(dx(x - y) == 1.0);
  CHECK(dy(x - y) == -1.0);
  // Product rule.
  CHECK(collo::value(x * y) == x0 * y0);
  CHECK(dx(x * y) == y0);
  CHECK(dy(x * y) == x0);
  // Quotient rule.
  CHECK(collo::value(x / y) == x0 / y0);
  CHECK(dx(x / y) == Approx(1.0 / y0).epsilon(1e-15));
  CHECK(dy(x / y) == Approx(-x0 / (y0 * y0)).epsilon(1e-15));

  J z = x;
  z += y;
  CHECK(dy(z) == 1.0);
  z -= x;
  CHECK(dx(z) == 0.0);
  CHECK(collo::value(z) == y0);
  z = x;
  z *= y;
  CHECK(dx(z) == y0);
  CHECK(dy(z) == x0);
  z /= y;
  CHECK(collo::value(z) == Approx(x0).epsilon(1e-15));
  CHECK(dx(z) == Approx(1.0).epsilon(1e-15));
  CHECK(dy(z) == Approx(0.0).margin(1e-15));
  z = x;
  z *= z;  // aliasing: x^2
  CHECK(collo::value(z) == x0 * x0);
  CHECK(dx(z) == 2.0 * x0);
  z = x;
  z /= z;  // aliasing: 1
  CHECK(collo::value(z) == 1.0);
  CHECK(dx(z) == 0.0);

  // Comparisons between Jets: values only.
  const J x_constant = J(x0);
  CHECK(x == x_constant);  // different derivatives, equal values
  CHECK_FALSE(x != x_constant);
  CHECK(y < x);
  CHECK_FALSE(x < y);
  CHECK(x > y);
  CHECK_FALSE(y > x);
  CHECK(y <= x);
  CHECK(x <= x_constant);
  CHECK_FALSE(x <= y);
  CHECK(x >= y);
  CHECK(x >= x_constant);
  CHECK_FALSE(y >= x);

  // Literals in user code.
  CHECK(collo::value(x / 2) == 1.25);  // not integer division
  CHECK(dx(x / 2) == 0.5);
  CHECK(collo::value(1 / x) == 0.4);
  CHECK(collo::value(x + 1) == 3.5);
  CHECK(collo::value(2.0 * x) == 5.0);
  CHECK(collo::value(x * 0.5f) == 1.25);
}

}  // namespace

TEMPLATE_TEST_CASE("Jet arithmetic with Jets, T and scalars at every nesting depth",
                   "[ad][jet][arithmetic]", (Jet<double, 2>), (Jet<Jet<double, 2>, 2>),
                   (Jet<Jet<Jet<double, 2>, 2>, 2>)) {
  using J = TestType;
  using T = typename J::Scalar;
  STATIC_REQUIRE(MixesWith<J, J>);
  STATIC_REQUIRE(MixesWith<J, T>);
  STATIC_REQUIRE(MixesWith<J, double>);
  STATIC_REQUIRE(MixesWith<J, float>);
  STATIC_REQUIRE(MixesWith<J, int>);
  if constexpr (collo::scalar_depth_v<J> == 3) {
    STATIC_REQUIRE(MixesWith<J, Jet<double, 2>>);
  }
  // A Jet of another width is not a constant operand: mixing them does not compile.
  STATIC_REQUIRE_FALSE(Addable<J, Jet<double, 3>>);
  STATIC_REQUIRE_FALSE(Addable<Jet<double, 3>, J>);
  STATIC_REQUIRE(Addable<J, T>);

  check_jet_arithmetic<J>();

  SECTION("with double") { check_mixed_arithmetic<J>(4.0, 4.0); }
  SECTION("with int") { check_mixed_arithmetic<J>(3, 3.0); }
  SECTION("with float") { check_mixed_arithmetic<J>(4.5f, 4.5); }
  SECTION("with T (a constant of the value type)") { check_mixed_arithmetic<J>(T(6.0), 6.0); }
  if constexpr (collo::scalar_depth_v<J> == 3) {
    SECTION("with the innermost Jet") { check_mixed_arithmetic<J>(Jet<double, 2>(5.0), 5.0); }
  }
}

TEST_CASE("A lower-level Jet operand keeps its own derivatives", "[ad][jet][arithmetic]") {
  // In Jet<Jet<double,1>,1>, an operand of type Jet<double,1> is constant for the OUTER
  // derivative but carries inner derivatives.
  const J2 x = variable<J2>(2.0, 0);
  const J1 inner(3.0, 0);  // d/d(inner) = 1, d/d(outer) = 0
  const J2 product = x * inner;
  CHECK(product.a.a == 6.0);
  CHECK(product.a.v[0] == 2.0 + 3.0);  // inner derivative: d(x * inner) with both seeded
  CHECK(product.v[0].a == 3.0);        // outer derivative: inner is constant
  CHECK(product.v[0].v[0] == 1.0);
}

// ---------------------------------------------------------------------------------------
// Math functions: value, first derivative (formula + FD), chain rule, second derivative
// ---------------------------------------------------------------------------------------

TEST_CASE("sin", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::sin;
        return sin(x);
      },
      [](double x) { return std::cos(x); }, [](double x) { return -std::sin(x); },
      {-2.0, -0.3, 0.0, 0.7, 2.5});
}

TEST_CASE("cos", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::cos;
        return cos(x);
      },
      [](double x) { return -std::sin(x); }, [](double x) { return -std::cos(x); },
      {-2.0, -0.3, 0.0, 0.7, 2.5});
}

TEST_CASE("tan", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::tan;
        return tan(x);
      },
      [](double x) { return 1.0 / (std::cos(x) * std::cos(x)); },
      [](double x) { return 2.0 * std::tan(x) / (std::cos(x) * std::cos(x)); },
      {-1.2, -0.4, 0.0, 0.5, 1.3});
}

TEST_CASE("asin", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::asin;
        return asin(x);
      },
      [](double x) { return 1.0 / std::sqrt(1.0 - x * x); },
      [](double x) { return x / std::pow(1.0 - x * x, 1.5); }, {-0.9, -0.3, 0.0, 0.4, 0.85});
}

TEST_CASE("acos", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::acos;
        return acos(x);
      },
      [](double x) { return -1.0 / std::sqrt(1.0 - x * x); },
      [](double x) { return -x / std::pow(1.0 - x * x, 1.5); }, {-0.9, -0.3, 0.0, 0.4, 0.85});
}

TEST_CASE("atan", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::atan;
        return atan(x);
      },
      [](double x) { return 1.0 / (1.0 + x * x); },
      [](double x) { return -2.0 * x / ((1.0 + x * x) * (1.0 + x * x)); },
      {-3.0, -0.5, 0.0, 0.8, 4.0});
}

TEST_CASE("sinh", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::sinh;
        return sinh(x);
      },
      [](double x) { return std::cosh(x); }, [](double x) { return std::sinh(x); },
      {-2.0, -0.5, 0.0, 0.3, 1.7});
}

TEST_CASE("cosh", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::cosh;
        return cosh(x);
      },
      [](double x) { return std::sinh(x); }, [](double x) { return std::cosh(x); },
      {-2.0, -0.5, 0.0, 0.3, 1.7});
}

TEST_CASE("tanh", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::tanh;
        return tanh(x);
      },
      [](double x) { return 1.0 - std::tanh(x) * std::tanh(x); },
      [](double x) { return -2.0 * std::tanh(x) * (1.0 - std::tanh(x) * std::tanh(x)); },
      {-2.0, -0.5, 0.0, 0.3, 1.7});
}

TEST_CASE("sqrt", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::sqrt;
        return sqrt(x);
      },
      [](double x) { return 0.5 / std::sqrt(x); },
      [](double x) { return -0.25 / (x * std::sqrt(x)); }, {0.2, 1.0, 2.5, 40.0});
}

TEST_CASE("cbrt", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::cbrt;
        return cbrt(x);
      },
      [](double x) { return 1.0 / (3.0 * std::cbrt(x) * std::cbrt(x)); },
      [](double x) { return -2.0 / (9.0 * std::pow(std::cbrt(x), 5)); },
      {-8.0, -0.5, 0.3, 1.0, 27.0});
}

TEST_CASE("square", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using collo::square;
        return square(x);
      },
      [](double x) { return 2.0 * x; }, [](double) { return 2.0; }, {-3.0, -0.5, 0.0, 1.5});
}

TEST_CASE("exp", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::exp;
        return exp(x);
      },
      [](double x) { return std::exp(x); }, [](double x) { return std::exp(x); },
      {-3.0, -0.2, 0.0, 1.0, 3.0});
}

TEST_CASE("expm1", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::expm1;
        return expm1(x);
      },
      [](double x) { return std::exp(x); }, [](double x) { return std::exp(x); },
      {-2.0, -1e-3, 0.0, 0.5, 2.0});
}

TEST_CASE("log", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::log;
        return log(x);
      },
      [](double x) { return 1.0 / x; }, [](double x) { return -1.0 / (x * x); },
      {0.2, 0.9, 1.0, 3.0, 50.0});
}

TEST_CASE("log10", "[ad][jet][math]") {
  const double ln10 = std::log(10.0);
  check_unary(
      [](const auto& x) {
        using std::log10;
        return log10(x);
      },
      [&](double x) { return 1.0 / (x * ln10); }, [&](double x) { return -1.0 / (x * x * ln10); },
      {0.2, 0.9, 1.0, 3.0, 50.0});
}

TEST_CASE("log1p", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::log1p;
        return log1p(x);
      },
      [](double x) { return 1.0 / (1.0 + x); },
      [](double x) { return -1.0 / ((1.0 + x) * (1.0 + x)); }, {-0.7, -0.1, 0.0, 0.5, 9.0});
}

TEST_CASE("abs and fabs away from 0", "[ad][jet][math]") {
  const auto sign = [](double x) { return x > 0 ? 1.0 : -1.0; };
  check_unary(
      [](const auto& x) {
        using std::abs;
        return abs(x);
      },
      sign, [](double) { return 0.0; }, {-2.5, -0.1, 0.3, 4.0});
  check_unary(
      [](const auto& x) {
        using std::fabs;
        return fabs(x);
      },
      sign, [](double) { return 0.0; }, {-2.5, -0.1, 0.3, 4.0});
}

TEST_CASE("pow with a constant exponent (Jet^double, Jet^int)", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::pow;
        return pow(x, 2.5);
      },
      [](double x) { return 2.5 * std::pow(x, 1.5); },
      [](double x) { return 2.5 * 1.5 * std::pow(x, 0.5); }, {0.3, 1.0, 2.0, 5.0});
  check_unary(
      [](const auto& x) {
        using std::pow;
        return pow(x, -1.5);
      },
      [](double x) { return -1.5 * std::pow(x, -2.5); },
      [](double x) { return -1.5 * -2.5 * std::pow(x, -3.5); }, {0.4, 1.0, 3.0});
  // Integer exponent: negative bases are fine.
  check_unary(
      [](const auto& x) {
        using std::pow;
        return pow(x, 3);
      },
      [](double x) { return 3.0 * x * x; }, [](double x) { return 6.0 * x; },
      {-2.0, -0.5, 0.5, 1.7});
}

TEST_CASE("pow with a constant base (double^Jet)", "[ad][jet][math]") {
  for (const double base : {2.0, 0.5, 7.0}) {
    INFO("base = " << base);
    const double log_base = std::log(base);
    check_unary(
        [base](const auto& x) {
          using std::pow;
          return pow(base, x);
        },
        [&](double x) { return log_base * std::pow(base, x); },
        [&](double x) { return log_base * log_base * std::pow(base, x); }, {-2.0, 0.0, 0.5, 3.0});
  }
}

TEST_CASE("atan2 and hypot with one constant argument", "[ad][jet][math]") {
  check_unary(
      [](const auto& x) {
        using std::atan2;
        return atan2(x, 2.0);
      },
      [](double x) { return 2.0 / (4.0 + x * x); },
      [](double x) { return -4.0 * x / ((4.0 + x * x) * (4.0 + x * x)); },
      {-3.0, -0.5, 0.0, 1.0, 5.0});
  check_unary(
      [](const auto& x) {
        using std::atan2;
        return atan2(1.5, x);
      },
      [](double x) { return -1.5 / (x * x + 2.25); },
      [](double x) { return 3.0 * x / ((x * x + 2.25) * (x * x + 2.25)); },
      {-3.0, -0.5, 0.0, 1.0, 5.0});
  check_unary(
      [](const auto& x) {
        using std::hypot;
        return hypot(x, 2.0);
      },
      [](double x) { return x / std::hypot(x, 2.0); },
      [](double x) { return 4.0 / std::pow(std::hypot(x, 2.0), 3); }, {-3.0, -0.5, 0.0, 1.0, 5.0});
  check_unary(
      [](const auto& x) {
        using std::hypot;
        return hypot(3, x);
      },
      [](double x) { return x / std::hypot(3.0, x); },
      [](double x) { return 9.0 / std::pow(std::hypot(3.0, x), 3); }, {-3.0, -0.5, 0.0, 1.0, 5.0});
}

TEST_CASE("Arithmetic compositions of one variable", "[ad][jet][math]") {
  check_unary([](const auto& x) { return 1 / x; }, [](double x) { return -1.0 / (x * x); },
              [](double x) { return 2.0 / (x * x * x); }, {-2.0, -0.4, 0.3, 3.0});
  check_unary([](const auto& x) { return x * x * x - 2 * x + 1; },
              [](double x) { return 3.0 * x * x - 2.0; }, [](double x) { return 6.0 * x; },
              {-2.0, -0.4, 0.0, 0.3, 3.0});
  check_unary([](const auto& x) { return (x + 1) / (x - 2.0); },
              [](double x) { return -3.0 / ((x - 2.0) * (x - 2.0)); },
              [](double x) { return 6.0 / ((x - 2.0) * (x - 2.0) * (x - 2.0)); },
              {-1.0, 0.0, 1.0, 3.0, 5.0});
}

TEST_CASE("atan2(y, x) as a function of both arguments", "[ad][jet][math]") {
  check_binary(
      [](const auto& x, const auto& y) {
        using std::atan2;
        return atan2(y, x);
      },
      [](double x, double y) {
        const double r2 = x * x + y * y;
        return Gradient2{-y / r2, x / r2};
      },
      [](double x, double y) {
        const double r4 = (x * x + y * y) * (x * x + y * y);
        return Hessian2{2 * x * y / r4, (y * y - x * x) / r4, -2 * x * y / r4};
      },
      {{1.0, 0.5}, {-0.7, 1.2}, {-2.0, -0.3}, {0.4, -1.5}, {0.0, 2.0}});
}

TEST_CASE("hypot(x, y) as a function of both arguments", "[ad][jet][math]") {
  check_binary(
      [](const auto& x, const auto& y) {
        using std::hypot;
        return hypot(x, y);
      },
      [](double x, double y) {
        const double h = std::hypot(x, y);
        return Gradient2{x / h, y / h};
      },
      [](double x, double y) {
        const double h3 = std::pow(std::hypot(x, y), 3);
        return Hessian2{y * y / h3, -x * y / h3, x * x / h3};
      },
      {{3.0, 4.0}, {-0.5, 1.2}, {-2.0, -0.3}, {0.4, -1.5}, {2.0, 0.0}});
}

TEST_CASE("pow(x, y) with Jet base and Jet exponent", "[ad][jet][math]") {
  check_binary(
      [](const auto& x, const auto& y) {
        using std::pow;
        return pow(x, y);
      },
      [](double x, double y) {
        return Gradient2{y * std::pow(x, y - 1), std::log(x) * std::pow(x, y)};
      },
      [](double x, double y) {
        const double l = std::log(x);
        return Hessian2{y * (y - 1) * std::pow(x, y - 2), std::pow(x, y - 1) * (1 + y * l),
                        l * l * std::pow(x, y)};
      },
      {{0.5, 2.0}, {1.5, -0.7}, {2.0, 0.5}, {3.0, 3.0}, {1.0, 1.0}});
}

TEST_CASE("Product and quotient rules on multivariate functions", "[ad][jet][math]") {
  check_binary([](const auto& x, const auto& y) { return x * y; },
               [](double x, double y) {
                 return Gradient2{y, x};
               },
               [](double, double) {
                 return Hessian2{0.0, 1.0, 0.0};
               },
               {{1.0, 2.0}, {-3.0, 0.5}});
  check_binary([](const auto& x, const auto& y) { return x / y; },
               [](double x, double y) {
                 return Gradient2{1 / y, -x / (y * y)};
               },
               [](double x, double y) {
                 return Hessian2{0.0, -1 / (y * y), 2 * x / (y * y * y)};
               },
               {{1.0, 2.0}, {-3.0, 0.5}, {0.7, -1.3}});
  check_binary(
      [](const auto& x, const auto& y) {
        using std::exp;
        using std::sin;
        return x * sin(y) + exp(x * y);
      },
      [](double x, double y) {
        const double e = std::exp(x * y);
        return Gradient2{std::sin(y) + y * e, x * std::cos(y) + x * e};
      },
      [](double x, double y) {
        const double e = std::exp(x * y);
        return Hessian2{y * y * e, std::cos(y) + e + x * y * e, -x * std::sin(y) + x * x * e};
      },
      {{0.3, 1.1}, {-0.8, 0.4}, {1.2, -0.6}});

  // Three variables: f = x y z; gradient (yz, xz, xy).
  using K = Jet<double, 3>;
  const K x(2.0, 0), y(-3.0, 1), z(0.5, 2);
  const K f = x * y * z;
  CHECK(f.a == -3.0);
  CHECK(f.v[0] == -1.5);
  CHECK(f.v[1] == 1.0);
  CHECK(f.v[2] == -6.0);
}

TEST_CASE("Third derivatives through three nesting levels", "[ad][jet][math]") {
  for (const double x0 : {-1.0, 0.3, 2.0}) {
    INFO("x = " << x0);
    const J3 x = variable<J3>(x0, 0);
    const J3 s = sin(x);
    CHECK(s.v[0].v[0].v[0] == Approx(-std::cos(x0)).epsilon(1e-12).margin(1e-14));
    CHECK(s.v[0].v[0].a == Approx(-std::sin(x0)).epsilon(1e-12).margin(1e-14));
    CHECK(s.a.a.v[0] == Approx(std::cos(x0)).epsilon(1e-12).margin(1e-14));
    const J3 c = x * x * x;
    CHECK(c.v[0].v[0].v[0] == Approx(6.0).epsilon(1e-14));
    CHECK(c.v[0].v[0].a == Approx(6.0 * x0).epsilon(1e-14));
  }
  const J3 l = log(variable<J3>(2.0, 0));
  CHECK(l.v[0].v[0].v[0] == Approx(2.0 / 8.0).epsilon(1e-14));
}

TEST_CASE("Identities: log(exp(x)), f/f - 1, sin^2 + cos^2", "[ad][jet][math]") {
  for (const double x0 : {-1.3, 0.2, 0.9, 2.4}) {
    INFO("x = " << x0);
    const J2 x = variable<J2>(x0, 0);
    const J2 id = log(exp(x));
    CHECK(id.a.a == Approx(x0).epsilon(1e-15));
    CHECK(id.v[0].a == Approx(1.0).epsilon(1e-15));
    CHECK(id.v[0].v[0] == Approx(0.0).margin(1e-14));

    const J2 f = sin(x) * exp(x) + 2.0;
    const J2 zero = f / f - 1;
    CHECK(zero.a.a == Approx(0.0).margin(1e-15));
    CHECK(zero.v[0].a == Approx(0.0).margin(1e-14));
    CHECK(zero.v[0].v[0] == Approx(0.0).margin(1e-13));

    const J2 one = square(sin(x)) + square(cos(x));
    CHECK(one.v[0].a == Approx(0.0).margin(1e-15));
    CHECK(one.v[0].v[0] == Approx(0.0).margin(1e-14));

    if (x0 > 0) {
      const J2 root = sqrt(x) * sqrt(x);
      CHECK(root.v[0].a == Approx(1.0).epsilon(1e-14));
      CHECK(root.v[0].v[0] == Approx(0.0).margin(1e-13));
    }
  }
}

// ---------------------------------------------------------------------------------------
// atan2 in all four quadrants
// ---------------------------------------------------------------------------------------

TEST_CASE("atan2 in all four quadrants and on the axes", "[ad][jet][math][atan2]") {
  using K = Jet<double, 2>;
  const double r = 1.7;
  // Angles in every quadrant, on every axis, and close to the branch cut at +-pi.
  for (const double angle : {0.3, 0.5 * kPi, 2.0, 3.1, -3.1, -2.2, -0.5 * kPi, -0.4, 0.0}) {
    const double x0 = r * std::cos(angle);
    const double y0 = r * std::sin(angle);
    INFO("angle = " << angle << ", (x, y) = (" << x0 << ", " << y0 << ")");
    const K y(y0, 0), x(x0, 1);
    const K theta = atan2(y, x);
    CHECK(theta.a == std::atan2(y0, x0));
    CHECK(theta.a == Approx(angle).epsilon(1e-14).margin(1e-15));
    const double r2 = x0 * x0 + y0 * y0;
    CHECK(theta.v[0] == Approx(x0 / r2).epsilon(1e-14).margin(1e-15));   // d/dy
    CHECK(theta.v[1] == Approx(-y0 / r2).epsilon(1e-14).margin(1e-15));  // d/dx
  }
  // Signed zeros select the side of the branch cut exactly like std::atan2.
  CHECK(atan2(K(0.0, 0), K(-1.0, 1)).a == kPi);
  CHECK(atan2(K(-0.0, 0), K(-1.0, 1)).a == -kPi);
  // Combined direction: (x dy - y dx) / (x^2 + y^2) with dy = 2, dx = 3.
  const K t = atan2(K(-0.5, Eigen::Vector2d(2.0, 0.0)), K(-1.5, Eigen::Vector2d(3.0, 0.0)));
  CHECK(t.a == std::atan2(-0.5, -1.5));
  CHECK(t.v[0] == Approx((-1.5 * 2.0 - -0.5 * 3.0) / (1.5 * 1.5 + 0.5 * 0.5)).epsilon(1e-14));
  CHECK(t.v[1] == 0.0);
}

// ---------------------------------------------------------------------------------------
// Documented edge cases (E1-E9 in jet.hpp)
// ---------------------------------------------------------------------------------------

TEST_CASE("E1 sqrt at 0 and below", "[ad][jet][edge]") {
  using K = Jet<double, 2>;
  const K s = sqrt(K(0.0, 0));
  CHECK(s.a == 0.0);
  CHECK(s.v[0] == kInf);
  CHECK(std::isnan(s.v[1]));  // 0 * inf
  CHECK(sqrt(K(0.0, Eigen::Vector2d(-1.0, 0.0))).v[0] == -kInf);
  const K n = sqrt(K(-1.0, 0));
  CHECK(std::isnan(n.a));
  CHECK(std::isnan(n.v[0]));
}

TEST_CASE("E2 cbrt at 0", "[ad][jet][edge]") {
  const J1 c = cbrt(J1(0.0, 0));
  CHECK(c.a == 0.0);
  CHECK(c.v[0] == kInf);
}

TEST_CASE("E3 asin and acos at +-1", "[ad][jet][edge]") {
  CHECK(asin(J1(1.0, 0)).a == std::asin(1.0));
  CHECK(asin(J1(1.0, 0)).v[0] == kInf);
  CHECK(asin(J1(-1.0, 0)).a == std::asin(-1.0));
  CHECK(asin(J1(-1.0, 0)).v[0] == kInf);
  CHECK(acos(J1(1.0, 0)).a == 0.0);
  CHECK(acos(J1(1.0, 0)).v[0] == -kInf);
  CHECK(acos(J1(-1.0, 0)).a == std::acos(-1.0));
  CHECK(acos(J1(-1.0, 0)).v[0] == -kInf);
  CHECK(std::isnan(asin(J1(1.5, 0)).v[0]));
}

TEST_CASE("E4 abs at 0 has zero derivative", "[ad][jet][edge]") {
  const J1 a = abs(J1(0.0, 0));
  CHECK(a.a == 0.0);
  CHECK(a.v[0] == 0.0);
  const J1 negative_zero = abs(J1(-0.0, 0));
  CHECK_FALSE(std::signbit(negative_zero.a));
  CHECK(negative_zero.v[0] == 0.0);
  CHECK(fabs(J1(0.0, 0)).v[0] == 0.0);
  CHECK(abs(J1(-2.0, 0)).v[0] == -1.0);
  CHECK(abs(J1(2.0, 0)).v[0] == 1.0);
  const J2 nested = abs(variable<J2>(0.0, 0));
  CHECK(nested.a.v[0] == 0.0);
  CHECK(nested.v[0].a == 0.0);
  CHECK(nested.v[0].v[0] == 0.0);
  CHECK(std::isnan(abs(J1(std::nan(""), 0)).v[0]));
}

TEST_CASE("E5 hypot at the origin has zero derivative", "[ad][jet][edge]") {
  using K1 = Jet<double, 2>;
  using K2 = Jet<K1, 2>;
  const K1 h = hypot(K1(0.0, 0), K1(0.0, 1));
  CHECK(h.a == 0.0);
  CHECK(h.v == Eigen::Vector2d::Zero());
  const K2 h2 = hypot(K2(K1(0.0, 0), 0), K2(K1(0.0, 1), 1));
  CHECK(h2.a.a == 0.0);
  CHECK(h2.a.v == Eigen::Vector2d::Zero());
  for (int i = 0; i < 2; ++i) {
    CHECK(h2.v[i].a == 0.0);
    CHECK(h2.v[i].v == Eigen::Vector2d::Zero());
  }
  // Next to the origin the usual formula applies.
  const K1 near = hypot(K1(1e-300, 0), K1(0.0, 1));
  CHECK(near.v[0] == 1.0);
  CHECK(near.v[1] == 0.0);
}

TEST_CASE("E6 atan2 at the origin has NaN derivative", "[ad][jet][edge]") {
  using K = Jet<double, 2>;
  const K t = atan2(K(0.0, 0), K(0.0, 1));
  CHECK(t.a == std::atan2(0.0, 0.0));
  CHECK(std::isnan(t.v[0]));
  CHECK(std::isnan(t.v[1]));
}

TEST_CASE("E7 log at 0", "[ad][jet][edge]") {
  const J1 l = log(J1(0.0, 0));
  CHECK(l.a == -kInf);
  CHECK(l.v[0] == kInf);
}

TEST_CASE("E8 pow special cases", "[ad][jet][edge]") {
  using K = Jet<double, 2>;
  // Constant exponent.
  CHECK(pow(J1(0.0, 0), 0).a == 1.0);
  CHECK(pow(J1(0.0, 0), 0).v[0] == 0.0);
  CHECK(pow(J1(0.0, 0), 2.0).a == 0.0);
  CHECK(pow(J1(0.0, 0), 2.0).v[0] == 0.0);
  CHECK(pow(J1(0.0, 0), 1.0).v[0] == 1.0);
  CHECK(pow(J1(0.0, 0), 0.5).v[0] == kInf);
  CHECK(pow(J1(-2.0, 0), 3).a == -8.0);
  CHECK(pow(J1(-2.0, 0), 3).v[0] == 12.0);
  CHECK(pow(J1(-2.0, 0), 2.0).v[0] == -4.0);
  CHECK(pow(J1(3.0, 0), 0.0).v[0] == 0.0);
  // Constant base.
  CHECK(pow(0.0, J1(2.0, 0)).a == 0.0);
  CHECK(pow(0.0, J1(2.0, 0)).v[0] == 0.0);
  CHECK(pow(-2.0, J1(2.0, 0)).a == 4.0);
  CHECK(std::isnan(pow(-2.0, J1(2.0, 0)).v[0]));
  // Both Jets.
  const K zero_base = pow(K(0.0, 0), K(2.0, 1));
  CHECK(zero_base.a == 0.0);
  CHECK(zero_base.v == Eigen::Vector2d::Zero());
  const K zero_zero = pow(K(0.0, 0), K(0.0, 1));
  CHECK(zero_zero.a == 1.0);
  CHECK(std::isnan(zero_zero.v[0]));                        // 0 * dx + (-inf) * 0
  CHECK(zero_zero.v[1] == -kInf);                           // 0 * 0 + (-inf) * dy
  CHECK(pow(K(0.0, 0), 0.0).v == Eigen::Vector2d::Zero());  // constant exponent: clean
  const K negative_base = pow(K(-2.0, 0), K(2.0, 1));
  CHECK(negative_base.a == 4.0);
  CHECK(std::isnan(negative_base.v[0]));
  CHECK(std::isnan(negative_base.v[1]));
  // ... whereas a constant exponent on a negative base is fine.
  CHECK(pow(K(-2.0, 0), 2.0).v[0] == -4.0);
}

TEST_CASE("E9 isfinite / isnan / isinf look at value and derivatives", "[ad][jet][edge]") {
  using K = Jet<double, 2>;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const K finite(1.0, 0);
  CHECK(isfinite(finite));
  CHECK_FALSE(isnan(finite));
  CHECK_FALSE(isinf(finite));

  const K nan_value(nan, 0);
  CHECK_FALSE(isfinite(nan_value));
  CHECK(isnan(nan_value));
  CHECK_FALSE(isinf(nan_value));

  const K nan_derivative(1.0, Eigen::Vector2d(0.0, nan));
  CHECK_FALSE(isfinite(nan_derivative));
  CHECK(isnan(nan_derivative));
  CHECK_FALSE(isinf(nan_derivative));

  const K inf_derivative(1.0, Eigen::Vector2d(-kInf, 0.0));
  CHECK_FALSE(isfinite(inf_derivative));
  CHECK_FALSE(isnan(inf_derivative));
  CHECK(isinf(inf_derivative));

  const K inf_value(kInf, 0);
  CHECK_FALSE(isfinite(inf_value));
  CHECK(isinf(inf_value));

  // sqrt at 0: finite value, infinite derivative.
  CHECK_FALSE(isfinite(sqrt(J1(0.0, 0))));
  CHECK(isinf(sqrt(J1(0.0, 0))));

  // Nested: a NaN deep inside a derivative component.
  Jet<K, 2> nested = Jet<K, 2>(K(1.0, 0), 0);
  CHECK(isfinite(nested));
  nested.v[1].v[0] = nan;
  CHECK_FALSE(isfinite(nested));
  CHECK(isnan(nested));
  nested.v[1].v[0] = kInf;
  CHECK(isinf(nested));
  CHECK_FALSE(isnan(nested));
}

TEST_CASE("Jet streams as [value ; derivatives]", "[ad][jet]") {
  std::ostringstream os;
  os << Jet<double, 2>(1.5, 1);
  CHECK(os.str() == "[1.5 ; 0, 1]");
}

// ---------------------------------------------------------------------------------------
// Eigen integration (eigen.hpp)
// ---------------------------------------------------------------------------------------

TEST_CASE("Eigen::NumTraits of Jet", "[ad][eigen]") {
  using Traits = Eigen::NumTraits<Jet<double, 3>>;
  STATIC_REQUIRE(std::is_same_v<Traits::Real, Jet<double, 3>>);
  STATIC_REQUIRE(std::is_same_v<Traits::NonInteger, Jet<double, 3>>);
  STATIC_REQUIRE(std::is_same_v<Traits::Nested, Jet<double, 3>>);
  STATIC_REQUIRE(std::is_same_v<Traits::Literal, Jet<double, 3>>);
  STATIC_REQUIRE(Traits::IsComplex == 0);
  STATIC_REQUIRE(Traits::IsInteger == 0);
  STATIC_REQUIRE(Traits::IsSigned == 1);
  STATIC_REQUIRE(Traits::RequireInitialization == 1);
  STATIC_REQUIRE(Traits::MulCost > Traits::AddCost);
  CHECK(Traits::epsilon().a == std::numeric_limits<double>::epsilon());
  CHECK(Traits::epsilon().v == Eigen::Vector3d::Zero());
  CHECK(Traits::dummy_precision().a == Eigen::NumTraits<double>::dummy_precision());
  CHECK(Traits::highest().a == std::numeric_limits<double>::max());
  CHECK(Traits::lowest().a == std::numeric_limits<double>::lowest());
  CHECK(Traits::digits10() == std::numeric_limits<double>::digits10);
  CHECK(Eigen::NumTraits<Jet<Jet<double, 2>, 2>>::epsilon().a.a ==
        std::numeric_limits<double>::epsilon());
}

TEST_CASE("3x3 matrix-vector product of Jets matches the analytic Jacobian", "[ad][eigen]") {
  using K = Jet<double, 3>;
  const Eigen::Vector3d x0(0.7, -1.2, 2.1);
  Eigen::Matrix<K, 3, 1> x;
  for (int k = 0; k < 3; ++k) x(k) = K(x0(k), k);

  // M(x) = [[x0, 2, x1], [x2, x0, 1], [3, x1, x2]],  y = M(x) x.
  Eigen::Matrix<K, 3, 3> m;
  m << x(0), K(2.0), x(1), x(2), x(0), K(1.0), K(3.0), x(1), x(2);
  const Eigen::Matrix<K, 3, 1> y = m * x;

  const double a = x0(0), b = x0(1), c = x0(2);
  const Eigen::Vector3d expected_value(a * a + 2 * b + b * c, c * a + a * b + c,
                                       3 * a + b * b + c * c);
  Eigen::Matrix3d expected_jacobian;
  expected_jacobian << 2 * a, 2 + c, b,  //
      c + b, a, a + 1,                   //
      3, 2 * b, 2 * c;
  for (int i = 0; i < 3; ++i) {
    CHECK(y(i).a == Approx(expected_value(i)).epsilon(1e-15));
    for (int j = 0; j < 3; ++j) {
      INFO("row " << i << ", column " << j);
      CHECK(y(i).v[j] == Approx(expected_jacobian(i, j)).epsilon(1e-15).margin(1e-15));
    }
  }

  // Jet matrix times Jet matrix: (M M)(0, 0) = x0^2 + 2 x2 + 3 x1.
  const Eigen::Matrix<K, 3, 3> mm = m * m;
  CHECK(mm(0, 0).a == Approx(a * a + 2 * c + 3 * b).epsilon(1e-15));
  CHECK(mm(0, 0).v[0] == Approx(2 * a).epsilon(1e-15));
  CHECK(mm(0, 0).v[1] == Approx(3.0).epsilon(1e-15));
  CHECK(mm(0, 0).v[2] == Approx(2.0).epsilon(1e-15));
}

TEST_CASE("norm, squaredNorm, dot, sum, transpose on Jet vectors", "[ad][eigen]") {
  using K = Jet<double, 3>;
  const Eigen::Vector3d x0(0.7, -1.2, 2.1);
  Eigen::Matrix<K, 3, 1> x;
  for (int k = 0; k < 3; ++k) x(k) = K(x0(k), k);

  const K n = x.norm();
  CHECK(n.a == Approx(x0.norm()).epsilon(1e-15));
  const Eigen::Vector3d unit = x0 / x0.norm();
  for (int k = 0; k < 3; ++k) CHECK(n.v[k] == Approx(unit(k)).epsilon(1e-14));

  const K sq = x.squaredNorm();
  CHECK(sq.a == Approx(x0.squaredNorm()).epsilon(1e-15));
  for (int k = 0; k < 3; ++k) CHECK(sq.v[k] == Approx(2 * x0(k)).epsilon(1e-15));

  const Eigen::Vector3d b(0.5, 4.0, -2.0);
  const K d = x.dot(b.cast<K>());
  CHECK(d.a == Approx(x0.dot(b)).epsilon(1e-15));
  for (int k = 0; k < 3; ++k) CHECK(d.v[k] == b(k));
  const K mixed_dot = x.dot(b);  // Jet vector . double vector
  CHECK(mixed_dot.a == Approx(x0.dot(b)).epsilon(1e-15));
  for (int k = 0; k < 3; ++k) CHECK(mixed_dot.v[k] == b(k));

  const K s = x.sum();
  CHECK(s.a == Approx(x0.sum()).epsilon(1e-15));
  CHECK(s.v == Eigen::Vector3d::Ones());

  // Quadratic form x^T A x: gradient (A + A^T) x.
  Eigen::Matrix3d a;
  a << 2, -1, 0.5, 0.3, 1, 4, -2, 0, 3;
  const K q = (x.transpose() * a.cast<K>() * x)(0, 0);
  const Eigen::Vector3d expected_gradient = (a + a.transpose()) * x0;
  CHECK(q.a == Approx(x0.dot(a * x0)).epsilon(1e-14));
  for (int k = 0; k < 3; ++k) CHECK(q.v[k] == Approx(expected_gradient(k)).epsilon(1e-14));
  const Eigen::Matrix<K, 1, 3> row = x.transpose() * a;  // mixed Jet row * double matrix
  const Eigen::RowVector3d expected_row = x0.transpose() * a;
  for (int k = 0; k < 3; ++k) {
    CHECK(row(k).a == Approx(expected_row(k)).epsilon(1e-15));
    for (int j = 0; j < 3; ++j) CHECK(row(k).v[j] == a(j, k));
  }

  // Second derivatives of the norm through nested Jets: (I - u u^T) / |x|.
  using K2 = Jet<K, 3>;
  Eigen::Matrix<K2, 3, 1> x2;
  for (int k = 0; k < 3; ++k) x2(k) = K2(K(x0(k), k), k);
  const K2 n2 = x2.norm();
  const Eigen::Matrix3d expected_hessian =
      (Eigen::Matrix3d::Identity() - unit * unit.transpose()) / x0.norm();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      CHECK(n2.v[i].v[j] == Approx(expected_hessian(i, j)).epsilon(1e-13).margin(1e-15));
}

TEST_CASE("Mixed double-matrix * Jet-vector products and casts", "[ad][eigen]") {
  using K = Jet<double, 3>;
  Eigen::Matrix3d a;
  a << 2, -1, 0.5, 0.3, 1, 4, -2, 0, 3;
  const Eigen::Vector3d x0(0.7, -1.2, 2.1);
  Eigen::Matrix<K, 3, 1> x;
  for (int k = 0; k < 3; ++k) x(k) = K(x0(k), k);

  const Eigen::Matrix<K, 3, 1> y = a * x;  // double matrix * Jet vector
  const Eigen::Vector3d y0 = a * x0;
  for (int i = 0; i < 3; ++i) {
    CHECK(y(i).a == Approx(y0(i)).epsilon(1e-15));
    for (int j = 0; j < 3; ++j) CHECK(y(i).v[j] == a(i, j));  // Jacobian of A x is A
  }

  const Eigen::Matrix<K, 3, 3> a_jet = a.cast<K>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      CHECK(a_jet(i, j).a == a(i, j));
      CHECK(a_jet(i, j).v == Eigen::Vector3d::Zero());
    }
  const Eigen::Matrix<K, 3, 1> y_cast = a_jet * x;
  for (int i = 0; i < 3; ++i) {
    CHECK(y_cast(i).a == Approx(y(i).a).epsilon(1e-15));
    CHECK(y_cast(i).v == y(i).v);
  }

  // Sums with double vectors, scaling by double and by T.
  const Eigen::Vector3d b(1.0, 2.0, 3.0);
  const Eigen::Matrix<K, 3, 1> shifted = x + b.cast<K>();
  const Eigen::Matrix<K, 3, 1> scaled = 2.0 * x - x * K(0.5);
  for (int i = 0; i < 3; ++i) {
    CHECK(shifted(i).a == x0(i) + b(i));
    CHECK(shifted(i).v == x(i).v);
    CHECK(scaled(i).a == Approx(1.5 * x0(i)).epsilon(1e-15));
    CHECK(scaled(i).v == 1.5 * x(i).v);
  }

  // Nested Jets mixed with doubles: the second derivative of (A x)_i is zero, the first is A.
  using K2 = Jet<K, 3>;
  Eigen::Matrix<K2, 3, 1> x2;
  for (int k = 0; k < 3; ++k) x2(k) = K2(K(x0(k), k), k);
  const Eigen::Matrix<K2, 3, 1> y2 = a * x2;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      CHECK(y2(i).v[j].a == a(i, j));
      CHECK(y2(i).v[j].v == Eigen::Vector3d::Zero());
    }
}

TEST_CASE("std::numeric_limits of Jet gives the value type's limits", "[ad][jet]") {
  using Limits = std::numeric_limits<J2>;
  STATIC_REQUIRE(Limits::is_specialized);
  STATIC_REQUIRE(Limits::has_quiet_NaN);
  STATIC_REQUIRE(Limits::digits == std::numeric_limits<double>::digits);
  CHECK(std::isnan(collo::value(Limits::quiet_NaN())));
  CHECK(collo::value(Limits::infinity()) == kInf);
  CHECK(collo::value(Limits::epsilon()) == std::numeric_limits<double>::epsilon());
  CHECK(collo::value(Limits::max()) == std::numeric_limits<double>::max());
  CHECK(collo::value(Limits::lowest()) == std::numeric_limits<double>::lowest());
  CHECK(Limits::epsilon().a.v == Eigen::Matrix<double, 1, 1>::Zero());
  CHECK(Limits::epsilon().v[0].a == 0.0);
}
