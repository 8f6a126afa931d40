// SPDX-License-Identifier: MIT
#pragma once
// The whole locomotion job of one speed, as the `baleka` program runs it: contact-order search,
// transfer to Radau-2, seeded restarts, best-solution selection, acceleration, deceleration,
// stitching and the controller export, with progress lines and an output directory that is
// written completely or not at all.

#include <algorithm>
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <collo/atomic_directory.hpp>

#include "baleka_csv.hpp"
#include "baleka_locomotion.hpp"
#include "baleka_pipeline_options.hpp"
#include "baleka_pipeline_report.hpp"

namespace baleka {

/// What a program adds to a pipeline's output directory before it is moved into place (the
/// simulation, the plots): called with the staging directory, which holds every result.
using FinishOutputs = std::function<void(const std::string& staging_dir)>;

/// The pipeline's output directory, staged and moved into place whole (collo/atomic_directory.hpp),
/// or nothing at all when the options name none: each write is then a no-op.
class PipelineOutputs {
 public:
  explicit PipelineOutputs(const PipelineOptions& o) {
    if (!o.out_dir.empty())
      dir_.emplace(o.out_dir, o.overwrite, std::source_location::current(), "--out");
  }
  void solution(const std::string& name, const Model& model, const collo::Solution& s) {
    if (dir_) write_solution_csv(dir_->file(name), model, s);
  }
  void trajectory(const std::string& name, const collo::Trajectory& t) {
    if (dir_) write_trajectory_csv(t, dir_->file(name));
  }
  /// summary.json, then `finish` on the complete staging directory, then the move into place;
  /// the directory's final path (empty without one).
  std::string commit(const nlohmann::json& summary, const FinishOutputs& finish) {
    if (!dir_) return "";
    collo::write_atomically(dir_->file("summary.json"),
                            [&](std::ostream& f) { f << summary.dump(2) << '\n'; });
    if (finish) finish(dir_->staging());
    dir_->commit();
    return dir_->path();
  }

 private:
  std::optional<collo::AtomicDirectory> dir_;
};

/// What the stages share: the options (the transitions with the pipeline's robot and touchdown
/// limits), the solver settings, the outputs, and each stage's result for the next.
struct PipelineState {
  explicit PipelineState(const PipelineOptions& options)
      : o(with_transition_limits(options)),
        isolation{.parallel = o.parallel, .wall_seconds = o.restart_timeout},
        rule(Selection::parse(o.selection)),
        files(o),
        ipopt(ipopt_options(o.max_iterations, o.print_level)) {}

  static PipelineOptions with_transition_limits(PipelineOptions o) {
    for (TransitionOptions* t : {&o.acceleration, &o.deceleration}) {
      t->parameters = o.parameters;
      t->problem.touchdown = t->problem.touchdown.tightened(o.touchdown);
    }
    return o;
  }

  PipelineOptions o;
  collo::IsolationOptions isolation;
  Selection rule;
  PipelineOutputs files;
  collo::IpoptOptions ipopt;
  GaitOptions gait;                   ///< the gait with the contact order to use
  std::optional<Candidate> searched;  ///< that gait solved, when the search chose its order
  bool order_from_search = false;     ///< a table-4 setup's order, not algorithms 1-3's
  std::vector<Candidate> candidates;  ///< the transfer, then the restarts that solved
  Candidate chosen;                   ///< the selected gait
  StagedResult acceleration, deceleration;
};

/// How a stage ends: the next stage runs, the run stops (the report says why), or the run
/// starts again with algorithms 1-3's order.
enum class StageEnd { next, stop, without_search };

/// 1. The contact order: the BWE search over table 4, each order judged by its Radau-2 gait
/// beside algorithms 1-3's; or the dissertation's order.
inline StageEnd choose_contact_order(PipelineState& s, PipelineReport& report) {
  const PipelineOptions& o = s.o;
  s.gait = gait_setup(o.speed, o.nodes);
  s.gait.parameters = o.parameters;
  s.gait.problem.touchdown = o.touchdown;
  use_dissertation_order(s.gait, speed_class(o.speed));
  std::string source = "the dissertation's order (algorithms 1-3)";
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
    report.search_started(o, search.chosen_setups());
    collo::IpoptOptions search_ipopt = s.ipopt;
    search_ipopt.max_iter = std::min(o.search_max_iterations, o.max_iterations);
    search_ipopt.max_cpu_time = std::min(o.search_max_seconds, search_ipopt.max_cpu_time);
    std::vector<Candidate> found =
        search_contact_order(search, search_ipopt, s.ipopt, report.progress(), s.isolation);
    // Algorithms 1-3 are the dissertation's own tuned result of its search (5.3.1: "the setup
    // parameters were tuned ..., including the contact order"), so their gait is ranked with the
    // search's: at 1.5 m/s it beat every searched order, whose accelerations failed twice.
    found.push_back(run_candidate("algorithms 1-3", s.gait, s.ipopt));
    report.search_candidates(found, o.nodes);
    const auto setup_of_label = [](const Candidate& c) {
      return c.label.substr(0, c.label.find(" (TT"));
    };
    std::vector<Metrics> rows;
    std::vector<std::size_t> which;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < found.size(); ++i)
      if (found[i].ok()) {
        rows.push_back(found[i].metrics);
        which.push_back(i);
        names.push_back(setup_of_label(found[i]));
      }
    if (rows.empty()) {
      report.no_searched_order();
    } else {
      report.search_table(rows, names);
      std::string reason;
      const std::size_t best = which[select(rows, s.rule, &reason)];
      const bool dissertation_best = best + 1 == found.size();
      s.order_from_search = !dissertation_best;
      source = (dissertation_best ? std::string("the dissertation's order (algorithms 1-3)")
                                  : setup_of_label(found[best])) +
               ", ranked first of the search's (" + reason + ")";
      if (!dissertation_best)
        s.files.solution("search.csv", detail::gait_model(found[best].options),
                         found[best].result.penalty);
      s.searched = std::move(found[best]);
      s.searched->label = "transfer";
      s.gait = s.searched->options;
      s.gait.isolated = false;
    }
  }
  report.contact_order(source, s.gait);
  return StageEnd::next;
}

/// 2. The Radau-2 gait with the contact order (already solved if it came from the search), the
/// seeded restarts around it, and the selection among them.
inline StageEnd solve_gait_candidates(PipelineState& s, PipelineReport& report) {
  const PipelineOptions& o = s.o;
  const Candidate transfer = s.searched ? *s.searched : run_candidate("transfer", s.gait, s.ipopt);
  report.transfer(o.nodes, transfer);
  if (!transfer.ok()) {
    std::string failure = "the Radau-2 gait ended with " + transfer.result.final.solver_status;
    // A continuation (friction, touchdown limits) says how far it came.
    const std::string& why = transfer.result.final.message;
    if (why.find("continuation stopped") != std::string::npos)
      failure += " (" + why.substr(0, why.find(';')) + ")";
    report.failed(failure);
    return StageEnd::stop;
  }
  s.candidates = {transfer};
  if (o.seeds > 0) {
    report.restarts_started(o);
    // Each restart's two stages run in a child process (MUMPS is not thread-safe; a restart that
    // crashes or hangs is reported and the others go on); the Candidates are built here.
    std::vector<std::optional<Candidate>> restarts(o.seeds);
    collo::run_isolated(
        o.seeds, o.seed, s.isolation,
        [&](int, std::uint64_t seed) {
          const collo::Solution guess =
              perturbed_guess(transfer.result.final, s.gait, o.seed_fraction, seed);
          return solve_gait(s.gait, s.ipopt, &guess);
        },
        [&](const collo::IsolatedResult<StagedResult>& r) {
          if (!r.ok()) return report.restart_failed(r);
          restarts[r.index] = candidate_of("seed " + std::to_string(r.index + 1), s.gait, *r.value);
          report.restart(r, *restarts[r.index]);
        });
    for (std::optional<Candidate>& c : restarts)
      if (c && c->ok()) s.candidates.push_back(std::move(*c));
  }
  std::vector<Metrics> rows;
  for (const Candidate& c : s.candidates) rows.push_back(c.metrics);
  report.gait_candidates(rows);
  std::string reason;
  s.chosen = std::move(s.candidates[select(rows, s.rule, &reason)]);
  report.selected(s.chosen, reason);
  s.files.solution("gait.csv", detail::gait_model(s.chosen.options), s.chosen.result.final);
  return StageEnd::next;
}

/// A transition solved, reported and written; a searched contact order whose gait cannot be
/// reached from standby (or left to it) is dropped for algorithms 1-3's order: at 1.5 m/s search
/// 1's gait (TT 0.3 s) was not reachable (acceleration Maximum_Iterations_Exceeded) where the
/// dissertation's order's gait is.
inline StageEnd transition_end(PipelineState& s, PipelineReport& report, const std::string& name,
                               const StagedResult& r, const TransitionOptions& t) {
  const Model model = detail::transition_model(s.o.acceleration);
  report.transition(name, r, t, [&] { return metrics_of(model, r.final); });
  if (!r.final.success()) {
    report.failed(name + " ended with " + r.final.solver_status);
    return s.order_from_search ? StageEnd::without_search : StageEnd::stop;
  }
  s.files.solution(name + ".csv", model, r.final);
  return StageEnd::next;
}

/// 3. The acceleration from standby to the gait's first state.
inline StageEnd solve_acceleration(PipelineState& s, PipelineReport& report) {
  if (!s.o.acceleration_phase) return StageEnd::next;
  const collo::Solution& g = s.chosen.result.final;
  const GaitOptions& gait = s.chosen.options;
  s.acceleration = accelerate(g.x.row(0).transpose(),
                              gait_entry(*gait.problem.schedule_a, *gait.problem.schedule_b),
                              s.o.acceleration, s.ipopt);
  return transition_end(s, report, "acceleration", s.acceleration, s.o.acceleration);
}

/// 3. The deceleration from the gait's last state to standby: after whole cycles the legs are in
/// the swapped half's end state.
inline StageEnd solve_deceleration(PipelineState& s, PipelineReport& report) {
  if (!s.o.deceleration_phase) return StageEnd::next;
  const collo::Solution& g = s.chosen.result.final;
  const GaitOptions& gait = s.chosen.options;
  const int N = gait.problem.nodes;
  s.deceleration =
      decelerate(swap_legs(g.x.bottomRows(1).transpose()), (*gait.problem.schedule_b)[N],
                 (*gait.problem.schedule_a)[N], s.o.deceleration, s.ipopt);
  return transition_end(s, report, "deceleration", s.deceleration, s.o.deceleration);
}

/// 4. The stitched run (acceleration, whole gait cycles, deceleration) and the controller's
/// commands at the export rate.
inline StageEnd stitch_and_export(PipelineState& s, PipelineReport& report) {
  const PipelineOptions& o = s.o;
  if (!(o.stitch && o.acceleration_phase && o.deceleration_phase)) return StageEnd::next;
  const collo::Solution& g = s.chosen.result.final;
  const int cycles = cycles_for(o.run_length, s.acceleration.final, g, s.deceleration.final);
  const collo::Trajectory stitched =
      stitch_locomotion(s.acceleration.final, g, cycles, s.deceleration.final,
                        std::max(o.acceleration.relaxation, o.deceleration.relaxation),
                        std::max(o.acceleration.floor, o.deceleration.floor));
  const collo::Trajectory commands = controller_commands(stitched, o.rate_hz);
  report.stitched(o, cycles, stitched, commands);
  s.files.trajectory("stitched.csv", stitched);
  s.files.trajectory("commands.csv", commands);
  return StageEnd::next;
}

using PipelineStage = StageEnd (*)(PipelineState&, PipelineReport&);

/// The pipeline's stages, in order.
inline constexpr std::array<PipelineStage, 5> kPipelineStages = {
    choose_contact_order, solve_gait_candidates, solve_acceleration, solve_deceleration,
    stitch_and_export};

/// Runs the pipeline, printing progress to `log`. `preamble` goes into the summary first (a
/// rerun's record of why it runs). With an output directory, `finish` runs on its complete
/// contents before the directory is moved into place (collo/atomic_directory.hpp). A searched
/// contact order whose transitions fail is dropped for a second run with algorithms 1-3's
/// order, whose summary records the first run's failure and search.
inline PipelineResult run_pipeline(const PipelineOptions& options, std::ostream& log,
                                   const nlohmann::json& preamble = nlohmann::json::object(),
                                   const FinishOutputs& finish = {}) {
  PipelineOptions o = options;
  nlohmann::json first = preamble;
  for (;;) {
    o.check();
    PipelineState state(o);
    PipelineReport report(log, first);
    report.settings(state.o, state.rule);
    StageEnd end = StageEnd::next;
    for (PipelineStage stage : kPipelineStages)
      if ((end = stage(state, report)) != StageEnd::next) break;
    if (end == StageEnd::stop) return report.result();
    if (end == StageEnd::without_search) {
      report.retrying_without_search();
      o = state.o;
      o.search = false;
      first = report.fallback_preamble();
      continue;  // `state` and its staged directory go first
    }
    report.finished();
    const std::string path = state.files.commit(report.summary(), finish);
    if (!path.empty()) report.say("outputs in " + path + "/");
    return report.result();
  }
}

}  // namespace baleka
