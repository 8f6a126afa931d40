// SPDX-License-Identifier: MIT
// nlp::AdBlockSet: scatter of values, Jacobian, gradient and Hessian of its instances into the
// global arrays, row bounds, and the local-function protocol (AD unless the function brings its
// own Jacobian or weighted Hessian, a Cache per instance).

#include <catch2/catch.hpp>
#include <collo/nlp/ad_block_set.hpp>
#include <collo/nlp/sparse_nlp.hpp>

#include <cmath>

#include "../support/local_function_check.hpp"

namespace {

using collo::Vector;

// f(z) = [p z0 sin(z1) + z2^2, exp(z0) z1 z2]: every pair of inputs in the Hessian of w.f.
struct Smooth {
  template <class Z, class S>
  void operator()(const Z& z, double p, Vector<S, 2>& out) const {
    using std::exp;
    using std::sin;
    out[0] = p * z[0] * sin(z[1]) + z[2] * z[2];
    out[1] = exp(z[0]) * z[1] * z[2];
  }
};

// The same function with its own pieces, counting the calls; the Hessian is exact AD arithmetic
// on purpose so the test can ask for bitwise equality with the AD path.
struct SmoothWithPieces : Smooth {
  int* jacobian_calls;
  int* hessian_calls;
  void jacobian(const std::array<double, 3>& z, double p, std::array<double, 6>& J) const {
    ++*jacobian_calls;
    using J3 = collo::Jet<double, 3>;
    Vector<J3, 3> zj;
    for (int c = 0; c < 3; ++c) zj[c] = J3(z[c], c);
    Vector<J3, 2> out;
    (*this)(zj, p, out);
    for (int m = 0; m < 2; ++m)
      for (int c = 0; c < 3; ++c) J[m * 3 + c] = out[m].v[c];
  }
  void weighted_hessian(const std::array<double, 3>& z, double p, const std::array<double, 2>& w,
                        std::array<double, 6>& H) const {
    ++*hessian_calls;
    using H3 = collo::HessianJet<3>;
    Vector<H3, 3> zh;
    for (int c = 0; c < 3; ++c) zh[c] = H3(z[c], c);
    Vector<H3, 2> out;
    (*this)(zh, p, out);
    for (int i = 0; i < H3::kPairs; ++i) H[i] = w[0] * out[0].h[i] + w[1] * out[1].h[i];
  }
};

// A function whose pieces share work through a Cache: it records what it computed.
struct Cached : Smooth {
  struct Cache {
    collo::nlp::InputMemo<3, double> product;
  };
  double product(const std::array<double, 3>& z, Cache& cache) const {
    return cache.product.at(z, [&] {
      ++computed;
      return z[0] * z[1];
    });
  }
  static inline int computed = 0;
  void jacobian(const std::array<double, 3>& z, double p, std::array<double, 6>& J,
                Cache& cache) const {
    product(z, cache);
    std::array<double, 6> d;
    SmoothWithPieces{{}, &unused, &unused}.jacobian(z, p, d);
    J = d;
  }
  void weighted_hessian(const std::array<double, 3>& z, double p, const std::array<double, 2>& w,
                        std::array<double, 6>& H, Cache& cache) const {
    product(z, cache);
    SmoothWithPieces{{}, &unused, &unused}.weighted_hessian(z, p, w, H);
  }
  static inline int unused = 0;
};

template <class F>
collo::nlp::AdBlockSet<3, 2, F> three_instances(F f) {
  collo::nlp::AdBlockSet<3, 2, F> set(std::move(f), Vector<double, 2>(-1, 0),
                                      Vector<double, 2>(1, 2));
  // Instance 0 reads x0 x1 x2; instance 1 reads x2, a constant 0.5 and x0; instance 2 reads x1,
  // x2 and x0 again (so it shares every Hessian pair with instance 0).
  collo::nlp::BlockInputs<3> a, b, c;
  a.variable = {0, 1, 2};
  a.parameter = 1.5;
  b.variable = {2, -1, 0};
  b.constant = {0, 0.5, 0};
  b.parameter = -2.0;
  c.variable = {1, 2, 0};
  c.parameter = 0.25;
  set.add(a);
  set.add(b);
  set.add(c);
  return set;
}

const double x[] = {0.3, -0.7, 1.1};

std::array<double, 3> inputs(int instance) {
  switch (instance) {
    case 0:
      return {x[0], x[1], x[2]};
    case 1:
      return {x[2], 0.5, x[0]};
    default:
      return {x[1], x[2], x[0]};
  }
}
const int variable_of[3][3] = {{0, 1, 2}, {2, -1, 0}, {1, 2, 0}};
const double parameter_of[3] = {1.5, -2.0, 0.25};

}  // namespace

TEST_CASE("an AD block set scatters its instances' rows, entries and Hessian pairs", "[nlp]") {
  auto set = three_instances(Smooth{});
  REQUIRE(set.rows() == 6);
  CHECK_FALSE(set.is_cost());
  double lower[6], upper[6];
  set.row_bounds(lower, upper);
  for (int k = 0; k < 3; ++k) {
    CHECK(lower[2 * k] == -1);
    CHECK(upper[2 * k] == 1);
    CHECK(lower[2 * k + 1] == 0);
    CHECK(upper[2 * k + 1] == 2);
  }

  collo::nlp::JacobianPattern jacobian;
  jacobian.add(0, 0);  // an entry of an earlier component
  collo::nlp::HessianPattern hessian;
  set.structure(4, jacobian, hessian);
  // 3 + 2 + 3 active inputs, times 2 rows; rows from 4 on.
  REQUIRE(jacobian.size() == 1 + 16);
  // Instance 0 and 2 read the same three variables: 6 pairs; instance 1's pairs (2, 0) and its
  // diagonals are among them.
  CHECK(hessian.size() == 6);

  // Values at rows 4.., Jacobian entries at their (row, variable) and nothing for the constant.
  double g[10];
  std::fill(g, g + 10, -99.0);
  set.values(x, g);
  std::vector<double> values(jacobian.size(), -99.0);
  set.first_derivatives(x, values.data());
  CHECK(values[0] == -99.0);  // not its entry
  for (int k = 0; k < 3; ++k) {
    const auto z = inputs(k);
    Vector<double, 2> out;
    Smooth{}(Vector<double, 3>(z[0], z[1], z[2]), parameter_of[k], out);
    CHECK(g[4 + 2 * k] == out[0]);
    CHECK(g[4 + 2 * k + 1] == out[1]);
  }
  CHECK(g[3] == -99.0);
  for (int e = 1; e < jacobian.size(); ++e) {
    const int row = jacobian.rows[e] - 4, k = row / 2, m = row % 2;
    int slot = -1;
    for (int s = 0; s < 3; ++s)
      if (variable_of[k][s] == jacobian.cols[e]) slot = s;
    REQUIRE(slot >= 0);
    const auto ad = collo_test::detail::ad_jacobian<3, 2>(Smooth{}, inputs(k), parameter_of[k]);
    CHECK(values[e] == ad[m * 3 + slot]);
  }

  // The Hessian: each pair's value is the sum over the instances that touch it.
  const double lambda[10] = {0, 0, 0, 0, 0.4, -1.3, 0.8, 0.6, -0.2, 1.7};
  std::vector<double> h(hessian.size(), 0.0);
  set.add_hessian(x, 1.0, lambda, h.data());
  std::vector<double> expected(hessian.size(), 0.0);
  for (int k = 0; k < 3; ++k) {
    const auto packed = collo_test::detail::ad_hessian<3, 2>(
        Smooth{}, inputs(k), parameter_of[k], {lambda[4 + 2 * k], lambda[5 + 2 * k]});
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) {
        const int va = variable_of[k][a], vb = variable_of[k][b];
        if (va < 0 || vb < 0) continue;
        expected[hessian.position(va, vb)] += packed[collo::HessianJet<3>::index(a, b)];
      }
  }
  CHECK(hessian.size() == 6);  // the lookups above added nothing
  for (int e = 0; e < hessian.size(); ++e) CHECK(h[e] == Approx(expected[e]).epsilon(1e-14));
  // Zero multipliers skip an instance.
  std::vector<double> none(hessian.size(), 0.0);
  const double zero[10] = {};
  set.add_hessian(x, 1.0, zero, none.data());
  for (double v : none) CHECK(v == 0.0);
}

TEST_CASE("an AD cost block adds its gradient and sigma-weighted Hessian", "[nlp]") {
  auto f = [](const auto& z, double p, auto& out) { out[0] = p * z[0] * z[0] * z[1]; };
  auto set = collo::nlp::AdBlockSet<2, 1, decltype(f)>::cost(f);
  collo::nlp::BlockInputs<2> a, b;
  a.variable = {0, 1};
  a.parameter = 2.0;
  b.variable = {1, -1};
  b.constant = {0, 3.0};
  b.parameter = 0.5;
  set.add(a);
  set.add(b);
  CHECK(set.is_cost());
  CHECK(set.rows() == 0);
  collo::nlp::JacobianPattern jacobian;
  collo::nlp::HessianPattern hessian;
  set.structure(0, jacobian, hessian);
  CHECK(jacobian.size() == 0);
  const double x[] = {1.5, -2.0};
  double f_value = 1.0;
  set.values(x, &f_value);
  CHECK(f_value == Approx(1.0 + 2.0 * 1.5 * 1.5 * -2.0 + 0.5 * -2.0 * -2.0 * 3.0));
  double grad[2] = {10.0, 20.0};
  set.first_derivatives(x, grad);
  CHECK(grad[0] == Approx(10.0 + 2.0 * 2 * 1.5 * -2.0));
  CHECK(grad[1] == Approx(20.0 + 2.0 * 1.5 * 1.5 + 0.5 * 2 * -2.0 * 3.0));
  std::vector<double> h(hessian.size(), 0.0);
  set.add_hessian(x, 0.7, nullptr, h.data());
  CHECK(h[hessian.position(0, 0)] == Approx(0.7 * 2.0 * 2 * -2.0));
  CHECK(h[hessian.position(1, 0)] == Approx(0.7 * 2.0 * 2 * 1.5));
  CHECK(h[hessian.position(1, 1)] == Approx(0.7 * 0.5 * 2 * 3.0));
}

TEST_CASE("an AD block set uses a function's own Jacobian and weighted Hessian", "[nlp]") {
  int jacobian_calls = 0, hessian_calls = 0;
  STATIC_REQUIRE(collo::nlp::HasJacobian<SmoothWithPieces, 3, 2>);
  STATIC_REQUIRE(collo::nlp::HasWeightedHessian<SmoothWithPieces, 3, 2>);
  STATIC_REQUIRE_FALSE(collo::nlp::HasJacobian<Smooth, 3, 2>);
  STATIC_REQUIRE_FALSE(collo::nlp::HasWeightedHessian<Smooth, 3, 2>);
  auto own = three_instances(SmoothWithPieces{{}, &jacobian_calls, &hessian_calls});
  auto ad = three_instances(Smooth{});
  collo::nlp::JacobianPattern jo, ja;
  collo::nlp::HessianPattern ho, ha;
  own.structure(0, jo, ho);
  ad.structure(0, ja, ha);
  std::vector<double> vo(jo.size()), va(ja.size()), hvo(ho.size(), 0.0), hva(ha.size(), 0.0);
  own.first_derivatives(x, vo.data());
  ad.first_derivatives(x, va.data());
  CHECK(jacobian_calls == 3);
  CHECK(vo == va);  // the same arithmetic: bitwise
  const double lambda[6] = {0.4, -1.3, 0.8, 0.6, -0.2, 1.7};
  own.add_hessian(x, 1.0, lambda, hvo.data());
  ad.add_hessian(x, 1.0, lambda, hva.data());
  CHECK(hessian_calls == 3);
  CHECK(hvo == hva);
}

TEST_CASE("an AD block set keeps one cache per instance, in its own data", "[nlp]") {
  auto set = three_instances(Cached{});
  collo::nlp::JacobianPattern jacobian;
  collo::nlp::HessianPattern hessian;
  set.structure(0, jacobian, hessian);
  std::vector<double> v(jacobian.size()), h(hessian.size(), 0.0);
  const double lambda[6] = {0.4, -1.3, 0.8, 0.6, -0.2, 1.7};
  const double y[] = {0.3, -0.7, 1.2};
  Cached::computed = 0;
  set.first_derivatives(x, v.data());
  CHECK(Cached::computed == 3);  // once per instance
  set.add_hessian(x, 1.0, lambda, h.data());
  CHECK(Cached::computed == 3);  // the Hessian at the same inputs reuses them
  // A copy (what each NLP owns) keeps its own caches: evaluating it elsewhere leaves set's alone.
  auto copy = set;
  copy.first_derivatives(y, v.data());
  CHECK(Cached::computed == 6);
  set.add_hessian(x, 1.0, lambda, h.data());
  CHECK(Cached::computed == 6);
  // y changes only x2: instances reading it at slots 0 or 1 recompute; all three read x2.
  set.add_hessian(y, 1.0, lambda, h.data());
  CHECK(Cached::computed == 9);
  // And a changed input is never served from the cache: the results equal AD at y.
  auto ad = three_instances(Smooth{});
  collo::nlp::JacobianPattern ja;
  collo::nlp::HessianPattern ha;
  ad.structure(0, ja, ha);
  std::vector<double> va(ja.size());
  ad.first_derivatives(y, va.data());
  set.first_derivatives(y, v.data());
  CHECK(v == va);
  CHECK(Cached::computed == 9);
}

TEST_CASE("the local-function checker accepts correct pieces", "[nlp]") {
  int calls = 0;
  const std::array<double, 3> z{0.3, -0.7, 1.1};
  const auto ad = collo_test::check_local_function<3, 2>(Smooth{}, z, 1.5, {0.4, -1.3});
  const auto own = collo_test::check_local_function<3, 2>(SmoothWithPieces{{}, &calls, &calls}, z,
                                                          1.5, {0.4, -1.3});
  // Each piece once against AD, then through the engine: the Jacobian, the Hessian, and both for
  // the weighted gradient with the Hessian.
  CHECK(calls == 6);
  CHECK(own.jacobian == ad.jacobian);
  CHECK(own.hessian == ad.hessian);
  CHECK(ad.largest_hessian > 0.1);
  collo_test::check_local_function<3, 2>(Cached{}, z, 1.5, {0.4, -1.3});
}
