// SPDX-License-Identifier: MIT
// Tests of collo/integrators/{butcher_tableau,radau_iia,integrator}.hpp.

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "collo/integrators/butcher_tableau.hpp"
#include "collo/integrators/integrator.hpp"
#include "collo/integrators/radau_iia.hpp"

namespace {

using Catch::Matchers::Contains;

/// Largest |sum_i b_i c_i^(k-1) - 1/k| over k = 1..kmax (the quadrature conditions B(kmax)).
double b_residual(const collo::ButcherTableau& t, int kmax) {
  double worst = 0;
  for (int k = 1; k <= kmax; ++k) {
    double s = 0;
    for (int i = 0; i < t.stages; ++i) s += t.b(i) * std::pow(t.c(i), k - 1);
    worst = std::max(worst, std::abs(s - 1.0 / k));
  }
  return worst;
}

/// Largest |sum_j A_ij c_j^(k-1) - c_i^k / k| over i and k = 1..K (the stage conditions C(K)).
double c_residual(const collo::ButcherTableau& t) {
  double worst = 0;
  for (int k = 1; k <= t.stages; ++k)
    for (int i = 0; i < t.stages; ++i) {
      double s = 0;
      for (int j = 0; j < t.stages; ++j) s += t.A(i, j) * std::pow(t.c(j), k - 1);
      worst = std::max(worst, std::abs(s - std::pow(t.c(i), k) / k));
    }
  return worst;
}

/// (K! (K-1)!)^2 / ((2K-1)! (2K)!): the error of K-point right Radau quadrature on t^(2K-1).
double radau_error_constant(int K) {
  auto factorial = [](int n) {
    double f = 1;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
  };
  const double num = factorial(K) * factorial(K - 1);
  return num * num / (factorial(2 * K - 1) * factorial(2 * K));
}

void check_structure(const collo::ButcherTableau& t, int K) {
  REQUIRE(t.stages == K);
  REQUIRE(t.order == 2 * K - 1);
  CHECK(t.name == (K == 1 ? std::string("bwe") : "radau" + std::to_string(K)));
  REQUIRE(t.c.size() == K);
  REQUIRE(t.b.size() == K);
  REQUIRE(t.A.rows() == K);
  REQUIRE(t.A.cols() == K);
  CHECK(t.c(K - 1) == 1.0);
  CHECK(t.c(0) > 0.0);
  for (int i = 1; i < K; ++i) CHECK(t.c(i) > t.c(i - 1));
  CHECK(t.b == t.A.row(K - 1).transpose());  // exactly: stiffly accurate
}

// Linear test problem y' = lambda y + cos(omega t), y(0) = 1: forced, so the stage values (not only
// the stability function) enter the error, and its exact solution is known.
struct ForcedDecay {
  double lambda = -3.0, omega = 5.0, y0 = 1.0;
  double exact(double t) const {
    const double d = lambda * lambda + omega * omega;
    const double alpha = -lambda / d, beta = omega / d;  // particular solution coefficients
    return std::exp(lambda * t) * (y0 - alpha) + alpha * std::cos(omega * t) +
           beta * std::sin(omega * t);
  }
};

/// |y_N - y(T)| for the implicit Runge-Kutta method of tableau t with N steps over [0, T]. The
/// stage equations Y = y_n + h A (lambda Y + g) are linear and solved exactly each step.
double end_error(const collo::ButcherTableau& t, const ForcedDecay& p, int N, double T = 2.0) {
  const int K = t.stages;
  const double h = T / N;
  const Eigen::MatrixXd S = Eigen::MatrixXd::Identity(K, K) - h * p.lambda * t.A;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(S);
  double y = p.y0;
  Eigen::VectorXd g(K);
  for (int n = 0; n < N; ++n) {
    const double tn = n * h;
    for (int j = 0; j < K; ++j) g(j) = std::cos(p.omega * (tn + t.c(j) * h));
    const Eigen::VectorXd Y = lu.solve(Eigen::VectorXd::Constant(K, y) + h * t.A * g);
    y += h * t.b.dot(p.lambda * Y + g);
  }
  return std::abs(y - p.exact(T));
}

}  // namespace

TEST_CASE("Radau IIA satisfies B(2K-1) and C(K), and not B(2K)", "[integrators][radau]") {
  const int K = GENERATE(range(1, 8));
  CAPTURE(K);
  const collo::ButcherTableau t = collo::radau_iia(K);
  check_structure(t, K);

  CHECK(b_residual(t, 2 * K - 1) <= 1e-13);
  CHECK(c_residual(t) <= 1e-13);

  // B(2K) fails by exactly the Radau quadrature error constant: the order is 2K - 1, no more.
  double s = 0;
  for (int i = 0; i < K; ++i) s += t.b(i) * std::pow(t.c(i), 2 * K - 1);
  const double defect = s - 1.0 / (2 * K);
  CHECK(std::abs(defect) > 1e-8);
  CHECK(defect == Approx(radau_error_constant(K)).epsilon(1e-6));
}

TEST_CASE("Radau IIA stays accurate up to the largest stage count", "[integrators][radau]") {
  const int K = GENERATE(range(8, collo::radau_max_stages + 1));
  CAPTURE(K);
  const collo::ButcherTableau t = collo::radau_iia(K);
  check_structure(t, K);
  CHECK(b_residual(t, 2 * K - 1) <= 1e-13);
  CHECK(c_residual(t) <= 1e-13);
}

TEST_CASE("one-stage Radau IIA is Backward Euler", "[integrators][radau]") {
  const collo::ButcherTableau t = collo::radau_iia(1);
  CHECK(t.name == "bwe");
  CHECK(t.stages == 1);
  CHECK(t.order == 1);
  REQUIRE(t.c.size() == 1);
  CHECK(t.c(0) == 1.0);
  CHECK(t.A(0, 0) == 1.0);
  CHECK(t.b(0) == 1.0);
  CHECK(&collo::BackwardEuler::tableau() == &collo::RadauIIA<1>::tableau());
}

TEST_CASE("two-stage Radau IIA is the dissertation's eq. 16", "[integrators][radau]") {
  const collo::ButcherTableau t = collo::radau_iia(2);
  const double tol = 1e-15;
  CHECK(std::abs(t.c(0) - 1.0 / 3.0) <= tol);
  CHECK(t.c(1) == 1.0);
  CHECK(std::abs(t.A(0, 0) - 5.0 / 12.0) <= tol);
  CHECK(std::abs(t.A(0, 1) + 1.0 / 12.0) <= tol);
  CHECK(std::abs(t.A(1, 0) - 3.0 / 4.0) <= tol);
  CHECK(std::abs(t.A(1, 1) - 1.0 / 4.0) <= tol);
  CHECK(std::abs(t.b(0) - 3.0 / 4.0) <= tol);
  CHECK(std::abs(t.b(1) - 1.0 / 4.0) <= tol);
}

TEST_CASE("three-stage Radau IIA matches Hairer & Wanner's closed form", "[integrators][radau]") {
  const collo::ButcherTableau t = collo::radau_iia(3);
  const double s6 = std::sqrt(6.0);
  const double c[3] = {(4 - s6) / 10, (4 + s6) / 10, 1};
  const double A[3][3] = {
      {(88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225},
      {(296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225},
      {(16 - s6) / 36, (16 + s6) / 36, 1.0 / 9},
  };
  const double tol = 1e-15;
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i);
    CHECK(std::abs(t.c(i) - c[i]) <= tol);
    CHECK(std::abs(t.b(i) - A[2][i]) <= tol);
    for (int j = 0; j < 3; ++j) {
      CAPTURE(j);
      CHECK(std::abs(t.A(i, j) - A[i][j]) <= tol);
    }
  }
}

TEST_CASE("Radau IIA converges with order 2K - 1 at the interval ends", "[integrators][radau]") {
  struct Case {
    int K;
    std::vector<int> steps;
  };
  // K = 4 stops at N = 40: at N = 80 its error (~1e-14) would be round-off.
  const Case which = GENERATE(Case{1, {10, 20, 40, 80}}, Case{2, {10, 20, 40, 80}},
                              Case{3, {10, 20, 40, 80}}, Case{4, {10, 20, 40}});
  CAPTURE(which.K);
  const collo::ButcherTableau t = collo::radau_iia(which.K);
  const ForcedDecay problem;
  std::vector<double> err;
  for (const int N : which.steps) err.push_back(end_error(t, problem, N));
  CHECK(err.back() > 1e-12);  // well above round-off, so the fitted order means something
  for (std::size_t m = 0; m + 1 < err.size(); ++m) {
    const double observed = std::log2(err[m] / err[m + 1]);
    CAPTURE(which.steps[m], err[m], err[m + 1], observed);
    CHECK(observed == Approx(t.order).margin(0.3));
  }
}

TEMPLATE_TEST_CASE("RadauIIA<K> models collo::Integrator and shares the run-time tableau",
                   "[integrators][radau]", collo::RadauIIA<1>, collo::RadauIIA<2>,
                   collo::RadauIIA<3>, collo::RadauIIA<5>) {
  STATIC_REQUIRE(collo::Integrator<TestType>);
  STATIC_REQUIRE(TestType::order == 2 * TestType::stages - 1);
  const collo::ButcherTableau& t = TestType::tableau();
  CHECK(&t == &TestType::tableau());  // computed once, same object every call
  CHECK(&t == &collo::tableau_of<TestType>());
  CHECK(&t == &collo::tableau_of(TestType{}));
  CHECK(t.stages == TestType::stages);
  const collo::ButcherTableau copy = collo::radau_iia(TestType::stages);
  CHECK(copy.A == t.A);
  CHECK(copy.c == t.c);
  CHECK(copy.name == t.name);
}

namespace {
struct ZeroStages {
  static constexpr int stages = 0;
  static const collo::ButcherTableau& tableau() { return collo::BackwardEuler::tableau(); }
};
struct RuntimeStages {
  static inline int stages = 1;  // not a constant expression
  static const collo::ButcherTableau& tableau() { return collo::BackwardEuler::tableau(); }
};
struct TableauByValue {
  static constexpr int stages = 1;
  static collo::ButcherTableau tableau() { return collo::radau_iia(1); }
};
struct NoTableau {
  static constexpr int stages = 1;
};
}  // namespace

TEST_CASE("collo::Integrator rejects types that do not provide a tableau", "[integrators][radau]") {
  STATIC_REQUIRE(collo::Integrator<collo::BackwardEuler>);
  STATIC_REQUIRE_FALSE(collo::Integrator<int>);
  STATIC_REQUIRE_FALSE(collo::Integrator<ZeroStages>);
  STATIC_REQUIRE_FALSE(collo::Integrator<RuntimeStages>);
  STATIC_REQUIRE_FALSE(collo::Integrator<TableauByValue>);
  STATIC_REQUIRE_FALSE(collo::Integrator<NoTableau>);
}

TEST_CASE("integrator_from_name accepts bwe and radau1..radau20", "[integrators][radau]") {
  const collo::ButcherTableau bwe = collo::integrator_from_name("bwe");
  CHECK(bwe.name == "bwe");
  CHECK(bwe.stages == 1);
  CHECK(collo::integrator_from_name("radau1").name == "bwe");

  const int K = GENERATE(range(1, collo::radau_max_stages + 1));
  CAPTURE(K);
  const collo::ButcherTableau t = collo::integrator_from_name("radau" + std::to_string(K));
  CHECK(t.stages == K);
  CHECK(t.A == collo::radau_iia(K).A);
}

TEST_CASE("integrator_from_name names the bad string and what is accepted",
          "[integrators][radau]") {
  const std::string bad = GENERATE(as<std::string>{}, "rk4", "", "radau", "radau0", "radau21",
                                   "radau03", "Radau3", "BWE", "radau 3", "radau3x", "radau-1",
                                   "radau+2", " bwe", "radau99999999999999999999");
  CAPTURE(bad);
  REQUIRE_THROWS_AS(collo::integrator_from_name(bad), collo::Error);
  REQUIRE_THROWS_WITH(collo::integrator_from_name(bad), Contains("'" + bad + "'"));
  REQUIRE_THROWS_WITH(collo::integrator_from_name(bad),
                      Contains("expected bwe or radauK with K = 1..20"));
}

TEST_CASE("the rk4 message reads as documented, at the caller's line", "[integrators][radau]") {
  const std::string expected =
      "unknown integrator 'rk4' (expected bwe or radauK with K = 1..20) [radau_iia.test.cpp:" +
      std::to_string(__LINE__ + 1) + "]";
  REQUIRE_THROWS_WITH(collo::integrator_from_name("rk4"), expected);
}

TEST_CASE("radau_iia rejects stage counts out of range, naming the value", "[integrators][radau]") {
  const int K = GENERATE(0, -1, collo::radau_max_stages + 1);
  CAPTURE(K);
  REQUIRE_THROWS_AS(collo::radau_iia(K), collo::Error);
  REQUIRE_THROWS_WITH(collo::radau_iia(K), Contains("K = " + std::to_string(K)));
  REQUIRE_THROWS_WITH(collo::radau_iia(K), Contains("1..20"));
}
