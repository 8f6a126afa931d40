// SPDX-License-Identifier: MIT
// The one instantiation of the 3-rod cart-pendulum problem type: its transcription, with the
// chain's generated dynamics and their derivatives (cartpendulum_model.hpp declares it extern for
// every other file). One file per n, so that a parallel build compiles them side by side.

#include "cartpendulum_model.hpp"

template class collo::OptimalControlProblem<cartpendulum::System<3>>;
template class collo::Transcription<collo::OptimalControlProblem<cartpendulum::System<3>>>;
