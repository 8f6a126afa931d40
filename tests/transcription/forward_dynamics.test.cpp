// SPDX-License-Identifier: MIT
// The differential (forward-dynamics) formulation of second-order policies
// (transcription/forward_dynamics_defects.hpp, model/forward_dynamics.hpp): qdd against the closed
// form and the residual, its NLP's derivatives against finite differences, its sizes and sparsity,
// its defects against qdd evaluated by hand, and the refusal of qdd handles.

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>
#include <cmath>

#include "../../examples/cartpendulum/cartpendulum_model.hpp"
#include "../support/derivative_check.hpp"
#include "../support/error_matchers.hpp"
#include "../support/mesh_kinds.hpp"
#include "../support/test_policies.hpp"

using collo_test::mesh_of_kind;

namespace {

using ArmProblem = collo::OptimalControlProblem<collo_test::ForcedArm>;

ArmProblem arm_problem(int K, collo::Mesh mesh, collo::Formulation formulation) {
  ArmProblem problem(collo_test::ForcedArm{}, collo::radau_iia(K), std::move(mesh), formulation);
  problem.fix_initial_state(Eigen::Vector4d(0.1, -0.2, 0.0, 0.0));
  problem.add_cost(collo::ControlEffort(1.0));
  problem.add_cost(collo::IntegralCost(collo::reads(collo::var::f(0), collo::var::qd(1)),
                                       [](const auto& f, const auto& w) { return f * f * w; }));
  problem.bound(collo::var::f(0), -3.0, 3.0);
  problem.guess_linear(Eigen::Vector4d(0.1, -0.2, 0.3, 0.4), Eigen::Vector4d(1.0, 0.5, -0.5, 0.2));
  return problem;
}

template <int n>
using ChainProblem = cartpendulum::Problem<n>;

}  // namespace

TEST_CASE("forward_dynamics solves the residual for qdd", "[transcription][forward_dynamics]") {
  // The two-link arm: r(q, qd, qdd, u, f) = 0 at the computed qdd, for a few states.
  const collo_test::ForcedArm arm;
  for (int trial = 0; trial < 5; ++trial) {
    const collo::Vector<double, 2> q(0.3 * trial - 0.5, 1.1 - 0.4 * trial);
    const collo::Vector<double, 2> qd(0.7 - 0.2 * trial, 0.1 * trial);
    const collo::Vector<double, 1> u(1.5 - trial), f(0.4 * trial);
    collo::Vector<double, 2> qdd, r;
    collo::forward_dynamics<double>(arm, q, qd, u, f, qdd);
    arm.residual(q, qd, qdd, u, f, r);
    CHECK(r.cwiseAbs().maxCoeff() < 1e-12);
    CHECK(qdd.norm() > 0.1);
  }
  // A chain of three rods on a cart (a LagrangianSystem): qdd = -M^{-1} bias, with M and bias
  // from the system's own mass_matrix and bias and Eigen's LLT.
  const cartpendulum::System<3> chain;
  const collo::Vector<double, 4> q(0.2, 0.5, -1.0, 2.5), qd(-0.3, 1.0, 0.4, -2.0);
  const collo::Vector<double, 1> u(7.0);
  const collo::Vector<double, 0> f;
  collo::Vector<double, 4> qdd;
  collo::forward_dynamics<double>(chain, q, qd, u, f, qdd);
  const Eigen::Matrix4d M = chain.mass_matrix(q);
  const collo::Vector<double, 4> expected = M.llt().solve(-chain.bias(q, qd, u, f));
  CHECK((qdd - expected).cwiseAbs().maxCoeff() < 1e-10 * (1 + expected.norm()));
}

TEST_CASE("forward_dynamics runs on Jet and HessianJet with the derivatives of qdd",
          "[transcription][forward_dynamics][ad]") {
  // The arm's qdd in z = (q, qd, u, f): value, gradient and Hessian against central differences
  // of the double evaluation.
  const collo_test::ForcedArm arm;
  constexpr int nz = 6;
  const std::array<double, nz> z0{0.4, -0.7, 0.9, -0.3, 1.2, 0.6};
  const auto qdd_at = [&](const std::array<double, nz>& z) {
    collo::Vector<double, 2> q(z[0], z[1]), qd(z[2], z[3]), qdd;
    collo::Vector<double, 1> u(z[4]), f(z[5]);
    collo::forward_dynamics<double>(arm, q, qd, u, f, qdd);
    return qdd;
  };
  using J = collo::Jet<double, nz>;
  using H = collo::HessianJet<nz>;
  collo::Vector<J, 2> qj(J(z0[0], 0), J(z0[1], 1)), qdj(J(z0[2], 2), J(z0[3], 3)), aj;
  collo::Vector<J, 1> uj(J(z0[4], 4)), fj(J(z0[5], 5));
  collo::forward_dynamics<J>(arm, qj, qdj, uj, fj, aj);
  collo::Vector<H, 2> qh(H(z0[0], 0), H(z0[1], 1)), qdh(H(z0[2], 2), H(z0[3], 3)), ah;
  collo::Vector<H, 1> uh(H(z0[4], 4)), fh(H(z0[5], 5));
  collo::forward_dynamics<H>(arm, qh, qdh, uh, fh, ah);
  const collo::Vector<double, 2> a0 = qdd_at(z0);
  const double step = 1e-5;
  for (int k = 0; k < 2; ++k) {
    CHECK(aj[k].a == Approx(a0[k]).epsilon(1e-14));
    CHECK(ah[k].a == Approx(a0[k]).epsilon(1e-14));
  }
  for (int c = 0; c < nz; ++c) {
    std::array<double, nz> zp = z0, zm = z0;
    zp[c] += step;
    zm[c] -= step;
    const collo::Vector<double, 2> fd = (qdd_at(zp) - qdd_at(zm)) / (2 * step);
    for (int k = 0; k < 2; ++k) {
      CHECK(aj[k].v[c] == Approx(fd[k]).margin(1e-7));
      CHECK(ah[k].g[c] == Approx(fd[k]).margin(1e-7));
    }
    for (int d = 0; d <= c; ++d) {
      std::array<double, nz> pp = z0, pm = z0, mp = z0, mm = z0;
      pp[c] += step, pp[d] += step;
      pm[c] += step, pm[d] -= step;
      mp[c] -= step, mp[d] += step;
      mm[c] -= step, mm[d] -= step;
      const collo::Vector<double, 2> fdh =
          (qdd_at(pp) - qdd_at(pm) - qdd_at(mp) + qdd_at(mm)) / (4 * step * step);
      for (int k = 0; k < 2; ++k) CHECK(ah[k].hessian(c, d) == Approx(fdh[k]).margin(1e-4));
    }
  }
}

TEST_CASE("cholesky_solve matches Eigen on a symmetric positive definite matrix",
          "[transcription][forward_dynamics]") {
  Eigen::Matrix3d A;
  A << 4, 1, -2, 0.5, 3, 0.2, 0.1, -1, 2;
  Eigen::Matrix3d M = A * A.transpose() + Eigen::Matrix3d::Identity();
  const collo::Vector<double, 3> b(1.0, -2.0, 0.5);
  const collo::Vector<double, 3> expected = M.llt().solve(b);
  collo::Vector<double, 3> x = b;
  Eigen::Matrix3d work = M;
  work.triangularView<Eigen::StrictlyUpper>().setConstant(1e300);  // the upper triangle unread
  collo::cholesky_solve<double, 3>(work, x);
  CHECK((x - expected).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("forward-dynamics NLP derivatives match finite differences",
          "[transcription][derivatives][forward_dynamics]") {
  const int K = GENERATE(1, 2, 3);
  const int kind = GENERATE(0, 1, 2);
  CAPTURE(K, kind);
  ArmProblem problem = arm_problem(K, mesh_of_kind(kind, 3, 1.5), collo::Formulation::differential);
  problem.add_path_constraint<1>(
      [](const auto& p, auto& g) { g[0] = p.q[0] * sin(p.qd[1]) + p.u[0] * p.f[0]; },
      Eigen::Matrix<double, 1, 1>(-5), Eigen::Matrix<double, 1, 1>(5));
  collo_test::check_derivatives(collo::transcribe_nlp(problem), 31u * K + kind);
}

TEST_CASE("forward-dynamics derivatives of a Lagrangian chain match finite differences",
          "[transcription][derivatives][forward_dynamics]") {
  const int kind = GENERATE(0, 1);
  CAPTURE(kind);
  ChainProblem<2> problem(cartpendulum::System<2>{}, collo::radau_iia(2),
                          mesh_of_kind(kind, 3, 2.0), collo::Formulation::differential);
  problem.add_cost(collo::ControlEffort(1.0));
  problem.guess_linear(cartpendulum::hanging<2>(0.0) + Eigen::VectorXd::Constant(6, 0.3),
                       cartpendulum::upright<2>(1.0));
  collo_test::check_derivatives(collo::transcribe_nlp(problem), 7u + kind);
}

TEST_CASE("the forward-dynamics form holds no qdd variables and no residual rows",
          "[transcription][layout][forward_dynamics]") {
  const int K = GENERATE(1, 2, 3);
  const int N = 5;
  CAPTURE(K);
  const ArmProblem differential =
      arm_problem(K, collo::Mesh::variable(N, 1.5), collo::Formulation::differential);
  const ArmProblem lifted =
      arm_problem(K, collo::Mesh::variable(N, 1.5), collo::Formulation::lifted);
  CHECK(differential.formulation() == collo::Formulation::differential);
  const auto nlp = collo::transcribe_nlp(differential);
  // x = [q, qd] at N K + 1 points, u and f at N K points, N step variables.
  CHECK(nlp.variables() == 4 * (N * K + 1) + 2 * N * K + N);
  CHECK(collo::transcribe_nlp(lifted).variables() == nlp.variables() + 2 * N * K);
  // The defects (4 per collocation point), one integral cost has no rows.
  CHECK(nlp.constraints() == 4 * N * K);
  CHECK(collo::transcribe_nlp(lifted).constraints() == nlp.constraints() + 2 * N * K);
}

TEST_CASE("the forward-dynamics defects are q_p - q_0 - h sum A qd and qd_p - qd_0 - h sum A qdd",
          "[transcription][forward_dynamics]") {
  const int K = 3, N = 2;
  const double T = 1.2;
  ArmProblem problem(collo_test::ForcedArm{}, collo::radau_iia(K), collo::Mesh::fixed(N, T),
                     collo::Formulation::differential);
  const collo::VariableLayout layout = collo::transcribe(problem).layout();
  Eigen::VectorXd z(layout.variables());
  for (int i = 0; i < z.size(); ++i) z[i] = std::sin(1.0 + 0.7 * i);
  problem.set_guess(z);
  auto nlp = collo::transcribe_nlp(problem);
  Eigen::VectorXd g(nlp.constraints());
  nlp.constraint_values(z.data(), g.data());
  const collo::ButcherTableau tableau = collo::radau_iia(K);
  const collo_test::ForcedArm arm;
  const auto state = [&](int k) {
    Eigen::Vector4d x;
    for (int i = 0; i < 4; ++i) x[i] = z[layout.state(k, i)];
    return x;
  };
  const double h = T / N;
  for (int n = 0; n < N; ++n)
    for (int p = 1; p <= K; ++p) {
      Eigen::Vector4d expected = state(layout.point(n, p)) - state(layout.point(n, 0));
      for (int j = 1; j <= K; ++j) {
        const int k = layout.point(n, j);
        const Eigen::Vector4d x = state(k);
        const collo::Vector<double, 1> u(z[problem.variable(collo::var::u(0), k)]);
        const collo::Vector<double, 1> f(z[problem.variable(collo::var::f(0), k)]);
        collo::Vector<double, 2> qdd;
        collo::forward_dynamics<double>(arm, collo::Vector<double, 2>(x.head<2>()),
                                        collo::Vector<double, 2>(x.tail<2>()), u, f, qdd);
        Eigen::Vector4d xdot;
        xdot << x.tail<2>(), qdd;
        expected -= h * tableau.A(p - 1, j - 1) * xdot;
      }
      for (int i = 0; i < 4; ++i) CHECK(g[((n * K) + p - 1) * 4 + i] == Approx(expected[i]));
    }
}

TEST_CASE("the forward-dynamics Jacobian leaves out what qdd cannot depend on",
          "[transcription][forward_dynamics]") {
  // The cart's position x enters no term of the chain's equations of motion (translation
  // invariance), so no qd defect row reads x at a stage point; every one reads the angles.
  const int K = 2, N = 3;
  ChainProblem<2> problem(cartpendulum::System<2>{}, collo::radau_iia(K),
                          collo::Mesh::fixed(N, 2.0), collo::Formulation::differential);
  auto nlp = collo::transcribe_nlp(problem);
  const collo::VariableLayout layout = collo::transcribe(problem).layout();
  const auto& pattern = nlp.jacobian_pattern();
  for (int n = 0; n < N; ++n)
    for (int p = 1; p <= K; ++p)
      for (int i = 3; i < 6; ++i) {  // the qd rows of (n, p)
        const int row = ((n * K) + p - 1) * 6 + i;
        for (int j = 1; j <= K; ++j) {
          const int k = layout.point(n, j);
          bool reads_x = false, reads_angle = false;
          for (int e = 0; e < pattern.size(); ++e) {
            if (pattern.rows[e] != row) continue;
            reads_x = reads_x || pattern.cols[e] == layout.state(k, 0);
            reads_angle = reads_angle || pattern.cols[e] == layout.state(k, 1);
          }
          CHECK_FALSE(reads_x);
          CHECK(reads_angle);
        }
      }
}

TEST_CASE("qdd handles are refused in the forward-dynamics form, and name the lifted one",
          "[transcription][forward_dynamics][bad_input]") {
  using collo::var::qdd;
  using collo_test::MessageContains;
  ArmProblem problem = arm_problem(2, collo::Mesh::fixed(4, 1.0), collo::Formulation::differential);
  const MessageContains names_lifted("collo::Formulation::lifted");
  CHECK_THROWS_MATCHES(problem.bound(qdd(1), -1.0, 1.0), collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.bound(qdd(1), -1.0, 1.0), collo::Error,
                       MessageContains("is the acceleration qdd_1"));
  CHECK_THROWS_MATCHES(problem.fix(collo::var::rate(2), 0.0), collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.variable(qdd(0), 3), collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.add_path_constraint(
                           collo::reads(qdd(0)), [](const auto& a) { return a; }, -1.0, 1.0),
                       collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(problem.add_cost(collo::IntegralCost(collo::reads(qdd(1)),
                                                            [](const auto& a) { return a * a; })),
                       collo::Error, names_lifted);
  CHECK_THROWS_MATCHES(
      collo::bound_accelerations(problem, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)),
      collo::Error, names_lifted);
  // The lifted form holds them.
  ArmProblem lifted = arm_problem(2, collo::Mesh::fixed(4, 1.0), collo::Formulation::lifted);
  CHECK_NOTHROW(lifted.bound(qdd(1), -1.0, 1.0));
  CHECK(lifted.variable(qdd(0), 3) >= 0);
  // States, controls and forces are variables in both; a rate of q is qd, a state.
  CHECK(problem.variable(collo::var::rate(0), 3) == problem.variable(collo::var::qd(0), 3));
  CHECK(problem.variable(collo::var::f(0), 3) != problem.variable(collo::var::u(0), 3));
}

TEST_CASE("force bounds land on the forces in the forward-dynamics form",
          "[transcription][forward_dynamics]") {
  // bound_forces writes the f entries of every collocation point, which sit nq earlier in the
  // NLP vector than in the lifted form.
  ArmProblem problem = arm_problem(2, collo::Mesh::fixed(3, 1.0), collo::Formulation::differential);
  collo::bound_forces(problem, collo::Vector<double, 1>(-0.25), collo::Vector<double, 1>(0.5));
  problem.bound_controls(collo::Vector<double, 1>(-2.0), collo::Vector<double, 1>(3.0));
  const collo::nlp::SparseNlp nlp = collo::transcribe_nlp(problem);
  for (int k = 1; k < problem.grid().points(); ++k) {
    const int f = problem.variable(collo::var::f(0), k), u = problem.variable(collo::var::u(0), k);
    CHECK(nlp.variable_lower()[f] == -0.25);
    CHECK(nlp.variable_upper()[f] == 0.5);
    CHECK(nlp.variable_lower()[u] == -2.0);
    CHECK(nlp.variable_upper()[u] == 3.0);
  }
}
