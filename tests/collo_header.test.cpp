// SPDX-License-Identifier: MIT
// collo/collo.hpp on its own gives every Eigen-only public header: this file includes nothing
// else of collo's and uses a symbol of each header the umbrella lists.

#include <catch2/catch.hpp>
#include <collo/collo.hpp>

#include <sstream>

namespace {
struct Integrator1 {  // x' = u
  static constexpr int nx = 1, nu = 1;
  template <class T>
  void dynamics(const collo::Vector<T, nx>&, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& xdot) const {
    xdot[0] = u[0];
  }
};
}  // namespace

TEST_CASE("collo.hpp alone provides every Eigen-only public header", "[umbrella]") {
  // ad/derivatives.hpp, ad/jet.hpp
  const auto g = collo::gradient([](const auto& p) { return p(0) * p(0); }, Eigen::Vector2d(3, 1));
  CHECK(g.gradient[0] == 6);
  CHECK(collo::value(collo::Jet<double, 1>(2.0)) == 2.0);
  // atomic_directory.hpp, atomic_file.hpp
  CHECK_THROWS_AS(collo::AtomicDirectory("", false), collo::Error);
  CHECK_THROWS_AS(collo::write_atomically("/nonexistent-collo-dir/f", [](std::ostream&) {}),
                  collo::Error);
  // directory_lock.hpp
  CHECK_THROWS_AS(collo::PathLock(""), collo::Error);
  // contact/complementarity.hpp
  const collo::contact::Options contact_options;
  CHECK(contact_options.friction > 0);
  // error.hpp
  CHECK_THROWS_AS(collo::Mesh::fixed(0, 1.0), collo::Error);
  // integrators/integrator.hpp, integrators/radau_iia.hpp
  CHECK(collo::integrator_from_name("radau3").stages == 3);
  CHECK(collo::radau_iia(2).order == 3);
  // model/policy.hpp
  STATIC_REQUIRE(collo::DynamicsPolicy<Integrator1>);
  // multistart.hpp
  CHECK(collo::restart_seed(0, 0) == 0xe220a8397b1dcdafULL);
  // solution.hpp
  CHECK(std::string(collo::to_string(collo::SolveStatus::time_limit)) == "time_limit");
  // trajectory/trajectory.hpp, trajectory/stitch.hpp, trajectory/resample.hpp
  collo::Trajectory t;
  t.t = Eigen::Vector2d(0, 1);
  t.x = Eigen::MatrixXd::Zero(2, 1);
  t.u = Eigen::MatrixXd::Zero(2, 0);
  t.phase_names = {"a"};
  t.phase_of_row = {0, 0};
  CHECK(collo::stitch({t}).rows() == 2);
  CHECK(collo::resample(t, 10.0, collo::ResampleSpec{{collo::Interpolation::linear}, {}}).rows() ==
        11);
  // transcription/mesh.hpp, node_range.hpp, problem.hpp, rate_limit.hpp and costs/*
  collo::OptimalControlProblem<Integrator1> problem(Integrator1{}, collo::RadauIIA<1>{},
                                                    collo::Mesh::fixed(2, 1.0));
  collo::add_rate_limit(problem, collo::var::u(0), 1.0, collo::NodeRange::all());
  // transcription/formulation.hpp
  CHECK(std::string(collo::to_string(problem.formulation())) ==
        collo::to_string(collo::default_formulation<Integrator1>));
  problem.add_cost(collo::ControlEffort(1.0));
  problem.add_cost(collo::FinalTime(1.0));
  problem.add_cost(collo::TerminalCost([](const auto& x) { return x[0]; }));
  problem.add_cost(
      collo::IntegralCost(collo::reads(collo::var::x(0)), [](const auto& x0) { return x0; }));
  problem.add_cost(collo::SumCost(
      collo::reads(collo::var::u(0)), [](const auto& u) { return u; }, 1.0));
  // transcription/transcription.hpp, variables.hpp
  const collo::Transcription transcription = collo::transcribe(problem);
  CHECK(transcription.nlp().variables() > 0);
  // contact/penalty.hpp
  CHECK(collo::contact::PenaltyOptions{}.stiffness > 0);
}
