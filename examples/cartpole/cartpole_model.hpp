// SPDX-License-Identifier: MIT
#pragma once
// The cart-pole swing-up of Kelly (2017), "An introduction to trajectory optimization: how to do
// your own direct collocation", SIAM Review 59(4), section 6: a cart of mass m1 on a track and a
// pole modelled as a point mass m2 at distance l from the pivot; q2 = 0 hangs down.

#include <collo/collo.hpp>
#include <limits>
#include <numbers>

namespace cartpole {

struct CartPole {
  static constexpr int nx = 4;  // [q1 cart position [m], q2 pole angle [rad], q1d, q2d]
  static constexpr int nu = 1;  // horizontal force on the cart [N]

  double cart_mass = 1.0;    // m1 [kg]
  double pole_mass = 0.3;    // m2 [kg]
  double pole_length = 0.5;  // l [m]
  double gravity = 9.81;     // g [m/s^2]

  // Kelly (2017) eqs. 6.1-6.2.
  template <class T>
  void dynamics(const collo::Vector<T, nx>& x, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    using std::cos;
    using std::sin;
    const T s = sin(x[1]), c = cos(x[1]);
    const T q2d_sq = x[3] * x[3];
    const double m1 = cart_mass, m2 = pole_mass, l = pole_length, g = gravity;
    const T denom = m1 + m2 * (1.0 - c * c);
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (l * m2 * s * q2d_sq + u[0] + m2 * g * c * s) / denom;
    xdot[3] = -(l * m2 * c * s * q2d_sq + u[0] * c + (m1 + m2) * g * s) / (l * denom);
  }
};

struct SwingUpTask {
  double distance = 1.0;      // d: final cart position [m]
  double duration = 2.0;      // T [s]
  double max_position = 2.0;  // |q1| <= d_max [m]
  double max_force = 20.0;    // |u| <= u_max [N]
};

/// The swing-up as an optimal control problem on a fixed mesh of N intervals.
inline collo::OptimalControlProblem<CartPole> make_swing_up(
    const collo::ButcherTableau& tableau, int intervals, const SwingUpTask& task = {},
    collo::Formulation formulation = collo::default_formulation<CartPole>) {
  collo::OptimalControlProblem<CartPole> problem(
      CartPole{}, tableau, collo::Mesh::fixed(intervals, task.duration), formulation);
  using namespace collo::var;
  problem.bound(x(0), -task.max_position, task.max_position);
  problem.bound(u(0), -task.max_force, task.max_force);
  problem.fix_initial_state(Eigen::Vector4d::Zero());
  problem.fix_final_state(Eigen::Vector4d(task.distance, std::numbers::pi, 0, 0));
  problem.add_cost(collo::ControlEffort(1.0));
  return problem;
}

}  // namespace cartpole

// The problem type is instantiated once, in cartpole_instantiation.cpp (library cartpole_problem):
// every other translation unit that includes this header skips the model's derivatives.
extern template class collo::OptimalControlProblem<cartpole::CartPole>;
extern template class collo::Transcription<collo::OptimalControlProblem<cartpole::CartPole>>;
