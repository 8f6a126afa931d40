// SPDX-License-Identifier: MIT
// The patterns every component registers its entries in.

#include <catch2/catch.hpp>
#include <collo/nlp/component.hpp>

TEST_CASE("a Jacobian pattern hands out consecutive positions, duplicates included", "[nlp]") {
  collo::nlp::JacobianPattern p;
  CHECK(p.add(3, 7) == 0);
  CHECK(p.add(0, 1) == 1);
  CHECK(p.add(3, 7) == 2);  // a component that needs one entry twice gets two (the NLP sums)
  REQUIRE(p.size() == 3);
  CHECK(p.rows == std::vector<int>{3, 0, 3});
  CHECK(p.cols == std::vector<int>{7, 1, 7});
}

TEST_CASE("a Hessian pattern keeps one lower-triangle entry per pair", "[nlp]") {
  collo::nlp::HessianPattern p;
  const int a = p.position(2, 5);  // upper triangle: stored as (5, 2)
  CHECK(a == 0);
  CHECK(p.position(5, 2) == a);
  CHECK(p.position(2, 5) == a);
  const int d = p.position(4, 4);
  CHECK(d == 1);
  CHECK(p.position(5, 3) == 2);
  REQUIRE(p.size() == 3);
  CHECK(p.rows == std::vector<int>{5, 4, 5});
  CHECK(p.cols == std::vector<int>{2, 4, 3});
  for (int e = 0; e < p.size(); ++e) CHECK(p.rows[e] >= p.cols[e]);
  // Large indices do not collide (the key packs both into 64 bits).
  const int big = p.position(1 << 20, 3);
  CHECK(p.position(3, 1 << 20) == big);
  CHECK(p.position(3, 1 << 19) != big);
}
