// SPDX-License-Identifier: MIT
#pragma once
// The highest steady speed (`baleka topspeed`): raise the speed until the gait fails, then
// bisect. A speed holds if its gait solves with the contact order and setup (TT, body height) of
// its speed class, or, at a running speed, with the other running class's: algorithm 2's order
// stops at 1.75 m/s, the fast class's reaches further. Each solve starts from the closest solved
// gait of the same class (a continuation), else from the kinematic guess.
//
//   baleka::TopSpeed r = baleka::find_top_speed({.nodes = 50}, std::cout);

#include <cstdio>
#include <map>
#include <ostream>

#include "baleka_gait.hpp"
#include "baleka_report.hpp"

namespace baleka {

struct TopSpeedOptions {
  double start = 2.0;         ///< first speed [m/s]
  double step = 0.5;          ///< speed increase [m/s]
  double resolution = 0.1;    ///< bisection resolution [m/s]
  int nodes = 50;             ///< N of the Radau-2 gait
  int max_iterations = 1000;  ///< Ipopt, per stage
  Parameters parameters{};

  /// Every option checked before any solve (find_top_speed() calls it first), with the
  /// `baleka topspeed` option's name in the message.
  void check() const {
    check_speed(start, "--start", true);
    COLLO_CHECK(std::isfinite(step) && step > 0 && step <= kMaxSpeed,
                "--step is " << step << " m/s (expected > 0 and <= " << kMaxSpeed << " m/s)");
    COLLO_CHECK(
        std::isfinite(resolution) && resolution > 0 && resolution <= step,
        "--resolution is " << resolution << " m/s (expected > 0 and <= --step " << step << " m/s)");
    COLLO_CHECK(nodes >= 2 && nodes <= kMaxNodes,
                "--nodes is " << nodes << " (expected N >= 2, at most " << kMaxNodes << ")");
    check_ipopt_limits(max_iterations, 0);
    parameters.validate();
  }
};

struct TopSpeed {
  double solved = 0;  ///< the highest speed solved [m/s]; 0: none
  double failed = 0;  ///< the lowest speed above it that did not [m/s]; 0: all up to kMaxSpeed did
};

/// Raises the speed from `start` by `step` until a gait fails (at most to kMaxSpeed, the highest
/// speed a gait is set up for: if that solves too, `failed` is 0), then bisects between the last
/// solved speed (or start - step, if the first fails) and the failed one, to `resolution`. Only a
/// speed that was solved is reported. A failure is any status but Solve_Succeeded: the result is
/// the highest speed this solver reaches, a lower bound on what the model can do. One line per
/// solve on `log`.
inline TopSpeed find_top_speed(const TopSpeedOptions& o, std::ostream& log) {
  o.check();
  const collo::IpoptOptions ipopt = ipopt_options(o.max_iterations);
  std::map<double, std::pair<SpeedClass, collo::Solution>> solved_gaits;
  const auto solve_with = [&](double v, SpeedClass cls) {
    GaitOptions g = gait_setup(class_speed(cls), o.nodes);
    g.parameters = o.parameters;
    g.speed = v;
    use_dissertation_order(g, cls);
    const collo::Solution* guess = nullptr;
    double guess_speed = 0;
    for (const auto& [speed, entry] : solved_gaits)
      if (entry.first == cls && (!guess || std::abs(speed - v) < std::abs(guess_speed - v))) {
        guess = &entry.second;
        guess_speed = speed;
      }
    char line[1024];
    StagedResult r;
    try {
      r = solve_gait(g, ipopt, guess);
    } catch (const collo::Error& e) {
      // E.g. the 1.5 m/s class's TT of 0.7 s carries a fast guess past the boom's reach.
      std::snprintf(line, sizeof line, "%.3f m/s, %s order: not solvable from this setup: ", v,
                    order_name(cls));
      log << line << e.what() << '\n' << std::flush;
      return false;
    }
    std::snprintf(line, sizeof line, "%.3f m/s, %s order: %s", v, order_name(cls),
                  stage_summary(r).c_str());
    log << line;
    if (guess) {
      std::snprintf(line, sizeof line, " (from the %.3f m/s gait)", guess_speed);
      log << line;
    }
    log << '\n' << std::flush;
    if (r.final.success()) solved_gaits[v] = {cls, r.final};
    return r.final.success();
  };
  const auto feasible = [&](double v) {
    const SpeedClass own = speed_class(v);
    if (solve_with(v, own)) return true;
    return own != SpeedClass::walk && solve_with(v, other_running_class(own));
  };
  TopSpeed t;
  double low = std::max(0.0, o.start - o.step);
  // Up to kMaxSpeed, the highest speed a gait is set up for (the last step lands on it).
  for (double v = o.start;; v = std::min(v + o.step, kMaxSpeed)) {
    if (!feasible(v)) {
      t.failed = v;
      break;
    }
    t.solved = low = v;
    if (v >= kMaxSpeed) break;
  }
  if (t.failed == 0) return t;  // every speed up to kMaxSpeed solved
  while (t.failed - low > o.resolution) {
    const double mid = 0.5 * (low + t.failed);
    if (feasible(mid)) {
      t.solved = low = mid;
    } else {
      t.failed = mid;
    }
  }
  return t;
}

}  // namespace baleka
