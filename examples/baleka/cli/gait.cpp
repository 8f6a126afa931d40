// SPDX-License-Identifier: MIT
// `baleka gait`: the steady half gait (5.3.1), with its contact order searched first (the
// order-then-gait recipe), algorithms 1-3's, or none.

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../../common/example_cli.hpp"
#include "../../common/ipopt_registered.hpp"
#include "baleka_report.hpp"
#include "baleka_search.hpp"
#include "command.hpp"
#include "help_text.hpp"

namespace baleka::cli {
namespace {

using examples::kExitSolved;

struct GaitCommand {
  baleka::GaitOptions gait;
  std::string integrator = "radau2", schedule = "search", out;
  int search_setup = 2;  ///< table 4's setup of the order stage (schedule "search")
  int max_iter = 1000, print_level = 0;
  std::vector<std::string> ipopt, ipopt2;  ///< name=value
  bool legs_only_periodicity = false;
  std::string formulation = "lifted";  ///< lifted or differential (every solve of the command)
  CLI::App* sub = nullptr;
};

CLI::App* add_gait(CLI::App& app, const std::string& name, const std::string& description,
                   GaitCommand& g, Common& c) {
  CLI::App* sub = g.sub = app.add_subcommand(name, description);
  baleka::GaitOptions& o = g.gait;
  sub->add_option("--speed", o.speed, "desired average speed [m/s]")->capture_default_str();
  sub->add_option("--duration", o.problem.duration,
                  "TT [s]; default algorithms 1-3's: " +
                      by_class([](const baleka::ClassRules& r) { return seconds(r.duration); }));
  sub->add_option("--knee-max", o.knee_max_deg, "maximum knee angle [deg]")->capture_default_str();
  examples::add_integrator_option(*sub, g.integrator, "bwe, or radauK");
  examples::add_nodes_option(*sub, o.problem.nodes, "N")->capture_default_str();
  sub->add_option("--schedule", g.schedule,
                  "the contact order: search (found first by table 4's BWE stage, --search-setup, "
                  "then fixed in the gait; algorithms 1-3's if that fails), dissertation "
                  "(algorithms 1-3's), or none (complementarity in the gait itself)")
      ->capture_default_str();
  sub->add_option("--search-setup", g.search_setup,
                  "table 4's setup whose BWE stage finds the order (--schedule search)")
      ->capture_default_str()
      ->check(examples::number_range(1, 5));
  examples::add_out_option(*sub, g.out);
  examples::add_json_flag(*sub, c.json);
  add_max_iter(sub, g.max_iter);
  add_print_level(sub, g.print_level);
  add_visuals_flags(sub, c.visuals);
  sub->add_option("--ipopt", g.ipopt, "extra Ipopt option name=value (repeatable)");
  sub->add_option("--ipopt2", g.ipopt2, "extra Ipopt option for stage 2 only");
  sub->add_option("--h-max", o.problem.h_max, "largest step scale h")->capture_default_str();
  sub->add_option("--h-guess", o.problem.h_guess, "initial step scale h of the guess")
      ->capture_default_str();
  sub->add_option("--transition-nodes", o.transition_nodes,
                  "nodes i = 1..n of the torque transition (eq. 36)")
      ->capture_default_str();
  add_touchdown_options(sub, o.problem.touchdown);
  add_mpcc_options(sub, o.mpcc, o.homotopy);
  sub->add_flag("--legs-only-periodicity", g.legs_only_periodicity,
                "eq. 35 as written: only the legs' states periodic, not y_b and the body's "
                "velocities (to compare with the dissertation)");
  sub->add_option("--formulation", g.formulation,
                  "how the dynamics enter the NLP: lifted (qdd variables with the residual rows, "
                  "the dissertation's) or differential (the defects call the forward dynamics "
                  "qdd = M(q)^-1 (-r(q, qd, 0, u, f)))")
      ->check(CLI::IsMember({"lifted", "differential"}))
      ->capture_default_str();
  return sub;
}

int run_gait(GaitCommand& g, const Common& c) {
  // With --json, stdout holds the JSON only: the text lines go to stderr.
  FILE* const text = c.json ? stderr : stdout;
  baleka::GaitOptions& gait = g.gait;
  // Every option before any work (docs/input-checks.md); gait.check() below has the rest.
  baleka::check_speed(gait.speed, "--speed");
  COLLO_CHECK(g.schedule == "search" || g.schedule == "none" || g.schedule == "dissertation",
              "--schedule '" << g.schedule << "' (expected search, dissertation or none)");
  // Options that the schedule would ignore are refused, not dropped.
  COLLO_CHECK(g.schedule == "search" || g.sub->count("--search-setup") == 0,
              "--search-setup " << g.search_setup << " needs --schedule search (--schedule "
                                << g.schedule << " searches no contact order)");
  COLLO_CHECK(g.schedule != "search" || g.ipopt2.empty(),
              "--ipopt2 with --schedule search: the gait with the found order is solved with "
              "--ipopt only, so --ipopt2 would be ignored (expected --schedule dissertation or "
              "none for --ipopt2)");
  baleka::check_ipopt_limits(g.max_iter, g.print_level);
  if (!g.out.empty()) examples::check_output_file("--out", g.out);
  gait.parameters = c.parameters();
  gait.problem.tableau = collo::integrator_from_name(g.integrator);
  // TT and the body-height bound follow the speed class as in algorithms 1-3 (at 4 m/s a 0.7 s
  // guess would carry x_b past the boom's reach, where asin(x_b / R_x) is undefined).
  const baleka::GaitOptions setup = baleka::gait_setup(gait.speed, gait.problem.nodes);
  if (g.sub->count("--duration") == 0) gait.problem.duration = setup.problem.duration;
  gait.min_body_height = setup.min_body_height;
  gait.problem.formulation = g.formulation == "differential" ? collo::Formulation::differential
                                                             : collo::Formulation::lifted;
  gait.periodic_body = !g.legs_only_periodicity;
  if (g.schedule == "dissertation") {
    // N first: the contact order is built for it (gait.check() below has the rest).
    COLLO_CHECK(gait.problem.nodes >= 2 && gait.problem.nodes <= baleka::kMaxNodes,
                "--nodes is " << gait.problem.nodes << " (expected N >= 2, at most "
                              << baleka::kMaxNodes << ")");
    baleka::use_dissertation_order(gait, baleka::speed_class(gait.speed));
  }
  gait.check();
  collo::IpoptOptions ipopt = baleka::ipopt_options(g.max_iter, g.print_level);
  examples::apply_checked_ipopt_settings(ipopt, g.ipopt, "--ipopt");
  collo::IpoptOptions ipopt2 = ipopt;
  examples::apply_checked_ipopt_settings(ipopt2, g.ipopt2, "--ipopt2");
  const baleka::SearchOptions search{.speed = gait.speed,
                                     .radau_nodes = gait.problem.nodes,
                                     .setups = {g.search_setup},
                                     .mpcc = gait.mpcc,
                                     .homotopy = gait.homotopy,
                                     .parameters = gait.parameters};
  if (g.schedule == "search")
    (void)search.chosen_setups();  // checks the setup against the speed's table 4
  if (c.check_only) return checked(c);
  baleka::StagedResult r;
  if (g.schedule == "search") {
    // The order first (5.3.1's search for one setup), then the gait with it fixed.
    const baleka::GaitOptions bwe = baleka::order_stage_setup(search, g.search_setup);
    collo::IpoptOptions search_ipopt = ipopt;
    search_ipopt.max_iter = std::min(ipopt.max_iter, baleka::kSearchMaxIterations);
    baleka::OrderThenGait found = baleka::solve_order_then_gait(bwe, gait, search_ipopt, ipopt);
    const collo::Solution& order = found.result.penalty;
    std::fprintf(text,
                 "contact order stage: table 4's setup %d (TT %.2f s, knees <= %.0f deg), Backward "
                 "Euler N = %d, %s: %s, %d iterations, %.1f s\n",
                 g.search_setup, bwe.problem.duration, bwe.knee_max_deg, search.nodes,
                 baleka::to_string(bwe.mpcc), order.solver_status.c_str(), order.iterations,
                 order.solve_seconds);
    if (found.result.final.success()) {
      gait = std::move(*found.gait);
      r = std::move(found.result);
      std::fprintf(text, "contact order from the search:\n  foot A %s\n  foot B %s\n",
                   baleka::schedule_string(*gait.problem.schedule_a).c_str(),
                   baleka::schedule_string(*gait.problem.schedule_b).c_str());
    } else {
      std::fprintf(text, "%s; using algorithms 1-3's contact order\n",
                   order.success() ? ("the gait with the found order ended with " +
                                      found.result.final.solver_status)
                                         .c_str()
                                   : ("the order stage ended with " + order.solver_status).c_str());
      baleka::use_dissertation_order(gait, baleka::speed_class(gait.speed));
      r = baleka::solve_gait(gait, ipopt, nullptr, &ipopt2);
    }
  } else {
    r = baleka::solve_gait(gait, ipopt, nullptr, &ipopt2);
  }
  std::fprintf(text, "%s", baleka::stage_lines(r).c_str());
  std::fprintf(text, "t[N] = %.4f s\n", r.final.final_time());
  std::fprintf(text, "%s%s", baleka::worst_violations(r).c_str(),
               baleka::evaluation_lines(r).c_str());
  if (!r.final.success()) return solver_failed(r.final);
  const baleka::Model model = baleka::detail::gait_model(gait);
  const baleka::Metrics m = baleka::metrics_of(model, r.final);
  std::fprintf(text, "%s\n%s\n", baleka::table_header().c_str(), baleka::table_row(1, m).c_str());
  if (c.json) {
    nlohmann::json j = baleka::stage_json(r.final);
    j["metrics"] = baleka::metrics_json(m);
    j["penalty_stage"] = baleka::stage_json(r.penalty);
    std::cout << j.dump() << std::endl;
  }
  write_outputs(g.out, model, r.final, c);
  return kExitSolved;
}

class Gait : public Command {
 public:
  CLI::App* add(CLI::App& app, const std::string& name, const std::string& description,
                Common& common) override {
    return add_gait(app, name, description, g_, common);
  }
  int run(const Common& common) override { return run_gait(g_, common); }

 private:
  GaitCommand g_;
};

}  // namespace

std::unique_ptr<Command> gait_command(const std::string&) { return std::make_unique<Gait>(); }

}  // namespace baleka::cli
