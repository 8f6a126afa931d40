// SPDX-License-Identifier: MIT
#pragma once
// How one collocation point of a policy is laid out as decision variables.
//
// Every point holds the state x; every collocation (stage) point also holds the stage variables
// w. The integration defects are written once against this layout (see defects.hpp):
//
//   kind          x            w                     dynamics residual at a stage point
//   first order   x (nx)       [xdot (nx), u (nu)]   xdot - f(x, u)                  (nx rows)
//   second order  [q, qd]      [qdd (nq), u, f, a]   r(q, qd, qdd, u, f)             (nq rows)
//
// `a` holds a second-order policy's auxiliary algebraic variables (`static constexpr int na`,
// 0 when absent), and after them w holds the blocks that components own (variables.hpp; their
// total width is BlockWidth): variables that constraints and costs use but the residual does not,
// such as the slack and penalty variables of a complementarity contact model.
//
// The derivative of each state component is one variable of the same point (first order: xdot_i;
// second order: qd_i for q_i and qdd_i for qd_i), so the defects are bilinear in the step and
// those variables, and their derivatives are exact and cheap. That is the lifted formulation; in
// the differential one (formulation.hpp, the default for first-order policies) the NLP vector
// does not hold a first-order point's xdot (VariableLayout::stage_entry gives -1 for it), but the
// positions in [x, w] below are the same in both.
//
// position(Variable) maps a handle (variables.hpp) to its place in the point vector [x, w]; the
// problem adds the blocks' offsets. A whole-point function receives a Point<T> view with named
// parts: `x`, `u`, and, for second-order policies, `q`, `qd`, `qdd`, `f`, `a`.

#include <Eigen/Core>
#include <limits>

#include "collo/error.hpp"
#include "collo/model/policy.hpp"
#include "collo/transcription/variables.hpp"

namespace collo {

/// Which block of a point a variable lives in.
enum class PointBlock { state, stage };

/// A read-only view of one point's variables, by part. A part is indexed like a vector
/// (`p.q[3]`); entries a constraint did not declare read as NaN. Use `vector()` for Eigen maths.
template <class T>
class PointPart {
 public:
  PointPart() = default;
  /// A view of `size` entries: entry i is values[slots[i]] (slots[i] < 0: not declared).
  PointPart(const T* values, const int* slots, int size)
      : values_(values), slots_(slots), size_(size) {}
  /// Entry i (NaN if the reads did not declare it).
  const T& operator[](int i) const {
    const int s = slots_[i];
    return s >= 0 ? values_[s] : undeclared();
  }
  /// The number of entries.
  int size() const { return size_; }
  /// The first N entries as an Eigen vector.
  template <int N>
  Vector<T, N> vector() const {
    Vector<T, N> v;
    for (int i = 0; i < N; ++i) v[i] = (*this)[i];
    return v;
  }

 private:
  static const T& undeclared() {
    static const T nan(std::numeric_limits<double>::quiet_NaN());
    return nan;
  }
  const T* values_ = nullptr;
  const int* slots_ = nullptr;
  int size_ = 0;
};

template <class Policy, int BlockWidth = 0>
struct PointLayout;

namespace detail {
[[noreturn]] inline void throw_variable_error(const std::string& message) { throw Error(message); }
inline void check_variable(const Variable& v, int size) {
  if (v.index < 0 || v.index >= size)
    throw Error(v.describe() + " is out of range (expected index 0.." + std::to_string(size - 1) +
                (size == 0 ? ", but the policy has none of this part)" : ")"));
}

template <class P>
constexpr int auxiliary_count() {
  if constexpr (requires { P::na; })
    return P::na;
  else
    return 0;
}
}  // namespace detail

/// The layout of a first-order policy's point: x, then w = [xdot, u, blocks].
template <FirstOrderPolicy P, int BlockWidth>
struct PointLayout<P, BlockWidth> {
  static constexpr bool second_order = false;  ///< a first-order policy
  static constexpr int nx = P::nx;             ///< states
  static constexpr int nu = P::nu;             ///< controls
  static constexpr int nf = 0;                 ///< forces (none)
  static constexpr int na = 0;
  static constexpr int nb = BlockWidth;           ///< width of the problem's blocks
  static constexpr int nw = P::nx + P::nu + nb;   ///< stage variables per collocation point
  static constexpr int nr = P::nx;                ///< dynamics residual rows per collocation point
  static constexpr int u_offset = P::nx;          ///< in w
  static constexpr int f_offset = P::nx + P::nu;  ///< in w (empty)
  static constexpr int a_offset = P::nx + P::nu;  ///< in w (empty)
  static constexpr int block_offset = a_offset;   ///< in w
  /// The entries of [x, w] the dynamics read: all but the blocks.
  static constexpr int dynamics_width = nx + nw - nb;

  /// The position in [x, w] of a handle of a part the policy has (blocks: the problem's).
  static int position(const Variable& v) {
    switch (v.part) {
      case Part::x:
        detail::check_variable(v, nx);
        return v.index;
      case Part::rate:
        detail::check_variable(v, nx);
        return nx + v.index;
      case Part::u:
        detail::check_variable(v, nu);
        return nx + u_offset + v.index;
      default:
        detail::throw_variable_error(v.describe() +
                                     " names a part a first-order policy does not have (expected "
                                     "x, rate or u, or a block the problem declares)");
    }
  }

  /// Where a variable is: the state block or the stage block of a point, at an offset.
  struct Source {
    PointBlock block;  ///< state or stage
    int offset;        ///< the offset in that block
  };
  /// Where the derivative of state i is: xdot_i, in w.
  static constexpr Source derivative_of_state(int i) { return {PointBlock::stage, i}; }

  /// A point's values, unpacked by part.
  template <class T>
  struct Point {
    Vector<T, nx> x;  ///< states
    Vector<T, nu> u;  ///< controls
  };

  /// The parts of a point vector z = [x, w].
  template <class T, class Z>
  static Point<T> unpack(const Z& z) {
    Point<T> p;
    p.x = z.template head<nx>();
    p.u = z.template segment<nu>(nx + u_offset);
    return p;
  }

  /// A point's values by part, as views (entries not declared read as NaN).
  template <class T>
  struct View {
    PointPart<T> x;  ///< the states
    PointPart<T> u;  ///< the controls
  };
  /// values[slots[e]] is point entry e of [x, w] (slots[e] < 0: not declared).
  template <class T>
  static View<T> view(const T* values, const int* slots) {
    return {{values, slots, nx}, {values, slots + nx + u_offset, nu}};
  }

  /// z = [x, w] (nx + nw); r (nr).
  /// poison: fill the policy's output with NaN first, so unwritten entries show (probe only).
  template <class T, class Z, class R>
  static void residual(const P& policy, const Z& z, R& r, bool poison = false) {
    Vector<T, nx> x = z.template head<nx>();
    Vector<T, nu> u = z.template segment<nu>(nx + u_offset);
    Vector<T, nx> xdot;
    if (poison) xdot.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
    policy.dynamics(x, u, xdot);
    r = z.template segment<nx>(nx) - xdot;
  }
};

/// The layout of a second-order policy's point: x = [q, qd], then w = [qdd, u, f, a, blocks].
template <SecondOrderPolicy P, int BlockWidth>
requires(!FirstOrderPolicy<P>) struct PointLayout<P, BlockWidth> {
  static constexpr bool second_order = true;
  static constexpr int nq = P::nq;  ///< coordinates
  static constexpr int nx = 2 * P::nq;
  static constexpr int nu = P::nu;
  static constexpr int nf = P::nf;
  /// the policy's own auxiliary variables
  static constexpr int policy_na = detail::auxiliary_count<P>();
  static_assert(policy_na >= 0, "collo: a policy's na (auxiliary variables) must be >= 0");
  static constexpr int nb = BlockWidth;
  /// Auxiliary variables: the policy's, then the blocks'.
  static constexpr int na = policy_na + nb;
  static constexpr int nw = P::nq + P::nu + P::nf + na;
  static constexpr int nr = P::nq;
  static constexpr int u_offset = P::nq;                     // in w
  static constexpr int f_offset = P::nq + P::nu;             // in w
  static constexpr int a_offset = P::nq + P::nu + P::nf;     // in w
  static constexpr int block_offset = a_offset + policy_na;  // in w
  /// The entries of [x, w] the residual reads: all but the auxiliary variables.
  static constexpr int dynamics_width = nx + nw - na;

  /// The position in [x, w] of a handle of a part the policy has (blocks: the problem's).
  static int position(const Variable& v) {
    switch (v.part) {
      case Part::x:
        detail::check_variable(v, nx);
        return v.index;
      case Part::rate:  // of q_i: qd_i (a state); of qd_i: qdd_i (a stage variable)
        detail::check_variable(v, nx);
        return nq + v.index;
      case Part::q:
        detail::check_variable(v, nq);
        return v.index;
      case Part::qd:
        detail::check_variable(v, nq);
        return nq + v.index;
      case Part::qdd:
        detail::check_variable(v, nq);
        return nx + v.index;
      case Part::u:
        detail::check_variable(v, nu);
        return nx + u_offset + v.index;
      case Part::f:
        detail::check_variable(v, nf);
        return nx + f_offset + v.index;
      case Part::a:
        detail::check_variable(v, policy_na);
        return nx + a_offset + v.index;
      default:
        detail::throw_variable_error(v.describe() + " names a block the problem does not declare");
    }
  }

  /// Where a variable is: the state block or the stage block of a point, at an offset.
  struct Source {
    PointBlock block;
    int offset;
  };
  /// Where the derivative of state i is: qd_i (in x) for q_i, qdd_i (in w) for qd_i.
  static constexpr Source derivative_of_state(int i) {
    return i < nq ? Source{PointBlock::state, nq + i} : Source{PointBlock::stage, i - nq};
  }

  /// A point's values, unpacked by part.
  template <class T>
  struct Point {
    Vector<T, nx> x;
    ///@{
    /// Coordinates, their rates and accelerations.
    Vector<T, nq> q, qd, qdd;
    ///@}
    Vector<T, nu> u;
    Vector<T, nf> f;  ///< forces
    Vector<T, na> a;  ///< auxiliary variables
  };

  /// A point's values by part, as views (entries not declared read as NaN).
  template <class T>
  struct View {
    PointPart<T> x;    ///< the states [q, qd]
    PointPart<T> q;    ///< the coordinates
    PointPart<T> qd;   ///< their rates
    PointPart<T> qdd;  ///< their accelerations
    PointPart<T> u;    ///< the controls
    PointPart<T> f;    ///< the forces
    PointPart<T> a;    ///< the auxiliary variables
  };
  /// The views of a point whose entry e of [x, w] is values[slots[e]] (slots[e] < 0: not declared).
  template <class T>
  static View<T> view(const T* values, const int* slots) {
    return {{values, slots, nx},
            {values, slots, nq},
            {values, slots + nq, nq},
            {values, slots + nx, nq},
            {values, slots + nx + u_offset, nu},
            {values, slots + nx + f_offset, nf},
            {values, slots + nx + a_offset, na}};
  }

  /// The parts of a point vector z = [x, w].
  template <class T, class Z>
  static Point<T> unpack(const Z& z) {
    Point<T> p;
    p.x = z.template head<nx>();
    p.q = z.template head<nq>();
    p.qd = z.template segment<nq>(nq);
    p.qdd = z.template segment<nq>(nx);
    p.u = z.template segment<nu>(nx + u_offset);
    p.f = z.template segment<nf>(nx + f_offset);
    p.a = z.template segment<na>(nx + a_offset);
    return p;
  }

  /// The dynamics residual r(q, qd, qdd, u, f) of the point vector z (poison: NaN for what the
  /// policy does not write, to catch unset entries).
  template <class T, class Z, class R>
  static void residual(const P& policy, const Z& z, R& r, bool poison = false) {
    Vector<T, nq> q = z.template head<nq>();
    Vector<T, nq> qd = z.template segment<nq>(nq);
    Vector<T, nq> qdd = z.template segment<nq>(nx);
    Vector<T, nu> u = z.template segment<nu>(nx + u_offset);
    Vector<T, nf> f = z.template segment<nf>(nx + f_offset);
    Vector<T, nq> out;
    if (poison) out.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
    policy.residual(q, qd, qdd, u, f, out);
    r = out;
  }
};

}  // namespace collo
