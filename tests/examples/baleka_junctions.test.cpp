// SPDX-License-Identifier: MIT
// Where the transitions meet the gait (eq. 32): the stitched plan is continuous there, because a
// robot cannot follow a jump. 5.3.2's 10 % relaxation let the 0.5 m/s deceleration start 4.1 cm
// above the gait's end, and eq. 32's free deflections let the 4.0 m/s one start with a sole
// deflecting at 819 m/s (docs/baleka.md, "The junctions").

#include <catch2/catch.hpp>
#include <cmath>

#include "../../examples/baleka/studies/baleka_pipeline.hpp"

namespace {

constexpr int kNq = baleka::Model::nq;

/// The largest difference between `a` and `b` over the states a junction matches, and which.
std::pair<double, int> junction_jump(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                     bool with_deflections) {
  const std::vector<int> skip = baleka::unmatched_states(with_deflections);
  std::pair<double, int> worst{0.0, -1};
  for (int i = 0; i < a.size(); ++i) {
    if (std::find(skip.begin(), skip.end(), i) != skip.end()) continue;
    const double d = std::abs(a[i] - b[i]);
    if (d > worst.first) worst = {d, i};
  }
  return worst;
}

}  // namespace

TEST_CASE("Baleka junctions: the transitions meet the 1.5 m/s gait without a jump",
          "[baleka][locomotion]") {
  baleka::GaitOptions o = baleka::gait_setup(1.5, 20);
  baleka::use_dissertation_order(o, baleka::speed_class(1.5));
  const baleka::StagedResult gait = baleka::solve_gait(o, baleka::ipopt_options());
  REQUIRE(gait.final.success());
  const collo::Solution& g = gait.final;
  const int N = o.problem.nodes;

  baleka::TransitionOptions t = baleka::acceleration_setup(1.5);
  t.problem.nodes = 25;
  baleka::TransitionOptions d = baleka::deceleration_setup(1.5);
  d.problem.nodes = 25;
  // The defaults: matched to 5 mm (m, rad, m/s, rad/s), the deceleration's soles included.
  CHECK(t.relaxation == 0);
  CHECK(d.floor == 0.005);
  CHECK(d.match_deflections);

  const baleka::StagedResult acc =
      baleka::accelerate(g.x.row(0).transpose(), (*o.problem.schedule_a)[1],
                         (*o.problem.schedule_b)[1], t, baleka::ipopt_options());
  INFO("acceleration: " << acc.final.solver_status << " " << acc.final.worst_violation);
  REQUIRE(acc.final.success());
  const Eigen::VectorXd gait_end = baleka::swap_legs(g.x.bottomRows(1).transpose());
  const baleka::StagedResult dec = baleka::decelerate(
      gait_end, (*o.problem.schedule_b)[N], (*o.problem.schedule_a)[N], d, baleka::ipopt_options());
  INFO("deceleration: " << dec.final.solver_status << " " << dec.final.worst_violation);
  REQUIRE(dec.final.success());

  // Into the gait: every state but x_b and the deflections within 5 mm / 5 mrad / 5 mm/s.
  const auto [into, into_state] =
      junction_jump(acc.final.x.bottomRows(1).transpose(), g.x.row(0).transpose(), false);
  INFO("largest jump into the gait: " << into << " in state " << into_state);
  CHECK(into <= 0.005 + 1e-6);
  // Out of the gait: the same, the soles' deflections and their rates included.
  Eigen::VectorXd dec_start = dec.final.x.row(0).transpose();
  dec_start[baleka::XB] = gait_end[baleka::XB];
  const auto [out, out_state] = junction_jump(dec_start, gait_end, true);
  INFO("largest jump out of the gait: " << out << " in state " << out_state);
  CHECK(out <= 0.005 + 1e-6);
  for (const baleka::LegIndex& leg : {baleka::kLegA, baleka::kLegB})
    CHECK(std::abs(dec.final.x(0, kNq + leg.deflection) - gait_end[kNq + leg.deflection]) <=
          0.005 + 1e-6);

  // The stitched plan's junctions, checked to the same 5 mm by stitch_locomotion itself.
  const collo::Trajectory stitched =
      baleka::stitch_locomotion(acc.final, g, 1, dec.final, t.relaxation, t.floor);
  CHECK(stitched.final_time() ==
        Approx(acc.final.final_time() + 2 * g.final_time() + dec.final.final_time()));

  // A state on the match's bound passes it by Ipopt's bound relaxation (1e-8): accepted; by
  // more than the solver's slack: refused, with the junction named.
  collo::Solution on_bound = acc.final;
  const int last = static_cast<int>(on_bound.t.size()) - 1;
  on_bound.x(last, kNq + baleka::XB) = g.x(0, kNq + baleka::XB) + t.floor + 2e-8;
  CHECK_NOTHROW(baleka::stitch_locomotion(on_bound, g, 1, dec.final, t.relaxation, t.floor));
  on_bound.x(last, kNq + baleka::XB) = g.x(0, kNq + baleka::XB) + t.floor + 1e-4;
  CHECK_THROWS_WITH(baleka::stitch_locomotion(on_bound, g, 1, dec.final, t.relaxation, t.floor),
                    Catch::Contains("junction 1 ('acceleration' -> 'gait 1a')"));

  // 5.3.2's 10 % is still there on request, and then the junctions may jump (by up to 10 % of
  // the body's height, 3.5 cm at 0.35 m): the check refuses such a plan at 5 mm.
  baleka::TransitionOptions loose = d;
  loose.relaxation = 0.1;
  loose.floor = 0.02;
  loose.match_deflections = false;
  const baleka::StagedResult dec_loose =
      baleka::decelerate(gait_end, (*o.problem.schedule_b)[N], (*o.problem.schedule_a)[N], loose,
                         baleka::ipopt_options());
  REQUIRE(dec_loose.final.success());
  Eigen::VectorXd loose_start = dec_loose.final.x.row(0).transpose();
  loose_start[baleka::XB] = gait_end[baleka::XB];
  const double loose_jump = junction_jump(loose_start, gait_end, false).first;
  INFO("largest jump with 5.3.3's 10 %: " << loose_jump);
  CHECK(loose_jump > 0.005);
  CHECK_THROWS_AS(baleka::stitch_locomotion(acc.final, g, 1, dec_loose.final, 0, 0.005),
                  collo::Error);
}
