// SPDX-License-Identifier: MIT
// Tutorial step 6 (docs/tutorial.md): contact, first through complementarity, then with a known
// contact order.
// A one-legged hopper: a body (10 kg) on a telescoping massive foot (1 kg), q = [x, y_body,
// y_foot], the leg force u pushing the two apart. It starts and ends standing at rest; at
// t = T/2 the foot must be 10 cm above the ground, so it has to jump. Where and when the foot is
// on the ground is not given: the complementarity of contact::add_complementarity finds it.
// Physics that does not come from collo checks the answer: no ground force in flight, y GRF = 0
// to the relaxation's bound, and the hopper's momentum in flight falls at exactly M g.

#include <cmath>
#include <collo/collo.hpp>
#include <collo/contact/complementarity.hpp>
#include <collo/mechanics/lagrangian_system.hpp>
#include <collo/solvers/ipopt.hpp>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

constexpr int X = 0, YB = 1, YF = 2;                    // coordinates
constexpr int GRF_Y = 0, GRF_X_POS = 1, GRF_X_NEG = 2;  // forces f

struct Hopper {
  static constexpr int nq = 3, nu = 1, nf = 3;
  double body_mass = 10.0, foot_mass = 1.0, g = 9.81;

  static auto foot_position() {          // the contact point: the foot at (x, y_foot)
    return [](const auto& c, auto& p) {  // c = [x, y_foot]
      p[0] = c[0];
      p[1] = c[1];
    };
  }
  auto terms() const {
    using namespace collo::mechanics;
    auto body_of = [](const auto& c, auto& pose) {  // c = [x, y] of body<X, Y>
      pose.position << c[0], c[1];
      pose.angle = 0.0 * c[0];  // it does not rotate
    };
    return std::tuple{body<X, YB>(body_mass, 0.0, body_of, g),
                      body<X, YF>(foot_mass, 0.0, body_of, g),
                      actuation<0, YB, YF>({1.0, -1.0}),  // u pushes the body up, the foot down
                      point_force<GRF_X_POS, GRF_Y, X, YF>(foot_position()),  // GRF_x+ and GRF_y
                      point_force<GRF_X_NEG, -1, X, YF>(foot_position(), -1.0)};  // -GRF_x-
  }
};

using System = collo::mechanics::LagrangianSystem<Hopper>;
using Problem = collo::OptimalControlProblem<System, collo::contact::Slacks<0>>;  // + V+-, GP
const auto foot =
    collo::contact::point<0, X, YF>(Hopper::foot_position(), {GRF_Y, GRF_X_POS, GRF_X_NEG});
constexpr int kIntervals = 30;
constexpr double kDuration = 1.0;

Problem make_hop() {
  using namespace collo::var;
  Problem problem(System{}, collo::RadauIIA<2>{}, collo::Mesh::fixed(kIntervals, kDuration));
  problem.bound(u(0), -1000.0, 1000.0);
  problem.add_path_constraint(
      collo::reads(q(YB), q(YF)),  // leg length in [0.4, 1] m
      [](const auto& yb, const auto& yf) { return yb - yf; }, 0.4, 1.0);
  const Eigen::VectorXd standing = (Eigen::VectorXd(6) << 0, 0.7, 0, 0, 0, 0).finished();
  problem.fix_initial_state(standing);
  problem.fix_final_state(standing);
  problem.bound(q(YF), 0.1, 1.0, collo::NodeRange::only(kIntervals / 2));  // the jump
  problem.guess_linear(standing, standing);
  problem.add_cost(collo::ControlEffort(1e-3));
  return problem;
}

struct Check {
  double largest_flight_force = 0, largest_product = 0, momentum_error = 0;
};

Check check(const collo::Solution& s, double total_mass, double g) {
  using namespace collo::var;
  const Eigen::VectorXd yf = s.values(q(YF)), grf = s.values(f(GRF_Y));
  const Hopper model;
  const Eigen::VectorXd p =  // vertical momentum
      model.body_mass * s.values(qd(YB)) + model.foot_mass * s.values(qd(YF));
  Check c;
  int flight_start = -1;
  for (int k = 1; k < s.t.size(); ++k) {
    c.largest_product = std::max(c.largest_product, yf[k] * grf[k]);
    const bool flying = yf[k] > 1e-3;
    if (flying) c.largest_flight_force = std::max(c.largest_flight_force, grf[k]);
    if (flying && flight_start < 0) flight_start = k;
    if (flying && flight_start >= 0)  // p(t) - p(t0) = -M g (t - t0) between flying points
      c.momentum_error = std::max(
          c.momentum_error,
          std::abs(p[k] - p[flight_start] + total_mass * g * (s.t[k] - s.t[flight_start])));
    if (!flying) flight_start = -1;
  }
  return c;
}

int main() {
  const Hopper model;
  const double total_mass = model.body_mass + model.foot_mass;
  collo::contact::Options contact;  // mu = 0.8, products relaxed to <= 1e-6

  // (a) Through contact: the solver chooses when the foot is down.
  Problem free_order = make_hop();
  collo::contact::add_complementarity(free_order, contact, foot);
  collo::IpoptOptions monotone;  // Ipopt's own barrier path: a lower local optimum here
  monotone.mu_strategy = "monotone";
  const collo::Solution a = collo::solve(free_order, monotone);

  // The contact order it found, node by node, then (b) the same hop with that order given: smooth
  // constraints instead of complementarity.
  collo::contact::Schedule order(kIntervals + 1, false);
  const Eigen::VectorXd yf = a.values(collo::var::q(YF));
  std::string pattern;
  for (int n = 1; n <= kIntervals; ++n) {
    order[n] = yf[n * a.stages] < 1e-4;
    pattern += order[n] ? '_' : '^';
  }
  Problem known_order = make_hop();
  collo::contact::add_scheduled_contact(known_order, contact, foot, order);
  known_order.set_guess(a);
  const collo::Solution b = collo::solve(known_order, monotone);

  bool ok = true;
  for (const auto& [name, s] : {std::pair{"complementarity", &a}, std::pair{"known order", &b}}) {
    const Check c = check(*s, total_mass, model.g);
    const bool physical =
        c.largest_flight_force <= 1e-3 && c.largest_product <= 2e-6 && c.momentum_error <= 1e-6;
    std::printf("%-16s %s, J = %.3f; GRF = 0 in flight, y_foot GRF <= 2e-6, dp/dt = -M g: %s\n",
                name, collo::to_string(s->status), s->objective, physical ? "yes" : "NO");
    if (!s->success() || !physical) {
      std::fprintf(stderr,
                   "step 6 (%s): expected success, no force in flight (got up to %.3g N, "
                   "expected < 1e-3), y GRF <= 2e-6 (got %.3g) and momentum falling at M g "
                   "(error %.3g, expected < 1e-6)\n",
                   name, c.largest_flight_force, c.largest_product, c.momentum_error);
      ok = false;
    }
  }
  std::printf("contact order    %s (_ stance, ^ flight, per node)\n", pattern.c_str());
  if (pattern.find('^') == std::string::npos || pattern.back() != '_') {
    std::fprintf(stderr, "step 6: expected a flight phase and the foot down at the end\n");
    ok = false;
  }
  return ok ? 0 : 1;
}
