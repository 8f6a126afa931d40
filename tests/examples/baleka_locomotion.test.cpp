// SPDX-License-Identifier: MIT
// Baleka II locomotion (dissertation 5.3) on reduced settings: half gaits that walk and run with
// the average speed of eq. 34 and the leg-swap periodicity of eq. 35, within the motor model and
// the knee limits; acceleration and deceleration stitched with them (eq. 32) and exported for a
// 1 kHz controller; the best-solution categories; bad input.

#include <catch2/catch.hpp>
#include <cmath>

#include "../../examples/baleka/studies/baleka_pipeline.hpp"

namespace {

using baleka::Model;
constexpr int nq = Model::nq;

double model_weight_newtons() {
  const baleka::Parameters p;
  return p.total_mass() * p.gravity;
}

baleka::GaitOptions reduced_gait(double speed, int nodes) {
  baleka::GaitOptions o = baleka::gait_setup(speed, nodes);
  baleka::use_dissertation_order(o, baleka::speed_class(speed));
  return o;
}

/// Every requirement of the issue on a steady gait solution.
void check_gait(const baleka::GaitOptions& o, const collo::Solution& s) {
  const Model model = baleka::detail::gait_model(o);
  const baleka::Parameters& p = model.parameters();
  const int last = static_cast<int>(s.t.size()) - 1;
  // Ipopt's tol 1e-6 bounds the scaled KKT error; unscaled rows may be a little above it.
  CHECK(s.constraint_violation < 1e-5);
  // Eq. 34: the average speed is the desired one.
  CHECK((s.x(last, baleka::XB) - s.x(0, baleka::XB)) / s.final_time() ==
        Approx(o.speed).epsilon(1e-6));
  // Eq. 35: each leg's start is the other leg's end.
  for (const auto& [first, end] : baleka::leg_swap_periodicity())
    CHECK(s.values(first)[0] == Approx(s.values(end)[last]).margin(1e-6));
  const double slope = p.torque_speed_slope(), stall = p.stall_torque();
  const baleka::Kinematics& k = model.kinematics();
  const int motors[4] = {baleka::kLegA.ul, baleka::kLegA.ur, baleka::kLegB.ul, baleka::kLegB.ur};
  for (int i = 1; i <= last; ++i) {
    for (int m = 0; m < 4; ++m) {
      const double torque = s.u(i, m), speed = s.x(i, nq + motors[m]);
      CHECK(std::abs(torque) <= p.torque_limit + 1e-6);
      CHECK(std::abs(torque - slope * speed) <= stall + 1e-6);
    }
    for (const baleka::LegIndex& leg : {baleka::kLegA, baleka::kLegB}) {
      for (double knee : {k.knee_left_angle(s.x(i, leg.ul), s.x(i, leg.ll)),
                          k.knee_right_angle(s.x(i, leg.ur), s.x(i, leg.lr))}) {
        CHECK(knee >= p.knee_min - 1e-6);
        CHECK(knee <= p.knee_max + 1e-6);
      }
    }
    for (int a = 0; a < 12; ++a)
      if (a % 6 >= 2) CHECK(1e-6 * s.auxiliary()(i, a) <= 1e-6 + 1e-12);  // GP <= 1e-6
  }
}

// A contact order from fig. 28's strings: '#' in contact, '.' in flight, one per node 1..N.
collo::contact::Schedule parse_order(const std::string& text) {
  collo::contact::Schedule s(text.size() + 1, false);
  for (std::size_t n = 0; n < text.size(); ++n) s[n + 1] = text[n] == '#';
  return s;
}

}  // namespace

TEST_CASE("Baleka 1.5 m/s half gait runs: flight phase, eq. 34-35, motor and knee limits",
          "[baleka][locomotion]") {
  const baleka::GaitOptions o = reduced_gait(1.5, 20);
  const baleka::StagedResult r = baleka::solve_gait(o, baleka::ipopt_options());
  INFO(r.final.solver_status << " " << r.final.worst_violation);
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  check_gait(o, r.final);
  const baleka::Metrics m = baleka::metrics_of(baleka::detail::gait_model(o), r.final);
  CHECK(m.flight);
  CHECK(m.torque_cost > 0);
  // The body cannot hold 1.5 m/s without pushing: its speed varies around the average.
  CHECK(m.min_speed < 1.5);
  CHECK(m.max_speed > 1.5);
  // Landing from flight, the feet push harder than the robot's weight.
  CHECK(m.peak_grf_y > model_weight_newtons());
}

TEST_CASE("Baleka gaits with the motors' friction come by continuation; a stop says where",
          "[baleka][locomotion]") {
  baleka::GaitOptions o = reduced_gait(1.5, 20);
  const baleka::StagedResult frictionless = baleka::solve_gait(o, baleka::ipopt_options());
  REQUIRE(frictionless.final.success());
  o.parameters.plan_motor_friction = true;
  const baleka::StagedResult r = baleka::solve_gait(o, baleka::ipopt_options());
  INFO(r.final.solver_status << " " << r.final.worst_violation << " " << r.final.message);
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  check_gait(o, r.final);
  CHECK(r.final.message.empty());
  // The iterations are the whole continuation's: more than the frictionless solve's alone.
  CHECK(r.final.iterations > frictionless.final.iterations);
  // The friction costs torque: J_T (the torques squared) is well above the frictionless gait's.
  CHECK(r.final.objective > 1.2 * frictionless.final.objective);
  // A friction no gait can carry (100 N m s/rad): the continuation stops and says where.
  o.parameters.motor_viscous_friction = 100;
  const baleka::StagedResult stuck = baleka::solve_gait(o, baleka::ipopt_options(150));
  INFO(stuck.final.message);
  CHECK_FALSE(stuck.final.success());
  CHECK_THAT(stuck.final.message,
             Catch::StartsWith("the motors' friction continuation stopped at "));
}

TEST_CASE("Baleka gaits with touchdown limits come by continuation; a stop says where",
          "[baleka][locomotion]") {
  baleka::GaitOptions o = reduced_gait(1.5, 20);
  const baleka::StagedResult free = baleka::solve_gait(o, baleka::ipopt_options());
  REQUIRE(free.final.success());
  const auto touchdown_speed = [&](const collo::Solution& s) {
    return baleka::metrics_of(baleka::detail::gait_model(o), s).max_touchdown_speed;
  };
  o.problem.touchdown.max_foot_speed = 0.5;
  REQUIRE(touchdown_speed(free.final) > 1.0);  // the limit binds
  const baleka::StagedResult r = baleka::solve_gait(o, baleka::ipopt_options());
  INFO(r.final.solver_status << " " << r.final.message);
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  check_gait(o, r.final);
  CHECK(r.final.message.empty());
  CHECK(r.final.iterations > free.final.iterations);
  CHECK(touchdown_speed(r.final) <= 0.5 + 1e-6);
  // 1 N/s cannot raise GRF_y to the robot's weight within a gait: the continuation says so.
  o.problem.touchdown.max_grf_rate = 1;
  const baleka::StagedResult stuck = baleka::solve_gait(o, baleka::ipopt_options(150));
  INFO(stuck.final.message);
  CHECK_FALSE(stuck.final.success());
  CHECK_THAT(stuck.final.message, Catch::StartsWith("the touchdown limits' continuation stopped"));
}

TEST_CASE("Baleka 0.5 m/s half gait walks: a foot is always on the ground",
          "[baleka][locomotion]") {
  const baleka::GaitOptions o = reduced_gait(0.5, 20);
  const baleka::StagedResult r = baleka::solve_gait(o, baleka::ipopt_options());
  INFO(r.final.solver_status << " " << r.final.worst_violation);
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  check_gait(o, r.final);
  CHECK_FALSE(baleka::metrics_of(baleka::detail::gait_model(o), r.final).flight);
}

TEST_CASE("Baleka 4.0 m/s half gait runs: one stance per half gait, long flight",
          "[baleka][locomotion]") {
  const baleka::GaitOptions o = reduced_gait(4.0, 25);
  const baleka::StagedResult r = baleka::solve_gait(o, baleka::ipopt_options());
  INFO(r.final.solver_status << " " << r.final.worst_violation);
  REQUIRE(r.final.solver_status == "Solve_Succeeded");
  check_gait(o, r.final);
  const baleka::Metrics m = baleka::metrics_of(baleka::detail::gait_model(o), r.final);
  CHECK(m.flight);
  // Foot A carries the weight alone for 40 % of the nodes: the vertical impulse over the half
  // gait (y_b periodic) is the weight times its duration, so the mean stance force is well over
  // the weight.
  const int nq_u = nq + Model::nu;
  double impulse = 0;
  for (int i = 1; i < r.final.t.size(); ++i)
    impulse += r.final.stage(i, nq_u + baleka::GRF_A) * (r.final.t[i] - r.final.t[i - 1]);
  CHECK(impulse == Approx(model_weight_newtons() * r.final.final_time()).epsilon(0.15));
  CHECK(m.peak_grf_y > 2 * model_weight_newtons());
}

TEST_CASE("Baleka 4.0 m/s: acceleration with two strides and deceleration solve and stitch",
          "[baleka][locomotion]") {
  const baleka::GaitOptions o = reduced_gait(4.0, 25);
  const baleka::StagedResult gait = baleka::solve_gait(o, baleka::ipopt_options());
  REQUIRE(gait.final.success());
  const collo::Solution& g = gait.final;
  const int N = o.problem.nodes;
  baleka::TransitionOptions t = baleka::acceleration_setup(4.0);
  t.problem.nodes = 25;
  const baleka::StagedResult acc =
      baleka::accelerate(g.x.row(0).transpose(), (*o.problem.schedule_a)[1],
                         (*o.problem.schedule_b)[1], t, baleka::ipopt_options());
  INFO("acceleration: " << acc.final.solver_status << " " << acc.final.worst_violation);
  REQUIRE(acc.final.solver_status == "Solve_Succeeded");
  // The fast class's torque headroom: the acceleration's torques within 30 - 3 N m.
  CHECK(acc.final.u.cwiseAbs().maxCoeff() <= 30 - t.torque_headroom + 1e-6);
  // From rest to within 10 % of the gait's speed.
  const int end = static_cast<int>(acc.final.t.size()) - 1;
  CHECK(acc.final.x(end, nq + baleka::XB) >= 0.9 * g.x(0, nq + baleka::XB) - 0.02 - 1e-6);
  // 5.3.3's junction (10 %, the soles free): this reduced gait ends in a flight that a matched
  // stop cannot continue for 30 % of its nodes (Infeasible_Problem_Detected at 0.5 and 1.0 s);
  // the pipeline's N = 50 stops from the searched 4.0 m/s gait do (docs/baleka.md).
  baleka::TransitionOptions d;
  d.problem.nodes = 25;
  d.relaxation = 0.1;
  d.floor = 0.02;
  d.match_deflections = false;
  const baleka::StagedResult dec = baleka::decelerate(
      baleka::swap_legs(g.x.bottomRows(1).transpose()), (*o.problem.schedule_b)[N],
      (*o.problem.schedule_a)[N], d, baleka::ipopt_options());
  INFO("deceleration: " << dec.final.solver_status << " " << dec.final.worst_violation);
  REQUIRE(dec.final.solver_status == "Solve_Succeeded");
  const collo::Trajectory stitched =
      baleka::stitch_locomotion(acc.final, g, 1, dec.final, 0.1, 0.02);
  CHECK(stitched.final_time() ==
        Approx(acc.final.final_time() + 2 * g.final_time() + dec.final.final_time()));
  // 7.1's deceleration with the legs apart: the feet end at least the spread apart, where
  // 5.3.3's ends with them closer.
  const auto spread_at_end = [](const collo::Solution& s) {
    const auto feet = baleka::detail::feet_of(Model(), s.x.bottomRows(1).transpose());
    return std::abs(feet[0].x() - feet[1].x());
  };
  d.final_foot_spread = 0.3;
  const baleka::StagedResult apart = baleka::decelerate(
      baleka::swap_legs(g.x.bottomRows(1).transpose()), (*o.problem.schedule_b)[N],
      (*o.problem.schedule_a)[N], d, baleka::ipopt_options());
  INFO("deceleration with the legs apart: " << apart.final.solver_status << ", spread "
                                            << spread_at_end(apart.final) << " m, without "
                                            << spread_at_end(dec.final) << " m");
  REQUIRE(apart.final.solver_status == "Solve_Succeeded");
  CHECK(spread_at_end(dec.final) < 0.3);
  CHECK(spread_at_end(apart.final) >= 0.3 - 1e-6);
  // Refused by name: negative, beyond the legs' reach, or on an acceleration.
  d.final_foot_spread = -0.1;
  CHECK_THROWS_WITH(d.check("decel"), Catch::Contains("--decel-foot-spread is -0.1 m"));
  d.final_foot_spread = 2.0;
  CHECK_THROWS_WITH(d.check("decel"), Catch::Contains("expected 0 .. 1 m"));
  t.final_foot_spread = 0.3;
  CHECK_THROWS_WITH(t.check("accel"), Catch::Contains("only for a deceleration"));
}

TEST_CASE("Baleka acceleration contact order: push-off, then strides ending in flight",
          "[baleka][locomotion]") {
  const auto one_push = baleka::acceleration_order(10, 0, true, false);
  for (int n = 1; n <= 10; ++n) {
    CHECK(one_push[0][n] == (n <= 3 || n > 7));  // A lands for the gait's n = 1 contact
    CHECK(one_push[1][n] == (n <= 3));
  }
  // Two strides over the 35 nodes after the push-off: flight, A, flight, B, flight, 7 nodes each.
  const auto strides = baleka::acceleration_order(50, 2, false, false);
  std::string a, b;
  for (int n = 1; n <= 50; ++n) {
    a += strides[0][n] ? '#' : '.';
    b += strides[1][n] ? '#' : '.';
  }
  CHECK(a ==
        std::string(15, '#') + std::string(7, '.') + std::string(7, '#') + std::string(21, '.'));
  CHECK(b ==
        std::string(15, '#') + std::string(21, '.') + std::string(7, '#') + std::string(7, '.'));
  CHECK_THROWS_WITH(baleka::acceleration_order(10, -1, false, false),
                    Catch::Contains("strides is -1"));

  // A gait that begins in the air: foot B's stance ends one node before N, so foot A (B at N,
  // swapped) lifted off one node before the gait; foot A's own stance ended three nodes before
  // N. The acceleration enters it from the stance of the foot that lifted off last: A lands at
  // 70 % and lifts off one node before the end.
  const auto as_strings = [](const std::array<collo::contact::Schedule, 2>& order) {
    return baleka::schedule_string(order[0]) + " " + baleka::schedule_string(order[1]);
  };
  const baleka::GaitEntry airborne =
      baleka::gait_entry(parse_order("...####..."), parse_order(".......##."));
  CHECK_FALSE(airborne.a_in_contact);
  CHECK_FALSE(airborne.b_in_contact);
  CHECK(airborne.a_lifted_nodes_ago == 1);
  CHECK(airborne.b_lifted_nodes_ago == 0);
  CHECK(as_strings(baleka::acceleration_order(10, 0, airborne)) == "###....##. ###.......");
  // The legs swapped: B lands and lifts off.
  const baleka::GaitEntry swapped =
      baleka::gait_entry(parse_order(".......##."), parse_order("...####..."));
  CHECK(swapped.a_lifted_nodes_ago == 0);
  CHECK(swapped.b_lifted_nodes_ago == 1);
  CHECK(as_strings(baleka::acceleration_order(10, 0, swapped)) == "###....... ###....##.");
  // A foot down at n = 1 is entered down, whatever the other did; a lift-off longer ago than
  // 0.3 N is no part of the landing phase (the feet stay in the air, as without an entry).
  const baleka::GaitEntry down =
      baleka::gait_entry(parse_order("####......"), parse_order("......###."));
  CHECK(down.a_in_contact);
  CHECK(down.a_lifted_nodes_ago + down.b_lifted_nodes_ago == 0);
  CHECK(as_strings(baleka::acceleration_order(10, 0, down)) ==
        as_strings(baleka::acceleration_order(10, 0, true, false)));
  const baleka::GaitEntry long_ago =
      baleka::gait_entry(parse_order("...##....."), parse_order("..###....."));
  CHECK(long_ago.a_lifted_nodes_ago + long_ago.b_lifted_nodes_ago == 0);
  CHECK(as_strings(baleka::acceleration_order(10, 0, long_ago)) == "###....... ###.......");
  CHECK_THROWS_WITH(baleka::gait_entry(parse_order("###"), parse_order("##")),
                    Catch::Contains("same N"));
}

TEST_CASE("Baleka speed classes: algorithms 1-3's thresholds drive every class default",
          "[baleka][locomotion]") {
  using baleka::SpeedClass;
  CHECK(baleka::speed_class(0.99) == SpeedClass::walk);
  CHECK(baleka::speed_class(1.0) == SpeedClass::run);
  CHECK(baleka::speed_class(2.74) == SpeedClass::run);
  CHECK(baleka::speed_class(2.75) == SpeedClass::fast_run);
  for (SpeedClass c : {SpeedClass::walk, SpeedClass::run, SpeedClass::fast_run})
    CHECK(baleka::speed_class(baleka::class_speed(c)) == c);
  // Just below and at the fast-run threshold: TT, body height, search setups, acceleration.
  const double below = std::nextafter(baleka::kFastRunSpeed, 0.0), at = baleka::kFastRunSpeed;
  CHECK(baleka::gait_setup(below, 50).problem.duration == 0.7);
  CHECK(baleka::gait_setup(at, 50).problem.duration == 0.4);
  CHECK(baleka::gait_setup(below, 50).min_body_height == 0.27);
  CHECK(baleka::gait_setup(0.5, 50).min_body_height == 0.25);
  CHECK(baleka::table4_setups(below).size() == 5);
  CHECK(baleka::table4_setups(at).size() == 2);
  CHECK(baleka::acceleration_setup(below).strides == 0);
  CHECK(std::isinf(baleka::acceleration_setup(below).problem.touchdown.max_grf_rate));
  CHECK(baleka::acceleration_setup(at).problem.touchdown.max_grf_rate == 2e4);
  CHECK(baleka::acceleration_setup(below).torque_headroom == 0);
  CHECK(baleka::acceleration_setup(at).torque_headroom == 3);
  CHECK(std::isinf(baleka::deceleration_setup(below).problem.touchdown.max_grf_rate));
  CHECK(baleka::deceleration_setup(at).problem.touchdown.max_grf_rate == 2e4);
  // The pipeline's own limits tighten a transition's, never loosen them.
  const baleka::TouchdownLimits fast = baleka::acceleration_setup(at).problem.touchdown;
  CHECK(fast.tightened({.max_grf_rate = 5e4}).max_grf_rate == 2e4);
  CHECK(fast.tightened({.max_grf_rate = 1e4}).max_grf_rate == 1e4);
  CHECK(fast.tightened({.max_foot_speed = 1.5}).max_foot_speed == 1.5);
  CHECK(fast.tightened({}).max_grf_rate == 2e4);
  CHECK(baleka::acceleration_setup(at).strides == 2);
  CHECK(baleka::deceleration_setup(below).problem.duration == 0.5);
  CHECK(baleka::deceleration_setup(at).problem.duration == 1.0);
}

TEST_CASE("Baleka acceleration and deceleration stitch with the gait into one trajectory",
          "[baleka][locomotion]") {
  const double speed = GENERATE(0.5, 1.5);
  CAPTURE(speed);
  const baleka::GaitOptions o = reduced_gait(speed, 20);
  const baleka::StagedResult gait = baleka::solve_gait(o, baleka::ipopt_options());
  REQUIRE(gait.final.success());
  const collo::Solution& g = gait.final;
  const int N = o.problem.nodes;
  baleka::TransitionOptions t{.problem = {.nodes = 20, .duration = 0.6}};
  const baleka::StagedResult acc =
      baleka::accelerate(g.x.row(0).transpose(), (*o.problem.schedule_a)[1],
                         (*o.problem.schedule_b)[1], t, baleka::ipopt_options());
  INFO("acceleration: " << acc.final.solver_status << " " << acc.final.worst_violation);
  REQUIRE(acc.final.solver_status == "Solve_Succeeded");
  CHECK(acc.penalty.iterations <= t.feasibility_max_iterations);
  t.problem.duration = 0.5;
  const baleka::StagedResult dec = baleka::decelerate(
      baleka::swap_legs(g.x.bottomRows(1).transpose()), (*o.problem.schedule_b)[N],
      (*o.problem.schedule_a)[N], t, baleka::ipopt_options());
  INFO("deceleration: " << dec.final.solver_status << " " << dec.final.worst_violation);
  REQUIRE(dec.final.solver_status == "Solve_Succeeded");
  // The deceleration ends at rest.
  const int last = static_cast<int>(dec.final.t.size()) - 1;
  for (int i = 0; i < nq; ++i) CHECK(dec.final.x(last, nq + i) == Approx(0).margin(1e-6));
  // Acceleration starts at standby.
  const Eigen::VectorXd standby = baleka::standby_state(Model());
  for (int i = 0; i < 2 * nq; ++i) CHECK(acc.final.x(0, i) == Approx(standby[i]).margin(1e-9));

  const collo::Trajectory stitched =
      baleka::stitch_locomotion(acc.final, g, 1, dec.final, 0.1, 0.02);
  const double expected = acc.final.final_time() + 2 * g.final_time() + dec.final.final_time();
  CHECK(stitched.final_time() == Approx(expected).epsilon(1e-12));
  for (int i = 1; i < stitched.rows(); ++i) {
    CHECK(stitched.t[i] > stitched.t[i - 1]);  // time continuous, no duplicate junction rows
    CHECK(std::abs(stitched.x(i, baleka::XB) - stitched.x(i - 1, baleka::XB)) < 0.05);
  }
  // x_b carried forward: the robot ends ahead of where the gait alone would put it.
  CHECK(stitched.final_state()[baleka::XB] >
        acc.final.x(acc.final.t.size() - 1, baleka::XB) + 2 * speed * g.final_time() - 1e-9);

  const collo::Trajectory commands = baleka::controller_commands(stitched, 1000);
  CHECK(commands.rows() == static_cast<int>(std::floor(stitched.final_time() * 1000 + 1e-9)) + 1);
  CHECK(commands.x.cols() == 8);
  CHECK(commands.u.cols() == 4);
  CHECK(commands.t[1] - commands.t[0] == Approx(1e-3));
  // Positions at the knots are the stitched positions (the spline interpolates).
  CHECK(commands.x(0, 0) == Approx(stitched.x(0, baleka::kLegA.ul)).margin(1e-12));

  // Phases whose states do not match are refused, naming the junction.
  collo::Solution wrong = dec.final;
  wrong.x.col(baleka::YB).array() += 0.2;
  CHECK_THROWS_WITH(baleka::stitch_locomotion(acc.final, g, 1, wrong, 0.1, 0.02),
                    Catch::Contains("deceleration"));
}

TEST_CASE("Baleka contact-order search: complementarity finds an order, Radau-2 judges it",
          "[baleka][locomotion][search]") {
  // Table 4's second 1.5 m/s setup (TT 0.6 s, knees <= 150 deg) on small meshes: BWE N = 20
  // without a contact order, then the Radau-2 gait with the order it found.
  const baleka::SearchSetup setup = baleka::table4_setups(1.5)[1];
  const baleka::GaitOptions bwe = baleka::gait_setup(1.5, 20, setup);
  CHECK(bwe.problem.duration == 0.6);
  CHECK_FALSE(bwe.problem.schedule_a.has_value());
  const baleka::Candidate c =
      baleka::search_candidate("search", bwe, baleka::gait_setup(1.5, 20),
                               baleka::ipopt_options(300), baleka::ipopt_options());
  INFO("bwe: " << c.result.penalty.solver_status << ", radau2: " << c.result.final.solver_status);
  REQUIRE(c.result.penalty.success());
  // The Radau-2 gait used the order read off the BWE solution's contact forces.
  const Model model = baleka::detail::gait_model(bwe);
  REQUIRE(c.options.problem.schedule_a.has_value());
  collo::contact::Schedule read_a = baleka::without_flicker(
      baleka::transfer_schedule(baleka::contact_of(model, c.result.penalty, 0), 20));
  collo::contact::Schedule read_b = baleka::without_flicker(
      baleka::transfer_schedule(baleka::contact_of(model, c.result.penalty, 1), 20));
  // Each foot's first node continues the other's last (the leg swap), nothing else changes.
  const bool a_last = read_a[20], b_last = read_b[20];
  read_a[1] = read_a[1] || b_last;
  read_b[1] = read_b[1] || a_last;
  CHECK(*c.options.problem.schedule_a == read_a);
  CHECK(*c.options.problem.schedule_b == read_b);
  CHECK(c.options.flight_clearance == 0.0);
  CHECK(c.options.problem.nodes == 20);
  CHECK(c.options.problem.tableau.name == "radau2");
  // The Radau-2 gait ran with that order. On this small mesh it ends Infeasible_Problem_Detected
  // (at N = 50 this setup's order gives a 0.45 s run, docs/baleka.md); whatever its status, it is
  // reported, and a success must meet every gait requirement.
  CHECK(c.result.final.iterations > 0);
  CHECK_FALSE(c.result.final.solver_status.empty());
  if (c.ok()) check_gait(c.options, c.result.final);

  // A BWE stage that stops early leaves no order: its Radau-2 stage is reported as not run.
  const baleka::Candidate capped =
      baleka::search_candidate("capped", bwe, baleka::gait_setup(1.5, 20), baleka::ipopt_options(2),
                               baleka::ipopt_options());
  CHECK_FALSE(capped.ok());
  CHECK(capped.result.penalty.solver_status == "Maximum_Iterations_Exceeded");
  CHECK(capped.result.final.solver_status == "not_run");
  CHECK(capped.result.final.iterations == 0);
}

TEST_CASE("Baleka relaxation homotopy: eps driven down to GP_max, every step counted",
          "[baleka][locomotion][search][homotopy]") {
  // Table 4's second 1.5 m/s setup on BWE N = 20, three steps eps = 1e-2, 1e-4, 1e-6.
  baleka::GaitOptions bwe = baleka::gait_setup(1.5, 20, baleka::table4_setups(1.5)[1]);
  bwe.mpcc = baleka::Mpcc::homotopy;
  bwe.homotopy = {.bounds = {1e-2, 1e-4, 1e-6}, .step_max_iterations = 100};
  const collo::Solution s = baleka::solve_order_stage(bwe, baleka::ipopt_options(300));
  INFO(s.message);
  REQUIRE(s.success());
  // The message has one entry per step, in order, and the iterations are all of them.
  const auto first = s.message.find("eps 1e-02"), second = s.message.find("eps 1e-04"),
             last = s.message.find("eps 1e-06");
  REQUIRE(first != std::string::npos);
  REQUIRE(second != std::string::npos);
  REQUIRE(last != std::string::npos);
  CHECK((first < second && second < last));
  int step_iterations = 0;
  for (std::size_t at = s.message.find(", "); at != std::string::npos;
       at = s.message.find(", ", at + 1))
    step_iterations += std::atoi(s.message.c_str() + at + 2);
  CHECK(step_iterations == s.iterations);
  // The last step is the dissertation's problem: every contact product PF_y GRF_y within
  // GP_max = 1e-6 (eq. 26), recomputed from the trajectory, not read from the slacks.
  const Model model = baleka::detail::gait_model(bwe);
  const Eigen::MatrixXd feet = baleka::foot_positions(model, s), f = s.forces();
  for (long k = 1; k < s.t.size(); ++k) {
    CHECK(feet(k, 1) * f(k, baleka::GRF_A) <= 1e-6 * (1 + 1e-6) + 1e-9);
    CHECK(feet(k, 3) * f(k, baleka::GRF_B) <= 1e-6 * (1 + 1e-6) + 1e-9);
  }

  // A step stopped by its budget still hands its point on; the next steps run from it.
  bwe.homotopy.step_max_iterations = 1;
  const collo::Solution capped = baleka::solve_order_stage(bwe, baleka::ipopt_options(300));
  INFO(capped.message);
  CHECK(capped.message.find("eps 1e-02: Maximum_Iterations_Exceeded, 1 iterations") !=
        std::string::npos);
  CHECK(capped.message.find("eps 1e-06") != std::string::npos);

  // Bad schedules are refused before any solve.
  bwe.homotopy = {.bounds = {1e-4, 1e-2}};
  CHECK_THROWS_WITH(bwe.check(), Catch::Contains("homotopy bound 2 is 0.01"));
  bwe.homotopy = {.bounds = {}};
  CHECK_THROWS_WITH(bwe.check(), Catch::Contains("homotopy has no steps"));
}

TEST_CASE("Baleka seeded search guesses: the stances move, the guess stays consistent",
          "[baleka][locomotion][search]") {
  const baleka::GaitOptions bwe = baleka::gait_setup(1.5, 40, baleka::table4_setups(1.5)[1]);
  const Model model = baleka::detail::gait_model(bwe);
  // The stances of the class's order read back as the fractions schedule_between() was given.
  const auto order = baleka::contact_order(baleka::speed_class(1.5), 40);
  const auto stances = baleka::stance_fractions(order.a);
  REQUIRE(stances.size() == 1);
  CHECK(baleka::schedule_between(40, stances[0].first, stances[0].second) == order.a);

  const collo::Solution base = baleka::kinematic_guess(model, bwe);
  const collo::Solution zero = baleka::seeded_guess(bwe, 0, 0.1);
  const collo::Solution one = baleka::seeded_guess(bwe, 1, 0.1);
  const collo::Solution again = baleka::seeded_guess(bwe, 1, 0.1);
  const collo::Solution two = baleka::seeded_guess(bwe, 2, 0.1);
  CHECK(zero.x == base.x);             // seed 0 is the kinematic guess itself
  CHECK(one.x == again.x);             // a seed always gives the same guess
  CHECK((one.x - base.x).norm() > 0);  // and seeds differ from it and from each other
  CHECK((one.x - two.x).norm() > 0);
  // Every seeded guess keeps both legs' chains closed (eq. 27), as the kinematic guess does.
  const baleka::Kinematics& k = model.kinematics();
  for (const collo::Solution* g : {&one, &two})
    for (long p = 0; p < g->x.rows(); ++p)
      for (const baleka::LegIndex& leg : {baleka::kLegA, baleka::kLegB}) {
        const Eigen::Vector2d gap = k.ankle_right(g->x(p, baleka::XB), g->x(p, baleka::YB),
                                                  g->x(p, leg.ur), g->x(p, leg.lr)) -
                                    k.ankle_left(g->x(p, baleka::XB), g->x(p, baleka::YB),
                                                 g->x(p, leg.ul), g->x(p, leg.ll));
        CHECK(gap.norm() < 1e-6);
      }
}

TEST_CASE("Baleka contact orders lose one-node flickers, not stances",
          "[baleka][locomotion][search]") {
  // A flight node inside a stance and a stance node inside a flight take their neighbours'.
  CHECK(baleka::schedule_string(baleka::without_flicker(parse_order("#.####...#..##"))) ==
        "######......##");
  // Runs of two nodes stay, and so do the first and last nodes (the half gait's ends).
  CHECK(baleka::schedule_string(baleka::without_flicker(parse_order(".##..##..#"))) ==
        ".##..##..#");
  CHECK(baleka::schedule_string(baleka::without_flicker(parse_order("#......#"))) == "#......#");
}

TEST_CASE("Baleka searched contact orders continue across the leg swap",
          "[baleka][locomotion][search]") {
  const auto consistent = [&](const std::string& a, const std::string& b) {
    collo::contact::Schedule sa = parse_order(a), sb = parse_order(b);
    baleka::make_leg_swap_consistent(sa, sb);
    return baleka::schedule_string(sa) + " " + baleka::schedule_string(sb);
  };
  // Foot B stands at N, so foot A (B's state at N, swapped) stands at n = 1.
  CHECK(consistent(".####.....", "......####") == "#####..... ......####");
  // And the reverse: foot A at N is foot B at n = 1.
  CHECK(consistent("......####", ".####.....") == "......#### #####.....");
  // Both ends in flight: a flight phase across the swap, left as it is. A stance at n = 1 with
  // the other foot in flight at N (a touchdown at the swap) is kept too: only stances are added.
  CHECK(consistent("...####...", "........#.") == "...####... ........#.");
  CHECK(consistent("####......", ".....###..") == "####...... .....###..");
  CHECK_THROWS_WITH(consistent("####", "###"), Catch::Contains("same N"));

  // A searched order replaces algorithm 2's start: no 3 cm clearance of a foot in flight at
  // n = 1, no algorithm's conditions, the order on the gait's mesh without flickers.
  baleka::GaitOptions radau = baleka::gait_setup(1.5, 10);
  baleka::use_dissertation_order(radau, baleka::SpeedClass::run);
  REQUIRE(radau.start.has_value());
  const baleka::GaitOptions searched = baleka::with_searched_order(
      radau, parse_order("..########.........."), parse_order("#.........#.....####"));
  CHECK(baleka::schedule_string(*searched.problem.schedule_a) == "#####.....");
  CHECK(baleka::schedule_string(*searched.problem.schedule_b) == "#.......##");
  CHECK(searched.flight_clearance == 0.0);
  CHECK_FALSE(searched.start.has_value());
  CHECK(searched.clearances.empty());
  CHECK(searched.problem.nodes == 10);
}

TEST_CASE("Baleka best-solution categories rank and select", "[baleka][locomotion][select]") {
  baleka::Metrics fast, gentle;
  fast.final_time = 0.2;
  fast.torque_cost = 2.0;
  fast.peak_torque = -30;
  fast.max_speed = 2.0;
  fast.min_speed = 1.0;
  gentle.final_time = 0.4;
  gentle.torque_cost = 0.5;
  gentle.peak_torque = 10;
  gentle.max_speed = 1.6;
  gentle.min_speed = 1.4;
  const std::vector<baleka::Metrics> rows = {fast, gentle};
  CHECK(baleka::select(rows, baleka::Selection::parse("A")) == 0);
  CHECK(baleka::select(rows, baleka::Selection::parse("B")) == 1);
  CHECK(baleka::select(rows, baleka::Selection::parse("D")) == 1);  // |T_P| 10 < 30
  CHECK(baleka::select(rows, baleka::Selection::parse("weighted:A=5,B=1")) == 0);
  CHECK(baleka::select(rows, baleka::Selection::standard()) == 1);  // wins B, D and G
  std::string reason;
  baleka::select(rows, baleka::Selection::standard(), &reason);
  CHECK_THAT(reason, Catch::Contains("row 2"));
  CHECK_THROWS_WITH(baleka::Selection::parse("Z"), Catch::Contains("unknown category 'Z'"));
  CHECK_THROWS_WITH(baleka::Selection::parse("weighted:A=x"), Catch::Contains("weight 'x'"));
  CHECK_THROWS_WITH(baleka::select({}, baleka::Selection::standard()),
                    Catch::Contains("no solutions"));
}

TEST_CASE("Baleka contact orders transfer between meshes", "[baleka][locomotion]") {
  const collo::contact::Schedule s100 = baleka::schedule_between(100, 0.0, 0.75);
  const collo::contact::Schedule s50 = baleka::transfer_schedule(s100, 50);
  REQUIRE(s50.size() == 51);
  int in_contact = 0;
  for (int n = 1; n <= 50; ++n) in_contact += s50[n] ? 1 : 0;
  CHECK(in_contact == 37);  // nodes 1..37 of 50 hold fractions below 0.75
  CHECK(baleka::schedule_string(s50).substr(0, 3) == "###");
  CHECK(baleka::schedule_string(s50).back() == '.');
}

TEST_CASE("Baleka gait options are checked by name", "[baleka][locomotion][errors]") {
  baleka::GaitOptions o = reduced_gait(1.5, 20);
  o.speed = -1;
  CHECK_THROWS_WITH(baleka::make_gait(baleka::detail::gait_model(o), o, baleka::Cost::penalty),
                    Catch::Contains("--speed is -1"));
  o = reduced_gait(1.5, 20);
  o.problem.schedule_a = baleka::schedule_between(10, 0, 1);
  CHECK_THROWS_WITH(baleka::make_gait(baleka::detail::gait_model(o), o, baleka::Cost::penalty),
                    Catch::Contains("contact schedule has 11 entries"));
  baleka::TransitionOptions t;
  t.problem.nodes = 10;
  t.feasibility_max_iterations = 0;
  CHECK_THROWS_WITH(
      baleka::accelerate(baleka::standby_state(Model()), true, true, t, baleka::ipopt_options()),
      Catch::Contains("feasibility stage limit is 0 iterations"));
}

TEST_CASE("Baleka barrier choice: per problem, unless the caller chose", "[baleka][locomotion]") {
  const collo::IpoptOptions plain = baleka::ipopt_options();
  const auto monotone = baleka::with_barrier(plain, baleka::Barrier::monotone);
  CHECK(monotone.mu_strategy == "monotone");
  CHECK(monotone.bound_mult_init_method == "constant");
  const auto filter = baleka::with_barrier(plain, baleka::Barrier::adaptive_filter);
  CHECK(filter.mu_strategy == "adaptive");
  CHECK(filter.adaptive_mu_globalization == "obj-constr-filter");
  CHECK(filter.bound_mult_init_method == "constant");
  // A known contact order: adaptive with Ipopt's filter safeguard and collo's mu-based multipliers.
  const auto known_order = baleka::with_barrier(plain, baleka::Barrier::adaptive);
  CHECK(known_order.mu_strategy == "adaptive");
  CHECK(known_order.adaptive_mu_globalization == "obj-constr-filter");
  CHECK(known_order.bound_mult_init_method == "mu-based");
  // The caller's own choice (--ipopt mu_strategy=...) reaches Ipopt after these, so it wins.
  collo::IpoptOptions chosen = plain;
  chosen.string_options["mu_strategy"] = "adaptive";
  CHECK(baleka::with_barrier(chosen, baleka::Barrier::monotone).string_options.at("mu_strategy") ==
        "adaptive");
  CHECK_FALSE(plain.string_options.contains("mu_strategy"));
}

TEST_CASE("Baleka touchdown metrics on a stance computed by hand", "[baleka][metrics]") {
  // Backward Euler, N = 10 steps of 4 ms: each point holds its force over its step. Foot A lands
  // at point 4 with 800 N, then 200 N for two steps; the body (and so the foot) falls at 2 m/s.
  const baleka::Model m;
  collo::Solution s =
      collo::trajectory_guess<baleka::Problem>(Eigen::VectorXd::LinSpaced(11, 0.0, 0.04));
  s.intervals = 10;
  s.stages = 1;
  s.nq = nq;
  s.nu = Model::nu;
  s.nf = Model::nf;
  s.na = baleka::Problem::Layout::na;
  const Eigen::VectorXd rest = baleka::rest_state(m.kinematics(), 0.0, 0.5, 0.0, 0.2);
  s.x = rest.transpose().replicate(11, 1);
  for (int k = 0; k <= 10; ++k) s.at(collo::var::qd(baleka::YB), k) = -2.0;
  s.u = Eigen::MatrixXd::Zero(11, Model::nu);
  s.node.assign(11, 0);
  for (int k = 1; k <= 10; ++k) s.node[k] = k;
  s.at(collo::var::f(baleka::GRF_A), 4) = 800;
  s.at(collo::var::f(baleka::GRF_A), 5) = 200;
  s.at(collo::var::f(baleka::GRF_A), 6) = 200;
  const std::vector<baleka::Stance> stances = baleka::stances_of(m, s);
  REQUIRE(stances.size() == 1);
  const baleka::Stance& st = stances[0];
  CHECK(st.foot == 0);
  CHECK(st.start == Approx(0.012));  // point 4's step is [12, 16] ms
  CHECK(st.end == Approx(0.024));
  CHECK(st.impulse == Approx((800 + 200 + 200) * 0.004));
  CHECK(st.peak == Approx(800));
  // Best 10 ms window: [12, 22] ms, (800 * 4 + 200 * 4 + 200 * 2) / 10 = 440 N.
  CHECK(st.peak_window == Approx(440));
  CHECK(st.touchdown_speed == Approx(2.0));  // the foot moves with the body here
  const baleka::Metrics metrics = baleka::metrics_of(m, s);
  CHECK(metrics.peak_grf_window == Approx(440));
  CHECK(metrics.max_impulse == Approx(4.8));
  // A window longer than the stance averages its whole impulse.
  CHECK(baleka::stances_of(m, s, 0.1)[0].peak_window == Approx(4.8 / 0.1));
  // Radau-2: the points of one interval split it 3/4, 1/4 (the weights b); a constant force's
  // impulse is force times the interval whatever the split.
  collo::Solution r = s;
  r.intervals = 5;
  r.stages = 2;
  for (int k = 0; k <= 10; ++k) r.at(collo::var::f(baleka::GRF_A), k) = k == 3 || k == 4 ? 100 : 0;
  // (points 3 and 4: interval 2, [8, 16] ms)
  const baleka::Stance rs = baleka::stances_of(m, r)[0];
  CHECK(rs.impulse == Approx(100 * 0.008));
  CHECK(rs.start == Approx(0.008));
}

TEST_CASE("Baleka algorithms 1-3: the start conditions as each algorithm states them",
          "[baleka][locomotion]") {
  baleka::GaitOptions o;
  o.problem.nodes = 50;
  baleka::use_dissertation_order(o, baleka::SpeedClass::walk);
  REQUIRE(o.start);
  CHECK(o.start->min_height[1] == 0.05);  // algorithm 1, line 6: PF_YB > 0.05
  CHECK_FALSE(o.start->zero_deflection[0]);
  CHECK(o.start->zero_deflection[1]);  // line 5: Delta_B = 0
  CHECK((*o.problem.schedule_a)[1]);   // line 8: foot A down for n < 0.9 N
  CHECK(o.clearances.empty());
  baleka::use_dissertation_order(o, baleka::SpeedClass::run);
  CHECK(o.start->min_height[1] == 0.03);  // algorithm 2, line 6
  baleka::use_dissertation_order(o, baleka::SpeedClass::fast_run);
  CHECK(o.start->zero_deflection[0]);  // algorithm 3, line 5: Delta_A = 0
  REQUIRE(o.clearances.size() == 1);   // lines 9-10: PF_YB > 0.03 for 0.45 N < n < 0.65 N
  CHECK(o.clearances[0].foot == 1);
  CHECK(o.clearances[0].height == 0.03);
}

TEST_CASE("Baleka run length: as many gait cycles as a distance or a duration needs",
          "[baleka][locomotion]") {
  // Phases as straight lines: acceleration 1 m in 0.6 s, half gait 0.5 m in 0.35 s,
  // deceleration 0.4 m in 0.5 s.
  const auto phase = [](double distance, double duration) {
    collo::Solution s;
    s.t = Eigen::Vector2d(0.0, duration);
    s.x = Eigen::MatrixXd::Zero(2, 24);
    s.x(1, baleka::XB) = distance;
    return s;
  };
  const collo::Solution acc = phase(1.0, 0.6), half = phase(0.5, 0.35), dec = phase(0.4, 0.5);
  using Kind = baleka::RunLength::Kind;
  // (10 - 1.4) / 1.0 = 8.6: 9 cycles reach it, 8 do not.
  CHECK(baleka::cycles_for({Kind::distance, 10.0}, acc, half, dec) == 9);
  CHECK(baleka::cycles_for({Kind::distance, 2.4}, acc, half, dec) == 1);
  CHECK(baleka::cycles_for({Kind::distance, 1.0}, acc, half, dec) == 0);
  // (20 - 1.1) / 0.7 = 27.
  CHECK(baleka::cycles_for({Kind::duration, 20.0}, acc, half, dec) == 27);
  CHECK(baleka::cycles_for({Kind::cycles, 3}, acc, half, dec) == 3);
  const baleka::RunLength rotation = baleka::RunLength::full_rotation(baleka::Parameters{});
  CHECK(rotation.value == Approx(2 * M_PI * 2.575));
  CHECK_THROWS_WITH(baleka::cycles_for({Kind::cycles, -1}, acc, half, dec),
                    Catch::Contains("run length is -1 cycles"));
  CHECK_THROWS_WITH(baleka::cycles_for({Kind::distance, 5}, acc, phase(0.0, 0.3), dec),
                    Catch::Contains("a gait cycle covers 0 m"));
}
