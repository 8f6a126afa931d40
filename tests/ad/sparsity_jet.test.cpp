// SPDX-License-Identifier: MIT
// Tests for collo::SparsityJet (include/collo/ad/sparsity_jet.hpp) and nlp::local_pattern: each
// rule gives the exact pattern of functions whose derivatives are known by hand, and never drops
// an entry that HessianJet finds nonzero at random points (the rules are safe); a branch on a
// value falls back to the dense pattern.

#include "collo/ad/sparsity_jet.hpp"

#include <catch2/catch.hpp>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "collo/ad/hessian_jet.hpp"
#include "collo/nlp/local_pattern.hpp"

namespace {

using S3 = collo::SparsityJet<3>;
using H3 = collo::HessianJet<3>;
using Pairs = std::set<std::pair<int, int>>;

S3 var(int k) { return S3::variable(k); }

std::set<int> gradient_of(const S3& s) {
  std::set<int> g;
  for (int i = 0; i < 3; ++i)
    if (s.g[i]) g.insert(i);
  return g;
}
Pairs hessian_of(const S3& s) {
  Pairs h;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= i; ++j)
      if (s.hessian(i, j)) h.insert({i, j});
  return h;
}

// f written once, run on structures and on HessianJets.
struct Case {
  std::string name;
  std::function<S3(const S3&, const S3&, const S3&)> structure;
  std::function<H3(const H3&, const H3&, const H3&)> numbers;
};

// A case's expression need not read all of x, y and z.
#define COLLO_ARGS(T) \
  [[maybe_unused]] const T &x, [[maybe_unused]] const T &y, [[maybe_unused]] const T &z
#define COLLO_CASE(expr)                                                            \
  Case {                                                                            \
#expr, [](COLLO_ARGS(S3)) { return expr; }, [](COLLO_ARGS(H3)) { return expr; } \
  }

std::vector<Case> cases() {
  return {
      COLLO_CASE(x * y + 0.0 * z),
      COLLO_CASE(sin(x) + 2.0 * y - z / 4.0),
      COLLO_CASE(x / y),
      COLLO_CASE(3.0 / (x + z)),
      COLLO_CASE(cos(x * y) * z),
      COLLO_CASE(exp(x) * log(y + 3.0) + sqrt(z + 2.0)),
      COLLO_CASE(tan(x) + asin(y / 3.0) + acos(z / 3.0)),
      COLLO_CASE(atan(x) * sinh(y) + cosh(z) - tanh(x * z)),
      COLLO_CASE(cbrt(x + 2.0) + square(y) + expm1(z) + log10(x + 3.0) + log1p(y + 1.5)),
      COLLO_CASE(pow(x + 2.0, 2.5) + pow(2.0, y) + pow(x + 2.0, z)),
      COLLO_CASE(pow(x, 1.0) + pow(y, 0.0) * z),
      COLLO_CASE(atan2(x, y) + atan2(z, 2.0) + hypot(x, 1.0)),
      COLLO_CASE(hypot(y, z) + atan2(1.0, x)),
      COLLO_CASE((x - y) * (x + y) + (-z)),
  };
}

}  // namespace

TEST_CASE("SparsityJet: patterns of functions whose derivatives are known", "[ad][sparsity]") {
  const S3 x = var(0), y = var(1), z = var(2);
  // A product pairs its factors, and no factor with itself.
  const S3 p = x * y;
  CHECK(gradient_of(p) == std::set<int>{0, 1});
  CHECK(hessian_of(p) == Pairs{{1, 0}});
  // Linear combinations have no Hessian.
  CHECK(hessian_of(3.0 * x - y / 2.0 + z + 1.0).empty());
  CHECK(gradient_of(3.0 * x - y / 2.0 + z + 1.0) == std::set<int>{0, 1, 2});
  // A nonlinear function of one variable: its diagonal only.
  CHECK(hessian_of(sin(x) + y) == Pairs{{0, 0}});
  // x / y: d2/dx2 = 0, d2/dxdy and d2/dy2 are not.
  CHECK(hessian_of(x / y) == Pairs{{1, 0}, {1, 1}});
  // A literal zero removes what it multiplies; pow(., 1) is the identity, pow(., 0) a constant.
  const S3 zero = 0.0 * sin(x * y);
  CHECK_FALSE(zero.a);
  CHECK(gradient_of(zero).empty());
  CHECK(hessian_of(zero).empty());
  CHECK(hessian_of(pow(x, 1.0)).empty());
  CHECK(gradient_of(pow(x, 0.0)).empty());
  CHECK(hessian_of(x * x) == Pairs{{0, 0}});
  // A zero factor made at run time (a product with a zero constant) leaves the other out too.
  CHECK(gradient_of((y - y) * x) == std::set<int>{0, 1});  // x - x is not known to be zero
  CHECK(gradient_of(S3(0.0) * x).empty());
}

TEST_CASE(
    "SparsityJet: nested in a Jet, the acceleration of x_b + l sin(th) does not depend on x_b",
    "[ad][sparsity]") {
  // The body rule of mechanics/terms.hpp: a point p(q) along q + qd t + qdd t^2 / 2 has the
  // acceleration J qdd + qd^T H qd as its second t-derivative. Variables: x_b, th, and their rates
  // and accelerations (6).
  using S = collo::SparsityJet<6>;
  using J1 = collo::Jet<S, 1>;
  using J2 = collo::Jet<J1, 1>;
  const auto along = [](int q, int qd, int qdd) {
    J1 inner(S::variable(q));
    inner.v[0] = S::variable(qd);
    J2 outer(inner);
    outer.v[0] = J1(S::variable(qd));
    outer.v[0].v[0] = S::variable(qdd);
    return outer;
  };
  const J2 xb = along(0, 2, 4), th = along(1, 3, 5);
  const J2 px = xb + 0.3 * sin(th);
  const S ax = px.v[0].v[0];
  // d2/dt2 (x_b + l sin th) = xdd_b + l (cos th thdd - sin th thd^2)
  CHECK_FALSE(ax.g[0]);  // not x_b
  CHECK_FALSE(ax.g[2]);  // not xd_b
  CHECK(ax.g[1]);
  CHECK(ax.g[3]);
  CHECK(ax.g[4]);
  CHECK(ax.g[5]);
  for (int i = 0; i < 6; ++i) {
    CHECK_FALSE(ax.hessian(0, i));
    CHECK_FALSE(ax.hessian(2, i));
    CHECK_FALSE(ax.hessian(4, i));  // linear in xdd_b
  }
  CHECK(ax.hessian(1, 1));
  CHECK(ax.hessian(3, 3));
  CHECK(ax.hessian(5, 1));
  CHECK_FALSE(ax.hessian(5, 5));  // linear in thdd
  CHECK_FALSE(ax.hessian(5, 3));
}

TEST_CASE("SparsityJet: no entry HessianJet finds nonzero at random points is left out",
          "[ad][sparsity]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-0.9, 0.9);
  for (const Case& c : cases()) {
    CAPTURE(c.name);
    const S3 s = c.structure(var(0), var(1), var(2));
    int nonzero = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const H3 h = c.numbers(H3(unit(rng), 0), H3(unit(rng), 1), H3(unit(rng), 2));
      for (int i = 0; i < 3; ++i) {
        if (h.g[i] != 0.0) {
          CHECK(s.g[i]);
          ++nonzero;
        }
        for (int j = 0; j <= i; ++j)
          if (h.hessian(i, j) != 0.0) CHECK(s.hessian(i, j));
      }
    }
    CHECK(nonzero > 0);
  }
}

TEST_CASE("SparsityJet: a comparison or a value has no structure", "[ad][sparsity]") {
  const S3 x = var(0), y = var(1);
  CHECK_THROWS_AS((void)(x < y), collo::StructureUnknown);
  CHECK_THROWS_AS((void)(x > 0.0), collo::StructureUnknown);
  CHECK_THROWS_AS((void)collo::value(x), collo::StructureUnknown);
  using J = collo::Jet<S3, 1>;
  CHECK_THROWS_AS((void)abs(J(x)), collo::StructureUnknown);  // Jet's abs branches on the value
}

namespace {
struct TwoRows {
  template <class Z, class Out>
  void operator()(const Z& z, double p, Out& out) const {
    out[0] = z[0] * z[1] + p * z[3];  // p = 0 leaves z[3] out
    out[1] = sin(z[2]) + z[1];
  }
};
struct Branching {
  template <class Z, class Out>
  void operator()(const Z& z, double, Out& out) const {
    out[0] = z[0] > z[1] ? z[0] : z[1] * z[1];
  }
};
}  // namespace

TEST_CASE("local_pattern: per-row Jacobian and the union of the rows' Hessians",
          "[nlp][sparsity]") {
  const auto p = collo::nlp::local_pattern<4, 2>(TwoRows{}, 2.0);
  CHECK(p.structural);
  CHECK(p.jacobian[0].to_string() == "1011");  // bitset strings read from the last input
  CHECK(p.jacobian[1].to_string() == "0110");
  using H = collo::HessianJet<4>;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j <= i; ++j) {
      const bool expected = (i == 1 && j == 0) || (i == 2 && j == 2);
      CHECK(p.hessian[H::index(i, j)] == expected);
    }
  // The parameter is a value: at 0 its input drops out.
  CHECK_FALSE(collo::nlp::local_pattern<4, 2>(TwoRows{}, 0.0).jacobian[0][3]);
  // A branch on a value keeps every entry.
  const auto dense = collo::nlp::local_pattern<2, 1>(Branching{}, 0.0);
  CHECK_FALSE(dense.structural);
  CHECK(dense.jacobian[0].all());
  CHECK(dense.hessian.all());
}
