// SPDX-License-Identifier: MIT
#pragma once

// Radau IIA collocation, any stage count K (K = 1 is Backward Euler).
//
// What it is
// ----------
// A K-stage Radau IIA method is collocation by a polynomial of degree K on each interval, with the
// collocation times c_1 < ... < c_K (fractions of the interval) at the roots of
//
//     P_K(2c - 1) - P_{K-1}(2c - 1)        (P_n: Legendre polynomials),
//
// the right-hand Gauss-Radau points, so that c_K = 1: the last stage is the interval end. It is
// A-stable and L-stable (stiff decay), of order 2K - 1 at the interval ends and stage order K.
// K = 1 is Backward Euler (c = 1, A = 1); K = 2 is the dissertation's tableau (seed eq. 16):
//
//     c = [1/3, 1],   A = [ 5/12  -1/12 ]
//                         [ 3/4    1/4  ]
//
// Collocation form used by collo
// ------------------------------
// For interval n of length h with start state x[n, 0] and stage derivatives xdot[n, j] (decision
// variables, or f(x, u) evaluated at the stage), the state at stage p = 1..K is
//
//     x[n, p] = x[n, 0] + h * sum_{j=1..K} A(p, j) * xdot[n, j]                 (seed eqs. 17-18)
//
// and a second-order model applies it twice (q from qd, qd from qdd). Because c_K = 1, the last
// stage is the interval end and b equals the last row of A, so continuity between intervals is
// simply x[n + 1, 0] = x[n, K]; no separate quadrature with b is needed.
//
// A(i, j) = integral from 0 to c_i of the j-th Lagrange basis polynomial on the nodes c; the
// tableau is computed at run time to full double precision (see detail::compute_radau_iia).
//
// Example
// -------
//     #include "collo/integrators/radau_iia.hpp"
//
//     const collo::ButcherTableau& t = collo::RadauIIA<3>::tableau();
//     // t.stages == 3, t.order == 5, t.name == "radau3"
//     // t.c == [0.155051..., 0.644949..., 1]   ((4 - sqrt 6) / 10, (4 + sqrt 6) / 10, 1)
//     // defect of interval n at stage p (zero-based rows of A):
//     //     x[n][p] - x0[n] - h * sum_j t.A(p, j) * xdot[n][j] == 0
//     collo::ButcherTableau same = collo::radau_iia(3);  // the same numbers, chosen at run time
//
// WARNINGs
// --------
// 1. Indices are zero-based: stage p of the formulas above (1..K) is row p - 1 of A, and the
//    interval end is c(K - 1) == 1.0 exactly. Do not add an extra "end of interval" defect with b:
//    it duplicates the last stage's defect and makes the NLP Jacobian rank deficient.
// 2. Order 2K - 1 holds only at the interval ends. Inside an interval (at the stages, or when
//    interpolating a solution) the accuracy is that of stage order K. Compare integrators at the
//    nodes, not at the collocation points.
// 3. The tableau is run-time data (Eigen::VectorXd / MatrixXd), not constexpr; only `stages` and
//    `order` of RadauIIA<K> are compile-time. Read it at set-up, keep the reference, and do not
//    call radau_iia() (which returns a copy) in an evaluation loop.
// 4. K is limited to 1..radau_max_stages (20). Large K clusters the nodes towards 0 and 1 and makes
//    the collocation system ill-conditioned; more intervals with K = 2..5 are almost always better
//    than one interval with many stages.
// 5. radau_iia(1) and "radau1" give the tableau named "bwe": Backward Euler is Radau IIA with one
//    stage, and collo prints it by its usual name.
// Tutorial: docs/tutorial.md, steps 1 and 3.

#include "collo/error.hpp"
#include "collo/integrators/butcher_tableau.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <source_location>
#include <string>
#include <vector>

namespace collo {

/// Largest stage count accepted by radau_iia(), RadauIIA<K> and integrator_from_name().
inline constexpr int radau_max_stages = 20;

namespace detail {

/// P_n(x), P_{n-1}(x) and their derivatives, by the three-term recurrence (P_{-1} := 0).
struct LegendrePair {
  long double p = 1.0L, p_prev = 0.0L, dp = 0.0L, dp_prev = 0.0L;
};

inline LegendrePair legendre_pair(int n, long double x) {
  LegendrePair r;  // n = 0
  for (int k = 0; k < n; ++k) {
    // (k + 1) P_{k+1} = (2k + 1) x P_k - k P_{k-1}, differentiated for the derivative.
    const long double kk = k;
    const long double p_next = ((2 * kk + 1) * x * r.p - kk * r.p_prev) / (kk + 1);
    const long double dp_next = ((2 * kk + 1) * (r.p + x * r.dp) - kk * r.dp_prev) / (kk + 1);
    r.p_prev = r.p;
    r.dp_prev = r.dp;
    r.p = p_next;
    r.dp = dp_next;
  }
  return r;
}

/// Newton iteration x <- x - g(x) / g'(x), where step(x) returns g / g'; stops once the step no
/// longer shrinks the correction below a few ulps, then takes two polishing steps.
template <class Step>
long double newton(long double x, Step step) {
  constexpr long double tol = 4 * std::numeric_limits<long double>::epsilon();
  for (int it = 0; it < 100; ++it) {
    const long double dx = step(x);
    x -= dx;
    if (std::fabs(dx) <= tol * std::max(1.0L, std::fabs(x))) break;
  }
  return x;
}

/// n-point Gauss-Legendre rule on [-1, 1] in long double (exact for degree 2n - 1).
inline void gauss_legendre(int n, std::vector<long double>& x, std::vector<long double>& w) {
  x.resize(static_cast<std::size_t>(n));
  w.resize(static_cast<std::size_t>(n));
  const long double pi = std::numbers::pi_v<long double>;
  for (int i = 0; i < n; ++i) {
    // Tricomi's starting guess; Newton on P_n converges to the i-th root from it.
    long double xi = std::cos(pi * (i + 0.75L) / (n + 0.5L));
    xi = newton(xi, [n](long double t) {
      const LegendrePair l = legendre_pair(n, t);
      return l.p / l.dp;
    });
    const long double dp = legendre_pair(n, xi).dp;
    x[static_cast<std::size_t>(i)] = xi;
    w[static_cast<std::size_t>(i)] = 2 / ((1 - xi * xi) * dp * dp);
  }
}

/// Nodes c_1 < ... < c_K in (0, 1] of K-stage Radau IIA, with c_K = 1 exactly.
inline std::vector<long double> radau_iia_nodes(int K) {
  // In x = 2c - 1 the nodes are the roots of f = P_K - P_{K-1}; x = 1 is one of them. The others
  // are found by Newton on f deflated by the roots already known (so no root is found twice),
  // started from cos(2 pi i / (2K - 1)), the classical estimate of the Gauss-Radau points, and
  // then polished by Newton on f itself.
  const auto f_over_df = [K](long double x) {
    const LegendrePair l = legendre_pair(K, x);
    return (l.p - l.p_prev) / (l.dp - l.dp_prev);
  };
  std::vector<long double> roots{1.0L};
  const long double pi = std::numbers::pi_v<long double>;
  for (int i = 1; i < K; ++i) {
    long double x = std::cos(2 * pi * i / (2 * K - 1));
    x = newton(x, [&](long double t) {
      const LegendrePair l = legendre_pair(K, t);
      const long double f = l.p - l.p_prev;
      const long double df = l.dp - l.dp_prev;
      long double s = 0;
      for (const long double r : roots) s += 1 / (t - r);
      return f / (df - f * s);  // Newton step for f / prod(t - r)
    });
    x = newton(x, f_over_df);
    roots.push_back(x);
  }
  std::vector<long double> c(roots.size());
  std::transform(roots.begin(), roots.end(), c.begin(), [](long double x) { return (1 + x) / 2; });
  std::sort(c.begin(), c.end());
  c.back() = 1.0L;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const bool ok = c[i] > 0 && c[i] <= 1 && (i == 0 || c[i] > c[i - 1]);
    COLLO_CHECK(ok, "collo::radau_iia: node computation failed for K = "
                        << K << " (please report this bug)");
  }
  return c;
}

/// The K-stage Radau IIA tableau, computed in long double and rounded once to double.
inline ButcherTableau compute_radau_iia(int K) {
  const std::vector<long double> c = radau_iia_nodes(K);
  const auto k = static_cast<std::size_t>(K);

  // A(i, j) = int_0^{c_i} l_j(t) dt by Gauss-Legendre quadrature of the product-form Lagrange
  // basis, rather than by solving the Vandermonde system sum_j A_ij c_j^(k-1) = c_i^k / k. The
  // monomial Vandermonde matrix on [0, 1] has a condition number growing exponentially in K (about
  // 1e15 at K = 20), which would leave only a few correct digits even in long double. The
  // quadrature is exact (l_j has degree K - 1), each l_j(t) is a product of K - 1 factors with
  // relative error O(K eps), and the Lebesgue constant of the Radau nodes is small, so every A_ij
  // is accurate to a few long-double ulps (~1e-18), below the final rounding to double.
  std::vector<long double> xq, wq;
  gauss_legendre(K / 2 + 1, xq, wq);
  std::vector<long double> denom(k, 1.0L);
  for (std::size_t j = 0; j < k; ++j)
    for (std::size_t m = 0; m < k; ++m)
      if (m != j) denom[j] *= c[j] - c[m];

  ButcherTableau t;
  t.stages = K;
  t.order = 2 * K - 1;
  t.name = K == 1 ? "bwe" : "radau" + std::to_string(K);
  t.c.resize(K);
  t.A.resize(K, K);
  for (std::size_t i = 0; i < k; ++i) {
    t.c(static_cast<Eigen::Index>(i)) = static_cast<double>(c[i]);
    for (std::size_t j = 0; j < k; ++j) {
      long double integral = 0;
      for (std::size_t q = 0; q < xq.size(); ++q) {
        const long double s = c[i] * (1 + xq[q]) / 2;  // map [-1, 1] to [0, c_i]
        long double l = 1;
        for (std::size_t m = 0; m < k; ++m)
          if (m != j) l *= s - c[m];
        integral += wq[q] * l / denom[j];
      }
      t.A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          static_cast<double>(integral * c[i] / 2);
    }
  }
  t.b = t.A.row(K - 1).transpose();
  return t;
}

/// Every Radau IIA tableau, computed once per process on first use (thread-safe static init).
inline const ButcherTableau& radau_iia_cached(int K) {
  static const std::array<ButcherTableau, radau_max_stages> all = [] {
    std::array<ButcherTableau, radau_max_stages> a;
    for (int s = 1; s <= radau_max_stages; ++s)
      a[static_cast<std::size_t>(s - 1)] = compute_radau_iia(s);
    return a;
  }();
  return all[static_cast<std::size_t>(K - 1)];
}

}  // namespace detail

/// @brief The K-stage Radau IIA tableau (K = 1: Backward Euler, named "bwe").
/// @param K number of stages, 1..radau_max_stages.
/// @throws collo::Error naming K and the caller's line if K is out of range.
[[nodiscard]] inline ButcherTableau radau_iia(
    int K, std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, K >= 1 && K <= radau_max_stages,
                 "collo::radau_iia: invalid stage count K = " << K << " (expected K = 1.."
                                                              << radau_max_stages << ")");
  return detail::radau_iia_cached(K);
}

/// @brief Radau IIA with K stages as a compile-time integrator type (see collo::Integrator).
/// @tparam K number of stages, 1..radau_max_stages.
template <int K>
struct RadauIIA {
  static_assert(K >= 1,
                "RadauIIA<K> needs K >= 1 stages: use RadauIIA<1> (Backward Euler) or more");
  static_assert(K <= radau_max_stages,
                "RadauIIA<K> supports at most collo::radau_max_stages (20) stages: use more "
                "intervals instead of more stages");

  static constexpr int stages = K;         ///< K
  static constexpr int order = 2 * K - 1;  ///< 2K - 1 at the interval ends

  /// The tableau, computed once per process; the reference stays valid for the whole program.
  static const ButcherTableau& tableau() { return detail::radau_iia_cached(K); }
};

/// Backward Euler: one-stage Radau IIA (c = 1, A = 1, b = 1), order 1.
using BackwardEuler = RadauIIA<1>;

}  // namespace collo
