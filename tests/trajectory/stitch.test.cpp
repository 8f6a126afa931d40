// SPDX-License-Identifier: MIT
// Trajectory from a Solution, phase transforms, and stitching phases with junction checks. The
// Solutions are filled by hand: no solver needed.

#include <catch2/catch.hpp>
#include <collo/trajectory/stitch.hpp>

using Catch::Contains;

namespace {

// A 2-state, 1-control solution on t = t0 + {0, 0.1, 0.3, 0.6}: x0 = position, x1 = velocity.
collo::Solution make_solution(double t0, double x_start) {
  collo::Solution s;
  s.nq = 1;
  s.nu = 1;
  s.t = (Eigen::VectorXd(4) << 0, 0.1, 0.3, 0.6).finished().array() + t0;
  s.x.resize(4, 2);
  s.x << x_start, 1,     //
      x_start + 0.1, 1,  //
      x_start + 0.3, 1,  //
      x_start + 0.6, 1;  //
  s.u = (Eigen::MatrixXd(4, 1) << 5, 5, 6, 7).finished();
  s.node = {0, 1, 2, 3};
  return s;
}

// Two states (left, right) and two controls (left, right torque).
collo::Trajectory make_phase(std::string name, Eigen::MatrixXd x, Eigen::MatrixXd u) {
  collo::Trajectory p;
  p.t = Eigen::VectorXd::LinSpaced(x.rows(), 0.0, 0.1 * static_cast<double>(x.rows() - 1));
  p.x = std::move(x);
  p.u = std::move(u);
  p.phase_names = {std::move(name)};
  p.phase_of_row.assign(p.t.size(), 0);
  return p;
}

}  // namespace

TEST_CASE("from_solution copies the grid trajectory as one phase", "[trajectory][stitch]") {
  const collo::Solution s = make_solution(0.0, 0.0);
  const collo::Trajectory tr = collo::from_solution(s, "stance", {"x", "xd"}, {"F"});
  CHECK(tr.t == s.t);
  CHECK(tr.x == s.x);
  CHECK(tr.u == s.u);
  CHECK(tr.phase_names == std::vector<std::string>{"stance"});
  CHECK(tr.phase_of_row == std::vector<int>{0, 0, 0, 0});
  CHECK(tr.state_name(1) == "xd");
  CHECK(tr.control_name(0) == "F");
  CHECK(tr.final_state() == Eigen::Vector2d(0.6, 1));

  collo::Solution no_controls = s;
  no_controls.u.resize(0, 0);
  CHECK(collo::from_solution(no_controls, "free").u.rows() == 4);

  collo::Solution empty;
  CHECK_THROWS_WITH(collo::from_solution(empty, "p"), Contains("no time points"));
  collo::Solution bad_u = s;
  bad_u.u.resize(3, 1);
  CHECK_THROWS_WITH(collo::from_solution(bad_u, "p"),
                    Contains("u has 3 rows") && Contains("expected 4"));
  CHECK_THROWS_WITH(collo::from_solution(s, "p", {"only one"}),
                    Contains("state_names has size 1") && Contains("expected 0 or 2"));
}

TEST_CASE("stitch makes time continuous and keeps one row per junction", "[trajectory][stitch]") {
  // The second solution starts at t = 5 and its position where the first one ends.
  const collo::Trajectory a = collo::from_solution(make_solution(0.0, 0.0), "A");
  const collo::Trajectory b = collo::from_solution(make_solution(5.0, 0.6), "B");
  const collo::Trajectory c = collo::from_solution(make_solution(-1.0, 1.2), "C");
  const collo::Trajectory abc = collo::stitch({a, b, c});

  REQUIRE(abc.rows() == 4 + 3 + 3);
  const Eigen::VectorXd expected_t =
      (Eigen::VectorXd(10) << 0, 0.1, 0.3, 0.6, 0.7, 0.9, 1.2, 1.3, 1.5, 1.8).finished();
  for (int k = 0; k < 10; ++k) CHECK(abc.t[k] == Approx(expected_t[k]).margin(1e-14));
  CHECK(abc.t[3] == a.t[3]);  // the junction time is exactly the previous phase's last time
  CHECK(abc.phase_names == std::vector<std::string>{"A", "B", "C"});
  CHECK(abc.phase_of_row == std::vector<int>{0, 0, 0, 1, 1, 1, 2, 2, 2, 2});
  // Position is continuous 0 .. 1.8; at each junction the next phase's first row is kept (its
  // control 5, not the previous phase's last control 7).
  for (int k = 0; k < 10; ++k) CHECK(abc.x(k, 0) == Approx(expected_t[k]));
  CHECK(abc.u(2, 0) == 6);
  CHECK(abc.u(3, 0) == 5);
  CHECK(abc.u(6, 0) == 5);
  CHECK(abc.u(9, 0) == 7);

  // A single phase comes back unchanged.
  const collo::Trajectory only = collo::stitch({a});
  CHECK(only.t == a.t);
  CHECK(only.x == a.x);

  // A stitched trajectory can itself be a phase: its phases are kept.
  const collo::Trajectory nested = collo::stitch({collo::stitch({a, b}), c});
  CHECK(nested.phase_names == abc.phase_names);
  CHECK(nested.phase_of_row == abc.phase_of_row);
  CHECK(nested.x == abc.x);
}

TEST_CASE("stitch refuses states that do not meet at a junction", "[trajectory][stitch]") {
  const collo::Trajectory a = collo::from_solution(make_solution(0.0, 0.0), "stance A");
  collo::Solution sb = make_solution(0.0, 0.6);
  sb.x(0, 1) = 1.25;        // velocity jumps by 0.25
  sb.x(0, 0) = 0.6 + 1e-3;  // position by 1e-3: the velocity is the worst
  const collo::Trajectory b = collo::from_solution(sb, "flight", {}, {});

  CHECK_THROWS_WITH(collo::stitch({a, b}),
                    Contains("junction 1") && Contains("'stance A' -> 'flight'") &&
                        Contains("state 1 (x1)") && Contains("mismatch 0.25"));

  collo::StitchOptions skip_velocity;
  skip_velocity.skip_states = {1};
  CHECK_THROWS_WITH(collo::stitch({a, b}, skip_velocity),
                    Contains("state 0 (x0)") && Contains("mismatch 0.001"));
  skip_velocity.tolerance = 2e-3;
  CHECK(collo::stitch({a, b}, skip_velocity).rows() == 7);

  // 10 % relative: |1 - 1.25| = 0.25 > 0.1 * 1.25; 20 % passes.
  collo::StitchOptions relative;
  relative.tolerance = 2e-3;
  relative.relative_tolerance = 0.1;
  CHECK_THROWS_WITH(collo::stitch({a, b}, relative), Contains("state 1"));
  relative.relative_tolerance = 0.2;
  CHECK(collo::stitch({a, b}, relative).rows() == 7);

  collo::Solution snan = make_solution(0.0, 0.6);
  snan.x(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(collo::stitch({a, collo::from_solution(snan, "nan")}),
                    Contains("state 1") && Contains("nan"));
}

TEST_CASE("stitch refuses bad phase lists", "[trajectory][stitch][errors]") {
  const collo::Trajectory a = collo::from_solution(make_solution(0.0, 0.0), "A");
  CHECK_THROWS_WITH(collo::stitch({}), Contains("no phases"));

  collo::Trajectory three_states = a;
  three_states.x.conservativeResize(Eigen::NoChange, 3);
  three_states.x.col(2).setZero();
  CHECK_THROWS_WITH(collo::stitch({a, three_states}),
                    Contains("phases[1] has 3 states") && Contains("expected 2"));

  collo::Trajectory no_controls = a;
  no_controls.u.resize(4, 0);
  CHECK_THROWS_WITH(collo::stitch({a, no_controls}),
                    Contains("phases[1] has 0 controls") && Contains("expected 1"));

  collo::Trajectory short_phase = a;
  short_phase.t.resize(1);
  short_phase.x.conservativeResize(1, Eigen::NoChange);
  short_phase.u.conservativeResize(1, Eigen::NoChange);
  short_phase.phase_of_row = {0};
  CHECK_THROWS_WITH(collo::stitch({a, short_phase}),
                    Contains("phases[1] has 1 row") && Contains("at least 2"));

  collo::Trajectory bad_rows = a;
  bad_rows.phase_of_row = {0, 0, 0, 1};
  CHECK_THROWS_WITH(collo::stitch({bad_rows}),
                    Contains("phases[0]: phase_of_row[3] is 1") && Contains("expected 0 .. 0"));

  collo::StitchOptions bad_skip;
  bad_skip.skip_states = {2};
  CHECK_THROWS_WITH(collo::stitch({a}, bad_skip),
                    Contains("skip_states[0] is 2") && Contains("expected 0 .. 1"));

  // Names: the first phase that has them gives them; the others must agree.
  collo::Trajectory b = collo::from_solution(make_solution(0.0, 0.6), "B", {"p", "v"}, {"F"});
  collo::Trajectory c = collo::from_solution(make_solution(0.0, 1.2), "C", {"v", "p"});
  CHECK_THROWS_WITH(collo::stitch({a, b, c}),
                    Contains("phases[2] has other state_names than the phases before it"));
  c.state_names.clear();
  c.control_names = {"G"};
  CHECK_THROWS_WITH(collo::stitch({a, b, c}), Contains("phases[2] has other control_names"));
  c.control_names.clear();
  const collo::Trajectory abc = collo::stitch({a, b, c});
  CHECK(abc.state_names == b.state_names);
  CHECK(abc.control_names == b.control_names);
}

TEST_CASE("a phase transform swaps legs and carries a coordinate forward",
          "[trajectory][stitch][transform]") {
  // States [x_b, left, right]; controls [left torque, right torque].
  collo::Trajectory stride;
  stride.t = Eigen::Vector3d(0, 0.2, 0.5);
  stride.x.resize(3, 3);
  stride.x << 0.0, 1.0, 2.5,  //
      0.1, 1.5, 1.8,          //
      0.3, 2.0, 1.0;          //
  stride.u.resize(3, 2);
  stride.u << 10, 20,  //
      11, 21,          //
      12, 22;          //
  stride.phase_names = {"stride 1"};
  stride.phase_of_row = {0, 0, 0};

  // The mirrored stride starts with the legs swapped and x_b where this stride ends.
  collo::PhaseTransform swap;
  swap.permutation = {0, 2, 1};
  swap.control_permutation = {1, 0};
  swap.shifted_states = {0};
  collo::Trajectory mirrored = collo::apply_transform(stride, swap, stride.final_state());
  mirrored.phase_names = {"stride 2"};

  CHECK(mirrored.x.col(0).isApprox(Eigen::Vector3d(0.3, 0.4, 0.6)));
  CHECK(mirrored.x.col(1) == stride.x.col(2));
  CHECK(mirrored.x.col(2) == stride.x.col(1));
  CHECK(mirrored.u.col(0) == stride.u.col(1));
  CHECK(mirrored.u.col(1) == stride.u.col(0));
  CHECK(mirrored.t == stride.t);

  // The left leg ends at 2.0 but the right one started at 2.5: no match at the junction...
  CHECK_THROWS_WITH(collo::stitch({stride, mirrored}), Contains("'stride 1' -> 'stride 2'") &&
                                                           Contains("state 1") &&
                                                           Contains("mismatch 0.5"));
  // ... but a symmetric stride (each leg ends where the other started) continues.
  stride.x(0, 2) = 2.0;
  mirrored = collo::apply_transform(stride, swap, stride.final_state());
  const collo::Trajectory two = collo::stitch({stride, mirrored});
  CHECK(two.rows() == 5);
  CHECK(two.x.col(0).isApprox((Eigen::VectorXd(5) << 0, 0.1, 0.3, 0.4, 0.6).finished()));
  CHECK(two.t[4] == Approx(1.0));

  // Without shifted states no previous end is needed; the identity changes nothing.
  const collo::Trajectory same = collo::apply_transform(stride, collo::PhaseTransform{});
  CHECK(same.x == stride.x);
  CHECK(same.u == stride.u);
}

TEST_CASE("a phase transform refuses what is not a permutation", "[trajectory][stitch][errors]") {
  collo::Trajectory p = make_phase("p", Eigen::MatrixXd::Zero(3, 3), Eigen::MatrixXd::Zero(3, 2));
  collo::PhaseTransform t;
  t.permutation = {0, 1};
  CHECK_THROWS_WITH(collo::apply_transform(p, t),
                    Contains("PhaseTransform::permutation has size 2") && Contains("expected 3"));
  t.permutation = {0, 1, 3};
  CHECK_THROWS_WITH(collo::apply_transform(p, t),
                    Contains("permutation[2] is 3") && Contains("expected 0 .. 2"));
  t.permutation = {0, 1, 1};
  CHECK_THROWS_WITH(collo::apply_transform(p, t), Contains("permutation[2] repeats 1"));
  t.permutation = {2, 0, 1};
  t.control_permutation = {0, 0};
  CHECK_THROWS_WITH(collo::apply_transform(p, t),
                    Contains("PhaseTransform::control_permutation[1] repeats 0"));
  t.control_permutation = {};
  t.shifted_states = {0};
  CHECK_THROWS_WITH(collo::apply_transform(p, t),
                    Contains("previous_end has size 0") && Contains("expected 3"));
  t.shifted_states = {3};
  CHECK_THROWS_WITH(collo::apply_transform(p, t, Eigen::Vector3d::Zero()),
                    Contains("shifted_states[0] is 3"));
}
