// SPDX-License-Identifier: MIT
// nlp::SparseNlp: the row layout of its components, the bounds, one shared Hessian pattern and
// the sums it forms.

#include <catch2/catch.hpp>
#include <collo/error.hpp>
#include <collo/nlp/ad_block_set.hpp>
#include <collo/nlp/sparse_nlp.hpp>

namespace {

using collo::Vector;

// g = x_a * x_b, with bounds [lo, hi].
auto product_rows(int a, int b, double lo, double hi) {
  auto f = [](const auto& z, double, auto& out) { out[0] = z[0] * z[1]; };
  auto set = std::make_unique<collo::nlp::AdBlockSet<2, 1, decltype(f)>>(f, Vector<double, 1>(lo),
                                                                         Vector<double, 1>(hi));
  collo::nlp::BlockInputs<2> in;
  in.variable = {a, b};
  set->add(in);
  return set;
}

collo::nlp::SparseNlp make() {
  collo::nlp::SparseNlp nlp(3);
  nlp.add(product_rows(0, 1, -1, 1), "first");
  auto cost = [](const auto& z, double p, auto& out) { out[0] = p * z[0] * z[1]; };
  auto costs = std::make_unique<collo::nlp::AdBlockSet<2, 1, decltype(cost)>>(
      collo::nlp::AdBlockSet<2, 1, decltype(cost)>::cost(cost));
  collo::nlp::BlockInputs<2> in;
  in.variable = {1, 0};  // the same pair as "first", in the other order
  in.parameter = 3.0;
  costs->add(in);
  nlp.add(std::move(costs), "cost");
  nlp.add(product_rows(2, 1, 0, 5), "second");
  nlp.finalize();
  return nlp;
}

}  // namespace

TEST_CASE("a sparse NLP lays its components' rows out in order, with their bounds", "[nlp]") {
  auto nlp = make();
  REQUIRE(nlp.variables() == 3);
  REQUIRE(nlp.constraints() == 2);  // the cost has no rows
  CHECK(nlp.constraint_lower()[0] == -1);
  CHECK(nlp.constraint_upper()[0] == 1);
  CHECK(nlp.constraint_lower()[1] == 0);
  CHECK(nlp.constraint_upper()[1] == 5);
  CHECK(nlp.describe_row(0) == "first, row 0 of 1");
  CHECK(nlp.describe_row(1) == "second, row 0 of 1");
  const auto& j = nlp.jacobian_pattern();
  REQUIRE(j.size() == 4);
  CHECK(j.rows == std::vector<int>{0, 0, 1, 1});
  CHECK(j.cols == std::vector<int>{0, 1, 2, 1});
  CHECK(nlp.variable_lower()[0] == -collo::nlp::SparseNlp::kInfinity);

  const double x[] = {2.0, -3.0, 0.5};
  Eigen::Vector2d g;
  nlp.constraint_values(x, g.data());
  CHECK(g[0] == -6.0);
  CHECK(g[1] == -1.5);
  CHECK(nlp.objective(x) == 3.0 * -3.0 * 2.0);
  double grad[3] = {7, 7, 7};  // overwritten, not added to
  nlp.gradient(x, grad);
  CHECK(grad[0] == 3.0 * -3.0);
  CHECK(grad[1] == 3.0 * 2.0);
  CHECK(grad[2] == 0.0);
  Eigen::Vector4d jv;
  nlp.jacobian_values(x, jv.data());
  CHECK(jv[0] == -3.0);
  CHECK(jv[1] == 2.0);
  CHECK(jv[2] == -3.0);
  CHECK(jv[3] == 0.5);
}

TEST_CASE("a sparse NLP's components share one Hessian pattern", "[nlp]") {
  auto nlp = make();
  const auto& h = nlp.hessian_pattern();
  // Pairs: (1,0) from "first" and the cost (shared), (2,1) from "second"; the products' diagonals
  // are structurally zero (nlp/local_pattern.hpp) and not registered.
  REQUIRE(h.size() == 2);
  for (int e = 0; e < h.size(); ++e) CHECK(h.rows[e] >= h.cols[e]);
  const double x[] = {2.0, -3.0, 0.5}, lambda[] = {0.5, -2.0};
  std::vector<double> values(h.size(), 99.0);  // overwritten, not added to
  nlp.hessian_values(x, 0.25, lambda, values.data());
  for (int e = 0; e < h.size(); ++e) {
    const int i = h.rows[e], k = h.cols[e];
    double expected = 0;
    if (i == 1 && k == 0) expected = lambda[0] + 0.25 * 3.0;  // first and the cost, summed
    if (i == 2 && k == 1) expected = lambda[1];
    CHECK(values[e] == expected);
  }
  CHECK(nlp.stats().hessian_calls == 1);
}

TEST_CASE("a sparse NLP is finalised exactly once", "[nlp]") {
  auto nlp = make();
  CHECK(nlp.finalized());
  CHECK_THROWS_AS(nlp.finalize(), collo::Error);
  CHECK_THROWS_AS(nlp.add(product_rows(0, 1, 0, 0)), collo::Error);
}
