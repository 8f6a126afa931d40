// SPDX-License-Identifier: MIT
#pragma once
// Every run shows itself: the model's geometry as model.json beside the run's outputs, then the
// plots (RUN/plots/*.png|svg) and the animation (RUN/animation.html) written by
// scripts/baleka_plots.py (docs/visuals.md).
//
//   baleka::write_visuals("out", model.parameters(), {}, std::cout);          // a directory
//   baleka::write_visuals("high-drop.csv", model.parameters(), {}, std::cout); // a task's CSV
//
// A run that solved stays a success when its pictures fail: write_visuals reports the failure
// (a warning on stderr, and VisualsResult::ok false) and the caller's exit code is unchanged.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <collo/atomic_file.hpp>

#include "baleka_parameters.hpp"

extern char** environ;

namespace baleka {

struct VisualsOptions {
  bool plots = true;      ///< RUN/plots/ (--no-plots)
  bool animation = true;  ///< RUN/animation.html (--no-animation)
  std::string sim;        ///< a simulation directory (sim.csv) to overlay on the plan, or empty
  /// The script's lines (where the plots are) on stderr, e.g. when stdout carries --json.
  bool messages_to_stderr = false;
  /// The directory the run will be moved to, when it is written in a staging directory: the
  /// script's lines name this path.
  std::string report_as;
};

struct VisualsResult {
  bool ok = true;
  std::string message;  ///< why not, when !ok
};

/// The numbers the plots and the animation need, from the same Parameters the problem used, so
/// that no second parameter set is copied by hand into the scripts.
inline nlohmann::json model_json(const Parameters& p) {
  return {{"format", "baleka-model/1"},
          {"coordinates",
           {"x_b", "y_b", "th_ULA", "th_LLA", "th_URA", "th_LRA", "D_A", "th_ULB", "th_LLB",
            "th_URB", "th_LRB", "D_B"}},
          {"kinematics",
           {{"hip_half_spacing", p.hip_half_spacing},
            {"hip_drop", p.hip_drop},
            {"upper_length", p.upper.length},
            {"lower_left_length", p.lower_left.length},
            {"lower_right_length", p.lower_right.length},
            {"foot_length", p.foot_length},
            {"foot_angle", p.foot_angle},
            {"ankle_offset", p.ankle_offset}}},
          {"motor",
           {{"torque_limit", p.torque_limit},
            {"rated_torque", p.rated_torque},
            {"rated_speed", p.rated_speed()},
            {"no_load_speed", p.no_load_speed()},
            {"torque_speed_slope", p.torque_speed_slope()},
            {"stall_torque", p.stall_torque()}}},
          {"foot", {{"max_deflection", p.max_deflection}, {"friction", p.friction}}},
          {"boom",
           {{"radius_x", p.boom_radius_x},
            {"radius_y", p.boom_radius_y},
            {"pivot_height", p.boom_pivot_height}}},
          {"knee", {{"min", p.knee_min}, {"max", p.knee_max}}},
          {"max_force", p.max_force()},
          {"total_mass", p.total_mass()},
          {"gravity", p.gravity}};
}

/// Where model.json goes for a run: DIR/model.json, or FILE.model.json beside a task's CSV.
inline std::string model_json_path(const std::string& run) {
  namespace fs = std::filesystem;
  if (fs::is_directory(run)) return (fs::path(run) / "model.json").string();
  fs::path p(run);
  return (p.parent_path() / (p.stem().string() + ".model.json")).string();
}

/// The plotting script: $BALEKA_PLOTS_SCRIPT, else the source tree's scripts/ compiled in by
/// CMake (BALEKA_SCRIPTS_DIR), else scripts/ beside the program.
inline std::string plots_script() {
  if (const char* env = std::getenv("BALEKA_PLOTS_SCRIPT"); env && *env) return env;
#ifdef BALEKA_SCRIPTS_DIR
  return std::string(BALEKA_SCRIPTS_DIR) + "/baleka_plots.py";
#else
  return "scripts/baleka_plots.py";
#endif
}

/// Writes model.json for `run` (a directory or a task's CSV), then the plots and the animation
/// unless options turn them off. Prints where they are to `log`.
inline VisualsResult write_visuals(const std::string& run, const Parameters& parameters,
                                   const VisualsOptions& options, std::ostream& log) {
  namespace fs = std::filesystem;
  VisualsResult result;
  const auto fail = [&](const std::string& why) {
    result.ok = false;
    result.message = why;
    std::cerr << "warning: " << why << " (the run's results are written)\n";
    return result;
  };
  try {
    const std::string model = model_json_path(run);
    collo::write_atomically(
        model, [&](std::ostream& out) { out << model_json(parameters).dump(2) << '\n'; });
  } catch (const collo::Error& e) {
    return fail(std::string("model.json not written: ") + e.what());
  }
  if (!options.plots && !options.animation) return result;
  const std::string script = plots_script();
  const char* python_env = std::getenv("BALEKA_PYTHON");
  // /usr/bin/python3 is Debian's, with python3-matplotlib; a python3 earlier on PATH may lack it.
  const std::string python = python_env && *python_env ? python_env : "/usr/bin/python3";
  if (!fs::is_regular_file(script))
    return fail("plots and animation not written: the plotting script '" + script +
                "' is missing (set BALEKA_PLOTS_SCRIPT to its path)");
  if (!fs::exists(python))
    return fail("plots and animation not written: no Python at '" + python +
                "' (install python3-matplotlib: scripts/install-deps.sh, or set BALEKA_PYTHON)");
  std::vector<std::string> args{python, script, run};
  if (!options.plots) args.push_back("--no-plots");
  if (!options.animation) args.push_back("--no-animation");
  if (!options.sim.empty()) {
    args.push_back("--sim");
    args.push_back(options.sim);
  }
  if (!options.report_as.empty()) {
    args.push_back("--report-as");
    args.push_back(options.report_as);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  log << std::flush;
  std::cout << std::flush;
  // fork + exec rather than posix_spawn, for PR_SET_PDEATHSIG: a run killed while it draws takes
  // its plotter with it, instead of leaving it writing into a directory the next run reuses.
  // Between fork and exec only async-signal-safe calls (system calls) are made.
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
#endif
    if (options.messages_to_stderr) dup2(2, 1);
    execve(python.c_str(), argv.data(), environ);
    _exit(127);
  }
  if (pid < 0) return fail("plots and animation not written: cannot start '" + python + "'");
  int status = 0;
  pid_t waited = 0;
  do {
    waited = waitpid(pid, &status, 0);
  } while (waited == -1 && errno == EINTR);
  if (waited != pid) return fail("plots and animation not written: lost the plotting process");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return fail("plots and animation not written: '" + script + "' exited with status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  return result;
}

}  // namespace baleka
