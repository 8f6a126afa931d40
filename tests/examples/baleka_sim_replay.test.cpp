// SPDX-License-Identifier: MIT
// `baleka simulate`: bad inputs, the impedance standby, a short replay of a 1.5 m/s plan and
// the high drop's release against collo's model. Short runs only (a few simulated seconds).

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include "../support/error_matchers.hpp"

#include "../../examples/baleka/robot/baleka_pose.hpp"
#include "../../examples/baleka/simulation/baleka_sim_cli.hpp"
#include "../../examples/baleka/simulation/baleka_sim_mujoco.hpp"

using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kData = BALEKA_TEST_DATA;
const std::string kCommands = kData + "/baleka_commands_1.5.csv";
const std::string kPlan = kData + "/baleka_stitched_1.5.csv";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A copy of the fixture's commands with `edit` applied to its lines.
std::string edited_commands(const std::string& name,
                            const std::function<void(std::vector<std::string>&)>& edit) {
  std::vector<std::string> lines;
  std::istringstream in(slurp(kCommands));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  edit(lines);
  const fs::path dir = fs::temp_directory_path() / "baleka_sim_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream out(path);
  for (const std::string& line : lines) out << line << '\n';
  return path;
}

std::string replace_field(const std::string& line, int field, const std::string& value) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  f[field] = value;
  std::string out;
  for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
  return out;
}

}  // namespace

TEST_CASE("simulate refuses bad commands with the file and line", "[baleka][sim][input]") {
  using baleka::sim::read_commands;
  CHECK_THROWS_WITH(read_commands("/nonexistent/commands.csv"),
                    Contains("'/nonexistent/commands.csv' cannot be opened"));
  const std::string empty = edited_commands("empty.csv", [](auto& l) { l.clear(); });
  CHECK_THROWS_WITH(read_commands(empty), Contains("is empty"));
  const std::string truncated =
      edited_commands("truncated.csv", [](auto& l) { l[5] = l[5].substr(0, 40); });
  CHECK_THROWS_WITH(read_commands(truncated), Contains("truncated.csv' line 6 has"));
  const std::string missing = edited_commands("missing.csv", [](auto& l) {
    for (auto* line : {&l[0]}) *line = replace_field(*line, 4, "pos_XYZ");
  });
  CHECK_THROWS_WITH(read_commands(missing),
                    Contains("line 1 column 5 is 'pos_XYZ' (expected 'pos_URA')"));
  const std::string nan =
      edited_commands("nan.csv", [](auto& l) { l[9] = replace_field(l[9], 3, "nan"); });
  CHECK_THROWS_WITH(read_commands(nan), Contains("nan.csv' line 10 column 'vel_ULA' is 'nan'"));
  const std::string text =
      edited_commands("text.csv", [](auto& l) { l[3] = replace_field(l[3], 12, "1.0x"); });
  CHECK_THROWS_WITH(read_commands(text), Contains("line 4 column 'torque_ULB' is '1.0x'"));
  const std::string time =
      edited_commands("time.csv", [](auto& l) { l[7] = replace_field(l[7], 0, "0.001"); });
  CHECK_THROWS_WITH(read_commands(time),
                    Contains("time.csv' line 8: time 0.001 does not increase"));
  CHECK_THROWS_WITH(baleka::sim::parse_variant("boom"), Contains("unknown variant 'boom'"));
  // The fixture itself reads.
  const baleka::sim::Commands c = read_commands(kCommands);
  CHECK(c.rows() == 801);
  CHECK(c.phase.front() == "acceleration");
}

TEST_CASE("simulate writes nothing on bad input", "[baleka][sim][input]") {
  const fs::path out = fs::temp_directory_path() / "baleka_sim_test" / "not-written";
  fs::remove_all(out);
  baleka::sim::SimulateRequest r;
  r.out = out.string();
  r.commands =
      edited_commands("bad-time.csv", [](auto& l) { l[2] = replace_field(l[2], 0, "-1"); });
  std::ostringstream log;
  CHECK_THROWS_WITH(baleka::sim::run_simulate(r, baleka::Parameters{}, log),
                    Contains("does not increase"));
  r.commands = kCommands;
  r.variant = "boom";
  CHECK_THROWS_WITH(baleka::sim::run_simulate(r, baleka::Parameters{}, log),
                    Contains("unknown variant"));
  r.variant = "rig";
  r.plan = kData + "/no-such-plan.csv";
  CHECK_THROWS_WITH(baleka::sim::run_simulate(r, baleka::Parameters{}, log),
                    Contains("cannot be opened"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("The impedance standby lifts the resting robot to 0.35 m less its P-gain sag",
          "[baleka][sim][standby]") {
  const baleka::Parameters p;
  const baleka::sim::Commands commands = baleka::sim::read_commands(kCommands);
  baleka::sim::SimulationOptions o;
  o.model.timestep = 1e-4;
  o.standby_start = 0.5;
  o.commands_start = 100;  // never reached
  o.duration = 3.0;
  const auto r = baleka::sim::simulate(p, o, commands, nullptr);
  // At rest (unactuated) the legs fold onto their limits and the body sits low.
  const auto& rest = r.samples[490];
  CHECK(rest.phase == "rest");
  CHECK(rest.x[1] < 0.2);
  // Standby: each leg a virtual spring of Kp_r = 600 N/m at r_des = 0.35 m carrying its share of
  // the weight, so the body settles lower by the leg's load / Kp_r (about 0.07 m; the hardware's
  // error was 0.03 m). Within 1 cm of that, steady, the foot under the body.
  double height = 0, load = 0, lowest = 1, highest = 0;
  int n = 0;
  for (const auto& s : r.samples)
    if (s.t > 2.5) {
      height += s.x[1];
      load += 0.5 * (s.grf_y[0] + s.grf_y[1]);
      lowest = std::min(lowest, s.x[1]);
      highest = std::max(highest, s.x[1]);
      ++n;
    }
  height /= n;
  load /= n;
  INFO("standby body height " << height << " m, leg load " << load << " N");
  CHECK(load == Approx(p.total_mass() * p.gravity / 2).epsilon(0.05));
  const double sag = load / o.controller.kp_r;
  CHECK(height == Approx(o.controller.r_des - sag).margin(0.01));
  CHECK(height > 0.25);
  CHECK(highest - lowest < 1e-3);
  CHECK(r.samples.back().phase == "standby");
}

TEST_CASE("A short replay of the 1.5 m/s plan stays upright and tracks it",
          "[baleka][sim][replay]") {
  const baleka::Parameters p;
  const baleka::sim::Commands commands = baleka::sim::read_commands(kCommands);
  const baleka::sim::Plan plan = baleka::sim::read_plan(kPlan);
  for (auto variant : {baleka::sim::Variant::rig, baleka::sim::Variant::planar}) {
    baleka::sim::SimulationOptions o;
    o.model.variant = variant;
    o.model.timestep = 1e-4;
    o.model.motor_friction = false;  // the plan's motors: frictionless (below: with friction)
    o.from_plan = true;
    o.hold_after = 0.2;
    const auto r = baleka::sim::simulate(p, o, commands, &plan);
    const auto h = baleka::sim::headline(p, r, commands, &plan, o);
    INFO(baleka::sim::variant_name(variant)
         << ": speed " << h.mean_speed << " of " << h.planned_speed << ", height RMS "
         << h.height_rms << " max " << h.height_max);
    CHECK_FALSE(h.fell);
    CHECK(h.height_max < 0.04);
    CHECK(h.height_rms < 0.01);
    CHECK(h.mean_speed == Approx(h.planned_speed).epsilon(0.1));
    double position = 0, closure = 0;
    int n = 0;
    for (const auto& s : r.samples) {
      for (int m = 0; m < 4; ++m) {
        const int c = m < 2 ? 2 + 2 * m : 7 + 2 * (m - 2);
        position += std::pow(s.x[c] - s.motor_command[m], 2);
        ++n;
      }
      closure = std::max(closure, s.closure_error.maxCoeff());
    }
    CHECK(std::sqrt(position / n) < 0.03);  // rad
    CHECK(closure < 1e-3);                  // m
    // The feet carried the robot: an impulse of about its weight times the time.
    double impulse = 0;
    for (const auto& s : r.samples) impulse += (s.grf_y[0] + s.grf_y[1]) * 1e-3;
    CHECK(impulse == Approx(p.total_mass() * p.gravity * r.simulated_seconds).epsilon(0.25));
    if (variant == baleka::sim::Variant::planar) {
      // Without the boom (the planar model has the robot's mass alone) the floor and gravity are
      // the only vertical forces: the impulse of the feet's millisecond means is the weight's
      // plus the change of vertical momentum (the body's, m dy_b, the legs' moving with it),
      // where the 1 kHz instants only sample it.
      double mean_impulse = 0;
      for (std::size_t i = 0; i + 1 < r.samples.size(); ++i)
        mean_impulse += (r.samples[i].grf_y_mean[0] + r.samples[i].grf_y_mean[1]) * 1e-3;
      const double seconds = r.samples.back().t - r.samples.front().t;
      const double mass = p.robot_mass();
      const double momentum = mass * (r.samples.back().x[13] - r.samples.front().x[13]);
      INFO("impulse of the millisecond means " << mean_impulse << " N s, of the instants "
                                               << impulse << " N s, weight x time + momentum "
                                               << mass * p.gravity * seconds + momentum);
      CHECK(mean_impulse == Approx(mass * p.gravity * seconds + momentum).epsilon(1e-3));
    }
    // The motors' friction (7.1), which this plan does not know of, costs tracking but the
    // replay still holds.
    o.model.motor_friction = true;
    const auto rf = baleka::sim::simulate(p, o, commands, &plan);
    const auto hf = baleka::sim::headline(p, rf, commands, &plan, o);
    double position_friction = 0;
    for (const auto& s : rf.samples)
      for (int m = 0; m < 4; ++m) {
        const int c = m < 2 ? 2 + 2 * m : 7 + 2 * (m - 2);
        position_friction += std::pow(s.x[c] - s.motor_command[m], 2);
      }
    INFO("with motor friction: position RMS " << std::sqrt(position_friction / n) << " rad against "
                                              << std::sqrt(position / n));
    CHECK_FALSE(hf.fell);
    CHECK(position_friction > position);
    CHECK(hf.mean_speed < h.mean_speed);
  }
}

TEST_CASE("The drops' release acceleration is collo's with the boom's radial motion",
          "[baleka][sim][drop]") {
  // The body on the boom moves on a sphere: at pitch theta its vertical motion carries a radial
  // one of tan(theta) times it, which appendix A's planar model (collo's) leaves out. With
  // everything on the boom at the same pitch rate, MuJoCo's release acceleration is collo's
  // times cos^2(theta): 0.88 at the high drop's 0.95 m (where it is below g, against eq. 31), 0.97
  // at the low drop's 0.5 m.
  const baleka::Parameters p;
  const baleka::Model model(p);
  const baleka::Policy policy(model);
  const auto& k = model.kinematics();
  for (const double height : {0.95, 0.5}) {
    // The drops (6.3.3): feet 0.25 or 0.2 m below the body, at rest, no torque.
    const Eigen::VectorXd x0 = baleka::rest_state(k, 0.0, height, 0.0, height > 0.9 ? 0.7 : 0.3);
    const Eigen::VectorXd q = x0.head(12), qd = Eigen::VectorXd::Zero(12);
    // Collo: M qdd + C + G = A^T lambda with the closures A qdd = 0 (zero velocity).
    auto closure = [&](const Eigen::VectorXd& c) {
      Eigen::Vector4d out;
      for (int leg = 0; leg < 2; ++leg) {
        const baleka::LegIndex& i = leg ? baleka::kLegB : baleka::kLegA;
        out.segment<2>(2 * leg) = k.ankle_right(c[0], c[1], c[i.ur], c[i.lr]) -
                                  k.ankle_left(c[0], c[1], c[i.ul], c[i.ll]);
      }
      return out;
    };
    Eigen::Matrix<double, 4, 12> A;
    for (int j = 0; j < 12; ++j) {
      Eigen::VectorXd a = q, b = q;
      a[j] += 1e-7;
      b[j] -= 1e-7;
      A.col(j) = (closure(a) - closure(b)) / 2e-7;
    }
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(16, 16);
    kkt.topLeftCorner(12, 12) = policy.mass_matrix(q);
    kkt.topRightCorner(12, 4) = -A.transpose();
    kkt.bottomLeftCorner(4, 12) = A;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(16);
    rhs.head(12) =
        -policy.bias(q, qd, Eigen::Vector4d::Zero(), Eigen::Matrix<double, 10, 1>::Zero());
    const double collo_ydd = kkt.fullPivLu().solve(rhs)[baleka::YB];

    baleka::sim::ModelOptions o;
    o.variant = baleka::sim::Variant::rig;
    baleka::sim::Mujoco mj(p, o);
    mj.set_state(q, qd);
    const double pitch = mj.d->qpos[mj.pitch_qpos];
    const double mujoco_ydd = p.boom_radius_y * std::cos(pitch) * mj.d->qacc[mj.pitch_dof];
    const double c2 = std::pow(std::cos(pitch), 2);
    INFO("body at " << height << " m, pitch " << pitch << " rad: release acceleration collo "
                    << collo_ydd << ", MuJoCo " << mujoco_ydd << " m/s^2");
    CHECK(mujoco_ydd == Approx(collo_ydd * c2).epsilon(0.01));
    CHECK(std::abs(mujoco_ydd - collo_ydd) > 0.5 * (1 - c2) * std::abs(collo_ydd));
    // Released, it falls until the feet land: 0.1 s later y = y0 + a t^2 / 2.
    for (int i = 0; i < 2000; ++i) mj_step(mj.m, mj.d);
    Eigen::VectorXd q1(12), qd1(12);
    mj.get_state(q1, qd1);
    CHECK(q1[1] == Approx(height + 0.5 * mujoco_ydd * 0.01).margin(2e-3));
  }
}

TEST_CASE("The low drop lands at the free-fall time of its release acceleration",
          "[baleka][sim][drop]") {
  // 6.3.3's low drop: body at 0.5 m, feet 0.3 m above the ground, unactuated. The TO lands at
  // 0.245 +- 0.01 s (tests/examples/baleka.test.cpp); MuJoCo's rig at sqrt(2 h / a) with its
  // own release acceleration a (0.97 of the TO's, above).
  const baleka::Parameters p;
  const baleka::Model model(p);
  const Eigen::VectorXd x0 = baleka::rest_state(model.kinematics(), 0.0, 0.5, 0.0, 0.3);
  baleka::sim::ModelOptions o;
  baleka::sim::Mujoco mj(p, o);
  mj.set_state(x0.head(12), x0.tail(12));
  const double a = p.boom_radius_y * std::cos(mj.d->qpos[mj.pitch_qpos]) * mj.d->qacc[mj.pitch_dof];
  double landing = -1, peak = 0;
  for (int i = 1; i <= 8000; ++i) {  // 0.4 s
    mj_step(mj.m, mj.d);
    const double force = mj.grf(0)[0] + mj.grf(1)[0];
    if (landing < 0 && force > 0) landing = i * o.timestep;
    if (landing > 0 && i * o.timestep < landing + 0.05) peak = std::max(peak, force);
  }
  INFO("landing at " << landing << " s, impact peak " << peak << " N, release " << a << " m/s^2");
  REQUIRE(landing > 0);
  CHECK(landing == Approx(std::sqrt(2 * 0.3 / -a)).epsilon(0.02));
  CHECK(landing == Approx(0.245).margin(0.01));
  // The impact goes through the soles' spring and damper: per foot at most about D v + K Delta
  // at the touchdown speed v (1.1 kN per foot here, above eq. 19's 914 N bound of the TO).
  const double speed = -a * landing;
  CHECK(peak > p.total_mass() * p.gravity);
  CHECK(peak / 2 < p.foot_damping * speed + p.foot_stiffness * p.max_deflection);
}

TEST_CASE("simulate checks every option before reading the commands", "[baleka][sim][input]") {
  const auto request = [](auto change) {
    baleka::sim::SimulateRequest r;
    r.commands = kCommands;
    r.out = (fs::temp_directory_path() / "baleka_sim_test" / "not-written").string();
    change(r);
    return r;
  };
  CHECK_NOTHROW(request([](auto&) {}).check());
  CHECK_THROWS_MATCHES(
      request([](auto& r) { r.commands = kData; }).check(), collo::Error,
      collo_test::MessageContains("--commands '" + kData + "' is not a regular file"));
  CHECK_THROWS_MATCHES(request([](auto& r) { r.out = kCommands; }).check(), collo::Error,
                       collo_test::MessageContains("is a file (expected a directory)"));
  CHECK_THROWS_MATCHES(request([](auto& r) { r.options.model.timestep = 1e-2; }).check(),
                       collo::Error, collo_test::MessageContains("--timestep is 0.01 s"));
  CHECK_THROWS_MATCHES(request([](auto& r) { r.options.controller.kd = std::nan(""); }).check(),
                       collo::Error, collo_test::MessageContains("--kd is nan"));
  CHECK_THROWS_MATCHES(request([](auto& r) { r.options.hold_after = 1e5; }).check(), collo::Error,
                       collo_test::MessageContains("--hold is 100000 s"));
  CHECK_THROWS_MATCHES(request([](auto& r) {
                         r.plan = kCommands;
                         r.no_plan = true;
                       }).check(),
                       collo::Error, collo_test::MessageContains("exclude each other"));
  CHECK_THROWS_MATCHES(request([](auto& r) { r.write_model = kData; }).check(), collo::Error,
                       collo_test::MessageContains("--write-model '" + kData + "' is a directory"));
}
