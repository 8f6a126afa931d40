// SPDX-License-Identifier: MIT
// `baleka sweep` (docs/sweep.md): a grid of study tasks on this machine's cores or on MPI, and
// `baleka sweep-task`, the hidden per-task program an MPI rank execs.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "../../common/example_cli.hpp"
#include "baleka_sweep.hpp"
#include "command.hpp"
#ifdef BALEKA_HAS_MPI
#include "baleka_sweep_mpi.hpp"
#endif

namespace baleka::cli {
namespace {

using examples::kExitSolved;
using examples::kExitSolverFailed;

/// CLI11's help, without the blank line CLI11 adds after the last group it prints when a hidden
/// group (--test-faults') follows it.
class HiddenGroupFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name,
                        CLI::AppFormatMode mode) const override {
    std::string help = CLI::Formatter::make_help(app, std::move(name), mode);
    if (help.size() >= 3 && help.compare(help.size() - 3, 3, "\n\n\n") == 0) help.pop_back();
    return help;
  }
};

struct SweepCommand {
  baleka::sweep::SweepGrid grid;  ///< the options' values (applied over --tasks' when given)
  std::string tasks_file, out;
  std::string test_faults;  ///< --test-faults (hidden: the sweep tests' failing tasks)
  bool overwrite = false;
  int parallel = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  double timeout = std::numeric_limits<double>::infinity();
  CLI::App* sub = nullptr;
};

CLI::App* add_sweep(CLI::App& app, const std::string& name, const std::string& description,
                    SweepCommand& s, Common& c) {
  CLI::App* sub = s.sub = app.add_subcommand(name, description);
  // Hidden: for the tests only.
  sub->add_option("--test-faults", s.test_faults,
                  "tasks whose process fails on purpose: index:crash (SIGABRT), index:throw or "
                  "index:hang, comma-separated (tests/sweep/sweep_runs.py)")
      ->group("");
  sub->formatter(std::make_shared<HiddenGroupFormatter>());
  baleka::sweep::SweepGrid& g = s.grid;
  sub->add_option("--tasks", s.tasks_file,
                  "a JSON task file with the grid's axes and budgets (docs/sweep.md); options "
                  "given beside it replace its keys");  // checked by read_task_file
  sub->add_option("--speeds", g.speeds, "speeds [m/s], comma-separated")
      ->delimiter(',')
      ->default_str("1.5");
  sub->add_option("--setups", g.setups,
                  "setups, comma-separated: 0 is algorithms 1-3's order (no order stage), 1.. "
                  "table 4's (default: all of table 4's)")
      ->delimiter(',');
  sub->add_option("--seeds", g.seeds,
                  "guess seeds, comma-separated (0: the unperturbed kinematic guess)")
      ->delimiter(',')
      ->default_str("0");
  sub->add_option("--integrators", g.integrators,
                  "integrators of the order stage, comma-separated: bwe or radauK")
      ->delimiter(',')
      ->default_str("bwe");
  sub->add_option("--nodes", g.nodes, "N of the order stage, comma-separated")
      ->delimiter(',')
      ->default_str("100");
  sub->add_option("--mpcc", g.mpcc,
                  "how the order stage solves the complementarity, comma-separated: homotopy, "
                  "penalty")
      ->delimiter(',')
      ->default_str("homotopy");
  baleka::StudyBudgets& b = g.budgets;
  sub->add_option("--order-max-iter", b.order_max_iterations,
                  "Ipopt iterations of the order stage's last (or only) solve")
      ->capture_default_str();
  sub->add_option("--homotopy", b.homotopy.bounds,
                  "the homotopy's bounds eps, decreasing, comma-separated (the last is GP_max)")
      ->delimiter(',')
      ->default_str("1e-2,1e-3,1e-4,1e-5,1e-6");
  sub->add_option("--homotopy-step-iter", b.homotopy.step_max_iterations,
                  "Ipopt iterations of each homotopy step but the last")
      ->capture_default_str();
  sub->add_option("--max-iter", b.max_iterations,
                  "Ipopt iterations of the gait and each acceleration stage")
      ->capture_default_str();
  sub->add_option("--gait-nodes", b.gait_nodes, "N of the Radau-2 gait")->capture_default_str();
  sub->add_option(
         "--seed-jitter", b.seed_jitter,
         "a seeded guess's stances: each end moved by up to this fraction of the half gait")
      ->capture_default_str();
  sub->add_flag(
      "--no-acceleration", [&b](std::int64_t) { b.acceleration = false; },
      "skip each task's acceleration step");
  const std::map<std::string, baleka::Cost> costs{
      {"penalty", baleka::Cost::penalty}, {"penalty_and_torque", baleka::Cost::penalty_and_torque}};
  sub->add_option("--order-cost", b.order_cost,
                  "the order stage's cost: penalty (J_GP, the dissertation's search) or "
                  "penalty_and_torque (J_GP + J_T)")
      ->transform(CLI::CheckedTransformer(costs, CLI::ignore_case))
      ->default_str("penalty");
  sub->add_option("--out", s.out,
                  "output directory: results.jsonl (appended as tasks end; a sweep killed "
                  "halfway resumes from it), then sweep.csv and sweep.json")
      ->required()
      ->check(examples::non_empty_path());
  sub->add_flag("--overwrite", s.overwrite,
                "discard the results already in --out instead of resuming them");
  sub->add_option("--parallel", s.parallel,
                  "without MPI: tasks solved at once, each in its own process (default: the "
                  "machine's cores); under mpirun each rank solves one task at a time")
      ->capture_default_str()
      ->check(examples::number_range(1, 256));
  sub->add_option("--task-timeout", s.timeout,
                  "wall-clock limit of each task [s]; a task past it is killed and recorded as "
                  "timed_out, the sweep goes on (default: none)")
      ->check(examples::positive_finite());
  examples::add_json_flag(*sub, c.json, "print a JSON summary as one line at the end");
  return sub;
}

/// The grid: the task file's values, then the options given on the command line.
baleka::sweep::SweepGrid sweep_grid(const SweepCommand& s, const Common& c) {
  baleka::sweep::SweepGrid g;
  if (!s.tasks_file.empty()) baleka::sweep::read_task_file(s.tasks_file, g);
  const auto given = [&](const char* name) { return s.sub->count(name) > 0; };
  const baleka::sweep::SweepGrid& o = s.grid;
  if (given("--speeds")) g.speeds = o.speeds;
  if (given("--setups")) g.setups = o.setups;
  if (given("--seeds")) g.seeds = o.seeds;
  if (given("--integrators")) g.integrators = o.integrators;
  if (given("--nodes")) g.nodes = o.nodes;
  if (given("--mpcc")) g.mpcc = o.mpcc;
  if (given("--order-max-iter")) g.budgets.order_max_iterations = o.budgets.order_max_iterations;
  if (given("--homotopy")) g.budgets.homotopy.bounds = o.budgets.homotopy.bounds;
  if (given("--homotopy-step-iter"))
    g.budgets.homotopy.step_max_iterations = o.budgets.homotopy.step_max_iterations;
  if (given("--max-iter")) g.budgets.max_iterations = o.budgets.max_iterations;
  if (given("--gait-nodes")) g.budgets.gait_nodes = o.budgets.gait_nodes;
  if (given("--seed-jitter")) g.budgets.seed_jitter = o.budgets.seed_jitter;
  if (given("--no-acceleration")) g.budgets.acceleration = false;
  if (given("--order-cost")) g.budgets.order_cost = o.budgets.order_cost;
  if (given("--rotor-inertia") || s.tasks_file.empty()) g.rotor_inertia = c.rotor_inertia;
  g.test_faults = baleka::sweep::parse_test_faults(s.test_faults);
  g.check();
  return g;
}

/// The table once every task has a row, and the summary.
int finish_sweep(const std::string& out, const nlohmann::json& identity,
                 const baleka::sweep::ResultsLog& log, std::size_t total, const Common& c) {
  // With --json, stdout holds the JSON only: the text lines go to stderr.
  FILE* const text = c.json ? stderr : stdout;
  std::vector<baleka::sweep::SweepRow> rows;
  int ok = 0, not_run = 0;
  for (const auto& [index, row] : log.rows()) {
    rows.push_back(row);
    ok += row.ok();
    not_run += row.run_status != "ok";
  }
  if (rows.size() != total) {
    std::cerr << "error: " << rows.size() << " of " << total
              << " tasks have a row; no table written (run the same command again to resume)\n";
    return kExitSolverFailed;
  }
  baleka::sweep::write_table(out, identity, rows);
  std::fprintf(text,
               "sweep: %zu tasks, %d ok (the gait and the acceleration solved), %d whose process "
               "failed (crash, timeout, exception)\ntable: %s/sweep.csv, %s/sweep.json\n",
               total, ok, not_run, out.c_str(), out.c_str());
  if (c.json)
    std::cout << nlohmann::json{{"tasks", total},
                                {"ok", ok},
                                {"process_failures", not_run},
                                {"csv", out + "/sweep.csv"},
                                {"json", out + "/sweep.json"}}
                     .dump()
              << std::endl;
  return kExitSolved;
}

int run_sweep(const SweepCommand& s, const Common& c) {
  FILE* const text = c.json ? stderr : stdout;
  // Every option before any work (docs/input-checks.md).
  const baleka::sweep::SweepGrid grid = sweep_grid(s, c);
  const std::vector<baleka::StudyTask> tasks = grid.tasks();
  const nlohmann::json identity = baleka::sweep::grid_identity(grid);
  examples::check_output_directory("--out", s.out);
  if (c.check_only) return checked(c);
  const auto record = [&](baleka::sweep::ResultsLog& log) {
    return [&log, text, total = tasks.size()](const baleka::sweep::SweepRow& row) {
      log.append(row);
      std::fprintf(text, "%s\n",
                   baleka::sweep::progress_line(row, log.rows().size(), total).c_str());
      std::fflush(text);
    };
  };
  const auto pending_of = [&](const baleka::sweep::ResultsLog& log) {
    std::vector<int> pending;
    for (int i = 0; i < static_cast<int>(tasks.size()); ++i)
      if (!log.has(i)) pending.push_back(i);
    if (log.resumed() > 0)
      std::fprintf(text, "sweep: resuming %s: %zu of %zu tasks already have a row\n",
                   log.path().c_str(), log.resumed(), tasks.size());
    return pending;
  };
#ifdef BALEKA_HAS_MPI
  if (baleka::sweep::launched_by_mpi())
    return baleka::sweep::run_on_mpi(
        [&] { return std::make_unique<baleka::sweep::ResultsLog>(s.out, identity, s.overwrite); },
        [&](baleka::sweep::ResultsLog& log, int ranks) {
          std::fprintf(text, "sweep: %zu tasks on %d MPI ranks (one task per rank at a time)\n",
                       tasks.size(), ranks);
          baleka::sweep::coordinate(ranks, collo::own_executable(c.argv0), pending_of(log), tasks,
                                    grid, s.timeout, record(log));
          return finish_sweep(s.out, identity, log, tasks.size(), c);
        },
        collo::own_executable(c.argv0), s.timeout);
#else
  COLLO_CHECK(!baleka::sweep::launched_by_mpi(),
              "this baleka was built without MPI, so under mpirun or srun every rank would run "
              "the whole sweep into the same --out (expected: run it without a launcher, or "
              "build with libopenmpi-dev installed and COLLO_WITH_MPI=ON; docs/sweep.md)");
#endif
  baleka::sweep::ResultsLog log(s.out, identity, s.overwrite);
  const std::vector<int> pending = pending_of(log);
  std::fprintf(text, "sweep: %zu tasks on this machine, %d at a time\n", tasks.size(), s.parallel);
  std::fflush(text);
  baleka::sweep::run_local(pending, tasks, grid, s.parallel, s.timeout, record(log));
  return finish_sweep(s.out, identity, log, tasks.size(), c);
}

/// The hidden per-task child of an MPI rank: one task's spec in, its outcome out on a pipe.
struct SweepTaskCommand {
  std::string spec;
  int result_fd = 3;
};

CLI::App* add_sweep_task(CLI::App& app, const std::string& name, const std::string& description,
                         SweepTaskCommand& t) {
  CLI::App* sub = app.add_subcommand(name, description);
  sub->group("");  // hidden: `baleka sweep` starts it
  sub->add_option("--spec", t.spec, "the task as JSON")->required();
  sub->add_option("--result-fd", t.result_fd, "where the outcome goes")->capture_default_str();
  return sub;
}

int run_sweep_task(const SweepTaskCommand& t, const Common& c) {
  nlohmann::json spec;
  try {
    spec = nlohmann::json::parse(t.spec);
  } catch (const nlohmann::json::exception& e) {
    throw collo::Error("--spec is not JSON (" + examples::printable(e.what()) +
                       "; expected the task object that baleka sweep writes)");
  }
  COLLO_CHECK(spec.is_object(), "--spec is a JSON " << spec.type_name()
                                                    << " (expected the task object that baleka "
                                                       "sweep writes)");
  if (c.check_only) return checked(c);
  const std::string reply = baleka::sweep::child_reply(spec).dump() + "\n";
  std::size_t done = 0;
  while (done < reply.size()) {
    const ssize_t n = ::write(t.result_fd, reply.data() + done, reply.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      std::cerr << "error: --result-fd " << t.result_fd << ": cannot write the task's outcome ("
                << std::strerror(errno) << ")\n";
      return kExitSolverFailed;
    }
    done += static_cast<std::size_t>(n);
  }
  return kExitSolved;
}

class Sweep : public Command {
 public:
  CLI::App* add(CLI::App& app, const std::string& name, const std::string& description,
                Common& common) override {
    return add_sweep(app, name, description, s_, common);
  }
  int run(const Common& common) override { return run_sweep(s_, common); }

 private:
  SweepCommand s_;
};

class SweepTask : public Command {
 public:
  CLI::App* add(CLI::App& app, const std::string& name, const std::string& description,
                Common&) override {
    return add_sweep_task(app, name, description, t_);
  }
  int run(const Common& common) override { return run_sweep_task(t_, common); }

 private:
  SweepTaskCommand t_;
};

}  // namespace

std::unique_ptr<Command> sweep_command(const std::string&) { return std::make_unique<Sweep>(); }
std::unique_ptr<Command> sweep_task_command(const std::string&) {
  return std::make_unique<SweepTask>();
}

}  // namespace baleka::cli
