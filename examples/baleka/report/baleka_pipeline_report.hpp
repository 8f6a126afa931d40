// SPDX-License-Identifier: MIT
#pragma once
// What the whole locomotion job (baleka_pipeline.hpp) says as it goes: one time-stamped progress
// line per event on the log, and the same events in the JSON summary (summary.json, and
// `baleka pipeline --json`). The stages solve; this prints and records.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "baleka_pipeline_options.hpp"
#include "baleka_report.hpp"

namespace baleka {

struct PipelineResult {
  bool ok = false;
  std::string failure;  ///< the stage that failed and its Ipopt status
  nlohmann::json summary;
};

class PipelineReport {
 public:
  /// Starts the clock of the progress lines; `preamble` goes into the summary first (a rerun's
  /// record of why it runs).
  PipelineReport(std::ostream& log, const nlohmann::json& preamble)
      : log_(log), start_(std::chrono::steady_clock::now()) {
    result_.summary = preamble;
  }

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// "[   12.3 s] line" on the log (from any thread).
  void say(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "[%7.1f s] ", elapsed());
    log_ << stamp << line << std::endl;
  }
  Progress progress() {
    return [this](const std::string& line) { say(line); };
  }
  nlohmann::json& summary() { return result_.summary; }
  const PipelineResult& result() const { return result_; }

  void settings(const PipelineOptions& o, const Selection& rule) {
    nlohmann::json& j = summary();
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
  }

  // ---------------------------------------------------------------- 1. the contact order
  void search_started(const PipelineOptions& o, const std::vector<int>& setups) {
    std::string list;
    for (int i : setups) list += (list.empty() ? "" : ", ") + std::to_string(i);
    say("contact-order search: Backward Euler, N = " + std::to_string(o.search_nodes) + " (" +
        to_string(o.mpcc) + "), table 4's setups " + list + " for " + std::to_string(o.speed) +
        " m/s, " + std::to_string(o.search_seeds) +
        " seed(s) each; each order then solved with "
        "Radau-2");
  }
  /// The search's candidates (the last one algorithms 1-3's gait), each with its contact order
  /// and, when it solved, its metrics.
  void search_candidates(const std::vector<Candidate>& found, int nodes) {
    say("algorithms 1-3's order, radau2 N = " + std::to_string(nodes) + ": " +
        stage_summary(found.back().result));
    nlohmann::json js = nlohmann::json::array();
    for (const Candidate& c : found) {
      js.push_back({{"label", c.label}, {"stages", stages_json(c.result)}});
      if (c.options.problem.schedule_a && c.options.problem.schedule_b) {  // fig. 28 of each
        js.back()["A"] = schedule_string(*c.options.problem.schedule_a);
        js.back()["B"] = schedule_string(*c.options.problem.schedule_b);
      }
      if (c.ok()) js.back()["metrics"] = metrics_json(c.metrics);
    }
    summary()["search"] = js;
  }
  void no_searched_order() {
    say("search: no setup reached Solve_Succeeded; using the dissertation's contact order");
  }
  /// Tables 5's columns of the candidates that solved, each named by its setup.
  void search_table(const std::vector<Metrics>& rows, const std::vector<std::string>& names) {
    say("search results (Radau-2 gaits with each setup's order and with algorithms 1-3's; "
        "tables 5's columns):\n" +
        table_header());
    for (std::size_t r = 0; r < rows.size(); ++r)
      say(table_row(static_cast<int>(r) + 1, rows[r]) + "   " + names[r]);
  }
  void contact_order(const std::string& source, const GaitOptions& gait) {
    const std::string a = schedule_string(*gait.problem.schedule_a);
    const std::string b = schedule_string(*gait.problem.schedule_b);
    say("contact order from " + source + ":\n  foot A " + a + "\n  foot B " + b);
    summary()["contact_order"] = {{"source", source}, {"A", a}, {"B", b}};
  }

  // ---------------------------------------------------------------- 2. the gait
  void transfer(int nodes, const Candidate& transfer) {
    say("radau2 N = " + std::to_string(nodes) +
        " with the contact order: " + stage_summary(transfer.result));
    summary()["transfer"] = stages_json(transfer.result);
  }
  void restarts_started(const PipelineOptions& o) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g s", o.restart_timeout);
    say("seeded restarts: " + std::to_string(o.seeds) + " from base seed " +
        std::to_string(o.seed) + ", " + std::to_string(o.parallel) +
        " at once, each in its own process (wall-clock limit " + limit + " each)");
    nlohmann::json jr = nlohmann::json::array();
    for (int i = 0; i < o.seeds; ++i) jr.push_back({{"restart", i + 1}});
    summary()["restarts"] = jr;
  }
  void restart_failed(const collo::IsolatedResult<StagedResult>& r) {
    say("restart " + std::to_string(r.index + 1) + " (seed " + std::to_string(r.seed) +
        ") failed: " + r.error);
    nlohmann::json& entry = summary()["restarts"][r.index];
    entry["seed"] = r.seed;
    entry["error"] = r.error;
    entry["cause"] = collo::to_string(r.status);
  }
  void restart(const collo::IsolatedResult<StagedResult>& r, const Candidate& c) {
    say("restart " + std::to_string(r.index + 1) + " (seed " + std::to_string(r.seed) +
        "): " + stage_summary(*r.value));
    nlohmann::json& entry = summary()["restarts"][r.index];
    entry["seed"] = r.seed;
    entry["stages"] = stages_json(*r.value);
    if (c.ok()) entry["metrics"] = metrics_json(c.metrics);
  }
  void gait_candidates(const std::vector<Metrics>& rows) {
    say("gait candidates (table 6's columns; 1 = the transfer, then the restarts that "
        "succeeded):\n" +
        table_header());
    for (std::size_t r = 0; r < rows.size(); ++r) say(table_row(static_cast<int>(r) + 1, rows[r]));
  }
  void selected(const Candidate& chosen, const std::string& reason) {
    say("selected " + chosen.label + ": " + reason);
    summary()["gait"] = {
        {"selected", chosen.label}, {"reason", reason}, {"metrics", metrics_json(chosen.metrics)}};
  }

  // ---------------------------------------------------------------- 3. transitions, 4. stitch
  /// A transition's stages; its metrics when it solved (`metrics` is then called).
  template <class MetricsOf>
  void transition(const std::string& name, const StagedResult& r, const TransitionOptions& t,
                  MetricsOf&& metrics) {
    say(name + ": radau2 N = " + std::to_string(t.problem.nodes) + ", TT " +
        std::to_string(t.problem.duration) + " s: " + stage_summary(r));
    summary()[name] = stages_json(r);
    if (r.final.success()) summary()[name]["metrics"] = metrics_json(metrics());
  }
  void stitched(const PipelineOptions& o, int cycles, const collo::Trajectory& stitched,
                const collo::Trajectory& commands) {
    say("stitched: acceleration + " + std::to_string(cycles) + " cycles + deceleration (" +
        o.run_length.describe() + " asked), " + std::to_string(stitched.final_time()) + " s, x_b " +
        std::to_string(stitched.final_state()[XB]) + " m; " + std::to_string(commands.rows()) +
        " commands at " + std::to_string(o.rate_hz) + " Hz");
    summary()["stitched"] = {{"duration", stitched.final_time()},
                             {"distance", stitched.final_state()[XB]},
                             {"cycles", cycles},
                             {"run_length", o.run_length.describe()},
                             {"rows", stitched.rows()},
                             {"commands", commands.rows()},
                             {"rate_hz", o.rate_hz}};
  }

  // ---------------------------------------------------------------- the end
  void failed(const std::string& failure) {
    result_.failure = failure;
    summary()["failure"] = failure;
  }
  void retrying_without_search() {
    say(result_.failure + " from the searched contact order; again with algorithms 1-3's order");
  }
  /// The summary of a run that stops here for a run with algorithms 1-3's order.
  nlohmann::json fallback_preamble() const {
    return {{"search_fallback",
             {{"failure", result_.failure},
              {"search", result_.summary.value("search", nlohmann::json())}}}};
  }
  void finished() {
    summary()["total_seconds"] = elapsed();
    result_.ok = true;
  }

 private:
  std::ostream& log_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  PipelineResult result_;
};

}  // namespace baleka
