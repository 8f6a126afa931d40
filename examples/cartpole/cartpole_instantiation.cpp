// SPDX-License-Identifier: MIT
// The one instantiation of the cart-pole problem type: its transcription, with the model's
// dynamics and their derivatives (cartpole_model.hpp declares it extern for every other file).

#include "cartpole_model.hpp"

template class collo::OptimalControlProblem<cartpole::CartPole>;
template class collo::Transcription<collo::OptimalControlProblem<cartpole::CartPole>>;
