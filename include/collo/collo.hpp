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

/// @mainpage collo
/// A header-only C++20 library for trajectory optimisation by direct collocation. This is the
/// reference of every public symbol of include/collo/; to learn the library, start with
/// docs/tutorial.md (eight steps, each a program under examples/tutorial/), then docs/howto.md
/// and docs/architecture.md. The entry points: collo::OptimalControlProblem (a problem, by
/// handle: collo::var), collo::Mesh, collo::RadauIIA, the costs (collo::ControlEffort,
/// collo::FinalTime, collo::IntegralCost), collo::solve with collo::IpoptOptions or
/// collo::NloptOptions, and collo::Solution; collo::mechanics::LagrangianSystem for models from
/// bodies and joints, collo::contact for contact.

#include "collo/ad/derivatives.hpp"
#include "collo/ad/jet.hpp"
#include "collo/atomic_directory.hpp"
#include "collo/atomic_file.hpp"
#include "collo/constraints/average_rate.hpp"
#include "collo/constraints/boundary.hpp"
#include "collo/constraints/bounds.hpp"
#include "collo/constraints/linear.hpp"
#include "collo/constraints/link.hpp"
#include "collo/constraints/periodicity.hpp"
#include "collo/constraints/rate_limit.hpp"
#include "collo/contact/complementarity.hpp"
#include "collo/contact/penalty.hpp"
#include "collo/costs/control_effort.hpp"
#include "collo/costs/final_time.hpp"
#include "collo/costs/integral.hpp"
#include "collo/costs/sum.hpp"
#include "collo/costs/terminal.hpp"
#include "collo/directory_lock.hpp"
#include "collo/error.hpp"
#include "collo/integrators/integrator.hpp"
#include "collo/integrators/radau_iia.hpp"
#include "collo/model/forward_dynamics.hpp"
#include "collo/model/policy.hpp"
#include "collo/multistart.hpp"
#include "collo/solution.hpp"
#include "collo/solvers/solve.hpp"
#include "collo/trajectory/resample.hpp"
#include "collo/trajectory/stitch.hpp"
#include "collo/trajectory/trajectory.hpp"
#include "collo/transcription/formulation.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/mesh.hpp"
#include "collo/transcription/node_range.hpp"
#include "collo/transcription/problem.hpp"
#include "collo/transcription/transcription.hpp"
#include "collo/transcription/variables.hpp"
