// SPDX-License-Identifier: MIT
// Every local-function type in collo, made by a factory and run through the one generic check
// (tests/support/local_function_check.hpp): its AD Jacobian and Hessian against central
// differences, its own pieces against AD, its pattern holding every nonzero, its cache against a
// fresh one, and the derivative engine's dispatch returning those pieces. A new local-function
// type belongs in the list at the end.

#include <catch2/catch.hpp>
#include <collo/collo.hpp>
#include <collo/contact/complementarity.hpp>
#include <collo/contact/penalty.hpp>
#include <collo/mechanics/lagrangian_system.hpp>
#include <random>
#include <tuple>

#include "../support/arm.hpp"
#include "../support/local_function_check.hpp"
#include "../support/test_policies.hpp"

namespace {

using collo_test::Arm;

// Inputs in [-1, 1] (offset by `shift` for functions that need them away from a kink), and
// weights, both from a fixed seed.
template <int W, int M>
struct Sample {
  std::array<double, W> z;
  std::array<double, M> w;
};
template <int W, int M>
Sample<W, M> sample(unsigned seed, double shift = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  Sample<W, M> s;
  for (double& v : s.z) v = unit(rng) + shift;
  for (double& v : s.w) v = unit(rng);
  return s;
}

// A mechanics term of the test arm, by its place in Arm::terms().
template <std::size_t I>
struct ArmTerm {
  using F = std::tuple_element_t<I, decltype(Arm{}.terms())>;
  static constexpr int W = F::inputs, M = F::rows;
  static F make() { return std::get<I>(Arm{}.terms()); }
  static double parameter() { return 0.0; }
  // The arm's base (term 0) is a point mass on a line, its row 2 qdd_0, and its spring (term 3) is
  // quadratic, its rows linear: both have no curvature.
  static constexpr bool nonlinear = I != 0 && I != 3 && F::nonlinear;
};

struct FrictionTerm {
  using F = decltype(collo::mechanics::friction<1>(1.0, 1.2, 0.3));
  static constexpr int W = F::inputs, M = F::rows;
  static F make() { return collo::mechanics::friction<1>(1.0, 1.2, 0.3); }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};

// A foot on a two-coordinate leg, for the contact rows.
inline auto leg_tip() {
  return [](const auto& c, auto& p) {
    using std::cos;
    using std::sin;
    p[0] = c[0] + 0.6 * sin(c[1]) + 0.1 * c[0] * c[1];
    p[1] = 0.5 - 0.6 * cos(c[1]);
  };
}
using Foot = decltype(collo::contact::point<0, 0, 1>(leg_tip(), {0, 1, 2}));
using PenaltyFoot = decltype(collo::contact::penalty_point<0, 0, 1>(leg_tip(), {0, 1}));

struct ComplementarityRowsFactory {
  using Rows = collo::contact::detail::ComplementarityRows<Foot>;
  static constexpr int W = Rows::W, M = Rows::M;
  using F = collo::detail::PointFunction<W, M, Rows>;
  static F make() {
    return F{Rows{collo::contact::point<0, 0, 1>(leg_tip(), {0, 1, 2}), 0.8, 1e-6}};
  }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};

struct StanceRowsFactory {
  using Rows = collo::contact::detail::StanceRows<Foot>;
  static constexpr int W = Rows::W, M = Rows::M;
  using F = collo::detail::PointFunction<W, M, Rows>;
  static F make() { return F{Rows{collo::contact::point<0, 0, 1>(leg_tip(), {0, 1, 2}), 0.8}}; }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};

struct PenaltyRowsFactory {
  using Rows = collo::contact::detail::PenaltyRows<PenaltyFoot>;
  static constexpr int W = 2 * 2 + 3, M = 3;
  using F = collo::detail::PointFunction<W, M, Rows>;
  static F make() {
    collo::contact::PenaltyOptions options;
    options.smoothing = 0.5;  // wide, so that central differences resolve the softplus
    options.slip_speed = 0.5;
    return F{Rows{collo::contact::penalty_point<0, 0, 1>(leg_tip(), {0, 1}), options}};
  }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};

// The user-facing wrappers, around small nonlinear functions.
inline auto product_of_reads() {
  return [](const auto& a, const auto& b, const auto& c) { return a * b * c + a * a; };
}
struct SumCostTermFactory {
  using F = collo::detail::SumCostTerm<3, decltype(product_of_reads())>;
  static constexpr int W = 3, M = 1;
  static F make() { return F{product_of_reads()}; }
  static double parameter() { return 0.7; }
  static constexpr bool nonlinear = true;
};
struct IntegralCostTermFactory {
  using F = collo::detail::IntegralCostTerm<3, decltype(product_of_reads())>;
  static constexpr int W = 4, M = 1;  // the reads and the step
  static F make() { return F{product_of_reads()}; }
  static double parameter() { return 0.3; }
  static constexpr bool nonlinear = true;
};
struct PathConstraintFactory {
  struct Rows {
    template <class T>
    collo::Vector<T, 2> operator()(const T& a, const T& b, const T& c) const {
      using std::sin;
      return collo::Vector<T, 2>(sin(a) * b, c * c - a);
    }
  };
  using F = collo::detail::PointFunction<3, 2, Rows>;
  static constexpr int W = 3, M = 2;
  static F make() { return F{Rows{}}; }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};
struct TerminalCostTermFactory {
  struct Phi {
    template <class Z>
    auto operator()(const Z& x) const {
      return x[0] * x[0] * x[1];
    }
  };
  using F = collo::detail::TerminalCostTerm<Phi>;
  static constexpr int W = 2, M = 1;
  static F make() { return F{Phi{}}; }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};
struct BoundaryFunctionFactory {
  struct B {
    template <class T, class Out>
    void operator()(const collo::Vector<T, 2>& x0, const collo::Vector<T, 2>& xN, Out& out) const {
      out[0] = x0[0] * xN[1] - x0[1];
    }
  };
  using F = collo::detail::BoundaryFunction<2, B>;
  static constexpr int W = 4, M = 1;
  static F make() { return F{B{}}; }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};
struct FirstOrderRatesFactory {
  struct Pendulum {
    static constexpr int nx = 2, nu = 1;
    template <class T>
    void dynamics(const collo::Vector<T, 2>& x, const collo::Vector<T, 1>& u,
                  collo::Vector<T, 2>& xdot) const {
      using std::sin;
      xdot[0] = x[1];
      xdot[1] = -9.81 * sin(x[0]) + u[0] * x[0];
    }
  };
  using F = collo::detail::FirstOrderRates<Pendulum>;
  static constexpr int W = 3, M = 2;
  static F make() { return F{Pendulum{}}; }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};
struct ResidualFunctionFactory {
  using Layout = collo::PointLayout<collo_test::ForcedArm>;
  using F = collo::detail::ResidualFunction<Layout, collo_test::ForcedArm>;
  static constexpr int W = Layout::nx + Layout::nw - Layout::na, M = Layout::nr;
  static F make() { return F{collo_test::ForcedArm{}}; }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};
struct WholePointFunctionFactory {
  using Layout = collo::PointLayout<collo_test::ForcedArm>;
  struct G {
    template <class View, class Out>
    void operator()(const View& p, Out& out) const {
      out[0] = p.q[0] * p.qd[1] + p.u[0] * p.f[0];
    }
  };
  using F = collo::detail::WholePointFunction<Layout, G>;
  static constexpr int W = Layout::nx + Layout::nw, M = 1;
  static F make() { return F{G{}, F::every_slot()}; }
  static double parameter() { return 0.0; }
  static constexpr bool nonlinear = true;
};

using EveryLocalFunction =
    std::tuple<ArmTerm<0>, ArmTerm<1>, ArmTerm<2>, ArmTerm<3>, ArmTerm<4>, ArmTerm<5>, ArmTerm<6>,
               ArmTerm<7>, FrictionTerm, ComplementarityRowsFactory, StanceRowsFactory,
               PenaltyRowsFactory, SumCostTermFactory, IntegralCostTermFactory,
               PathConstraintFactory, TerminalCostTermFactory, BoundaryFunctionFactory,
               FirstOrderRatesFactory, ResidualFunctionFactory, WholePointFunctionFactory>;

}  // namespace

TEMPLATE_LIST_TEST_CASE("every local-function type passes the generic derivative check",
                        "[nlp][local_function][derivatives]", EveryLocalFunction) {
  constexpr int W = TestType::W, M = TestType::M;
  const auto f = TestType::make();
  STATIC_REQUIRE(collo::nlp::LocalFunction<std::decay_t<decltype(f)>, W, M>);
  for (unsigned seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const auto s = sample<W, M>(seed);
    const auto pieces = collo_test::check_local_function<W, M>(f, s.z, TestType::parameter(), s.w);
    // Not a vacuous pass: the function depends on its inputs, and a nonlinear one has curvature.
    CHECK(pieces.largest_jacobian > 1e-3);
    if (TestType::nonlinear) CHECK(pieces.largest_hessian > 1e-6);
  }
}
