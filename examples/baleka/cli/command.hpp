// SPDX-License-Identifier: MIT
#pragma once
// One `baleka` subcommand, as the program's table (baleka.cpp) sees it: each lives in its own
// translation unit here (so that editing one rebuilds that one), declares its options on its
// CLI::App and runs once the command line is parsed. What several subcommands share (the robot's
// options, --json, --check-only, the pictures) is in Common and the option helpers below.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "baleka_parameters.hpp"
#include "baleka_visuals.hpp"

namespace collo {
struct Solution;
}

namespace baleka {
class Model;
struct TouchdownLimits;
struct Homotopy;
enum class Mpcc;
}  // namespace baleka

namespace baleka::cli {

/// What every subcommand shares: --json, the pictures and the robot's rotor inertia.
struct Common {
  bool json = false;
  bool check_only = false;        ///< --check-only: check every option, report, exit 0
  const CLI::App* app = nullptr;  ///< for --check-only's report
  const char* argv0 = "";         ///< the program as started (the sweep execs itself)
  VisualsOptions visuals;         ///< plots and animation of every run (baleka_visuals.hpp)
  std::string rotor_inertia = "reflected";
  bool plan_motor_friction = false;
  double torque_headroom = 0, friction_margin = 0;

  Parameters parameters() const;
};

class Command {
 public:
  virtual ~Command() = default;
  /// Declares the subcommand `name` on `app` with its own options; returns it.
  virtual CLI::App* add(CLI::App& app, const std::string& name, const std::string& description,
                        Common& common) = 0;
  /// Runs it (the command line parsed and CLI11's checks passed); the exit code.
  virtual int run(const Common& common) = 0;
};

// The subcommands, one file each (the table in baleka.cpp names them).
std::unique_ptr<Command> task_command(const std::string& name);  ///< cli/tasks.cpp
std::unique_ptr<Command> gait_command(const std::string& name);  ///< cli/gait.cpp
/// pipeline, accelerate, decelerate, stitch (cli/locomotion.cpp)
std::unique_ptr<Command> locomotion_command(const std::string& name);
std::unique_ptr<Command> topspeed_command(const std::string& name);    ///< cli/topspeed.cpp
std::unique_ptr<Command> sweep_command(const std::string& name);       ///< cli/sweep.cpp
std::unique_ptr<Command> sweep_task_command(const std::string& name);  ///< cli/sweep.cpp
std::unique_ptr<Command> simulate_command(const std::string& name);    ///< cli/simulate.cpp

// ------------------------------------------------------------------ shared option groups
void add_visuals_flags(CLI::App* sub, VisualsOptions& visuals);
void add_touchdown_options(CLI::App* sub, TouchdownLimits& limits);
/// How the complementarity is solved without a contact order (baleka_solve.hpp, Mpcc).
void add_mpcc_options(CLI::App* sub, Mpcc& mpcc, Homotopy& homotopy);
void add_max_iter(CLI::App* sub, int& max_iter);
void add_print_level(CLI::App* sub, int& print_level);
/// The options every subcommand takes: --rotor-inertia, --check-only, --time-limit,
/// --memory-limit, and with `plan_options` the planning margins (--plan-motor-friction,
/// --torque-headroom, --friction-margin).
void add_shared_options(CLI::App* sub, Common& common, bool plan_options);

/// The trajectory CSV and the pictures of a task or gait that solved.
void write_outputs(const std::string& out, const Model& model, const collo::Solution& s,
                   const Common& c);
/// --check-only: every option passed its checks; print them as parsed and stop before any work.
int checked(const Common& c);
/// "error: the solver ended with ...": the exit code of a solve that failed.
int solver_failed(const collo::Solution& s);

}  // namespace baleka::cli
