// SPDX-License-Identifier: MIT
// Two NLPs transcribed from one problem share nothing: evaluated from two threads at once, at
// different points, many times, each gives exactly the serial results. (The bodies' motion caches
// are each NLP's own data; pure collo, no solver.)

#include <catch2/catch.hpp>
#include <collo/collo.hpp>
#include <collo/mechanics/lagrangian_system.hpp>

#include <random>
#include <thread>
#include <vector>

#include "../support/arm.hpp"

namespace {

// A two-link arm on a sliding base: bodies (with motion caches), a potential, damping,
// actuation and a point force.
using collo_test::Arm;
using Policy = collo::mechanics::LagrangianSystem<Arm>;

struct Results {
  Eigen::VectorXd g, jacobian, hessian, gradient;
  double f = 0;
  bool operator==(const Results& o) const {
    // Bitwise: the same doubles, not close ones.
    auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return a.size() == b.size() &&
             std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
    };
    return same(g, o.g) && same(jacobian, o.jacobian) && same(hessian, o.hessian) &&
           same(gradient, o.gradient) && std::memcmp(&f, &o.f, sizeof f) == 0;
  }
};

Results evaluate(collo::nlp::SparseNlp& nlp, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& lambda) {
  Results r;
  r.g.resize(nlp.constraints());
  r.jacobian.resize(nlp.jacobian_pattern().size());
  r.hessian.resize(nlp.hessian_pattern().size());
  r.gradient.resize(nlp.variables());
  nlp.constraint_values(x.data(), r.g.data());
  r.f = nlp.objective(x.data());
  nlp.gradient(x.data(), r.gradient.data());
  nlp.jacobian_values(x.data(), r.jacobian.data());
  nlp.hessian_values(x.data(), 0.7, lambda.data(), r.hessian.data());
  return r;
}

}  // namespace

TEST_CASE("two NLPs of one problem evaluated from two threads give the serial results",
          "[mechanics][threads]") {
  collo::OptimalControlProblem<Policy> problem(Policy{}, collo::radau_iia(3),
                                               collo::Mesh::variable(12, 1.0));
  problem.guess_linear(Eigen::VectorXd::LinSpaced(6, 0.1, 0.6),
                       Eigen::VectorXd::LinSpaced(6, -0.4, 0.9));
  problem.add_cost(
      collo::IntegralCost(collo::reads(collo::var::u(0), collo::var::u(1)),
                          [](const auto& u0, const auto& u1) { return u0 * u0 + u1 * u1; }));

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  collo::nlp::SparseNlp reference = collo::transcribe_nlp(problem);
  // Two points per thread, so each NLP's caches are invalidated at every other call.
  std::vector<Eigen::VectorXd> points(4);
  for (auto& x : points) {
    x = reference.initial_guess();
    for (int i = 0; i < x.size(); ++i) x[i] += 0.5 * unit(rng);
  }
  Eigen::VectorXd lambda(reference.constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);

  std::vector<Results> serial;
  for (const auto& x : points) {
    auto nlp = collo::transcribe_nlp(problem);
    serial.push_back(evaluate(nlp, x, lambda));
  }
  REQUIRE_FALSE(serial[0] == serial[1]);  // the points differ, and so do the results

  constexpr int kRounds = 300;
  int mismatches[2] = {0, 0};
  std::vector<collo::nlp::SparseNlp> nlps;
  nlps.push_back(collo::transcribe_nlp(problem));
  nlps.push_back(collo::transcribe_nlp(problem));
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < kRounds; ++round) {
        const int which = 2 * t + round % 2;
        if (!(evaluate(nlps[t], points[which], lambda) == serial[which])) ++mismatches[t];
      }
    });
  for (auto& thread : threads) thread.join();
  CHECK(mismatches[0] == 0);
  CHECK(mismatches[1] == 0);
}
