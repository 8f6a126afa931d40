// SPDX-License-Identifier: MIT
// `baleka high-drop | low-drop | leg-rotation`: the validation tasks (dissertation 5.2).

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../../common/example_cli.hpp"
#include "baleka_report.hpp"
#include "baleka_tasks.hpp"
#include "command.hpp"

namespace baleka::cli {
namespace {

class TaskCommand : public Command {
 public:
  explicit TaskCommand(Task task) : task_(task) {}

  CLI::App* add(CLI::App& app, const std::string& name, const std::string& description,
                Common& c) override {
    CLI::App* sub = app.add_subcommand(name, description);
    examples::add_integrator_option(*sub, integrator_, "bwe, or radauK (K = 1..20)");
    examples::add_nodes_option(*sub, nodes_, "mesh intervals N (default: the dissertation's)");
    examples::add_out_option(*sub, out_);
    examples::add_json_flag(*sub, c.json);
    sub->add_flag("--fixed-steps", fixed_steps_, "h = 1 at every node instead of h in [0.5, 1.2]");
    add_max_iter(sub, max_iter_);
    add_print_level(sub, print_level_);
    add_visuals_flags(sub, c.visuals);
    return sub;
  }

  int run(const Common& c) override {
    // Every option before any work (docs/input-checks.md).
    COLLO_CHECK(nodes_ >= 0 && nodes_ <= kMaxNodes, "--nodes is "
                                                        << nodes_ << " (expected N >= 1, at most "
                                                        << kMaxNodes << "; 0: the dissertation's)");
    check_ipopt_limits(max_iter_, print_level_);
    if (!out_.empty()) examples::check_output_file("--out", out_);
    const Model model(c.parameters());
    ProblemOptions options;
    options.tableau = collo::integrator_from_name(integrator_);
    if (c.check_only) return checked(c);
    options.nodes = nodes_ > 0 ? nodes_ : setup_of(task_).nodes;
    options.fixed_steps = fixed_steps_;
    const StagedResult r =
        solve_task(model, task_, options, ipopt_options(max_iter_, print_level_));
    const collo::Solution& s = r.final;
    const bool impact = task_ == Task::low_drop && s.success();
    if (c.json) {
      nlohmann::json j = stage_json(s);
      j["task"] = setup_of(task_).name;
      j["integrator"] = integrator_;
      j["nodes"] = options.nodes;
      j["variables"] = s.variables;
      j["constraints"] = s.constraints;
      j["penalty_stage"] = stage_json(r.penalty);
      if (impact) j["impact"] = impact_json(impact_of(model, s));
      std::cout << j.dump() << std::endl;
    } else {
      std::printf("%s", stage_lines(r).c_str());
      std::printf("size                   %d variables, %d constraints, t[N] = %.4f s\n",
                  s.variables, s.constraints, s.final_time());
      std::printf("%s", worst_violations(r).c_str());
      if (impact) std::printf("%s", impact_line(impact_of(model, s)).c_str());
    }
    if (!s.success()) return solver_failed(s);
    write_outputs(out_, model, s, c);
    return examples::kExitSolved;
  }

 private:
  Task task_;
  std::string integrator_ = "radau2", out_;
  int nodes_ = 0;  ///< 0: the dissertation's
  bool fixed_steps_ = false;
  int max_iter_ = 1000, print_level_ = 0;
};

}  // namespace

std::unique_ptr<Command> task_command(const std::string& name) {
  const Task task = name == "high-drop"  ? Task::high_drop
                    : name == "low-drop" ? Task::low_drop
                                         : Task::leg_rotation;
  return std::make_unique<TaskCommand>(task);
}

}  // namespace baleka::cli
