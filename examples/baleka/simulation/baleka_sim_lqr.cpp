// SPDX-License-Identifier: MIT
// The LQR along the plan (baleka_sim_lqr.hpp): the constrained linearisation of collo's model,
// the gains, gains.csv.

#include "baleka_sim_lqr.hpp"

#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <collo/control/lqr.hpp>
#include <collo/error.hpp>
#include <fstream>
#include <system_error>
#include <thread>

#include "baleka_csv.hpp"
#include "baleka_model.hpp"
#include "baleka_sim_csv.hpp"

namespace baleka::sim {
namespace {

using Vector12 = Eigen::Matrix<double, 12, 1>;
using State = Eigen::Matrix<double, 24, 1>;

/// The held constraints at q: the two closures (ankle_right - ankle_left), then each foot in
/// stance (its point); `rows` is their number.
Eigen::VectorXd constraints(const Kinematics& k, const Vector12& q,
                            const std::array<bool, 2>& stance) {
  Eigen::VectorXd c(4 + 2 * (stance[0] + stance[1]));
  c.segment<2>(0) = k.ankle_right(q[0], q[1], q[4], q[5]) - k.ankle_left(q[0], q[1], q[2], q[3]);
  c.segment<2>(2) = k.ankle_right(q[0], q[1], q[9], q[10]) - k.ankle_left(q[0], q[1], q[7], q[8]);
  int row = 4;
  for (int leg = 0; leg < 2; ++leg)
    if (stance[leg]) {
      const int b = leg ? 7 : 2;
      c.segment<2>(row) = k.foot(q[0], q[1], q[b + 2], q[b + 3], q[b + 4]);
      row += 2;
    }
  return c;
}

Eigen::MatrixXd constraint_jacobian(const Kinematics& k, const Vector12& q,
                                    const std::array<bool, 2>& stance) {
  constexpr double h = 1e-6;
  Eigen::MatrixXd J(4 + 2 * (stance[0] + stance[1]), 12);
  for (int i = 0; i < 12; ++i) {
    Vector12 a = q, b = q;
    a[i] += h, b[i] -= h;
    J.col(i) = (constraints(k, a, stance) - constraints(k, b, stance)) / (2 * h);
  }
  return J;
}

struct Linearizer {
  explicit Linearizer(const Parameters& p) : model(p), policy(model) {}
  Model model;
  Policy policy;

  Vector12 qdd(const State& x, const Eigen::Vector4d& u, const std::array<bool, 2>& stance) const {
    const Vector12 q = x.head<12>(), qd = x.tail<12>();
    const Kinematics& k = model.kinematics();
    const Eigen::MatrixXd J = constraint_jacobian(k, q, stance);
    // d^2/dt^2 c(q + t qd) at t = 0 is Jdot qd (with qdd = 0).
    constexpr double h = 1e-4;
    const Eigen::VectorXd jdot_qd =
        (constraints(k, q + h * qd, stance) - 2 * constraints(k, q, stance) +
         constraints(k, q - h * qd, stance)) /
        (h * h);
    const int m = static_cast<int>(J.rows());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(12 + m, 12 + m);
    K.topLeftCorner(12, 12) = policy.mass_matrix(q);
    K.topRightCorner(12, m) = J.transpose();
    K.bottomLeftCorner(m, 12) = J;
    Eigen::VectorXd rhs(12 + m);
    rhs << -policy.bias(q, qd, u, Eigen::Matrix<double, 10, 1>::Zero()), -jdot_qd;
    return Eigen::PartialPivLU<Eigen::MatrixXd>(K).solve(rhs).head<12>();
  }

  void linearize(const State& x, const Eigen::Vector4d& u, const std::array<bool, 2>& stance,
                 Eigen::Matrix<double, 24, 24>& A, Eigen::Matrix<double, 24, 4>& B) const {
    A.setZero();
    B.setZero();
    A.topRightCorner<12, 12>().setIdentity();
    for (int i = 0; i < 24; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
      State a = x, b = x;
      a[i] += h, b[i] -= h;
      A.block<12, 1>(12, i) = (qdd(a, u, stance) - qdd(b, u, stance)) / (2 * h);
    }
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(u[j]));
      Eigen::Vector4d a = u, b = u;
      a[j] += h, b[j] -= h;
      B.block<12, 1>(12, j) = (qdd(x, a, stance) - qdd(x, b, stance)) / (2 * h);
    }
  }
};

}  // namespace

Eigen::Matrix<double, 12, 1> constrained_acceleration(const Parameters& p,
                                                      const Eigen::Matrix<double, 24, 1>& x,
                                                      const Eigen::Vector4d& u,
                                                      const std::array<bool, 2>& stance) {
  return Linearizer(p).qdd(x, u, stance);
}

void linearize_constrained(const Parameters& p, const Eigen::Matrix<double, 24, 1>& x,
                           const Eigen::Vector4d& u, const std::array<bool, 2>& stance,
                           Eigen::Matrix<double, 24, 24>& A, Eigen::Matrix<double, 24, 4>& B) {
  Linearizer(p).linearize(x, u, stance, A, B);
}

TrackingGains tracking_gains(const Parameters& p, const Commands& commands, const Plan& plan,
                             const LqrWeights& w) {
  for (double v : {w.body_x, w.body_y, w.angle, w.deflection, w.body_rate, w.angle_rate,
                   w.deflection_rate, w.torque})
    COLLO_CHECK(std::isfinite(v) && v > 0, "an LQR weight is " << v << " (expected > 0)");
  COLLO_CHECK(commands.rows() >= 2, "no commands to compute gains for");
  const double plan_end = plan.t[plan.rows() - 1];
  COLLO_CHECK(
      commands.t[0] >= plan.t[0] - 1e-9 && commands.t[commands.rows() - 1] <= plan_end + 2e-3,
      "the plan '" << plan.path << "' covers " << plan.t[0] << " .. " << plan_end
                   << " s, the commands " << commands.t[0] << " .. "
                   << commands.t[commands.rows() - 1] << " s (expected the plan to "
                   << "cover the commands)");
  const auto start = std::chrono::steady_clock::now();
  const Linearizer linearizer(p);
  const Kinematics& k = linearizer.model.kinematics();
  const int n = commands.rows();
  TrackingGains g;
  g.t = commands.t;
  g.stance.resize(n);
  std::vector<std::array<bool, 2>> stance(n);
  for (int r = 0; r < n; ++r) {
    const State x = plan.state_at(commands.t[r]);
    for (int leg = 0; leg < 2; ++leg) {
      const int b = leg ? 7 : 2;
      stance[r][leg] = k.foot(x[0], x[1], x[b + 2], x[b + 3], x[b + 4])[1] < kPlanStanceHeight;
    }
    g.stance[r] = stance[r][0] && stance[r][1] ? "AB"
                  : stance[r][0]               ? "A"
                  : stance[r][1]               ? "B"
                                               : "-";
  }
  // The model is linearised every kLinearizationStride commands and at both sides of every
  // change of stance; between two such commands of one stance A and B are interpolated
  // linearly (the plan's own collocation points are 7 ms apart at 1.5 m/s).
  constexpr int kLinearizationStride = 4;
  std::vector<int> keys;
  for (int r = 0; r < n; ++r)
    if (r % kLinearizationStride == 0 || r == n - 1 || stance[r] != stance[r - 1] ||
        stance[r] != stance[r + 1])
      keys.push_back(r);
  std::vector<Eigen::Matrix<double, 24, 24>> Ak(keys.size());
  std::vector<Eigen::Matrix<double, 24, 4>> Bk(keys.size());
  auto work = [&](std::size_t first, std::size_t step) {
    for (std::size_t i = first; i < keys.size(); i += step) {
      const int r = keys[i];
      linearizer.linearize(plan.state_at(commands.t[r]), commands.torque.row(r).transpose(),
                           stance[r], Ak[i], Bk[i]);
    }
  };
  const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::thread helper;
  try {
    if (threads > 1) helper = std::thread(work, 1, threads);
  } catch (const std::system_error&) {  // no thread to be had: all of it on this one
  }
  work(0, helper.joinable() ? threads : 1);
  if (helper.joinable()) helper.join();
  std::vector<collo::control::DiscreteLinearSystem> systems(n);
  std::size_t key = 0;
  for (int r = 0; r < n; ++r) {
    while (key + 1 < keys.size() && keys[key + 1] <= r) ++key;
    Eigen::Matrix<double, 24, 24> A = Ak[key];
    Eigen::Matrix<double, 24, 4> B = Bk[key];
    if (keys[key] != r && key + 1 < keys.size()) {
      const int a = keys[key], b = keys[key + 1];
      const double w = double(r - a) / (b - a);
      A = (1 - w) * Ak[key] + w * Ak[key + 1];
      B = (1 - w) * Bk[key] + w * Bk[key + 1];
    }
    const double dt =
        r + 1 < n ? commands.t[r + 1] - commands.t[r] : commands.t[r] - commands.t[r - 1];
    systems[r] = collo::control::zero_order_hold(A, B, dt);
  }
  Eigen::Matrix<double, 24, 1> scale;
  for (int i = 0; i < 12; ++i) {
    const bool body = i < 2, deflection = i == 6 || i == 11;
    scale[i] = i == 0 ? w.body_x : i == 1 ? w.body_y : deflection ? w.deflection : w.angle;
    scale[12 + i] = body ? w.body_rate : deflection ? w.deflection_rate : w.angle_rate;
  }
  collo::control::LqrWeights weights;
  weights.Q = {Eigen::MatrixXd(scale.cwiseInverse().cwiseAbs2().asDiagonal())};
  weights.R = {Eigen::MatrixXd::Identity(4, 4) / (w.torque * w.torque)};
  weights.Qf = weights.Q[0];
  const collo::control::LqrGains lqr = collo::control::time_varying_lqr(systems, weights);
  g.K.resize(n);
  for (int r = 0; r < n; ++r) g.K[r] = lqr.K[r];
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

void write_gains_csv(const TrackingGains& g, const std::string& path) {
  std::vector<std::string> columns{"t", "stance"};
  const std::vector<std::string> states = state_columns();
  for (const char* m : kMotorNames)
    for (const std::string& s : states) columns.push_back(std::string("K_") + m + "_" + s);
  baleka::write_csv(path, columns, static_cast<long>(g.K.size()), 10,
                    [&](baleka::CsvRow& row, long r) {
                      row << g.t[r] << g.stance[r];
                      for (int m = 0; m < 4; ++m)
                        for (int i = 0; i < 24; ++i) row << g.K[r](m, i);
                    });
}

TrackingGains read_gains(const std::string& path) {
  using namespace csv_detail;
  std::ifstream in(path);
  COLLO_CHECK(in.good(), "gains file '" << path << "' cannot be opened");
  const char* what = "gains file";
  const Table table = read_table(in, path, what);
  std::vector<std::string> expected{"t", "stance"};
  const std::vector<std::string> states = state_columns();
  for (const char* m : kMotorNames)
    for (const std::string& x : states) expected.push_back(std::string("K_") + m + "_" + x);
  check_columns(table, expected, path, what);
  TrackingGains g;
  g.t = read_time(table, 0, path, what);
  const int n = static_cast<int>(table.rows.size());
  g.K.resize(n);
  for (int r = 0; r < n; ++r) {
    const std::string& stance = table.rows[r][1];
    COLLO_CHECK(stance == "A" || stance == "B" || stance == "AB" || stance == "-",
                what << " '" << path << "' line " << table.line[r] << ": stance '"
                     << examples::printable(stance) << "' (expected A, B, AB or -)");
    g.stance.push_back(stance);
    for (int m = 0; m < 4; ++m)
      for (int i = 0; i < 24; ++i) g.K[r](m, i) = number(table, r, 2 + 24 * m + i, path, what);
  }
  return g;
}

void check_gains_match(const TrackingGains& g, const Commands& commands) {
  COLLO_CHECK(static_cast<int>(g.K.size()) == commands.rows(),
              "the gains have " << g.K.size() << " rows, the commands '" << commands.path << "' "
                                << commands.rows() << " (expected one gain per command)");
  for (int r = 0; r < commands.rows(); ++r)
    COLLO_CHECK(std::abs(g.t[r] - commands.t[r]) <= 1e-6,
                "the gains' row " << r + 1 << " is at t = " << g.t[r] << " s, the command at "
                                  << commands.t[r] << " s (expected the commands' times)");
}

}  // namespace baleka::sim
