// SPDX-License-Identifier: MIT
#pragma once
// A cart with a chain of n uniform rods hanging from it, described as a Lagrangian model
// (collo/mechanics): the bodies' poses are written down, the equations of motion are generated.
//
//   q = [x, theta_1, ..., theta_n]   x the cart position [m] (track along the world x axis),
//                                    theta_i the ABSOLUTE angle of rod i from the downward
//                                    vertical [rad] (0 hangs, pi is upright), counter-clockwise
//   u = [F]                          a horizontal force on the cart [N]
//
// Rod i (1-based) hangs from the tip of rod i - 1 (rod 1 from the cart), so its centre of mass is
//
//   p_i = (x + sum_{j<i} l sin theta_j + l/2 sin theta_i,  -sum_{j<i} l cos theta_j - l/2 cos
//   theta_i)
//
// and its pose depends on coordinates 0..i. The swing-up task: from hanging at x = 0 to upright at
// x = d, at rest at both ends, in a fixed time, minimising the integral of u^2.

#include <cmath>
#include <collo/collo.hpp>
#include <collo/mechanics/lagrangian_system.hpp>
#include <limits>
#include <tuple>
#include <utility>

namespace cartpendulum {

template <int n>
struct CartPendulum {
  static_assert(n >= 1, "cartpendulum: at least one rod");
  static constexpr int links = n;
  static constexpr int nq = 1 + n;  // [x, theta_1..theta_n]
  static constexpr int nu = 1;      // horizontal force on the cart [N]
  static constexpr int nf = 0;

  double cart_mass = 1.0;   // [kg]
  double rod_mass = 0.3;    // each rod [kg]
  double rod_length = 0.5;  // each rod [m]
  double gravity = 9.81;    // [m/s^2]

  /// Inertia of a uniform rod about its centre [kg m^2].
  double rod_inertia() const { return rod_mass * rod_length * rod_length / 12.0; }

  auto terms() const {
    using namespace collo::mechanics;
    auto cart = body<0>(
        cart_mass, 0.0, [](const auto& c, auto& pose) { pose.position[0] = c[0]; }, gravity);
    return std::tuple_cat(std::tuple{cart, actuation<0, 0>({1.0})},
                          rods(std::make_integer_sequence<int, n>{}));
  }

 private:
  // Rod i (1-based) depends on coordinates 0..i: body<0, 1, ..., i>.
  template <int i, int... I>
  auto rod(std::integer_sequence<int, I...>) const {
    const double l = rod_length;
    return collo::mechanics::body<I...>(
        rod_mass, rod_inertia(),
        [l](const auto& c, auto& pose) {
          using std::cos;
          using std::sin;
          using S = std::decay_t<decltype(c[0])>;
          S px = c[0], py = S(0.0);
          for (int j = 1; j < i; ++j) {
            px += l * sin(c[j]);
            py -= l * cos(c[j]);
          }
          px += 0.5 * l * sin(c[i]);
          py -= 0.5 * l * cos(c[i]);
          pose.position[0] = px;
          pose.position[1] = py;
          pose.angle = c[i];
        },
        gravity);
  }
  template <int... R>
  auto rods(std::integer_sequence<int, R...>) const {
    return std::tuple{rod<R + 1>(std::make_integer_sequence<int, R + 2>{})...};
  }
};

template <int n>
using System = collo::mechanics::LagrangianSystem<CartPendulum<n>>;

template <int n>
using Problem = collo::OptimalControlProblem<System<n>>;

struct SwingUpTask {
  double distance = 1.0;      // final cart position [m]
  double duration = 3.0;      // T [s]
  double max_position = 3.0;  // |x| <= x_max [m]
  double max_force = 100.0;   // |u| <= u_max [N]
};

/// State [x, theta_1..n, xd, theta_1..n d] hanging at rest at cart position x.
template <int n>
Eigen::VectorXd hanging(double x) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(2 * (1 + n));
  s[0] = x;
  return s;
}

/// State upright (every rod at pi) at rest at cart position x.
template <int n>
Eigen::VectorXd upright(double x) {
  Eigen::VectorXd s = hanging<n>(x);
  s.segment(1, n).setConstant(M_PI);
  return s;
}

/// Mesh intervals N for Radau IIA K = 3 (radau3) that give a faithful swing-up of n rods: the work
/// of the cart force matches the potential energy gained, m g l n^2, to better than 1e-3. Coarser
/// meshes also converge, but for n >= 2 to trajectories that exploit the discretisation error
/// (n = 3, N = 30: 5.4 J of work for a 13.2 J gain; n = 2, N = 40: 5.75 J for 5.89 J).
constexpr int recommended_intervals(int links) { return links == 1 ? 30 : links == 2 ? 80 : 60; }

/// The swing-up of n rods as an optimal control problem on a fixed mesh of N intervals, in the
/// lifted formulation (qdd variables and residual rows) or the differential one (forward dynamics).
template <int n>
Problem<n> make_swing_up(const collo::ButcherTableau& tableau, int intervals,
                         const SwingUpTask& task = {},
                         collo::Formulation formulation = collo::default_formulation<System<n>>) {
  constexpr int nx = 2 * (1 + n);
  Problem<n> problem(System<n>{}, tableau, collo::Mesh::fixed(intervals, task.duration),
                     formulation);
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(nx, -inf);
  Eigen::VectorXd upper = Eigen::VectorXd::Constant(nx, inf);
  lower[0] = -task.max_position;
  upper[0] = task.max_position;
  problem.bound_states(lower, upper);
  problem.bound_controls(Eigen::VectorXd::Constant(1, -task.max_force),
                         Eigen::VectorXd::Constant(1, task.max_force));
  const Eigen::VectorXd start = hanging<n>(0.0), goal = upright<n>(task.distance);
  problem.fix_initial_state(start);
  problem.fix_final_state(goal);
  problem.add_cost(collo::ControlEffort(1.0));
  problem.guess_linear(start, goal);
  return problem;
}

}  // namespace cartpendulum

// The problem types are instantiated once, in cartpendulum_instantiation_<n>.cpp (library
// cartpendulum_problem): every other translation unit that includes this header (the program,
// its tests, the benchmarks) skips the chain's derivatives, 20-90 s of compile time each
// (docs/benchmarks.md, "Build and test time").
extern template class collo::OptimalControlProblem<cartpendulum::System<1>>;
extern template class collo::Transcription<collo::OptimalControlProblem<cartpendulum::System<1>>>;
extern template class collo::OptimalControlProblem<cartpendulum::System<2>>;
extern template class collo::Transcription<collo::OptimalControlProblem<cartpendulum::System<2>>>;
extern template class collo::OptimalControlProblem<cartpendulum::System<3>>;
extern template class collo::Transcription<collo::OptimalControlProblem<cartpendulum::System<3>>>;
