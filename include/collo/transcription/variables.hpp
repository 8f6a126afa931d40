// SPDX-License-Identifier: MIT
#pragma once
// Variable handles: how a problem's constraints, costs, bounds and links name the variables of a
// collocation point, by part and index, never by their offset in the NLP vector.
//
//   using namespace collo::var;
//   problem.bound(u(T_ULA), -20.0, 20.0);
//   problem.add_path_constraint(collo::reads(q(XB), q(YB), q(LEG_UR)),
//                               [&](const auto& xb, const auto& yb, const auto& ur) {
//                                 return yb - 0.2 * cos(ur);
//                               },
//                               0.0, inf);
//
// The parts are those of a policy (point_layout.hpp): states x and their rates (xdot, or q, qd,
// qdd for a second-order policy), controls u, forces f, a policy's auxiliary variables a, and the
// entries of a *block*: per-point variables that a component (a contact model, a user's
// constraint) owns. A block is a type with a width and a name, declared as a template argument of
// the problem, OptimalControlProblem<Policy, Block...>, and named by var::in<Block>(i):
//
//   struct Slacks { static constexpr int width = 2; static constexpr const char* name = "slacks";
//   }; collo::OptimalControlProblem<Model, Slacks> problem(model, collo::RadauIIA<2>{}, mesh);
//   problem.bound(collo::var::in<Slacks>(0), 0.0, 1.0);
//
// A function given reads(h0, h1, ...) is called with exactly those values, in that order, so a
// read that was not declared cannot be written: it does not compile.
// Tutorial: docs/tutorial.md, steps 1 and 5.

#include <array>
#include <concepts>
#include <cstddef>
#include <string>

namespace collo {

/// Which part of a collocation point a handle names.
enum class Part {
  x,      ///< state x_i (both kinds of policy)
  rate,   ///< the time derivative of state x_i (first order: xdot_i; second order: qd or qdd)
  q,      ///< coordinate q_i (second order)
  qd,     ///< coordinate rate qd_i (second order; the state x_{nq+i})
  qdd,    ///< coordinate acceleration qdd_i (second order)
  u,      ///< control u_i
  f,      ///< force f_i (second order)
  a,      ///< the policy's auxiliary variable a_i (second order)
  block,  ///< entry i of a block that a component owns
};

/// A block of per-point variables owned by a component: `width` entries at every collocation
/// point, with a name for messages and CSV headers.
template <class B>
concept VariableBlock = requires {
  { B::width } -> std::convertible_to<int>;
  { B::name } -> std::convertible_to<const char*>;
};

namespace detail {
/// One object per block type: its address is the block's identity in a Variable.
template <class B>
inline constexpr char block_identity = 0;
}  // namespace detail

/// A handle to one variable of a collocation point. Handles are plain values: they can be built
/// in loops and passed to functions (for example one leg's coordinates).
struct Variable {
  Part part = Part::x;               ///< which part of the point
  int index = 0;                     ///< the index within the part
  const void* block = nullptr;       ///< the block's identity, for Part::block
  const char* block_name = nullptr;  ///< the block's name, for messages

  /// Same part, index and block.
  friend constexpr bool operator==(const Variable& a, const Variable& b) {
    return a.part == b.part && a.index == b.index && a.block == b.block;
  }

  /// "q[3]", "u[0]", "contact slacks[4]".
  std::string describe() const {
    static constexpr const char* names[] = {"x", "xdot", "q", "qd", "qdd", "u", "f", "a"};
    const std::string name = part == Part::block ? std::string(block_name ? block_name : "block")
                                                 : std::string(names[static_cast<int>(part)]);
    return name + "[" + std::to_string(index) + "]";
  }
};

/// The handles, by part. `using namespace collo::var;` brings them in scope.
namespace var {
constexpr Variable x(int i) {
  return {Part::x, i};
}  ///< state x_i (first-order policies; or entry i of [q, qd])
constexpr Variable rate(int i) {
  return {Part::rate, i};
}  ///< xdot_i, the rate of state i (first-order policies)
constexpr Variable q(int i) { return {Part::q, i}; }      ///< coordinate q_i
constexpr Variable qd(int i) { return {Part::qd, i}; }    ///< rate qd_i
constexpr Variable qdd(int i) { return {Part::qdd, i}; }  ///< acceleration qdd_i
constexpr Variable u(int i) { return {Part::u, i}; }      ///< control u_i
constexpr Variable f(int i) { return {Part::f, i}; }      ///< force f_i
constexpr Variable a(int i) { return {Part::a, i}; }      ///< auxiliary variable a_i
/// Entry i of block B (a VariableBlock the problem declares).
template <VariableBlock B>
constexpr Variable in(int i) {
  return {Part::block, i, &detail::block_identity<B>, B::name};
}
}  // namespace var

/// The variables a constraint or cost reads, in the order its function takes them.
template <std::size_t N>
struct Reads {
  std::array<Variable, N> variables;  ///< the handles, in order
  /// N.
  static constexpr std::size_t size() { return N; }
};

template <std::same_as<Variable>... V>
constexpr Reads<sizeof...(V)> reads(V... v) {
  return {{v...}};
}

/// Reads from an array of handles built in a loop (for example a contact point's coordinates).
template <std::size_t N>
constexpr Reads<N> reads(const std::array<Variable, N>& v) {
  return {v};
}

/// The concatenation of two read lists.
template <std::size_t A, std::size_t B>
constexpr Reads<A + B> operator+(const Reads<A>& a, const Reads<B>& b) {
  Reads<A + B> r{};
  for (std::size_t i = 0; i < A; ++i) r.variables[i] = a.variables[i];
  for (std::size_t i = 0; i < B; ++i) r.variables[A + i] = b.variables[i];
  return r;
}

}  // namespace collo
