// SPDX-License-Identifier: MIT
#pragma once
// The terms a planar Lagrangian model is made of. Each term reads a few local variables and adds
// its share to the second-order residual
//
//   r(q, qd, qdd, u, f) = M(q) qdd + C(q, qd) qd + G(q) - Q(q, qd, u, f)
//
// on the coordinates it touches:
//
//   body<I...>(m, J, pose)              m J_p^T a_p + J J_th^T alpha + m g (dp_y/dq)^T
//                                       (inertia, gravity)
//   potential<I...>(V)                  dV/dq (springs, ...)
//   damping<I>(d)                       + d qd_I (Q_I = -d qd_I)
//   friction<I>(c, b, w)                + c tanh(qd_I / w) + b qd_I (a joint's Coulomb and
//                                       viscous friction, the Coulomb step smoothed over w)
//   actuation<J, I...>(b)               - b u_J on coordinates I... (Q = B u)
//   point_force<FX, FY, I...>(p, s)     - s J_p(q)^T [f_FX, f_FY] (contact, closure)
//
// `I...` are the coordinates (indices into q) the term depends on; `pose(c, out)` and `p(c, out)`
// receive only those coordinates, c = Vector<S, sizeof...(I)>, and are templates over S. Every
// term is a local function (nlp/local_function.hpp) of its `inputs` (input_map()) with `rows`
// outputs (coordinates()): term(z, p, out), and bodies and point forces add their jacobian() and
// weighted_hessian() from derivatives in q alone. Because a term is differentiated with the width
// of its own variables (3 * sizeof...(I) for a body), not of the whole point, the derivatives of
// a large model stay cheap (see structured_dynamics.hpp).
//
// Why J_p^T a_p: for a body whose CoM is p(q), Lagrange's equations of T = m/2 |J_p qd|^2 give
// d/dt dT/dqd - dT/dq = m J_p^T (J_p qdd + Jdot_p qd) = m J_p^T a_p, the body's acceleration a_p
// being the second time derivative of p along the motion; collo gets a_p from a nested dual
// evaluated along q + qd t + qdd t^2 / 2.
//
// WARNINGS
// 1. A term must depend only on the coordinates it names: the others are not passed to it.
// 2. The list of coordinates must not repeat an index.
// 3. A term type states `nonlinear`: false only if its contribution is linear in its inputs
//    (its Hessian is then skipped).
// Tutorial: docs/tutorial.md, steps 4 and 6.

#include <Eigen/Core>
#include <array>
#include <utility>

#include "collo/ad/hessian_jet.hpp"
#include "collo/ad/jet.hpp"
#include "collo/ad/seeding.hpp"
#include "collo/ad/vector.hpp"
#include "collo/nlp/local_function.hpp"

namespace collo::mechanics {

/// Planar pose of a body's centre of mass: position [m] in the world frame (y up) and angle [rad].
template <class S>
struct Pose {
  Vector<S, 2> position = Vector<S, 2>::Zero();  ///< of the centre of mass, world frame, y up [m]
  S angle = S(0.0);                              ///< [rad]
};

/// Which point-vector entries a term reads, in the order z = [q, qd, qdd, u, f].
enum class Part { q, qd, qdd, u, f };

/// Index of a term input in the point vector z = [q, qd, qdd, u, f].
template <int nq, int nu>
constexpr int point_index(std::pair<Part, int> input) {
  switch (input.first) {
    case Part::q:
      return input.second;
    case Part::qd:
      return nq + input.second;
    case Part::qdd:
      return 2 * nq + input.second;
    case Part::u:
      return 3 * nq + input.second;
    case Part::f:
      return 3 * nq + nu + input.second;
  }
  return -1;
}

namespace detail {

template <int... I>
constexpr bool distinct() {
  constexpr std::array<int, sizeof...(I)> a{I...};
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j)
      if (a[i] == a[j]) return false;
  return true;
}

template <class S, int M, class Z>
Vector<S, M> segment(const Z& z, int offset) {
  Vector<S, M> out;
  for (int i = 0; i < M; ++i) out[i] = z[offset + i];
  return out;
}

}  // namespace detail

/// A rigid body, or a rotor (mass 0), whose pose depends on coordinates I...
template <class PoseFn, int... I>
struct Body {
  static_assert(sizeof...(I) >= 1, "collo: a body must depend on at least one coordinate");
  static_assert(detail::distinct<I...>(), "collo: a body's coordinate list repeats an index");
  static constexpr int m = sizeof...(I);   ///< number of coordinates the body depends on
  static constexpr int inputs = 3 * m;     ///< its inputs: q, qd, qdd of those coordinates
  static constexpr int rows = m;           ///< its residual rows: one per coordinate
  static constexpr bool nonlinear = true;  ///< its rows are nonlinear in the inputs

  double mass;     ///< [kg]
  double inertia;  ///< about the CoM [kg m^2]
  double gravity;  ///< [m/s^2], acting along -y
  PoseFn pose;     ///< pose(c, pose): the centre of mass and angle from the coordinates c

  static constexpr std::array<int, rows> coordinates() { return {I...}; }  ///< the coordinates I...
  /// Inputs as (part, index) pairs: q_I..., qd_I..., qdd_I...
  static constexpr std::array<std::pair<Part, int>, inputs> input_map() {
    std::array<std::pair<Part, int>, inputs> a{};
    constexpr std::array<int, m> c{I...};
    for (int i = 0; i < m; ++i) {
      a[i] = {Part::q, c[i]};
      a[m + i] = {Part::qd, c[i]};
      a[2 * m + i] = {Part::qdd, c[i]};
    }
    return a;
  }

  /// What the Jacobian and the Hessian both need: for x, y and the angle, the pose, its rate
  /// J qd and its acceleration J qdd + qd^T H qd, each with its q-derivatives.
  struct Motion {
    ///@{
    /// The pose, its rate and its acceleration (x, y, angle), each with its q-derivatives.
    std::array<HessianJet<m>, 3> pose, rate, acceleration;
    ///@}
  };
  /// The motion at inputs z = [q, qd, qdd].
  Motion motion(const std::array<double, inputs>& z) const;
  /// The motion at the inputs it was computed at, shared by jacobian() and weighted_hessian()
  /// at one point (nlp/local_function.hpp: the caller keeps one per instance).
  using Cache = nlp::InputMemo<inputs, Motion>;

  /// entries of the packed Hessian over the inputs
  static constexpr int kHessianPairs = inputs * (inputs + 1) / 2;
  /// d out_r / d z_c at rows * inputs entries (row-major), from derivatives in q alone.
  void jacobian(const std::array<double, inputs>& z, double,
                std::array<double, rows * inputs>& jacobian, Cache& cache) const {
    jacobian_of(cache.at(z, [&] { return motion(z); }), jacobian);
  }
  /// The Hessian of sum_i w_i out_i over the 3m inputs, packed as HessianJet<3m> packs it, from
  /// derivatives in q alone (width m, not 3m).
  void weighted_hessian(const std::array<double, inputs>& z, double,
                        const std::array<double, rows>& w,
                        std::array<double, kHessianPairs>& hessian, Cache& cache) const {
    weighted_hessian_of(z, cache.at(z, [&] { return motion(z); }), w, hessian);
  }

  /// The pose along the motion q + qd t + qdd t^2 / 2 at t = 0, with q_i given by
  /// `q_seed(i)` (a constant, or a variable of S): the .v[0].v[0] of each part is its
  /// acceleration, .v[0].a (= .a.v[0]) its rate.
  template <class S, class Z, class Seed>
  Pose<Jet<Jet<S, 1>, 1>> pose_along_motion(const Z& z, Seed q_seed) const {
    const auto qt = seed_along_twice<S, m>(
        q_seed, [&](int i) { return z[m + i]; }, [&](int i) { return z[2 * m + i]; });
    Pose<Jet<Jet<S, 1>, 1>> pt;
    pose(qt, pt);
    return pt;
  }

  /// The body's rows of the residual, M(q) qdd + C(q, qd) qd + G(q), at inputs z.
  template <class Z, class S>
  void operator()(const Z& z, double, Vector<S, rows>& out) const {
    const Vector<S, m> q = detail::segment<S, m>(z, 0);
    // Jacobians of position and angle with respect to the body's coordinates.
    using JQ = Jet<S, m>;
    const Vector<JQ, m> qj = seed_variables<JQ, m>([&](int i) { return q[i]; });
    Pose<JQ> pj;
    pose(qj, pj);
    // Accelerations: second derivative along q + qd t + qdd t^2 / 2 (nested dual in t).
    const auto pt = pose_along_motion<S>(z, [&](int i) { return q[i]; });
    const S ax = pt.position[0].v[0].v[0], ay = pt.position[1].v[0].v[0];
    const S alpha = pt.angle.v[0].v[0];
    for (int i = 0; i < m; ++i)
      out[i] = mass * (pj.position[0].v[i] * ax + pj.position[1].v[i] * (ay + gravity)) +
               inertia * pj.angle.v[i] * alpha;
  }

 private:
  void jacobian_of(const Motion& motion, std::array<double, rows * inputs>& jacobian) const;
  void weighted_hessian_of(const std::array<double, inputs>& z, const Motion& motion,
                           const std::array<double, rows>& w,
                           std::array<double, kHessianPairs>& hessian) const;
};

template <class PoseFn, int... I>
auto Body<PoseFn, I...>::motion(const std::array<double, inputs>& z) const -> Motion {
  // One evaluation of the pose along q + qd t + qdd t^2 / 2 over HessianJet<m> in q.
  using H = HessianJet<m>;
  using J2 = Jet<Jet<H, 1>, 1>;
  const auto qt =
      seed_variables_along_twice<H, m>([&](int i) { return z[i]; }, [&](int i) { return z[m + i]; },
                                       [&](int i) { return z[2 * m + i]; });
  Pose<J2> pt;
  pose(qt, pt);
  Motion out;
  const std::array<const J2*, 3> parts{&pt.position[0], &pt.position[1], &pt.angle};
  for (int c = 0; c < 3; ++c) {
    out.pose[c] = parts[c]->a.a;
    out.rate[c] = parts[c]->v[0].a;
    out.acceleration[c] = parts[c]->v[0].v[0];
  }
  return out;
}

template <class PoseFn, int... I>
void Body<PoseFn, I...>::jacobian_of(const Motion& motion,
                                     std::array<double, rows * inputs>& jacobian) const {
  // r_i = sum_c mass_c (dp_c/dq_i) (a_c + g_c) with a = J qdd + qd^T H qd, so
  //   dr_i/dq_j = mass_c (H_ij (a + g) + J_i da/dq_j),  dr_i/dqd_j = mass_c J_i 2 (H qd)_j,
  //   dr_i/dqdd_j = mass_c J_i J_j.
  using H = HessianJet<m>;
  jacobian.fill(0.0);
  const std::array<double, 3> weights{mass, mass, inertia}, gravities{0.0, gravity, 0.0};
  for (int c = 0; c < 3; ++c) {
    const double weight = weights[c];
    if (weight == 0.0) continue;
    const H& p0 = motion.pose[c];           // pose: gradient J, Hessian H
    const H& v = motion.rate[c];            // J qd: gradient H qd
    const H& acc = motion.acceleration[c];  // acceleration and its q-gradient
    const double aa = acc.a + gravities[c];
    for (int i = 0; i < m; ++i) {
      double* row = jacobian.data() + i * inputs;
      const double wj = weight * p0.g[i];
      for (int j = 0; j < m; ++j) {
        row[j] += weight * p0.hessian(i, j) * aa + wj * acc.g[j];
        row[m + j] += 2.0 * wj * v.g[j];
        row[2 * m + j] += wj * p0.g[j];
      }
    }
  }
}

template <class PoseFn, int... I>
void Body<PoseFn, I...>::weighted_hessian_of(const std::array<double, inputs>& z,
                                             const Motion& motion,
                                             const std::array<double, rows>& w,
                                             std::array<double, kHessianPairs>& hessian) const {
  // phi = sum_c mass_c d_c (a_c + g_c) over c = x, y, angle, with d = D_w pose (the derivative
  // along w) and a the acceleration J qdd + qd^T (d2 pose/dq2) qd. phi is linear in qdd and
  // quadratic in qd, so every block of its Hessian is a product of q-derivatives:
  //   q q:     d'' (a + g) + d' a'^T + a' d'^T + d a''    (' = d/dq with qd, qdd held)
  //   qd q:    2 (d' v'^T + d v'')^T,  v = J qd (so v' = H qd, the gradient of a in qd / 2)
  //   qd qd:   2 d H
  //   qdd q:   (d' J^T + d H)^T
  // with HessianJet<m> over q carrying value, gradient and Hessian of each factor.
  using H = HessianJet<m>;
  using HW = Jet<H, 1>;
  Pose<HW> pw;
  pose(seed_hessian_along<m>(z, w), pw);

  hessian.fill(0.0);
  constexpr auto packed = HessianJet<inputs>::index;
  const std::array<double, 3> weights{mass, mass, inertia}, gravities{0.0, gravity, 0.0};
  const std::array<const HW*, 3> directional{&pw.position[0], &pw.position[1], &pw.angle};
  for (int c = 0; c < 3; ++c) {
    const double weight = weights[c];
    if (weight == 0.0) continue;
    const H& d = directional[c]->v[0];      // D_w pose and its q-derivatives
    const H& p0 = motion.pose[c];           // pose: J = p0.g, its Hessian p0.h
    const H& v = motion.rate[c];            // J qd
    const H& acc = motion.acceleration[c];  // J qdd + qd^T H qd
    const double da = d.a, aa = acc.a + gravities[c];
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j)
        hessian[packed(i, j)] += weight * (d.hessian(i, j) * aa + d.g[i] * acc.g[j] +
                                           acc.g[i] * d.g[j] + da * acc.hessian(i, j));
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        hessian[packed(m + j, i)] += weight * 2.0 * (d.g[i] * v.g[j] + da * v.hessian(i, j));
        hessian[packed(2 * m + j, i)] += weight * (d.g[i] * p0.g[j] + da * p0.hessian(i, j));
      }
    for (int j = 0; j < m; ++j)
      for (int k = 0; k <= j; ++k)
        hessian[packed(m + j, m + k)] += weight * 2.0 * da * p0.hessian(j, k);
  }
}

template <int... I, class PoseFn>
Body<PoseFn, I...> body(double mass, double inertia, PoseFn pose, double gravity = 9.81) {
  return {mass, inertia, gravity, std::move(pose)};
}

/// A potential energy V(q_I...) [J]; contributes dV/dq.
template <class EnergyFn, int... I>
struct Potential {
  static_assert(detail::distinct<I...>(), "collo: a potential's coordinate list repeats an index");
  static constexpr int m = sizeof...(I);   ///< number of coordinates V depends on
  static constexpr int inputs = m;         ///< its inputs: q of those coordinates
  static constexpr int rows = m;           ///< its residual rows: one per coordinate
  static constexpr bool nonlinear = true;  ///< its rows are nonlinear in the inputs
  EnergyFn energy;                         ///< energy(c) returns V at the coordinates c

  static constexpr std::array<int, rows> coordinates() { return {I...}; }  ///< the coordinates I...
  /// Inputs as (part, index) pairs: q_I...
  static constexpr std::array<std::pair<Part, int>, inputs> input_map() {
    std::array<std::pair<Part, int>, inputs> a{};
    constexpr std::array<int, m> c{I...};
    for (int i = 0; i < m; ++i) a[i] = {Part::q, c[i]};
    return a;
  }
  /// dV/dq at inputs z.
  template <class Z, class S>
  void operator()(const Z& z, double, Vector<S, rows>& out) const {
    using JQ = Jet<S, m>;
    const Vector<JQ, m> qj = seed_variables<JQ, m>([&](int i) { return z[i]; });
    const JQ V = energy(qj);
    out = V.v;
  }
};

template <int... I, class EnergyFn>
Potential<EnergyFn, I...> potential(EnergyFn energy) {
  return {std::move(energy)};
}

/// Viscous damping on coordinate I: Q_I = -d qd_I.
template <int I>
struct Damping {
  static constexpr int inputs = 1;          ///< its input: qd_I
  static constexpr int rows = 1;            ///< its residual row: coordinate I's
  static constexpr bool nonlinear = false;  ///< linear in its input
  double coefficient;                       ///< d [N s/m or N m s/rad]
  static constexpr std::array<int, 1> coordinates() { return {I}; }  ///< the coordinate I
  static constexpr std::array<std::pair<Part, int>, 1> input_map() {
    return {{{Part::qd, I}}};
  }  ///< its input: qd_I
  /// d qd_I at inputs z (the residual's sign: -Q_I).
  template <class Z, class S>
  void operator()(const Z& z, double, Vector<S, 1>& out) const {
    out[0] = coefficient * z[0];
  }
};

template <int I>
Damping<I> damping(double coefficient) {
  return {coefficient};
}

/// Joint friction on coordinate I: Q_I = -(c tanh(qd_I / w) + b qd_I). The Coulomb part c sign(qd)
/// is smoothed over the speed w so that the residual stays twice differentiable; it is within
/// 2 c exp(-2 |qd| / w) of the exact law, below 1e-3 c from |qd| = 3.9 w.
template <int I>
struct Friction {
  static constexpr int inputs = 1;         ///< its input: qd_I
  static constexpr int rows = 1;           ///< its residual row: coordinate I's
  static constexpr bool nonlinear = true;  ///< tanh
  double coulomb;                          ///< c [N or N m]
  double viscous;                          ///< b [N s/m or N m s/rad]
  double smoothing;                        ///< w [m/s or rad/s], > 0
  static constexpr std::array<int, 1> coordinates() { return {I}; }  ///< the coordinate I
  static constexpr std::array<std::pair<Part, int>, 1> input_map() {
    return {{{Part::qd, I}}};
  }  ///< its input: qd_I
  /// c tanh(qd_I / w) + b qd_I at inputs z (the residual's sign: -Q_I).
  template <class Z, class S>
  void operator()(const Z& z, double, Vector<S, 1>& out) const {
    using std::tanh;
    const S rate = z[0];
    out[0] = coulomb * tanh(rate * (1.0 / smoothing)) + viscous * rate;
  }
};

/// Friction<I> with Coulomb c, viscous b and smoothing speed w (> 0).
template <int I>
Friction<I> friction(double coulomb, double viscous, double smoothing) {
  return {coulomb, viscous, smoothing};
}

/// Control u_J acting on coordinates I... with gains b (a column of B): Q_I += b u_J.
template <int J, int... I>
struct Actuation {
  static_assert(detail::distinct<I...>(), "collo: an actuation's coordinate list repeats an index");
  static constexpr int m = sizeof...(I);    ///< number of coordinates u_J acts on
  static constexpr int inputs = 1;          ///< its input: u_J
  static constexpr int rows = m;            ///< its residual rows: one per coordinate
  static constexpr bool nonlinear = false;  ///< linear in its input
  std::array<double, m> gains;              ///< b: the gain of u_J on each coordinate
  static constexpr std::array<int, rows> coordinates() { return {I...}; }  ///< the coordinates I...
  static constexpr std::array<std::pair<Part, int>, 1> input_map() {
    return {{{Part::u, J}}};
  }  ///< its input: u_J
  /// -b u_J at inputs z (the residual's sign: -Q).
  template <class Z, class S>
  void operator()(const Z& z, double, Vector<S, rows>& out) const {
    for (int i = 0; i < m; ++i) out[i] = -gains[i] * z[0];
  }
};

template <int J, int... I>
Actuation<J, I...> actuation(std::array<double, sizeof...(I)> gains) {
  return {gains};
}

/// A force (f_FX, f_FY) [N] applied at point p(q_I...): Q += J_p^T [f_FX, f_FY]. Either force
/// index may be -1 for "no component".
template <class PointFn, int FX, int FY, int... I>
struct PointForce {
  static_assert(detail::distinct<I...>(),
                "collo: a point force's coordinate list repeats an index");
  static constexpr int m = sizeof...(I);  ///< number of coordinates the point depends on
  static constexpr int nforce = (FX >= 0) + (FY >= 0);  ///< number of force components (1 or 2)
  /// The input slot of f_FX and of f_FY (after the m coordinates), -1 for an absent component.
  static constexpr std::array<int, 2> force_slot = {FX >= 0 ? m : -1, FY >= 0 ? m + (FX >= 0) : -1};
  /// its inputs: q of the coordinates, then the force components
  static constexpr int inputs = m + nforce;
  static constexpr int rows = m;           ///< its residual rows: one per coordinate
  static constexpr bool nonlinear = true;  ///< its rows are nonlinear in the inputs
  PointFn point;       ///< point(c, p): the application point p from the coordinates c
  double scale = 1.0;  ///< Q += scale * J_p^T F (e.g. -1 for the reaction of a connection force)

  static constexpr std::array<int, rows> coordinates() { return {I...}; }  ///< the coordinates I...
  /// Inputs as (part, index) pairs: q_I..., then f_FX and f_FY as present.
  static constexpr std::array<std::pair<Part, int>, inputs> input_map() {
    std::array<std::pair<Part, int>, inputs> a{};
    constexpr std::array<int, m> c{I...};
    for (int i = 0; i < m; ++i) a[i] = {Part::q, c[i]};
    if (FX >= 0) a[force_slot[0]] = {Part::f, FX};
    if (FY >= 0) a[force_slot[1]] = {Part::f, FY};
    return a;
  }
  /// d out_r / d z_c at rows * inputs entries (row-major), from one pass over HessianJet<m>.
  void jacobian(const std::array<double, inputs>& z, double,
                std::array<double, rows * inputs>& jacobian) const;

  /// entries of the packed Hessian over the inputs
  static constexpr int kHessianPairs = inputs * (inputs + 1) / 2;
  /// The Hessian of sum_i w_i out_i over the inputs, packed as HessianJet<inputs> packs it, with
  /// derivatives in q alone (width m): the forces enter linearly, so their rows are first
  /// derivatives of the point and their block is zero.
  void weighted_hessian(const std::array<double, inputs>& z, double,
                        const std::array<double, rows>& w,
                        std::array<double, kHessianPairs>& hessian) const;

  /// -J_p^T F (times scale) at inputs z (the residual's sign: -Q).
  template <class Z, class S>
  void operator()(const Z& z, double, Vector<S, rows>& out) const {
    using JQ = Jet<S, m>;
    const Vector<JQ, m> qj = seed_variables<JQ, m>([&](int i) { return z[i]; });
    Vector<JQ, 2> p;
    point(qj, p);
    const S fx = FX >= 0 ? S(z[force_slot[0]]) : S(0.0);
    const S fy = FY >= 0 ? S(z[force_slot[1]]) : S(0.0);
    for (int i = 0; i < m; ++i) out[i] = -scale * (p[0].v[i] * fx + p[1].v[i] * fy);
  }
};

template <class PointFn, int FX, int FY, int... I>
void PointForce<PointFn, FX, FY, I...>::jacobian(
    const std::array<double, inputs>& z, double,
    std::array<double, rows * inputs>& jacobian) const {
  // r_i = -s sum_k (dp_k/dq_i) f_k: dr_i/dq_j = -s sum_k f_k d2p_k/dq_i dq_j, dr_i/df_k =
  // -s dp_k/dq_i.
  using H = HessianJet<m>;
  const Vector<H, m> qh = seed_variables<H, m>([&](int i) { return z[i]; });
  Vector<H, 2> p;
  point(qh, p);
  const std::array<double, 2> f{FX >= 0 ? double(z[force_slot[0]]) : 0.0,
                                FY >= 0 ? double(z[force_slot[1]]) : 0.0};
  for (int i = 0; i < m; ++i) {
    double* row = jacobian.data() + i * inputs;
    for (int j = 0; j < m; ++j)
      row[j] = -scale * (f[0] * p[0].hessian(i, j) + f[1] * p[1].hessian(i, j));
    for (int k = 0; k < 2; ++k)
      if (force_slot[k] >= 0) row[force_slot[k]] = -scale * p[k].g[i];
  }
}

template <class PointFn, int FX, int FY, int... I>
void PointForce<PointFn, FX, FY, I...>::weighted_hessian(
    const std::array<double, inputs>& z, double, const std::array<double, rows>& w,
    std::array<double, kHessianPairs>& hessian) const {
  // phi = -s sum_k f_k D_w p_k(q), D_w the derivative along w: its q q block is
  // -s sum_k f_k (D_w p_k)'', its f_k q block -s (D_w p_k)', its f f block zero.
  using H = HessianJet<m>;
  Vector<Jet<H, 1>, 2> p;
  point(seed_hessian_along<m>(z, w), p);
  hessian.fill(0.0);
  constexpr auto packed = HessianJet<inputs>::index;
  for (int k = 0; k < 2; ++k) {
    const int c = force_slot[k];
    if (c < 0) continue;
    const H& d = p[k].v[0];
    const double fk = z[c];
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j) hessian[packed(i, j)] += -scale * fk * d.hessian(i, j);
    for (int j = 0; j < m; ++j) hessian[packed(c, j)] = -scale * d.g[j];
  }
}

template <int FX, int FY, int... I, class PointFn>
PointForce<PointFn, FX, FY, I...> point_force(PointFn point, double scale = 1.0) {
  return {std::move(point), scale};
}

}  // namespace collo::mechanics
