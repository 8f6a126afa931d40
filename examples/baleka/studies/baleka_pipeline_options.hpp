// SPDX-License-Identifier: MIT
#pragma once
// What the whole locomotion job (baleka_pipeline.hpp) runs: its options, checked before any
// work, and the length of the stitched run.

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../../common/file_checks.hpp"
#include "../../common/parse_text.hpp"
#include "baleka_locomotion.hpp"

namespace baleka {

/// The length of a stitched run (acceleration, steady gait cycles, deceleration).
struct RunLength {
  enum class Kind { distance, duration, cycles };
  Kind kind = Kind::distance;
  double value = 0;  ///< [m], [s] or whole cycles

  static RunLength full_rotation(const Parameters& p) {
    return {Kind::distance, 2 * std::numbers::pi * p.boom_radius_x};
  }
  const char* unit() const {
    return kind == Kind::distance ? "m" : kind == Kind::duration ? "s" : "cycles";
  }
  /// The longest run accepted, 1000 m, s or cycles: far beyond the dissertation's runs (one
  /// rotation of the boom, 16.18 m in 15-50 s, 6.5), and short enough that the 1 kHz export stays
  /// near a million rows and the cycle count an int.
  static constexpr double max_value() { return 1000; }  ///< [m], [s] or cycles
  void check() const {
    COLLO_CHECK(std::isfinite(value) && value >= 0 && value <= max_value() &&
                    (kind != Kind::cycles || value == std::floor(value)),
                "run length is " << value << " " << unit()
                                 << " (expected a finite value >= 0 and <= " << max_value() << " "
                                 << unit() << (kind == Kind::cycles ? ", a whole number)" : ")"));
  }
  std::string describe() const {
    std::ostringstream s;
    s << value << " " << unit();
    return s.str();
  }
};

/// Full gait cycles (two half gaits) that make a run of acceleration, cycles and deceleration at
/// least `length` long: ceil((length - acceleration - deceleration) / cycle), at least 0, in
/// distance (x_b travelled) or time.
inline int cycles_for(const RunLength& length, const collo::Solution& acceleration,
                      const collo::Solution& half_gait, const collo::Solution& deceleration) {
  length.check();
  if (length.kind == RunLength::Kind::cycles) return static_cast<int>(length.value);
  const auto span = [&](const collo::Solution& s) {
    return length.kind == RunLength::Kind::distance ? s.x(s.x.rows() - 1, XB) - s.x(0, XB)
                                                    : s.t[s.t.size() - 1] - s.t[0];
  };
  const double cycle = 2 * span(half_gait);
  COLLO_CHECK(cycle > 0, "a gait cycle covers " << cycle << " " << length.unit()
                                                << " (expected > 0 to reach a run length)");
  const double rest = length.value - span(acceleration) - span(deceleration);
  const double cycles = rest <= 0 ? 0 : std::ceil(rest / cycle - 1e-9);
  COLLO_CHECK(cycles <= 10000, "a run of " << length.describe() << " takes " << cycles
                                           << " gait cycles of " << cycle << " " << length.unit()
                                           << " (expected at most 10000)");
  return static_cast<int>(cycles);
}

struct PipelineOptions {
  double speed = 1.5;      ///< X_bDes [m/s]
  bool search = true;      ///< BWE contact-order search (else algorithms 1-3's order)
  int search_nodes = 100;  ///< N of the search
  /// Ipopt's iteration limit for the last (or only) solve of each search run's BWE stage; the
  /// homotopy's earlier steps have theirs (Homotopy::step_max_iterations). A run that does not
  /// converge within it is skipped, so the limits bound the search's work.
  int search_max_iterations = kSearchMaxIterations;
  /// Ipopt's CPU-time limit for each BWE solve [s]: off (infinite) by default, as a time limit
  /// makes the result depend on how busy the machine is (at 1.5 m/s the former 40 s ranked
  /// algorithms 1-3's order first under load and setup 3's on an idle machine). Set, it is a
  /// safety net whose firing is reported as Maximum_CpuTime_Exceeded.
  double search_max_seconds = std::numeric_limits<double>::infinity();
  /// Table 4's setups that the search runs (empty: all five) and guesses per setup: the default,
  /// setups 1 and 2 from the kinematic guess, keeps the main job within its 3 minutes on 2 cores
  /// (docs/baleka.md, "The contact-order search"); `baleka sweep` runs the whole study.
  std::vector<int> search_setups{1, 2};
  int search_seeds = 1;
  Mpcc mpcc = Mpcc::homotopy;  ///< how the BWE stage solves the complementarity
  Homotopy homotopy{};
  int nodes = 50;          ///< N of the Radau-2 gait
  int seeds = 2;           ///< seeded restarts around the transferred gait
  std::uint64_t seed = 1;  ///< base seed of the restarts
  /// Restarts (and search setups) solved at once, each in its own process (collo::run_isolated).
  int parallel = 2;
  /// Wall-clock limit of each restart and each search setup [s]: one past it is killed, reported
  /// and left out; the others go on. At 1.5 m/s a restart takes 2-20 s and a search setup up to
  /// about 150 s, so 30 minutes only ends a hang (and a run stays reproducible while it does not
  /// fire: docs/reliability.md, "Isolated solves").
  double restart_timeout = 1800;
  double seed_fraction = 0.05;  ///< perturbation, a fraction of each state's range
  std::string selection = "weighted:A=1,B=1,D=1,G=1";
  bool acceleration_phase = true;  ///< solve the acceleration
  bool deceleration_phase = true;  ///< solve the deceleration
  bool stitch = true;              ///< stitch and export (needs both transitions)
  TransitionOptions acceleration{.problem = {.nodes = 50, .duration = 0.6}};
  TransitionOptions deceleration{.problem = {.nodes = 50, .duration = 0.5}};
  /// How long the stitched run is: a distance [m] (the default, one full rotation of the boom,
  /// 2 pi Rx, as the dissertation's runs of 6.5), a duration [s], or a number of full gait cycles;
  /// the first two stitch as many cycles as it takes to reach them.
  RunLength run_length = RunLength::full_rotation(Parameters{});
  double rate_hz = 1000;      ///< controller export rate
  int max_iterations = 1000;  ///< Ipopt, per stage
  int print_level = 0;        ///< Ipopt's print_level (its iteration log on stdout)
  std::string out_dir;        ///< empty: write nothing
  bool overwrite = false;     ///< replace an existing output directory
  Parameters parameters;      ///< the robot, for every solve (knee limits per stage)
  /// For the gaits and transitions (off by default); a transition keeps its own limits where
  /// they are tighter (the 4.0 m/s acceleration's GRF rate, acceleration_setup()).
  TouchdownLimits touchdown;

  /// Every option checked before any work (run_pipeline() calls it first), with the `baleka
  /// pipeline` option's name in the message (docs/input-checks.md).
  void check() const;
};

/// The longest run, in seconds, that a --distance asks for at --speed (distance / speed).
inline constexpr double kMaxRunSeconds = 1000;

inline void PipelineOptions::check() const {
  check_speed(speed, "--speed", true);
  const auto check_nodes = [](int n, const char* option) {
    COLLO_CHECK(n >= 2 && n <= kMaxNodes,
                option << " is " << n << " (expected N >= 2, at most " << kMaxNodes << ")");
  };
  check_nodes(nodes, "--nodes");
  check_nodes(search_nodes, "--search-nodes");
  COLLO_CHECK(search_max_iterations >= 1,
              "--search-max-iter is " << search_max_iterations << " (expected >= 1)");
  COLLO_CHECK(search_max_seconds > 0,
              "--search-max-seconds is " << search_max_seconds << " s (expected > 0)");
  COLLO_CHECK(search_seeds >= 1 && search_seeds <= 1000,
              "--search-seeds is " << search_seeds << " (expected 1 .. 1000)");
  homotopy.check();
  const int setups = static_cast<int>(table4_setups(speed).size());
  examples::check_no_repeats(search_setups, "--search-setups", "setup");
  for (int i : search_setups)
    COLLO_CHECK(i >= 1 && i <= setups, "--search-setups has " << i << " (expected 1 .. " << setups
                                                              << ", table 4's setups)");
  check_ipopt_limits(max_iterations, print_level);
  COLLO_CHECK(seeds >= 0 && seeds <= 1000, "--seeds is " << seeds << " (expected 0 .. 1000)");
  COLLO_CHECK(parallel >= 1 && parallel <= 256,
              "--parallel is " << parallel << " (expected 1 .. 256)");
  COLLO_CHECK(std::isfinite(restart_timeout) && restart_timeout > 0,
              "--restart-timeout is " << restart_timeout << " s (expected > 0, finite)");
  COLLO_CHECK(std::isfinite(seed_fraction) && seed_fraction >= 0 && seed_fraction <= 1,
              "--seed-fraction is " << seed_fraction
                                    << " (expected 0 .. 1, a fraction of each state's range)");
  // The controller runs at 1 kHz (6.3.1); below 100 Hz a half gait (0.2-0.4 s) would be a few
  // commands, above 10 kHz the export only grows.
  COLLO_CHECK(std::isfinite(rate_hz) && rate_hz >= 100 && rate_hz <= 10000,
              "--rate is " << rate_hz << " Hz (expected 100 .. 10000 Hz)");
  run_length.check();
  if (run_length.kind == RunLength::Kind::distance)
    COLLO_CHECK(run_length.value / speed <= kMaxRunSeconds,
                "--distance " << run_length.value << " m at --speed " << speed << " m/s is a "
                              << run_length.value / speed << " s run (expected at most "
                              << kMaxRunSeconds << " s)");
  COLLO_CHECK(touchdown.max_foot_speed > 0,
              "--touchdown-speed is " << touchdown.max_foot_speed << " m/s (expected > 0)");
  COLLO_CHECK(touchdown.max_grf_rate > 0,
              "--grf-rate is " << touchdown.max_grf_rate << " N/s (expected > 0)");
  // The transitions as run_pipeline() runs them: with the pipeline's robot and touchdown limits.
  for (auto [t, which] : {std::pair{acceleration, "accel"}, std::pair{deceleration, "decel"}}) {
    t.parameters = parameters;
    t.problem.touchdown = t.problem.touchdown.tightened(touchdown);
    t.check(which);
  }
  Selection::parse(selection);
  if (!out_dir.empty()) {
    examples::check_output_directory("--out", out_dir);
    COLLO_CHECK(overwrite || !std::filesystem::exists(out_dir),
                "output directory '"
                    << out_dir << "' exists (expected a new path, or --overwrite to replace it)");
  }
  parameters.validate();
}

}  // namespace baleka
