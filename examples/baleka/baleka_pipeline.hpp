// SPDX-License-Identifier: MIT
#pragma once
// The whole locomotion job of one speed, as the `baleka` program runs it: contact-order search,
// transfer to Radau-2, seeded restarts, best-solution selection, acceleration, deceleration,
// stitching and the controller export, with progress lines and an output directory that is
// written completely or not at all.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include <collo/atomic_directory.hpp>
#include <functional>

#include "../common/file_checks.hpp"
#include "../common/parse_text.hpp"
#include "baleka_csv.hpp"
#include "baleka_locomotion.hpp"
#include "baleka_report.hpp"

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

struct PipelineResult {
  bool ok = false;
  std::string failure;  ///< the stage that failed and its Ipopt status
  nlohmann::json summary;
};

/// What a program adds to a pipeline's output directory before it is moved into place (the
/// simulation, the plots): called with the staging directory, which holds every result.
using FinishOutputs = std::function<void(const std::string& staging_dir)>;

/// Runs the pipeline, printing progress to `log`. `preamble` goes into the summary first (a
/// rerun's record of why it runs). With an output directory, `finish` runs on its complete
/// contents before the directory is moved into place (collo/atomic_directory.hpp).
inline PipelineResult run_pipeline(const PipelineOptions& options, std::ostream& log,
                                   const nlohmann::json& preamble = nlohmann::json::object(),
                                   const FinishOutputs& finish = {}) {
  options.check();
  PipelineOptions o = options;
  for (TransitionOptions* t : {&o.acceleration, &o.deceleration}) {
    t->parameters = o.parameters;
    t->problem.touchdown = t->problem.touchdown.tightened(o.touchdown);
  }
  const collo::IsolationOptions isolation{.parallel = o.parallel,
                                          .wall_seconds = o.restart_timeout};
  const Selection rule = Selection::parse(o.selection);
  std::optional<collo::AtomicDirectory> out;
  if (!o.out_dir.empty())
    out.emplace(o.out_dir, o.overwrite, std::source_location::current(), "--out");

  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::mutex log_mutex;
  const Progress say = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "[%7.1f s] ", elapsed());
    log << stamp << line << std::endl;
  };
  const collo::IpoptOptions ipopt = ipopt_options(o.max_iterations, o.print_level);
  PipelineResult result;
  nlohmann::json& j = result.summary;
  j = preamble;
  j["speed"] = o.speed;
  j["seed"] = o.seed;
  j["selection"] = rule.describe();
  j["settings"] = {
      {"nodes", o.nodes},
      {"rotor_inertia", o.parameters.reflected_rotor_inertia ? "reflected" : "printed"},
      {"search", o.search},
      {"search_nodes", o.search_nodes},
      {"search_max_iterations", o.search_max_iterations},
      {"search_max_seconds",
       std::isfinite(o.search_max_seconds) ? nlohmann::json(o.search_max_seconds) : nullptr},
      {"search_setups", o.search_setups},
      {"search_seeds", o.search_seeds},
      {"mpcc", to_string(o.mpcc)},
      {"homotopy",
       {{"bounds", o.homotopy.bounds}, {"step_max_iterations", o.homotopy.step_max_iterations}}},
      {"seeds", o.seeds},
      {"parallel", o.parallel},
      {"restart_timeout", o.restart_timeout},
      {"seed_fraction", o.seed_fraction},
      {"max_iterations", o.max_iterations},
      {"feasibility_max_iterations",
       {{"acceleration", o.acceleration.feasibility_max_iterations},
        {"deceleration", o.deceleration.feasibility_max_iterations}}},
      {"run_length", o.run_length.describe()},
      {"rate_hz", o.rate_hz}};

  // 1. Contact order: BWE search over table 4, each order judged by its Radau-2 gait; or the
  // dissertation's order.
  GaitOptions gait = gait_setup(o.speed, o.nodes);
  gait.parameters = o.parameters;
  gait.problem.touchdown = o.touchdown;
  use_dissertation_order(gait, speed_class(o.speed));
  std::string order_source = "the dissertation's order (algorithms 1-3)";
  std::optional<Candidate> searched;
  bool order_from_search = false;  // a table-4 setup's order, not algorithms 1-3's
  if (o.search) {
    const SearchOptions search{.speed = o.speed,
                               .nodes = o.search_nodes,
                               .radau_nodes = o.nodes,
                               .setups = o.search_setups,
                               .seeds = o.search_seeds,
                               .mpcc = o.mpcc,
                               .homotopy = o.homotopy,
                               .parameters = o.parameters,
                               .touchdown = o.touchdown};
    std::string setups;
    for (int i : search.chosen_setups()) setups += (setups.empty() ? "" : ", ") + std::to_string(i);
    say("contact-order search: Backward Euler, N = " + std::to_string(o.search_nodes) + " (" +
        to_string(o.mpcc) + "), table 4's setups " + setups + " for " + std::to_string(o.speed) +
        " m/s, " + std::to_string(o.search_seeds) +
        " seed(s) each; each order then solved with "
        "Radau-2");
    collo::IpoptOptions search_ipopt = ipopt;
    search_ipopt.max_iter = std::min(o.search_max_iterations, o.max_iterations);
    search_ipopt.max_cpu_time = std::min(o.search_max_seconds, search_ipopt.max_cpu_time);
    std::vector<Candidate> found =
        search_contact_order(search, search_ipopt, ipopt, say, isolation);
    // Algorithms 1-3 are the dissertation's own tuned result of its search (5.3.1: "the setup
    // parameters were tuned ..., including the contact order"), so their gait is ranked with the
    // search's: at 1.5 m/s it beat every searched order, whose accelerations failed twice.
    found.push_back(run_candidate("algorithms 1-3", gait, ipopt));
    say("algorithms 1-3's order, radau2 N = " + std::to_string(o.nodes) + ": " +
        stage_summary(found.back().result));
    std::vector<Metrics> rows;
    std::vector<std::size_t> which;
    nlohmann::json js = nlohmann::json::array();
    for (std::size_t i = 0; i < found.size(); ++i) {
      js.push_back({{"label", found[i].label}, {"stages", stages_json(found[i].result)}});
      if (found[i].options.problem.schedule_a &&
          found[i].options.problem.schedule_b) {  // fig. 28 of each order
        js.back()["A"] = schedule_string(*found[i].options.problem.schedule_a);
        js.back()["B"] = schedule_string(*found[i].options.problem.schedule_b);
      }
      if (!found[i].ok()) continue;
      js.back()["metrics"] = metrics_json(found[i].metrics);
      rows.push_back(found[i].metrics);
      which.push_back(i);
    }
    j["search"] = js;
    if (rows.empty()) {
      say("search: no setup reached Solve_Succeeded; using the dissertation's contact order");
    } else {
      say("search results (Radau-2 gaits with each setup's order and with algorithms 1-3's; "
          "tables 5's columns):\n" +
          table_header());
      for (std::size_t r = 0; r < rows.size(); ++r)
        say(table_row(static_cast<int>(r) + 1, rows[r]) + "   " +
            found[which[r]].label.substr(0, found[which[r]].label.find(" (TT")));
      std::string reason;
      const std::size_t best = which[select(rows, rule, &reason)];
      const bool dissertation_best = best + 1 == found.size();
      order_from_search = !dissertation_best;
      order_source =
          (dissertation_best ? std::string("the dissertation's order (algorithms 1-3)")
                             : found[best].label.substr(0, found[best].label.find(" (TT"))) +
          ", ranked first of the search's (" + reason + ")";
      if (out && !dissertation_best)
        write_solution_csv(out->file("search.csv"), detail::gait_model(found[best].options),
                           found[best].result.penalty);
      searched = std::move(found[best]);
      searched->label = "transfer";
      gait = searched->options;
      gait.isolated = false;
    }
  }
  say("contact order from " + order_source + ":\n  foot A " +
      schedule_string(*gait.problem.schedule_a) + "\n  foot B " +
      schedule_string(*gait.problem.schedule_b));
  j["contact_order"] = {{"source", order_source},
                        {"A", schedule_string(*gait.problem.schedule_a)},
                        {"B", schedule_string(*gait.problem.schedule_b)}};

  // 2. Radau-2 with the contact order (already solved if it came from the search), then seeded
  // restarts around it.
  const Candidate transfer = searched ? *searched : run_candidate("transfer", gait, ipopt);
  say("radau2 N = " + std::to_string(o.nodes) +
      " with the contact order: " + stage_summary(transfer.result));
  j["transfer"] = stages_json(transfer.result);
  if (!transfer.ok()) {
    result.failure = "the Radau-2 gait ended with " + transfer.result.final.solver_status;
    // A continuation (friction, touchdown limits) says how far it came.
    const std::string& why = transfer.result.final.message;
    if (why.find("continuation stopped") != std::string::npos)
      result.failure += " (" + why.substr(0, why.find(';')) + ")";
    j["failure"] = result.failure;
    return result;
  }
  std::vector<Candidate> candidates{transfer};
  if (o.seeds > 0) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g s", o.restart_timeout);
    say("seeded restarts: " + std::to_string(o.seeds) + " from base seed " +
        std::to_string(o.seed) + ", " + std::to_string(o.parallel) +
        " at once, each in its own process (wall-clock limit " + limit + " each)");
    // Each restart's two stages run in a child process (MUMPS is not thread-safe; a restart that
    // crashes or hangs is reported and the others go on); the Candidates are built here.
    std::vector<std::optional<Candidate>> restarts(o.seeds);
    nlohmann::json jr = nlohmann::json::array();
    for (int i = 0; i < o.seeds; ++i) jr.push_back({{"restart", i + 1}});
    collo::run_isolated(
        o.seeds, o.seed, isolation,
        [&](int, std::uint64_t s) {
          const collo::Solution guess =
              perturbed_guess(transfer.result.final, gait, o.seed_fraction, s);
          return solve_gait(gait, ipopt, &guess);
        },
        [&](const collo::IsolatedResult<StagedResult>& r) {
          const std::string name = "restart " + std::to_string(r.index + 1);
          nlohmann::json& entry = jr[r.index];
          entry["seed"] = r.seed;
          if (!r.ok()) {
            say(name + " (seed " + std::to_string(r.seed) + ") failed: " + r.error);
            entry["error"] = r.error;
            entry["cause"] = collo::to_string(r.status);
            return;
          }
          restarts[r.index] = candidate_of("seed " + std::to_string(r.index + 1), gait, *r.value);
          say(name + " (seed " + std::to_string(r.seed) + "): " + stage_summary(*r.value));
          entry["stages"] = stages_json(*r.value);
          if (restarts[r.index]->ok()) entry["metrics"] = metrics_json(restarts[r.index]->metrics);
        });
    for (std::optional<Candidate>& c : restarts)
      if (c && c->ok()) candidates.push_back(std::move(*c));
    j["restarts"] = jr;
  }
  std::vector<Metrics> rows;
  for (const Candidate& c : candidates) rows.push_back(c.metrics);
  say("gait candidates (table 6's columns; 1 = the transfer, then the restarts that succeeded):\n" +
      table_header());
  for (std::size_t r = 0; r < rows.size(); ++r) say(table_row(static_cast<int>(r) + 1, rows[r]));
  std::string reason;
  const std::size_t best = select(rows, rule, &reason);
  const Candidate& chosen = candidates[best];
  say("selected " + chosen.label + ": " + reason);
  j["gait"] = {
      {"selected", chosen.label}, {"reason", reason}, {"metrics", metrics_json(chosen.metrics)}};
  const Model gait_model = detail::gait_model(chosen.options);
  if (out) write_solution_csv(out->file("gait.csv"), gait_model, chosen.result.final);

  // 3. Acceleration from standby and deceleration to it.
  const collo::Solution& g = chosen.result.final;
  const collo::contact::Schedule ca = *chosen.options.problem.schedule_a,
                                 cb = *chosen.options.problem.schedule_b;
  const int N = chosen.options.problem.nodes;
  const Model tm = detail::transition_model(o.acceleration);
  StagedResult acc, dec;
  // A searched contact order whose gait cannot be reached from standby (or left to it) is
  // dropped for algorithms 1-3's order: at 1.5 m/s search 1's gait (TT 0.3 s) was not reachable
  // (acceleration Maximum_Iterations_Exceeded) where the dissertation's order's gait is.
  const auto fall_back = [&]() -> PipelineResult {
    if (!order_from_search) return result;
    say(result.failure + " from the searched contact order; again with algorithms 1-3's order");
    out.reset();  // removes the staged directory; the second run stages its own
    PipelineOptions again = o;
    again.search = false;
    return run_pipeline(
        again, log, {{"search_fallback", {{"failure", result.failure}, {"search", j["search"]}}}},
        finish);
  };
  const auto transition = [&](const char* name, StagedResult& r, auto&& solve_it,
                              const TransitionOptions& t) {
    r = solve_it();
    say(std::string(name) + ": radau2 N = " + std::to_string(t.problem.nodes) + ", TT " +
        std::to_string(t.problem.duration) + " s: " + stage_summary(r));
    j[name] = stages_json(r);
    if (!r.final.success()) {
      result.failure = std::string(name) + " ended with " + r.final.solver_status;
      j["failure"] = result.failure;
      return false;
    }
    j[name]["metrics"] = metrics_json(metrics_of(tm, r.final));
    if (out) write_solution_csv(out->file(std::string(name) + ".csv"), tm, r.final);
    return true;
  };
  if (o.acceleration_phase && !transition(
                                  "acceleration", acc,
                                  [&] {
                                    return accelerate(g.x.row(0).transpose(), gait_entry(ca, cb),
                                                      o.acceleration, ipopt);
                                  },
                                  o.acceleration))
    return fall_back();
  // After whole cycles the legs are in the swapped half's end state.
  if (o.deceleration_phase && !transition(
                                  "deceleration", dec,
                                  [&] {
                                    return decelerate(swap_legs(g.x.bottomRows(1).transpose()),
                                                      cb[N], ca[N], o.deceleration, ipopt);
                                  },
                                  o.deceleration))
    return fall_back();

  if (o.stitch && o.acceleration_phase && o.deceleration_phase) {
    // 4. Stitch and export.
    const int cycles = cycles_for(o.run_length, acc.final, g, dec.final);
    const collo::Trajectory stitched =
        stitch_locomotion(acc.final, g, cycles, dec.final,
                          std::max(o.acceleration.relaxation, o.deceleration.relaxation),
                          std::max(o.acceleration.floor, o.deceleration.floor));
    const collo::Trajectory commands = controller_commands(stitched, o.rate_hz);
    say("stitched: acceleration + " + std::to_string(cycles) + " cycles + deceleration (" +
        o.run_length.describe() + " asked), " + std::to_string(stitched.final_time()) + " s, x_b " +
        std::to_string(stitched.final_state()[XB]) + " m; " + std::to_string(commands.rows()) +
        " commands at " + std::to_string(o.rate_hz) + " Hz");
    j["stitched"] = {{"duration", stitched.final_time()},
                     {"distance", stitched.final_state()[XB]},
                     {"cycles", cycles},
                     {"run_length", o.run_length.describe()},
                     {"rows", stitched.rows()},
                     {"commands", commands.rows()},
                     {"rate_hz", o.rate_hz}};
    if (out) {
      write_trajectory_csv(stitched, out->file("stitched.csv"));
      write_trajectory_csv(commands, out->file("commands.csv"));
    }
  }
  j["total_seconds"] = elapsed();
  result.ok = true;
  if (out) {
    collo::write_atomically(out->file("summary.json"),
                            [&](std::ostream& f) { f << j.dump(2) << '\n'; });
    if (finish) finish(out->staging());
    out->commit();
    say("outputs in " + out->path() + "/");
  }
  return result;
}

}  // namespace baleka
