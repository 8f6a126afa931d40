// SPDX-License-Identifier: MIT
// The replay of commands.csv in MuJoCo: reading the files, the motors' PD loops and limits, the
// impedance standby, the run, sim.csv and the metrics (docs/simulation.md).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <collo/atomic_file.hpp>
#include <collo/error.hpp>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include <Eigen/LU>

#include "baleka_csv.hpp"
#include "baleka_sim_csv.hpp"
#include "baleka_sim_lqr.hpp"
#include "baleka_sim_mujoco.hpp"

namespace baleka::sim {
namespace {

constexpr double kControlPeriod = 1e-3;  ///< the robot's 1 kHz loop [s]

// The motors' coordinates in collo's q, in kMotorNames order.
constexpr int kMotorCoordinate[4] = {2, 4, 7, 9};

// ------------------------------------------------------------------------------- the leg
/// The foot point relative to the body centre of a closed leg with upper links ul, ur and no
/// deflection (appendix C: the motors' angles to the foot).
Eigen::Vector2d foot_of(const Parameters& p, double ul, double ur, double near_ll) {
  const auto [ll, lr] = close_leg(p, ul, ur, near_ll);
  (void)ll;
  const double krx = p.hip_half_spacing - p.upper.length * std::cos(ur),
               kry = -p.hip_drop - p.upper.length * std::sin(ur);
  const double ax = krx - p.lower_right.length * std::cos(lr - p.ankle_offset),
               ay = kry - p.lower_right.length * std::sin(lr - p.ankle_offset);
  const double a = p.foot_angle - lr - p.ankle_offset;
  return {ax + p.foot_length * std::cos(a), ay - p.foot_length * std::sin(a)};
}

/// The virtual leg (6.4, appendix C): r from the body centre to the foot, phi from the
/// downward vertical (positive with the foot forward).
Eigen::Vector2d polar_of(const Parameters& p, double ul, double ur,
                         double near_ll = std::numeric_limits<double>::quiet_NaN()) {
  const Eigen::Vector2d f = foot_of(p, ul, ur, near_ll);
  return {f.norm(), std::atan2(f.x(), -f.y())};
}

/// d(r, phi)/d(ul, ur) by central differences.
Eigen::Matrix2d leg_jacobian(const Parameters& p, double ul, double ur,
                             double near_ll = std::numeric_limits<double>::quiet_NaN()) {
  constexpr double h = 1e-6;
  Eigen::Matrix2d J;
  J.col(0) = (polar_of(p, ul + h, ur, near_ll) - polar_of(p, ul - h, ur, near_ll)) / (2 * h);
  J.col(1) = (polar_of(p, ul, ur + h, near_ll) - polar_of(p, ul, ur - h, near_ll)) / (2 * h);
  return J;
}

/// The motor line (eqs. 20-22) and |T| <= T_Des applied to a demanded torque at output speed w.
double limit_torque(const Parameters& p, double demand, double w, bool& saturated) {
  const double slope = p.torque_speed_slope(), stall = p.stall_torque();
  const double hi = std::min(p.torque_limit, slope * w + stall);
  const double lo = std::max(-p.torque_limit, slope * w - stall);
  const double t = std::min(std::max(demand, lo), hi);
  saturated = t != demand;
  return t;
}

double knee_left(double ul, double ll) { return std::numbers::pi - ll + ul; }
double knee_right(const Parameters& p, double ur, double lr) {
  return std::numbers::pi - ur + lr - p.ankle_offset;
}

/// A standing pose of both legs with the foot straight below the body at distance r (the
/// impedance controller's target), found by Newton on the leg's polar map.
Eigen::VectorXd standing_state(const Parameters& p, double r, double lift) {
  double ul = std::numbers::pi / 2 - 0.5, ur = std::numbers::pi / 2 + 0.5;
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d e = polar_of(p, ul, ur) - Eigen::Vector2d(r, 0.0);
    if (e.norm() < 1e-13) break;
    Eigen::Vector2d step = leg_jacobian(p, ul, ur).inverse() * e;
    if (step.norm() > 0.1) step *= 0.1 / step.norm();  // stay on the closing branch
    ul -= step[0];
    ur -= step[1];
  }
  const auto [ll, lr] = close_leg(p, ul, ur);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  const Eigen::Vector2d f = foot_of(p, ul, ur, ll);
  x[1] = -f.y() + lift;
  for (int base : {2, 7}) x[base] = ul, x[base + 1] = ll, x[base + 2] = ur, x[base + 3] = lr;
  return x;
}

// ------------------------------------------------------------------------------ metrics
struct Group {
  std::string name;
  int first = -1, last = -1;  ///< sample indices, inclusive
};

std::string group_of(const std::string& phase) {
  if (phase.rfind("gait", 0) == 0) return "steady";
  return phase;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double e : v) s += e * e;
  return std::sqrt(s / v.size());
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

// ------------------------------------------------------------------------------ controller
Controller parse_controller(const std::string& name) {
  if (name == "pd") return Controller::pd;
  if (name == "lqr") return Controller::lqr;
  COLLO_CHECK(false, "unknown controller '" << name << "' (expected pd or lqr)");
  return Controller::pd;
}

Eigen::Vector2d virtual_leg(const Parameters& p, double ul, double ur, double near_ll) {
  return polar_of(p, ul, ur, near_ll);
}
Eigen::Matrix2d virtual_leg_jacobian(const Parameters& p, double ul, double ur, double near_ll) {
  return leg_jacobian(p, ul, ur, near_ll);
}
double motor_torque(const Parameters& p, double demand, double w, bool* saturated) {
  bool cut = false;
  const double t = limit_torque(p, demand, w, cut);
  if (saturated) *saturated = cut;
  return t;
}
double pd_demand(const ControllerOptions& c, double position_command, double position,
                 double velocity_command, double velocity, double feed_forward) {
  return c.kp * (position_command - position) + c.kd * (velocity_command - velocity) + feed_forward;
}

// ------------------------------------------------------------------------------ input files
Commands read_commands(const std::string& path) {
  std::ifstream in(path);
  COLLO_CHECK(in.good(), "commands file '" << path << "' cannot be opened");
  return parse_commands(in, path);
}

Plan read_plan(const std::string& path) {
  std::ifstream in(path);
  COLLO_CHECK(in.good(), "plan file '" << path << "' cannot be opened");
  return parse_plan(in, path);
}

Eigen::VectorXd Plan::state_at(double s) const {
  if (s <= t[0]) return x.row(0).transpose();
  if (s >= t[t.size() - 1]) return x.row(x.rows() - 1).transpose();
  const auto it = std::upper_bound(t.data(), t.data() + t.size(), s);
  const int k = static_cast<int>(it - t.data());
  const double w = (s - t[k - 1]) / (t[k] - t[k - 1]);
  return ((1 - w) * x.row(k - 1) + w * x.row(k)).transpose();
}

// ------------------------------------------------------------------------------ simulation
SimulationResult simulate(const Parameters& p, const SimulationOptions& o, const Commands& commands,
                          const Plan* plan) {
  p.validate();
  COLLO_CHECK(commands.rows() >= 2, "no commands to replay");
  const int substeps = static_cast<int>(std::lround(kControlPeriod / o.model.timestep));
  COLLO_CHECK(substeps >= 1 && std::abs(substeps * o.model.timestep - kControlPeriod) < 1e-12,
              "timestep " << o.model.timestep << " s does not divide the 1 ms command period");
  const bool lqr = o.controller.kind == Controller::lqr;
  if (lqr) {
    COLLO_CHECK(plan, "the LQR controller needs the plan (stitched.csv)");
    COLLO_CHECK(
        o.controller.gains && static_cast<int>(o.controller.gains->K.size()) == commands.rows(),
        "the LQR controller needs one gain per command ("
            << commands.rows() << ", got "
            << (o.controller.gains ? o.controller.gains->K.size() : 0) << ")");
  }
  COLLO_CHECK(std::isfinite(o.sensor_noise) && o.sensor_noise >= 0,
              "sensor noise is " << o.sensor_noise << " (expected >= 0)");
  COLLO_CHECK(std::isfinite(o.delay) && o.delay >= 0 && o.delay <= 0.1,
              "delay is " << o.delay << " s (expected 0 .. 0.1 s)");
  Mujoco mj(p, o.model);
  std::mt19937_64 noise_rng(o.noise_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Torques waiting for their time (the delay), in the order computed.
  std::deque<std::pair<double, Eigen::Vector4d>> pending;
  const double start = o.from_plan ? 0.0 : o.commands_start;
  const double length = commands.t[commands.rows() - 1] - commands.t[0];
  const double duration =
      o.duration > 0 ? o.duration : start + length + std::max(0.0, o.hold_after);
  COLLO_CHECK(std::isfinite(duration) && duration > 0 && duration < 3600,
              "duration is " << duration << " s (expected in (0, 3600))");

  // The initial state: the plan's first state, or (6.5) the robot at rest on its feet in the
  // standby pose, unactuated.
  Eigen::VectorXd x0;
  if (o.from_plan) {
    COLLO_CHECK(plan, "--from-plan needs the plan (stitched.csv)");
    x0 = plan->x.row(0).transpose();
  } else {
    x0 = standing_state(p, o.controller.r_des, 0.0);
  }
  mj.set_state(x0.head(12), x0.tail(12));

  SimulationResult result;
  result.variant = variant_name(o.model.variant);
  result.timestep = o.model.timestep;
  result.commands_start = start;
  const int ticks = static_cast<int>(std::floor(duration / kControlPeriod + 1e-9));
  result.samples.reserve(ticks + 1);
  Eigen::VectorXd q(12), qd(12);
  int row = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  double next_progress = 5.0;
  for (int k = 0; k <= ticks; ++k) {
    const double t = k * kControlPeriod;
    mj.get_state(q, qd);
    Sample s;
    s.t = t;
    s.x << q, qd;
    if (o.sensor_noise > 0)  // what the controllers read: the state with the sensors' noise
      for (int i = 0; i < 12; ++i) {
        q[i] += o.sensor_noise * gauss(noise_rng);
        qd[i] += o.sensor_noise / 0.01 * gauss(noise_rng);
      }
    s.motor_command.setZero();
    s.motor_velocity_command.setZero();
    s.feed_forward.setZero();
    Eigen::Vector4d demand = Eigen::Vector4d::Zero();
    bool actuated = true;
    if (t + 1e-9 >= start) {
      const double tc = commands.t[0] + (t - start);
      while (row + 1 < commands.rows() && commands.t[row + 1] <= tc + 1e-9) ++row;
      const bool after = tc > commands.t[commands.rows() - 1] + 1e-9;
      s.phase = after ? "hold" : commands.phase[row];
      for (int m = 0; m < 4; ++m) {
        s.motor_command[m] = commands.position(row, m);
        s.motor_velocity_command[m] = after ? 0.0 : commands.velocity(row, m);
        s.feed_forward[m] = commands.torque(row, m);
        const int c = kMotorCoordinate[m];
        demand[m] = pd_demand(o.controller, s.motor_command[m], q[c], s.motor_velocity_command[m],
                              qd[c], s.feed_forward[m]);
      }
      if (lqr && !after) {
        Eigen::Matrix<double, 24, 1> x;
        x << q, qd;
        const Eigen::Matrix<double, 24, 1> target = plan->state_at(tc);
        demand = s.feed_forward + o.controller.gains->K[row] * (target - x);
        if (o.controller.friction_compensation)  // the motors' friction at the planned rates
          for (int m = 0; m < 4; ++m) {
            const double w = target[12 + kMotorCoordinate[m]];
            demand[m] += p.motor_coulomb_friction * std::tanh(w / p.motor_friction_smoothing) +
                         p.motor_viscous_friction * w;
          }
      }
    } else if (t + 1e-9 >= o.standby_start) {
      s.phase = "standby";
      for (int leg = 0; leg < 2; ++leg) {
        const int ul = kMotorCoordinate[2 * leg], ur = kMotorCoordinate[2 * leg + 1];
        // Appendix C's map from the motors to the foot, on the leg's measured branch.
        const Eigen::Matrix2d J = leg_jacobian(p, q[ul], q[ur], q[ul + 1]);
        const Eigen::Vector2d polar = polar_of(p, q[ul], q[ur], q[ul + 1]);
        const Eigen::Vector2d rate = J * Eigen::Vector2d(qd[ul], qd[ur]);
        const ControllerOptions& c = o.controller;
        const double carried = c.weight_feedforward ? 0.5 * p.total_mass() * p.gravity : 0.0;
        const Eigen::Vector2d force(carried - c.kp_r * (polar[0] - c.r_des) - c.kd_r * rate[0],
                                    -c.kp_phi * (polar[1] - c.phi_des) - c.kd_phi * rate[1]);
        const Eigen::Vector2d torque = J.transpose() * force;  // eq. 42
        demand[2 * leg] = torque[0];
        demand[2 * leg + 1] = torque[1];
      }
    } else {
      s.phase = "rest";
      actuated = false;
    }
    for (int m = 0; m < 4; ++m) {
      bool saturated = false;
      s.torque[m] = actuated ? limit_torque(p, demand[m], qd[kMotorCoordinate[m]], saturated) : 0.0;
      s.saturated[m] = saturated ? 1.0 : 0.0;
    }
    pending.emplace_back(t + o.delay, s.torque);
    for (int leg = 0; leg < 2; ++leg) {
      const Eigen::Vector2d f = mj.grf(leg);
      s.grf_y[leg] = f[0];
      s.grf_x[leg] = f[1];
      s.closure_error[leg] = mj.closure_error(leg);
      const int base = leg ? 7 : 2;
      s.knee[2 * leg] = knee_left(q[base], q[base + 1]);
      s.knee[2 * leg + 1] = knee_right(p, q[base + 2], q[base + 3]);
    }
    if (mj.yaw_qpos >= 0) {
      s.boom_yaw = mj.d->qpos[mj.yaw_qpos];
      s.boom_pitch = mj.d->qpos[mj.pitch_qpos];
    }
    result.samples.push_back(std::move(s));
    if (k == ticks) break;
    Eigen::Vector2d grf_sum = Eigen::Vector2d::Zero();
    for (int i = 0; i < substeps; ++i) {
      const double now = t + i * o.model.timestep;
      while (!pending.empty() && pending.front().first <= now + 1e-12) {
        for (int m = 0; m < 4; ++m) mj.d->ctrl[mj.actuator_of[m]] = pending.front().second[m];
        pending.pop_front();
      }
      mj_step(mj.m, mj.d);
      // mj_step leaves the contacts of the state it stepped from; their forces act over it.
      for (int leg = 0; leg < 2; ++leg) grf_sum[leg] += mj.grf(leg)[0];
    }
    result.samples.back().grf_y_mean = grf_sum / substeps;
    COLLO_CHECK(std::isfinite(mj.d->qpos[0]) && std::isfinite(mj.d->qvel[0]),
                "MuJoCo's state became non-finite at t = " << t << " s");
    if (o.progress && t >= next_progress) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::ostringstream line;
      line.precision(3);
      line << "simulated " << t << " of " << duration << " s (" << wall << " s wall)";
      o.progress(line.str());
      next_progress += 5.0;
    }
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.simulated_seconds = ticks * kControlPeriod;
  return result;
}

void write_sim_csv(const SimulationResult& r, const std::string& path) {
  std::vector<std::string> columns{"t", "t_plan", "phase"};
  for (const std::string& n : state_columns()) columns.push_back(n);
  for (const char* prefix : {"cmd_", "velcmd_", "ff_", "torque_", "sat_"})
    for (const char* m : kMotorNames) columns.push_back(std::string(prefix) + m);
  for (const char* c : {"GRF_yA", "GRF_xA", "GRF_yB", "GRF_xB", "closure_A", "closure_B", "knee_LA",
                        "knee_RA", "knee_LB", "knee_RB", "boom_yaw", "boom_pitch"})
    columns.emplace_back(c);
  baleka::write_csv(path, columns, static_cast<long>(r.samples.size()), 10,
                    [&](baleka::CsvRow& row, long k) {
                      const Sample& s = r.samples[k];
                      row << s.t << s.t - r.commands_start << s.phase;
                      for (int i = 0; i < 24; ++i) row << s.x[i];
                      for (const Eigen::Vector4d* v : {&s.motor_command, &s.motor_velocity_command,
                                                       &s.feed_forward, &s.torque, &s.saturated})
                        for (int m = 0; m < 4; ++m) row << (*v)[m];
                      row << s.grf_y[0] << s.grf_x[0] << s.grf_y[1] << s.grf_x[1];
                      row << s.closure_error[0] << s.closure_error[1];
                      for (int i = 0; i < 4; ++i) row << s.knee[i];
                      row << s.boom_yaw << s.boom_pitch;
                    });
}

namespace {

/// Over samples first..last, the largest vertical force of a foot averaged over 1 ms (each
/// sample's `grf_y_mean`) and over 10 ms (a moving window of ten of them) [N]: impulses, so
/// unlike the instant's peak they converge as the timestep shrinks (docs/simulation.md).
std::pair<double, double> mean_force_peaks(const SimulationResult& r, int first, int last) {
  constexpr int window = 10;
  double peak_1ms = 0, peak_10ms = 0;
  for (int leg = 0; leg < 2; ++leg) {
    double sum = 0;
    for (int i = first; i <= last; ++i) {
      const double f = r.samples[i].grf_y_mean[leg];
      peak_1ms = std::max(peak_1ms, f);
      sum += f;
      if (i - first >= window) sum -= r.samples[i - window].grf_y_mean[leg];
      if (i - first + 1 >= window) peak_10ms = std::max(peak_10ms, sum / window);
    }
  }
  return {peak_1ms, peak_10ms};
}

struct Fall {
  bool fell = false;
  double time = std::numeric_limits<double>::quiet_NaN();
  std::string reason;
};

/// Knee angles LA RA LB RB of collo's q.
Eigen::Vector4d knees_of(const Parameters& p, const Eigen::VectorXd& q) {
  return {knee_left(q[2], q[3]), knee_right(p, q[4], q[5]), knee_left(q[7], q[8]),
          knee_right(p, q[9], q[10])};
}

Fall find_fall(const Parameters& p, const SimulationOptions& o, const SimulationResult& r,
               const Plan* plan) {
  // A knee at its limit (within 0.5 deg) counts as a hit where the plan is not there itself
  // (more than 2 deg from it): the plans ride the 10 deg bound in the deceleration.
  constexpr double deg = std::numbers::pi / 180;
  constexpr double knee_margin = 0.5 * deg, plan_margin = 2 * deg;
  for (const Sample& s : r.samples) {
    // Rest (unactuated) folds the legs onto their limits and sits the body low; the standby
    // starts from there. A fall counts once the commands run.
    if (s.t + 1e-9 < r.commands_start) continue;
    std::string reason;
    if (s.x[1] < o.fall_height)
      reason = "body below " + std::to_string(o.fall_height) + " m";
    else {
      Eigen::Vector4d planned = Eigen::Vector4d::Constant(0.5 * (p.knee_min + p.knee_max));
      if (plan)  // held at its last state after the commands
        planned = knees_of(p, plan->state_at(plan->t[0] + s.t - r.commands_start).head(12));
      for (int i = 0; i < 4 && reason.empty(); ++i)
        if ((s.knee[i] < p.knee_min + knee_margin && planned[i] > p.knee_min + plan_margin) ||
            (s.knee[i] > p.knee_max - knee_margin && planned[i] < p.knee_max - plan_margin))
          reason = "knee limit hit";
    }
    if (reason.empty() && s.closure_error.maxCoeff() > o.closure_broken)
      reason = "closure broken (> " + std::to_string(o.closure_broken) + " m)";
    if (!reason.empty()) return {true, s.t, reason};
  }
  return {};
}

}  // namespace

Headline headline(const Parameters& p, const SimulationResult& r, const Commands& commands,
                  const Plan* plan, const SimulationOptions& o) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Headline h{nan, nan, nan, nan, false};
  const double t0 = r.commands_start, t1 = t0 + commands.t[commands.rows() - 1] - commands.t[0];
  const Sample *first = nullptr, *last = nullptr;
  std::vector<double> height;
  h.height_max = 0;
  for (const Sample& s : r.samples) {
    if (s.t + 1e-9 < t0 || s.t > t1 + 1e-9) continue;
    if (!first) first = &s;
    last = &s;
    if (plan) {
      const double e = s.x[1] - plan->state_at(plan->t[0] + s.t - t0)[1];
      height.push_back(e);
      h.height_max = std::max(h.height_max, std::abs(e));
    }
  }
  if (first && last && last->t > first->t) {
    h.mean_speed = (last->x[0] - first->x[0]) / (last->t - first->t);
    if (plan)
      h.planned_speed = (plan->state_at(plan->t[0] + last->t - t0)[0] -
                         plan->state_at(plan->t[0] + first->t - t0)[0]) /
                        (last->t - first->t);
  }
  h.height_rms = plan ? rms(height) : nan;
  if (!plan) h.height_max = nan;
  h.fell = find_fall(p, o, r, plan).fell;
  return h;
}

std::string summary_json(const Parameters& p, const SimulationOptions& o, const SimulationResult& r,
                         const Commands& commands, const Plan* plan) {
  using nlohmann::json;
  const double t0 = r.commands_start;
  // The samples of each group, in time order.
  std::vector<Group> groups;
  for (int i = 0; i < static_cast<int>(r.samples.size()); ++i) {
    const std::string g = group_of(r.samples[i].phase);
    if (groups.empty() || groups.back().name != g) {
      // A group that comes back (it does not in a stitch) extends the earlier one.
      auto it =
          std::find_if(groups.begin(), groups.end(), [&](const Group& x) { return x.name == g; });
      if (it != groups.end() && &*it == &groups.back()) {
        it->last = i;
        continue;
      }
      groups.push_back({g, i, i});
    } else {
      groups.back().last = i;
    }
  }
  json phases = json::object();
  for (const Group& g : groups) {
    const Sample& a = r.samples[g.first];
    const Sample& b = r.samples[g.last];
    const double duration = b.t - a.t;
    json j;
    j["start"] = a.t;
    j["duration"] = duration;
    const bool commanded = g.name != "rest" && g.name != "standby";
    if (duration > 0) j["mean_speed"] = (b.x[0] - a.x[0]) / duration;
    std::vector<double> height, position, velocity;
    double height_max = 0, saturated = 0, torque_samples = 0, closure_max = 0;
    for (int i = g.first; i <= g.last; ++i) {
      const Sample& s = r.samples[i];
      closure_max = std::max(closure_max, s.closure_error.maxCoeff());
      if (g.name != "rest") {
        saturated += s.saturated.sum();
        torque_samples += 4;
      }
      if (commanded) {
        for (int m = 0; m < 4; ++m) {
          position.push_back(s.x[kMotorCoordinate[m]] - s.motor_command[m]);
          velocity.push_back(s.x[12 + kMotorCoordinate[m]] - s.motor_velocity_command[m]);
        }
        if (plan && s.phase != "hold") {
          const double e = s.x[1] - plan->state_at(plan->t[0] + s.t - t0)[1];
          height.push_back(e);
          height_max = std::max(height_max, std::abs(e));
        }
      }
    }
    if (commanded && plan && g.name != "hold" && duration > 0) {
      const Eigen::VectorXd pa = plan->state_at(plan->t[0] + a.t - t0),
                            pb = plan->state_at(plan->t[0] + b.t - t0);
      j["planned_speed"] = (pb[0] - pa[0]) / duration;
      j["height_error_rms"] = rms(height);
      j["height_error_max"] = height_max;
    }
    if (g.name == "standby") {
      // The hold of 6.4: the last half second before the commands.
      std::vector<double> err;
      for (int i = g.first; i <= g.last; ++i)
        if (r.samples[i].t > b.t - 0.5) err.push_back(r.samples[i].x[1] - o.controller.r_des);
      double mean = 0;
      for (double e : err) mean += e;
      j["body_height_mean"] = o.controller.r_des + mean / std::max<std::size_t>(1, err.size());
      j["body_height_error_rms"] = rms(err);
    }
    if (commanded) {
      j["motor_position_rms"] = rms(position);
      j["motor_velocity_rms"] = rms(velocity);
    }
    if (torque_samples > 0) j["torque_saturation_share"] = saturated / torque_samples;
    j["closure_error_max"] = closure_max;
    // Stances: contiguous samples of a foot with a vertical force.
    json stances = json::array();
    double peak = 0, impulse_sum = 0;
    int count = 0;
    // A stance: the foot's vertical force above 1 N, gaps below 10 ms (a touchdown's bounce)
    // merged.
    constexpr double stance_force = 1.0;
    constexpr int merged_gap = 10;
    for (int leg = 0; leg < 2; ++leg) {
      double impulse = 0, stance_peak = 0;
      bool in = false;
      int gap = 0;
      for (int i = g.first; i <= g.last + 1; ++i) {
        const bool contact = i <= g.last && r.samples[i].grf_y[leg] > stance_force;
        if (contact) {
          in = true;
          gap = 0;
          stance_peak = std::max(stance_peak, r.samples[i].grf_y[leg]);
        }
        if (in && i <= g.last) impulse += r.samples[i].grf_y[leg] * kControlPeriod;
        if (!contact && in && (++gap > merged_gap || i > g.last)) {
          peak = std::max(peak, stance_peak);
          impulse_sum += impulse;
          ++count;
          in = false;
          impulse = stance_peak = 0;
        }
      }
    }
    j["stances"] = count;
    j["grf_peak"] = peak;
    const auto [peak_1ms, peak_10ms] = mean_force_peaks(r, g.first, g.last);
    j["grf_peak_1ms"] = peak_1ms;
    j["grf_peak_10ms"] = peak_10ms;
    j["impulse_per_stance_mean"] = count ? number_or_null(impulse_sum / count) : json(nullptr);
    phases[g.name] = j;
  }
  json s;
  s["variant"] = r.variant;
  s["timestep"] = r.timestep;
  s["commands"] = commands.path;
  s["plan"] = plan ? json(plan->path) : json(nullptr);
  s["commands_start"] = t0;
  s["rotor_armature"] = p.rotor_reflected_inertia();
  s["friction_cone"] = o.model.elliptic_cone ? "elliptic" : "pyramidal";
  const double motor_scale = o.model.motor_friction ? o.model.motor_friction_scale : 0.0;
  s["motor_friction"] = {{"coulomb", motor_scale * p.motor_coulomb_friction},
                         {"viscous", motor_scale * p.motor_viscous_friction}};
  s["simulated_seconds"] = r.simulated_seconds;
  s["wall_seconds"] = r.wall_seconds;
  s["real_time_factor"] = r.wall_seconds > 0 ? r.simulated_seconds / r.wall_seconds : 0.0;
  s["controller"] = {{"kind", o.controller.kind == Controller::lqr ? "lqr" : "pd"},
                     {"sensor_noise", o.sensor_noise},
                     {"delay", o.delay},
                     {"kp", o.controller.kp},
                     {"kd", o.controller.kd},
                     {"r_des", o.controller.r_des},
                     {"kp_r", o.controller.kp_r},
                     {"kd_r", o.controller.kd_r},
                     {"kp_phi", o.controller.kp_phi},
                     {"kd_phi", o.controller.kd_phi},
                     {"weight_feedforward", o.controller.weight_feedforward}};
  const Headline h = headline(p, r, commands, plan, o);
  s["planned_speed"] = number_or_null(h.planned_speed);
  s["mean_speed"] = number_or_null(h.mean_speed);
  s["speed_ratio"] = number_or_null(h.mean_speed / h.planned_speed);
  s["height_error_rms"] = number_or_null(h.height_rms);
  s["height_error_max"] = number_or_null(h.height_max);
  const Fall fall = find_fall(p, o, r, plan);
  s["fell"] = fall.fell;
  s["fall_time"] = number_or_null(fall.time);
  s["fall_reason"] = fall.reason;
  s["fall_height"] = o.fall_height;
  // Time to rest: from the end of the commands until the body's speed stays below 0.05 m/s.
  const double end = t0 + commands.t[commands.rows() - 1] - commands.t[0];
  double settled = std::numeric_limits<double>::quiet_NaN();
  for (auto it = r.samples.rbegin(); it != r.samples.rend(); ++it) {
    if (it->t < end) break;
    if (std::hypot(it->x[12], it->x[13]) > 0.05) break;
    settled = it->t - end;
  }
  s["time_to_rest"] = number_or_null(settled);
  double closure_max = 0;
  for (const Sample& x : r.samples)
    if (x.phase != "rest") closure_max = std::max(closure_max, x.closure_error.maxCoeff());
  s["closure_error_max"] = closure_max;
  s["phases"] = phases;
  return s.dump(2) + "\n";
}

}  // namespace baleka::sim
