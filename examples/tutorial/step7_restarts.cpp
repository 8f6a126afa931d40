// SPDX-License-Identifier: MIT
// Tutorial step 7 (docs/tutorial.md): warm starts, multi-start and stitching two phases.
// A point mass in the plane (x'' = u, y'' = v) goes from rest at (-2, 0) to rest at (2, 0) in
// 2 s, minimising the integral of |u|^2, around a disc of radius 1 centred at (0, 0.2). There
// are two local optima: below the disc (a detour to y = -0.8) and above it (to y = 1.2); the one
// below is cheaper, since it deviates less from the straight line.

#include <cmath>
#include <collo/collo.hpp>
#include <collo/solvers/ipopt.hpp>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

struct PointMass {
  static constexpr int nx = 4, nu = 2;  // [x, y, x', y'], [x'', y'']
  template <class T>
  void dynamics(const collo::Vector<T, nx>& s, const collo::Vector<T, nu>& u,
                collo::Vector<T, nx>& sdot) const {
    sdot << s[2], s[3], u[0], u[1];
  }
};

using Problem = collo::OptimalControlProblem<PointMass>;
constexpr double kCentreY = 0.2;

Problem make_detour(double from_x, double to_x, double centre_x = 0.0) {
  using collo::var::x;
  Problem problem(PointMass{}, collo::RadauIIA<3>{}, collo::Mesh::fixed(20, 2.0));
  problem.fix_initial_state(Eigen::Vector4d(from_x, 0, 0, 0));
  problem.fix_final_state(Eigen::Vector4d(to_x, 0, 0, 0));
  problem.add_path_constraint(
      collo::reads(x(0), x(1)),
      [centre_x](const auto& px, const auto& py) {
        return (px - centre_x) * (px - centre_x) + (py - kCentreY) * (py - kCentreY);
      },
      1.0, std::numeric_limits<double>::infinity());  // outside the disc
  problem.add_cost(collo::ControlEffort(1.0));
  return problem;
}

// A guess that bends the straight line by `height` at mid-course: y = height sin(pi t / T).
Eigen::VectorXd detour_guess(const Problem& problem, double from_x, double to_x, double height) {
  using collo::var::x;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(problem.grid().nlp_variables());
  const Eigen::VectorXd t = problem.grid().times(z.data());
  const double T = t[t.size() - 1];
  for (int k = 0; k < t.size(); ++k) {
    z[problem.variable(x(0), k)] = from_x + (to_x - from_x) * t[k] / T;
    z[problem.variable(x(1), k)] = height * std::sin(std::numbers::pi * t[k] / T);
  }
  return z;
}

double lowest_y(const collo::Solution& s) { return s.values(collo::var::x(1)).minCoeff(); }

int main() {
  // Multi-start: 6 restarts, each from a detour of random height in [-1.5, 1.5], reproducible
  // from the base seed. One thread: Ipopt's MUMPS is not thread-safe (run solves in parallel
  // through collo/solvers/isolated.hpp, child processes, instead).
  const Problem nominal = make_detour(-2, 2);
  const auto restarts =
      collo::run_restarts(6, /*base_seed=*/42, /*threads=*/1, [&](int, std::uint64_t seed) {
        const double height =
            collo::perturb(Eigen::VectorXd::Zero(1), {{.index = 0, .half_width = 1.5}}, seed)[0];
        Problem problem = nominal;
        problem.set_guess(detour_guess(problem, -2, 2, height));
        return collo::solve(problem, collo::IpoptOptions{});
      });
  const collo::Solution* best = nullptr;
  double cheapest_above = std::numeric_limits<double>::infinity();
  for (const auto& r : restarts) {
    const collo::Solution& s = *r.value;
    const bool below = lowest_y(s) < 0;
    std::printf("restart %d: %s, passes %s, J = %.4f\n", r.index, collo::to_string(s.status),
                below ? "below" : "above", s.objective);
    if (!s.success()) continue;
    if (!below) cheapest_above = std::min(cheapest_above, s.objective);
    if (best == nullptr || s.objective < best->objective) best = &s;
  }

  // Warm start: the disc moved 5 cm to the right is a nearby problem; the best solution is a
  // guess close to its optimum, against the cold start from the straight line.
  Problem moved = make_detour(-2, 2, /*centre_x=*/0.05);
  moved.set_guess(detour_guess(moved, -2, 2, -1.0));
  const collo::Solution cold = collo::solve(moved, collo::IpoptOptions{});
  // The earlier solution's NLP vector (its trajectories interpolated if the mesh differs), and
  // Ipopt's barrier started small, since the guess is already near the optimum:
  moved.set_guess(*best);
  collo::IpoptOptions near;
  near.numeric_options["mu_init"] = 1e-6;
  const collo::Solution warm = collo::solve(moved, near);
  std::printf("moved disc: cold start %d iterations, warm start %d, J = %.4f\n", cold.iterations,
              warm.iterations, warm.objective);

  // Stitching: the way back, solved as its own phase, joined to the best way there.
  const collo::Solution back = collo::solve(make_detour(2, -2), collo::IpoptOptions{});
  const collo::Trajectory there_and_back =
      collo::stitch({collo::from_solution(*best, "there"), collo::from_solution(back, "back")});
  std::printf("stitched: %d rows, t from %.1f to %.1f s, phases %s and %s\n",
              static_cast<int>(there_and_back.t.size()), there_and_back.t[0],
              there_and_back.t[there_and_back.t.size() - 1], there_and_back.phase_names[0].c_str(),
              there_and_back.phase_names[1].c_str());
  std::string refused;
  try {  // the way there twice does not join: it ends at x = 2 and starts at x = -2
    collo::stitch({collo::from_solution(*best, "there"), collo::from_solution(*best, "again")});
  } catch (const collo::Error& e) {
    refused = e.what();
  }
  std::printf("stitching 'there' twice: %s\n", refused.empty() ? "accepted" : "refused");

  bool ok = best != nullptr && lowest_y(*best) <= kCentreY - 1.0 + 1e-6 &&
            best->objective < cheapest_above && std::isfinite(cheapest_above) && warm.success() &&
            cold.success() && warm.iterations < cold.iterations &&
            std::abs(warm.objective - cold.objective) < 1e-6 &&
            there_and_back.t.size() == best->t.size() + back.t.size() - 1 &&
            std::abs(there_and_back.t[there_and_back.t.size() - 1] - 4.0) < 1e-12 &&
            !refused.empty();
  if (!ok)
    std::fprintf(stderr,
                 "step 7: expected the best restart below the disc (y <= -0.8) and cheaper than "
                 "one above, a warm start in fewer iterations to the cold start's optimum, a "
                 "4 s stitched trajectory and the mismatched stitch refused\n");
  return ok ? 0 : 1;
}
