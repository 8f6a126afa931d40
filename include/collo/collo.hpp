// SPDX-License-Identifier: MIT
#pragma once
// collo: header-only direct-collocation trajectory optimisation.
//
// This umbrella header includes every public header that needs only Eigen (and the threads of
// collo/multistart.hpp; tests/collo_header.test.cpp uses a symbol of each). The solver backends
// are opt-in: include collo/solvers/ipopt.hpp (target collo::ipopt) or collo/solvers/nlopt.hpp
// (target collo::nlopt) yourself; each brings its options header, and collo/solvers/isolated.hpp
// runs either in a child process.
// Tutorial: docs/tutorial.md, step 1.

#include "collo/ad/derivatives.hpp"
#include "collo/ad/jet.hpp"
#include "collo/atomic_directory.hpp"
#include "collo/atomic_file.hpp"
#include "collo/contact/complementarity.hpp"
#include "collo/contact/penalty.hpp"
#include "collo/costs/control_effort.hpp"
#include "collo/costs/final_time.hpp"
#include "collo/costs/integral.hpp"
#include "collo/costs/sum.hpp"
#include "collo/costs/terminal.hpp"
#include "collo/error.hpp"
#include "collo/integrators/integrator.hpp"
#include "collo/integrators/radau_iia.hpp"
#include "collo/model/policy.hpp"
#include "collo/multistart.hpp"
#include "collo/solution.hpp"
#include "collo/solvers/solve.hpp"
#include "collo/trajectory/resample.hpp"
#include "collo/trajectory/stitch.hpp"
#include "collo/trajectory/trajectory.hpp"
#include "collo/transcription/mesh.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/problem.hpp"
#include "collo/transcription/rate_limit.hpp"
#include "collo/transcription/transcription.hpp"
#include "collo/transcription/variables.hpp"
