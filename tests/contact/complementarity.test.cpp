// SPDX-License-Identifier: MIT
// The contact rows' own Hessians (narrow duals over q, the forces and slacks entering at most
// bilinearly) against the HessianJet AD of the same rows and against finite differences.

#include <catch2/catch.hpp>
#include <collo/contact/complementarity.hpp>
#include <collo/mechanics/lagrangian_system.hpp>
#include <random>

#include "../support/derivative_check.hpp"

namespace {

// A cart with a swinging leg whose tip meets the ground: f = [GRF_y, GRF_x+, GRF_x-]; the
// contact's slacks are its own block.
struct LeggedCart {
  static constexpr int nq = 2, nu = 1, nf = 3;
  static auto tip() {
    return [](const auto& c, auto& p) {
      using std::cos;
      using std::sin;
      p[0] = c[0] + 0.6 * sin(c[1]) + 0.1 * c[0] * c[1];
      p[1] = 0.5 - 0.6 * cos(c[1]);
    };
  }
  auto terms() const {
    using namespace collo::mechanics;
    return std::tuple{body<0>(2.0, 0.0,
                              [](const auto& c, auto& pose) {
                                pose.position << c[0], 0.5 + 0.0 * c[0];
                                pose.angle = 0.0 * c[0];
                              }),
                      body<0, 1>(1.0, 0.1,
                                 [](const auto& c, auto& pose) {
                                   using std::cos;
                                   using std::sin;
                                   pose.position << c[0] + 0.3 * sin(c[1]), 0.5 - 0.3 * cos(c[1]);
                                   pose.angle = c[1];
                                 }),
                      actuation<0, 1>({1.0}), point_force<1, 0, 0, 1>(tip()),
                      point_force<2, -1, 0, 1>(tip(), -1.0)};
  }
};

using Policy = collo::mechanics::LagrangianSystem<LeggedCart>;
using Slacks = collo::contact::Slacks<0>;
using Problem = collo::OptimalControlProblem<Policy, Slacks>;

auto foot() { return collo::contact::point<0, 0, 1>(LeggedCart::tip(), {0, 1, 2}); }

Problem make_problem(int K) {
  Problem problem(Policy{}, collo::radau_iia(K), collo::Mesh::variable(4, 1.0));
  problem.guess_linear(Eigen::Vector4d(0.1, 0.4, 0.5, -0.3), Eigen::Vector4d(0.6, -0.2, 0.2, 0.8));
  return problem;
}

// The same rows without their weighted_hessian: the problem differentiates them with
// HessianJet over every read.
template <class Rows>
auto ad_only(Rows rows) {
  return [rows](const auto&... values) { return rows(values...); };
}

// Dense Hessians of the Lagrangian of two NLPs at one random point and multipliers.
double largest_difference(collo::nlp::SparseNlp& a, collo::nlp::SparseNlp& b, unsigned seed,
                          double& scale) {
  REQUIRE(a.variables() == b.variables());
  REQUIRE(a.constraints() == b.constraints());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  Eigen::VectorXd x = a.initial_guess();
  for (int i = 0; i < x.size(); ++i) x[i] += 0.5 * unit(rng);
  Eigen::VectorXd lambda(a.constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
  const auto da = collo_test::dense_derivatives(a, x, 0.7, lambda);
  const auto db = collo_test::dense_derivatives(b, x, 0.7, lambda);
  scale = db.hessian.cwiseAbs().maxCoeff();
  return (da.hessian - db.hessian).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("complementarity rows: their own Hessian equals AD and finite differences",
          "[contact][derivatives]") {
  const int K = GENERATE(1, 2);
  CAPTURE(K);
  collo::contact::Options options;
  options.max_penalty = 0.3;  // large enough that the penalty terms show in the differences
  Problem structured = make_problem(K);
  collo::contact::add_complementarity(structured, options, foot());
  auto nlp = collo::transcribe_nlp(structured);
  collo_test::check_derivatives(nlp, 41u + K);

  Problem ad = make_problem(K);
  const collo::contact::detail::ComplementarityRows<decltype(foot())> rows{foot(), options.friction,
                                                                           options.max_penalty};
  const double inf = std::numeric_limits<double>::infinity();
  ad.add_path_constraint(collo::contact::detail::complementarity_reads(foot()), ad_only(rows),
                         collo::Vector<double, 7>::Constant(-inf),
                         collo::Vector<double, 7>::Constant(inf));
  double scale = 0;
  auto ad_nlp = collo::transcribe_nlp(ad);
  CHECK(largest_difference(nlp, ad_nlp, 5u + K, scale) < 1e-12 * (1 + scale));
  CHECK(scale > 0.1);
}

TEST_CASE("stance rows: their own Hessian equals AD and finite differences",
          "[contact][derivatives]") {
  const int K = GENERATE(1, 2);
  CAPTURE(K);
  const collo::contact::Options options;
  const collo::contact::Schedule stance_throughout{false, true, true, true, true};
  Problem structured = make_problem(K);
  collo::contact::add_scheduled_contact(structured, options, foot(), stance_throughout);
  auto nlp = collo::transcribe_nlp(structured);
  collo_test::check_derivatives(nlp, 43u + K);

  Problem ad = make_problem(K);
  using namespace collo::var;
  for (int i = 0; i < 3; ++i) ad.bound(f(i), 0.0, options.max_force);
  for (const collo::Variable& v : Slacks::all()) ad.bound(v, 0.0, 0.0);
  const collo::contact::detail::StanceRows<decltype(foot())> rows{foot(), options.friction};
  const double inf = std::numeric_limits<double>::infinity();
  ad.add_path_constraint(collo::reads(q(0), q(1), qd(0), qd(1), f(0), f(1), f(2)), ad_only(rows),
                         collo::Vector<double, 3>(0, 0, 0), collo::Vector<double, 3>(0, 0, inf));
  double scale = 0;
  auto ad_nlp = collo::transcribe_nlp(ad);
  CHECK(largest_difference(nlp, ad_nlp, 7u + K, scale) < 1e-12 * (1 + scale));
  CHECK(scale > 0.1);
}
