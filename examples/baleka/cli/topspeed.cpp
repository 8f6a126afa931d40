// SPDX-License-Identifier: MIT
// `baleka topspeed`: the highest steady speed (baleka_topspeed.hpp).

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../../common/example_cli.hpp"
#include "baleka_topspeed.hpp"
#include "command.hpp"

namespace baleka::cli {
namespace {

using examples::kExitSolved;
using examples::kExitSolverFailed;

CLI::App* add_topspeed(CLI::App& app, const std::string& name, const std::string& description,
                       baleka::TopSpeedOptions& t, Common& c) {
  CLI::App* sub = app.add_subcommand(name, description);
  sub->add_option("--start", t.start, "first speed [m/s]")->capture_default_str();
  sub->add_option("--step", t.step, "speed increase [m/s]")->capture_default_str();
  sub->add_option("--resolution", t.resolution, "bisection resolution [m/s]")
      ->capture_default_str();
  examples::add_nodes_option(*sub, t.nodes, "N of the Radau-2 gait")->capture_default_str();
  add_max_iter(sub, t.max_iterations);
  examples::add_json_flag(*sub, c.json);
  return sub;
}

int run_topspeed(baleka::TopSpeedOptions& t, const Common& c) {
  t.parameters = c.parameters();
  if (c.check_only) {
    t.check();
    return checked(c);
  }
  FILE* const text = c.json ? stderr : stdout;
  const baleka::TopSpeed top = baleka::find_top_speed(t, c.json ? std::cerr : std::cout);
  if (top.solved == 0) {
    std::cerr << "error: no speed solved (the first failure was at " << top.failed << " m/s)\n";
    return kExitSolverFailed;
  }
  if (top.failed == 0)
    std::fprintf(text, "top speed: at least %.3f m/s, the highest speed a gait is set up for\n",
                 top.solved);
  else
    std::fprintf(text, "top speed: %.3f m/s (the gait at %.3f m/s did not solve)\n", top.solved,
                 top.failed);
  if (c.json)
    std::cout << nlohmann::json{{"top_speed", top.solved}, {"failed_at", top.failed}}.dump()
              << std::endl;
  return kExitSolved;
}

class TopSpeed : public Command {
 public:
  CLI::App* add(CLI::App& app, const std::string& name, const std::string& description,
                Common& common) override {
    return add_topspeed(app, name, description, t_, common);
  }
  int run(const Common& common) override { return run_topspeed(t_, common); }

 private:
  baleka::TopSpeedOptions t_;
};

}  // namespace

std::unique_ptr<Command> topspeed_command(const std::string&) {
  return std::make_unique<TopSpeed>();
}

}  // namespace baleka::cli
