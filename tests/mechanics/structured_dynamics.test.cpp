// SPDX-License-Identifier: MIT
// The term-by-term derivatives of a Lagrangian model's dynamics equal those of the whole-point AD
// path, and both equal finite differences.

#include <catch2/catch.hpp>
#include <collo/mechanics/lagrangian_system.hpp>
#include <random>

#include <collo/collo.hpp>

#include "../support/arm.hpp"
#include "../support/local_function_check.hpp"

namespace {

using collo_test::Arm;

// The same system with its terms hidden, so the transcription takes the whole-point AD path.
struct OpaqueArm {
  static constexpr int nq = 3, nu = 2, nf = 2;
  collo::mechanics::LagrangianSystem<Arm> system;
  template <class T>
  void residual(const collo::Vector<T, 3>& q, const collo::Vector<T, 3>& qd,
                const collo::Vector<T, 3>& qdd, const collo::Vector<T, 2>& u,
                const collo::Vector<T, 2>& f, collo::Vector<T, 3>& r) const {
    system.residual(q, qd, qdd, u, f, r);
  }
};

template <class Policy>
collo::nlp::SparseNlp make_nlp(int K) {
  collo::OptimalControlProblem<Policy> problem(Policy{}, collo::radau_iia(K),
                                               collo::Mesh::variable(3, 1.0));
  problem.guess_linear(Eigen::VectorXd::LinSpaced(6, 0.1, 0.6),
                       Eigen::VectorXd::LinSpaced(6, -0.4, 0.9));
  return collo::transcribe_nlp(problem);
}

Eigen::MatrixXd dense_jacobian(collo::nlp::SparseNlp& nlp, const Eigen::VectorXd& x) {
  Eigen::VectorXd v(nlp.jacobian_pattern().size());
  nlp.jacobian_values(x.data(), v.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nlp.constraints(), nlp.variables());
  for (int e = 0; e < v.size(); ++e)
    J(nlp.jacobian_pattern().rows[e], nlp.jacobian_pattern().cols[e]) += v[e];
  return J;
}

Eigen::MatrixXd dense_hessian(collo::nlp::SparseNlp& nlp, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& lambda) {
  Eigen::VectorXd v(nlp.hessian_pattern().size());
  nlp.hessian_values(x.data(), 1.0, lambda.data(), v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nlp.variables(), nlp.variables());
  for (int e = 0; e < v.size(); ++e) {
    const int i = nlp.hessian_pattern().rows[e], j = nlp.hessian_pattern().cols[e];
    H(i, j) += v[e];
    if (i != j) H(j, i) += v[e];
  }
  return H;
}

}  // namespace

TEST_CASE("termwise dynamics derivatives equal whole-point AD and finite differences",
          "[mechanics][structured][derivatives]") {
  STATIC_REQUIRE(collo::ProvidesDynamicsRows<collo::mechanics::LagrangianSystem<Arm>>);
  STATIC_REQUIRE_FALSE(collo::ProvidesDynamicsRows<OpaqueArm>);
  const int K = GENERATE(1, 2, 3);
  CAPTURE(K);
  auto structured = make_nlp<collo::mechanics::LagrangianSystem<Arm>>(K);
  auto opaque = make_nlp<OpaqueArm>(K);
  REQUIRE(structured.variables() == opaque.variables());
  REQUIRE(structured.constraints() == opaque.constraints());

  std::mt19937 rng(7 + K);
  std::uniform_real_distribution<double> unit(-1, 1);
  Eigen::VectorXd x = structured.initial_guess();
  for (int i = 0; i < x.size(); ++i) x[i] += 0.5 * unit(rng);
  for (int i = 0; i < x.size(); ++i)
    x[i] = std::clamp(x[i], structured.variable_lower()[i], structured.variable_upper()[i]);
  Eigen::VectorXd lambda(structured.constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);

  Eigen::VectorXd gs(structured.constraints()), go(opaque.constraints());
  structured.constraint_values(x.data(), gs.data());
  opaque.constraint_values(x.data(), go.data());
  CHECK((gs - go).cwiseAbs().maxCoeff() < 1e-12);

  const Eigen::MatrixXd Js = dense_jacobian(structured, x), Jo = dense_jacobian(opaque, x);
  CHECK((Js - Jo).cwiseAbs().maxCoeff() < 1e-10);
  const Eigen::MatrixXd Hs = dense_hessian(structured, x, lambda);
  const Eigen::MatrixXd Ho = dense_hessian(opaque, x, lambda);
  CHECK((Hs - Ho).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(Hs.norm() > 1.0);

  // And against central differences of the constraint values.
  const double h = 1e-6;
  double worst = 0;
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    Eigen::VectorXd gp(gs.size()), gm(gs.size());
    structured.constraint_values(xp.data(), gp.data());
    structured.constraint_values(xm.data(), gm.data());
    worst = std::max(worst, ((gp - gm) / (2 * h) - Js.col(j)).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-6);
  // Both patterns are the exact ones (each local function run on structures): the same entries.
  CHECK(structured.jacobian_pattern().size() == opaque.jacobian_pattern().size());
  CHECK(structured.hessian_pattern().size() == opaque.hessian_pattern().size());
}

TEST_CASE("the bodies' motion shared by the Jacobian and the Hessian never goes stale",
          "[mechanics][structured][derivatives]") {
  // The dynamics keep each body's motion from one call for the next at the same point: a call
  // at another point must recompute it, whichever of the two comes first.
  using Policy = collo::mechanics::LagrangianSystem<Arm>;
  auto reused = make_nlp<Policy>(2);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(-1, 1);
  const auto near_guess = [&] {
    Eigen::VectorXd x = reused.initial_guess();
    for (int i = 0; i < x.size(); ++i) x[i] += 0.5 * unit(rng);
    return x;
  };
  const Eigen::VectorXd x1 = near_guess(), x2 = near_guess();
  Eigen::VectorXd lambda(reused.constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
  const auto fresh_jacobian = [&](const Eigen::VectorXd& x) {
    auto fresh = make_nlp<Policy>(2);
    return dense_jacobian(fresh, x);
  };
  const auto fresh_hessian = [&](const Eigen::VectorXd& x) {
    auto fresh = make_nlp<Policy>(2);
    return dense_hessian(fresh, x, lambda);
  };
  // Jacobian at x1, then Hessian at x2, then both again at x1 in the other order.
  CHECK((dense_jacobian(reused, x1) - fresh_jacobian(x1)).cwiseAbs().maxCoeff() == 0.0);
  const Eigen::MatrixXd H2 = dense_hessian(reused, x2, lambda);
  CHECK((H2 - fresh_hessian(x2)).cwiseAbs().maxCoeff() == 0.0);
  CHECK((H2 - fresh_hessian(x1)).cwiseAbs().maxCoeff() > 1e-3);
  CHECK((dense_hessian(reused, x1, lambda) - fresh_hessian(x1)).cwiseAbs().maxCoeff() == 0.0);
  CHECK((dense_jacobian(reused, x2) - fresh_jacobian(x2)).cwiseAbs().maxCoeff() == 0.0);
}

namespace {

// Every piece of a term against AD and AD against central differences (the one local-function
// checker); the Hessian's entries (i, j) with i >= zero_row and zero_column <= j <= i must be
// zero: inputs that enter linearly (a body's qdd, a point force's forces).
template <class Term>
void check_term_derivatives(const Term& term, unsigned seed, int zero_row, int zero_column) {
  constexpr int W = Term::inputs, R = Term::rows;
  STATIC_REQUIRE(collo::nlp::HasJacobian<Term, W, R>);
  STATIC_REQUIRE(collo::nlp::HasWeightedHessian<Term, W, R>);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::array<double, W> z;
  for (double& v : z) v = unit(rng);
  std::array<double, R> w;
  for (double& v : w) v = unit(rng);
  const auto pieces = collo_test::check_local_function<W, R>(term, z, 0.0, w);
  CHECK(pieces.largest_jacobian > 0.1);
  CHECK(pieces.largest_hessian > 0.1);
  using H = collo::HessianJet<W>;
  for (int i = zero_row; i < W; ++i)
    for (int j = zero_column; j <= i; ++j) CHECK(pieces.hessian[H::index(i, j)] == 0.0);
}

}  // namespace

TEST_CASE("a body's Jacobian and Hessian from q-derivatives equal the full-width ones",
          "[mechanics][structured][derivatives]") {
  using namespace collo::mechanics;
  // Three coordinates, a pose nonlinear in each, and an angle: every block of the Hessian of
  // sum_i w_i r_i (q q, qd q, qd qd, qdd q) is nonzero; qdd qd and qdd qdd are zero (linear in
  // qdd).
  const auto link = body<0, 1, 2>(0.7, 0.02, [](const auto& c, auto& pose) {
    using std::cos;
    using std::sin;
    pose.position << c[0] + 0.8 * sin(c[1]) + 0.25 * sin(c[2]) * c[0],
        -0.8 * cos(c[1]) - 0.25 * cos(c[2] + c[1]);
    pose.angle = c[2] + 0.3 * sin(c[1]);
  });
  check_term_derivatives(link, 11, 6, 3);
}

TEST_CASE("a point force's Jacobian and Hessian from q-derivatives equal the full-width ones",
          "[mechanics][structured][derivatives]") {
  using namespace collo::mechanics;
  const auto tip = [](const auto& c, auto& p) {
    using std::cos;
    using std::sin;
    p << c[0] + 0.8 * sin(c[1]) + 0.5 * sin(c[2]) * c[0], -0.8 * cos(c[1]) - 0.5 * cos(c[2] + c[1]);
  };
  SECTION("both components") {
    check_term_derivatives(point_force<0, 1, 0, 1, 2>(tip, 1.7), 3, 3, 3);
  }
  SECTION("x only, as a reaction") {
    check_term_derivatives(point_force<1, -1, 0, 1, 2>(tip, -1.0), 5, 3, 3);
  }
  SECTION("y only") { check_term_derivatives(point_force<-1, 0, 0, 1, 2>(tip), 9, 3, 3); }
}
