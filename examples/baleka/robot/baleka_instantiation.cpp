// SPDX-License-Identifier: MIT
// The one instantiation of the Baleka II problem type: its transcription, with the model's
// dynamics and their derivatives (baleka_problem.hpp declares it extern for every other file).

#include "baleka_problem.hpp"

template class collo::OptimalControlProblem<baleka::Policy, baleka::SlacksA, baleka::SlacksB>;
template class collo::Transcription<baleka::Problem>;
