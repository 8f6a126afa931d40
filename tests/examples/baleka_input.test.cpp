// SPDX-License-Identifier: MIT
// Every Baleka option is checked before any work, in the library's option structs (so that a
// library user is protected as the program's is), with the program's option name, the value and
// what is expected (docs/input-checks.md). None of these cases solves anything.

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "../../examples/baleka/studies/baleka_pipeline.hpp"
#include "../../examples/baleka/studies/baleka_topspeed.hpp"
#include "../support/error_matchers.hpp"

namespace {

using collo_test::MessageContains;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

baleka::GaitOptions gait(double speed = 1.5, int nodes = 50) {
  baleka::GaitOptions o = baleka::gait_setup(speed, nodes);
  baleka::use_dissertation_order(o, baleka::speed_class(speed));
  return o;
}

template <class Change>
baleka::GaitOptions gait_with(Change change) {
  baleka::GaitOptions o = gait();
  change(o);
  return o;
}
template <class Change>
baleka::TransitionOptions transition_with(Change change) {
  baleka::TransitionOptions t;
  change(t);
  return t;
}
template <class Change>
baleka::PipelineOptions pipeline_with(Change change) {
  baleka::PipelineOptions o;
  change(o);
  return o;
}

}  // namespace

TEST_CASE("Baleka gait options: each bad value refused by its option's name",
          "[baleka][input][errors]") {
  CHECK_NOTHROW(gait().check());
  CHECK_NOTHROW(gait(0.5).check());
  CHECK_NOTHROW(gait(baleka::kMaxSpeed).check());
  // The speed 100 m/s of issue 17: refused, not a guess 40 m long that ends in Ipopt.
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.speed = 100; }).check(), collo::Error,
                       MessageContains("--speed is 100 m/s (expected >= 0 and <= 6 m/s"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.speed = -1; }).check(), collo::Error,
                       MessageContains("--speed is -1 m/s"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.speed = kNaN; }).check(), collo::Error,
                       MessageContains("--speed is nan m/s"));
  CHECK_THROWS_MATCHES(
      gait_with([](auto& o) { o.transition_nodes = 100; }).check(), collo::Error,
      MessageContains("--transition-nodes is 100 (expected 0 .. 24 for --nodes 50"));
  CHECK_NOTHROW(gait_with([](auto& o) { o.transition_nodes = 24; }).check());
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.transition_nodes = -2; }).check(), collo::Error,
                       MessageContains("--transition-nodes is -2"));
  // The dissertation's 5 holds on any mesh (kept to i < N - i - 1 there), more does not.
  CHECK_NOTHROW(gait(1.5, 8).check());
  baleka::GaitOptions small = gait(1.5, 8);
  small.transition_nodes = 6;
  CHECK_THROWS_MATCHES(small.check(), collo::Error,
                       MessageContains("--transition-nodes is 6 (expected 0 .. 5 for --nodes 8"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.problem.nodes = 1; }).check(), collo::Error,
                       MessageContains("--nodes is 1 (expected N >= 2"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.problem.nodes = 5000; }).check(), collo::Error,
                       MessageContains("--nodes is 5000 (expected N >= 2, at most 1000)"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.problem.duration = kInf; }).check(), collo::Error,
                       MessageContains("--duration is inf s (expected TT > 0"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.problem.h_max = 0.2; }).check(), collo::Error,
                       MessageContains("--h-max is 0.2 with h_min 0.5"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.problem.h_guess = -1; }).check(), collo::Error,
                       MessageContains("--h-guess is -1"));
  CHECK_THROWS_MATCHES(
      gait_with([](auto& o) { o.knee_max_deg = 5; }).check(), collo::Error,
      MessageContains("--knee-max is 5 deg (expected above the knee minimum 10 deg"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.problem.touchdown.max_grf_rate = 0; }).check(),
                       collo::Error, MessageContains("--grf-rate is 0 N/s (expected > 0)"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) {
                         o.problem.schedule_a.reset();
                         o.problem.touchdown.max_foot_speed = 0.5;
                       }).check(),
                       collo::Error,
                       MessageContains("--touchdown-speed needs both feet's contact orders"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) {
                         o.clearances.push_back({2, 0.4, 0.6, 0.03});
                       }).check(),
                       collo::Error, MessageContains("clearance of foot 2"));
  CHECK_THROWS_MATCHES(gait_with([](auto& o) { o.min_body_height = 5; }).check(), collo::Error,
                       MessageContains("gait body-height bound is 5 m"));
  // solve_gait checks first: no solve starts (this would take minutes if it did).
  CHECK_THROWS_MATCHES(
      baleka::solve_gait(gait_with([](auto& o) { o.speed = 100; }), baleka::ipopt_options()),
      collo::Error, MessageContains("--speed is 100"));
}

TEST_CASE("Baleka transition options: refused before the transition is built",
          "[baleka][input][errors]") {
  CHECK_NOTHROW(baleka::TransitionOptions{}.check("accel"));
  CHECK_THROWS_MATCHES(transition_with([](auto& t) { t.problem.nodes = 3; }).check("accel"),
                       collo::Error, MessageContains("--accel-nodes is 3 (expected N >= 4"));
  CHECK_NOTHROW(transition_with([](auto& t) { t.problem.nodes = 3; }).check("decel"));
  CHECK_THROWS_MATCHES(
      transition_with([](auto& t) { t.strides = 18; }).check("accel"), collo::Error,
      MessageContains("--accel-strides is 18 (expected 0 .. 17 for --accel-nodes 50"));
  CHECK_NOTHROW(transition_with([](auto& t) { t.strides = 17; }).check("accel"));
  CHECK(baleka::max_acceleration_strides(50) == 17);  // 35 nodes after the push: 2 s + 1 <= 35
  CHECK_THROWS_MATCHES(transition_with([](auto& t) { t.problem.duration = 0; }).check("decel"),
                       collo::Error, MessageContains("--decel-duration is 0 s"));
  CHECK_THROWS_MATCHES(
      transition_with([](auto& t) { t.feasibility_max_iterations = 0; }).check("decel"),
      collo::Error, MessageContains("--feasibility-iter is 0"));
  CHECK_THROWS_MATCHES(transition_with([](auto& t) { t.relaxation = kNaN; }).check("accel"),
                       collo::Error, MessageContains("--accel-relaxation is nan (expected 0 .. 1"));
  CHECK_THROWS_MATCHES(transition_with([](auto& t) { t.relaxation = 1.5; }).check("decel"),
                       collo::Error, MessageContains("--decel-relaxation is 1.5 (expected 0 .. 1"));
  CHECK_THROWS_MATCHES(transition_with([](auto& t) { t.floor = -0.01; }).check("decel"),
                       collo::Error, MessageContains("--match-floor is -0.01 (expected 0 .. 1"));
  CHECK_NOTHROW(transition_with([](auto& t) { t.relaxation = t.floor = 0; }).check("decel"));
  CHECK_THROWS_MATCHES(transition_with([](auto& t) { t.torque_headroom = 30; }).check("accel"),
                       collo::Error,
                       MessageContains("--accel-torque-headroom is 30 N m (expected 0 .. 30 N m"));
  CHECK_THROWS_MATCHES(transition_with([](auto& t) { t.knee_max_deg = 190; }).check("accel"),
                       collo::Error, MessageContains("accel knee maximum is 190 deg"));
  // accelerate() and decelerate() check first.
  const baleka::Model model;
  const Eigen::VectorXd standby = baleka::standby_state(model);
  CHECK_THROWS_MATCHES(
      baleka::accelerate(standby, true, true, transition_with([](auto& t) { t.strides = -1; }),
                         baleka::ipopt_options()),
      collo::Error, MessageContains("--accel-strides is -1"));
  CHECK_THROWS_MATCHES(
      baleka::decelerate(standby, true, true, transition_with([](auto& t) { t.problem.nodes = 0; }),
                         baleka::ipopt_options()),
      collo::Error, MessageContains("--decel-nodes is 0"));
}

TEST_CASE("Baleka pipeline options: refused before the output directory or any solve",
          "[baleka][input][errors]") {
  namespace fs = std::filesystem;
  const baleka::PipelineOptions defaults;
  CHECK_NOTHROW(defaults.check());
  // The transitions always have a contact order, so a touchdown speed limit is theirs to take
  // (it was refused for them, and so for every pipeline).
  CHECK_NOTHROW(pipeline_with([](auto& o) { o.touchdown.max_foot_speed = 1.5; }).check());
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.speed = 0; }).check(), collo::Error,
                       MessageContains("--speed is 0 m/s (expected > 0"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.search_nodes = 1; }).check(), collo::Error,
                       MessageContains("--search-nodes is 1"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.parallel = 0; }).check(), collo::Error,
                       MessageContains("--parallel is 0 (expected 1 .. 256)"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.restart_timeout = std::nan(""); }).check(),
                       collo::Error,
                       MessageContains("--restart-timeout is nan s (expected > 0, finite)"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.seed_fraction = -0.1; }).check(), collo::Error,
                       MessageContains("--seed-fraction is -0.1"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.rate_hz = kNaN; }).check(), collo::Error,
                       MessageContains("--rate is nan Hz"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.max_iterations = 0; }).check(), collo::Error,
                       MessageContains("--max-iter is 0 (expected >= 1)"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.print_level = 13; }).check(), collo::Error,
                       MessageContains("--print-level is 13 (expected 0 .. 12"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.search_max_seconds = 0; }).check(),
                       collo::Error, MessageContains("--search-max-seconds is 0 s"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) {
                         o.run_length = {baleka::RunLength::Kind::distance, 900};
                         o.speed = 0.5;
                       }).check(),
                       collo::Error,
                       MessageContains("--distance 900 m at --speed 0.5 m/s is a 1800 s run"));
  CHECK_THROWS_MATCHES(
      pipeline_with([](auto& o) {
        o.run_length = {baleka::RunLength::Kind::cycles, 2.5};
      }).check(),
      collo::Error,
      MessageContains("run length is 2.5 cycles") && MessageContains("a whole number"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.acceleration.problem.nodes = 2; }).check(),
                       collo::Error, MessageContains("--accel-nodes is 2"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.touchdown.max_foot_speed = -1; }).check(),
                       collo::Error, MessageContains("--touchdown-speed is -1 m/s"));
  CHECK_THROWS_MATCHES(pipeline_with([](auto& o) { o.selection = "Z"; }).check(), collo::Error,
                       MessageContains("unknown category 'Z'"));
  // An output directory that is a file is refused, even with overwrite (it is never removed).
  const fs::path file = fs::temp_directory_path() / "baleka_input_test_file.txt";
  std::ofstream(file) << "a file\n";
  CHECK_THROWS_MATCHES(pipeline_with([&](auto& o) {
                         o.out_dir = file.string();
                         o.overwrite = true;
                       }).check(),
                       collo::Error, MessageContains("is a file (expected a directory)"));
  CHECK(fs::is_regular_file(file));
  CHECK_THROWS_MATCHES(pipeline_with([&](auto& o) { o.out_dir = file.string() + "/out"; }).check(),
                       collo::Error, MessageContains("cannot create output directory"));
  fs::remove(file);
  // run_pipeline checks first.
  std::ostringstream log;
  CHECK_THROWS_MATCHES(baleka::run_pipeline(pipeline_with([](auto& o) { o.speed = 100; }), log),
                       collo::Error, MessageContains("--speed is 100 m/s"));
  CHECK(log.str().empty());
}

TEST_CASE("Baleka run lengths and top-speed options are bounded", "[baleka][input][errors]") {
  using Kind = baleka::RunLength::Kind;
  CHECK_NOTHROW(baleka::RunLength{Kind::distance, 1000}.check());
  CHECK_THROWS_MATCHES(
      (baleka::RunLength{Kind::distance, 1e6}.check()), collo::Error,
      MessageContains("run length is 1e+06 m (expected a finite value >= 0 and <= 1000 m"));
  CHECK_THROWS_MATCHES((baleka::RunLength{Kind::duration, kInf}.check()), collo::Error,
                       MessageContains("run length is inf s"));
  // A run whose solved gait is too short a cycle for its length (after the solve: it depends on
  // the gait) is refused too, not stitched into millions of rows.
  const auto phase = [](double duration, double distance) {
    collo::Solution s;
    s.t = Eigen::Vector2d(0, duration);
    s.x = Eigen::MatrixXd::Zero(2, 24);
    s.x(1, baleka::XB) = distance;
    return s;
  };
  CHECK_THROWS_MATCHES(
      baleka::cycles_for({Kind::distance, 1000}, phase(1, 0.5), phase(0.3, 0.001), phase(1, 0.5)),
      collo::Error, MessageContains("takes 499500 gait cycles"));

  const auto top = [](auto change) {
    baleka::TopSpeedOptions t;
    change(t);
    return t;
  };
  CHECK_NOTHROW(baleka::TopSpeedOptions{}.check());
  CHECK_THROWS_MATCHES(top([](auto& t) { t.start = 10; }).check(), collo::Error,
                       MessageContains("--start is 10 m/s (expected > 0 and <= 6 m/s"));
  CHECK_THROWS_MATCHES(top([](auto& t) { t.step = 0; }).check(), collo::Error,
                       MessageContains("--step is 0 m/s"));
  CHECK_THROWS_MATCHES(
      top([](auto& t) { t.resolution = 1; }).check(), collo::Error,
      MessageContains("--resolution is 1 m/s (expected > 0 and <= --step 0.5 m/s)"));
  CHECK_THROWS_MATCHES(top([](auto& t) { t.nodes = 1; }).check(), collo::Error,
                       MessageContains("--nodes is 1"));
  CHECK_THROWS_MATCHES(top([](auto& t) { t.max_iterations = 0; }).check(), collo::Error,
                       MessageContains("--max-iter is 0"));
  std::ostringstream log;
  CHECK_THROWS_MATCHES(baleka::find_top_speed(top([](auto& t) { t.start = kNaN; }), log),
                       collo::Error, MessageContains("--start is nan"));
  CHECK(log.str().empty());
}
