// SPDX-License-Identifier: MIT
#pragma once
// What every collo example program shares: the --integrator/--nodes/--solver/--out/--json
// options, solving with the chosen backend, and the printed and JSON summaries.
//
// Exit codes: 0 solved; 1 the solver did not reach its optimal status; 2 bad input.

#include <CLI/CLI.hpp>
#include <cmath>
#include <collo/collo.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "file_checks.hpp"
#include "parse_text.hpp"
#include "resource_limits.hpp"
#include "strict_number.hpp"

#ifdef COLLO_HAS_IPOPT
#include <collo/solvers/ipopt.hpp>
#endif
#ifdef COLLO_HAS_NLOPT
#include <collo/solvers/nlopt.hpp>
#endif

namespace examples {

constexpr int kExitSolved = 0;
constexpr int kExitSolverFailed = 1;
constexpr int kExitBadInput = 2;

/// The largest mesh a program accepts: the examples' meshes have at most N = 100 intervals, and
/// a Baleka gait at N = 10000 would be about 1.2 million variables (hours, gigabytes).
constexpr int kMaxNodes = 10000;

/// CLI11 checks of numbers, after strict_numbers' transform (strict_number.hpp) has refused
/// whatever is not a finite decimal number: finite_number() adds nothing to it, positive_finite()
/// refuses <= 0.
inline CLI::Validator finite_number() {
  return CLI::Validator([](std::string&) { return std::string(); }, "FINITE");
}
inline CLI::Validator positive_finite() { return positive(); }

struct CommonOptions {
  std::string integrator = "radau3";
  int nodes = 30;
  std::string solver = "ipopt";
  std::string out;
  bool json = false;
  bool check_only = false;  ///< --check-only: check every option, print them, exit 0
  int print_level = 0;
  int max_iterations = 3000;
};

/// A path option given as '': refused by name (without it, an empty --out would mean "write
/// nothing" and the run would end with exit 0 and no output).
inline CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "'' is empty (expected a path)" : std::string();
      },
      "");
}
/// non_empty_path on every option of `app`'s subcommands (and `app`) named in `names`.
inline void non_empty_paths(CLI::App& app, const std::vector<std::string>& names) {
  for (CLI::Option* option : app.get_options())
    for (const std::string& name : names)
      if (option->check_name(name) && option->get_type_size_max() > 0)
        option->transform(non_empty_path());  // first, before e.g. CLI::ExistingFile
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    non_empty_paths(*sub, names);
}

// The options one at a time, for a program whose subcommands take some of them with their own
// defaults (the value's) and help (examples/baleka/cli/baleka.cpp).
inline CLI::Option* add_integrator_option(
    CLI::App& app, std::string& integrator,
    const std::string& help = "bwe, or radauK for K = 1..20 (radau1 = bwe)") {
  return app.add_option("--integrator", integrator, help)->capture_default_str();
}
inline CLI::Option* add_nodes_option(
    CLI::App& app, int& nodes, const std::string& help = "number of mesh intervals N (>= 1)") {
  // 0 passes: the mesh refuses it with its own message (a Baleka task reads it as its default).
  return app.add_option("--nodes,-N", nodes, help)->check(number_range(0, kMaxNodes));
}
inline CLI::Option* add_out_option(
    CLI::App& app, std::string& out,
    const std::string& help = "write the trajectory as CSV to this file") {
  return app.add_option("--out", out, help)->check(non_empty_path());
}
inline CLI::Option* add_json_flag(
    CLI::App& app, bool& json, const std::string& help = "print one line of JSON with the result") {
  return app.add_flag("--json", json, help);
}
/// --check-only: parse and check every option (ranges, rules between options, paths), print
/// the options as parsed (check_only_report) and exit 0 before any solve or output; a bad
/// option exits 2 as without it. For scripts and the hostile-input table
/// (tests/cli/hostile_numbers.py).
inline CLI::Option* add_check_only_flag(CLI::App& app, bool& check_only) {
  return app.add_flag("--check-only", check_only,
                      "check every option and print them as parsed, then exit 0 without "
                      "solving or writing anything");
}
/// The options of `app` (and of its chosen subcommand) as parsed, after the transforms: one
/// line "name=value[,value...]" per option given, printed by --check-only.
inline std::string check_only_report(const CLI::App& app) {
  std::string out;
  const auto options = [&out](const CLI::App& a) {
    for (const CLI::Option* o : a.get_options()) {
      if (o->count() == 0 || o->get_name() == "--check-only") continue;
      out += o->get_name() + "=";
      const auto& r = o->results();
      for (std::size_t i = 0; i < r.size(); ++i) {
        if (i > 0) out += ',';
        out += printable(r[i]);
      }
      out += '\n';
    }
  };
  options(app);
  for (const CLI::App* sub : app.get_subcommands()) options(*sub);
  return "options checked:\n" + out;
}

inline CLI::Option* add_max_iter_option(CLI::App& app, int& max_iterations,
                                        const std::string& help = "solver iteration limit") {
  return app.add_option("--max-iter", max_iterations, help)
      ->capture_default_str()
      ->check(positive());
}
inline CLI::Option* add_print_level_option(
    CLI::App& app, int& print_level,
    const std::string& help = "solver verbosity (Ipopt print_level 0..12)") {
  return app.add_option("--print-level", print_level, help)
      ->capture_default_str()
      ->check(number_range(0, 12));  // Ipopt's levels
}

/// --duration and --distance of a swing-up task (the cart-pole's, the cart-pendulum's): the
/// swing-up time T > 0 and the final cart position d, finite.
template <class SwingUpTask>
void add_swing_up_options(CLI::App& app, SwingUpTask& task) {
  app.add_option("--duration", task.duration, "swing-up time T [s]")
      ->capture_default_str()
      ->check(positive_finite());
  app.add_option("--distance", task.distance, "final cart position d [m]")
      ->capture_default_str()
      ->check(finite_number());
}

inline void add_common_options(CLI::App& app, CommonOptions& o) {
  add_integrator_option(app, o.integrator);
  add_nodes_option(app, o.nodes)->capture_default_str();
  app.add_option("--solver", o.solver, "ipopt (exact Hessian), ipopt-lbfgs, or nlopt (SLSQP)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ipopt", "ipopt-lbfgs", "nlopt"}));
  add_out_option(app, o.out);
  add_json_flag(app, o.json);
  add_max_iter_option(app, o.max_iterations);
  add_print_level_option(app, o.print_level);
  add_check_only_flag(app, o.check_only);
  add_resource_options(app);
}

/// The common options' checks that need more than one value or the file system, before any
/// solve.
inline void check_common_options(const CommonOptions& o) {
  if (!o.out.empty()) check_output_file("--out", o.out);
}

template <class Problem>
collo::Solution solve_with(const Problem& problem, const CommonOptions& o) {
  if (o.solver == "ipopt" || o.solver == "ipopt-lbfgs") {
#ifdef COLLO_HAS_IPOPT
    collo::IpoptOptions options;
    options.exact_hessian = o.solver == "ipopt";
    options.print_level = o.print_level;
    options.max_iter = o.max_iterations;
    return collo::solve(problem, options);
#else
    throw collo::Error("this build has no Ipopt backend (configure with Ipopt installed)");
#endif
  }
#ifdef COLLO_HAS_NLOPT
  collo::NloptOptions options;
  options.max_evaluations = o.max_iterations;
  return collo::solve(problem, options);
#else
  throw collo::Error("this build has no NLopt backend (configure with NLopt installed)");
#endif
}

inline nlohmann::json summary_json(const collo::Solution& s, const CommonOptions& o) {
  nlohmann::json j;
  j["status"] = s.solver_status;
  j["collo_status"] = collo::to_string(s.status);
  j["solver"] = s.solver;
  j["integrator"] = o.integrator;
  j["nodes"] = s.intervals;
  j["iterations"] = s.iterations;
  j["objective"] = s.objective;
  j["constraint_violation"] = s.constraint_violation;
  j["final_time"] = s.final_time();
  j["solve_seconds"] = s.solve_seconds;
  j["eval_seconds"] = s.eval_seconds;
  j["variables"] = s.variables;
  j["constraints"] = s.constraints;
  if (!s.message.empty()) j["message"] = s.message;
  return j;
}

inline void print_summary(const collo::Solution& s, const CommonOptions& o) {
  if (o.json) {
    std::cout << summary_json(s, o).dump() << std::endl;
    return;
  }
  std::printf("status        %s (%s)\n", s.solver_status.c_str(), collo::to_string(s.status));
  if (!s.message.empty()) std::printf("message       %s\n", s.message.c_str());
  std::printf("solver        %s, %s, N = %d\n", s.solver.c_str(), o.integrator.c_str(),
              s.intervals);
  std::printf("iterations    %d\n", s.iterations);
  std::printf("objective     %.10g\n", s.objective);
  std::printf("violation     %.3g\n", s.constraint_violation);
  std::printf("size          %d variables, %d constraints\n", s.variables, s.constraints);
  std::printf("time          %.4f s solve, %.4f s in collo evaluations\n", s.solve_seconds,
              s.eval_seconds);
}

/// The one-line form of an error message for stderr: control characters and bytes outside
/// printable ASCII as \xNN (a newline would split it, an escape sequence garble the terminal).
inline std::string one_line(std::string_view text) { return printable(text); }

/// Whether a file-system error is the input's fault (a path too long, a loop of symlinks, a
/// missing or wrong kind of file, no permission) rather than the system's (I/O, no space).
inline bool is_bad_path(const std::error_code& ec) {
  using std::errc;
  for (const errc e : {errc::filename_too_long, errc::too_many_symbolic_link_levels,
                       errc::no_such_file_or_directory, errc::not_a_directory, errc::is_a_directory,
                       errc::permission_denied, errc::invalid_argument, errc::file_exists,
                       errc::directory_not_empty, errc::read_only_file_system,
                       errc::cross_device_link, errc::operation_not_permitted})
    if (ec == std::make_error_code(e)) return true;
  return false;
}

/// The programs' boundary: runs `body` and turns every exception into one line on stderr and
/// an exit code, never an abort (docs/reliability.md, "One boundary"):
///
///   exit 2 (bad input): collo::Error, CLI11's errors, a JSON parse or type error (a file or
///          argument that is not the JSON expected), std::invalid_argument, std::out_of_range,
///          std::length_error, a file-system error caused by the path (too long, a symlink
///          loop, missing, not a directory, no permission);
///   exit 1 (solver or system failure): std::bad_alloc (out of memory), any other file-system
///          error (I/O, no space), any other std::exception and anything else thrown.
///
/// A std::terminate (an exception escaping a thread or a noexcept function) prints one line too
/// and ends with exit 1 instead of SIGABRT.
template <class Body>
int guarded_main(Body body) noexcept {
  std::set_terminate([] {
    std::string what = "std::terminate was called (an internal error)";
    if (const std::exception_ptr e = std::current_exception()) {
      try {
        std::rethrow_exception(e);
      } catch (const std::exception& x) {
        what = std::string("uncaught exception: ") + x.what();
      } catch (...) {
        what = "uncaught exception of an unknown type";
      }
    }
    std::fprintf(stderr, "error: %s\n", one_line(what).c_str());
    std::fflush(stderr);
    std::_Exit(kExitSolverFailed);
  });
  const auto fail = [](int code, const std::string& what) {
    try {
      std::fflush(stdout);
      std::cerr << "error: " << one_line(what) << std::endl;
    } catch (...) {
    }
    return code;
  };
  try {
    return body();
  } catch (const collo::Error& e) {
    // collo's messages are written to be read as they are (some span lines on purpose).
    try {
      std::cerr << "error: " << e.what() << '\n';
    } catch (...) {
    }
    return kExitBadInput;
  } catch (const CLI::Error& e) {
    return fail(e.get_exit_code() == 0 ? kExitSolved : kExitBadInput, e.what());
  } catch (const nlohmann::json::exception& e) {
    return fail(kExitBadInput, std::string("not the JSON expected: ") + e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    std::string what = e.code().message();
    if (!e.path1().empty()) what += ": '" + e.path1().string() + "'";
    if (!e.path2().empty()) what += ", '" + e.path2().string() + "'";
    return fail(is_bad_path(e.code()) ? kExitBadInput : kExitSolverFailed,
                what + " (" + e.what() + ")");
  } catch (const std::bad_alloc&) {
    return fail(kExitSolverFailed,
                "out of memory (std::bad_alloc): the run needs more memory "
                "than it could get (a memory limit, ulimit -v?)");
  } catch (const ResourceError& e) {  // a memory or time limit: said as it is
    return fail(kExitSolverFailed, e.what());
  } catch (const std::invalid_argument& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::out_of_range& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::length_error& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::exception& e) {
    return fail(kExitSolverFailed, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(kExitSolverFailed, "internal error: an exception of an unknown type");
  }
}

/// The values given to the options that name a run's outputs (--out, --write-model), in `app`
/// and its subcommands.
inline std::vector<std::string> output_paths(const CLI::App& app) {
  std::vector<std::string> paths;
  for (const CLI::Option* option : app.get_options())
    if ((option->check_name("--out") || option->check_name("--write-model")) &&
        option->count() > 0 && !option->results().empty())
      paths.push_back(option->results().front());
  for (const CLI::App* sub : app.get_subcommands())
    for (std::string& p : output_paths(*sub)) paths.push_back(std::move(p));
  return paths;
}

/// Parses the command line and runs `body`, both inside guarded_main: --help exits 0, a bad
/// command line 2 with CLI11's message. Between the two, the resource limits given
/// (--time-limit, --memory-limit: resource_limits.hpp).
template <class Body>
int parse_and_run(CLI::App& app, int argc, char** argv, Body body) noexcept {
  return guarded_main([&]() -> int {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? kExitSolved : kExitBadInput;
    }
    apply_resource_limits(output_paths(app));
    const int code = body();
    if (code == kExitSolverFailed) note_memory_limit();
    return code;
  });
}

}  // namespace examples
