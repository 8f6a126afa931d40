// SPDX-License-Identifier: MIT
#pragma once
// The grid of a `baleka sweep` (docs/sweep.md): its axes (speeds x setups x seeds x integrators x
// N x MPCC) and the budgets every task shares, from options or a JSON task file; tasks() expands
// it in a fixed order (a row's index is its task's place in that order), and grid_identity() is
// what a results file must match to be resumed.

#include <cmath>
#include <fstream>
#include <istream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "../../common/file_checks.hpp"
#include "../../common/parse_text.hpp"
#include "../../common/strict_number.hpp"
#include "baleka_study.hpp"

namespace baleka::sweep {

using nlohmann::json;

inline const char* mpcc_name(Mpcc m) { return m == Mpcc::penalty ? "penalty" : "homotopy"; }
inline Mpcc mpcc_of(const std::string& name, const std::string& where) {
  if (name == "homotopy") return Mpcc::homotopy;
  if (name == "penalty") return Mpcc::penalty;
  COLLO_CHECK(false, where << ": '" << name << "' (expected homotopy or penalty)");
  return Mpcc::homotopy;
}

/// The sweep's axes and the budgets every task shares.
struct SweepGrid {
  std::vector<double> speeds{1.5};
  std::vector<int> setups;  ///< empty: 1 .. every setup of table 4 for each speed
  std::vector<std::uint64_t> seeds{0};
  std::vector<std::string> integrators{"bwe"};
  std::vector<int> nodes{100};
  std::vector<std::string> mpcc{"homotopy"};
  StudyBudgets budgets{};
  std::string rotor_inertia = "reflected";
  /// Tasks whose process fails on purpose, by index: "crash", "throw" or "hang" (the sweep
  /// tests' --test-faults; not part of the grid's identity).
  std::map<int, std::string> test_faults;

  /// Every check of the axes, naming the option (or task-file key) at fault.
  void check() const {
    COLLO_CHECK(!speeds.empty(), "--speeds is empty (expected at least one speed)");
    COLLO_CHECK(!seeds.empty(), "--seeds is empty (expected at least one seed)");
    COLLO_CHECK(!integrators.empty(), "--integrators is empty (expected bwe or radauK)");
    COLLO_CHECK(!nodes.empty(), "--nodes is empty (expected at least one N)");
    COLLO_CHECK(!mpcc.empty(), "--mpcc is empty (expected homotopy and/or penalty)");
    examples::check_no_repeats(speeds, "--speeds", "speed");
    examples::check_no_repeats(setups, "--setups", "setup");
    examples::check_no_repeats(seeds, "--seeds", "seed");
    examples::check_no_repeats(integrators, "--integrators", "integrator");
    examples::check_no_repeats(nodes, "--nodes", "N");
    examples::check_no_repeats(mpcc, "--mpcc", "method");
    for (double v : speeds) check_speed(v, "--speeds");
    for (double v : speeds) {
      const int n = static_cast<int>(table4_setups(v).size());
      for (int s : setups)
        COLLO_CHECK(s >= 0 && s <= n, "--setups has " << s << " at " << v << " m/s (expected 0 .. "
                                                      << n << ": 0 is algorithms 1-3's order, 1.."
                                                      << n << " table 4's)");
    }
    for (const std::string& i : integrators) {
      try {
        (void)collo::integrator_from_name(i);
      } catch (const collo::Error& e) {
        COLLO_CHECK(false, "--integrators: " << e.what());
      }
    }
    for (int n : nodes)
      COLLO_CHECK(n >= 2 && n <= kMaxNodes,
                  "--nodes has " << n << " (expected 2 .. " << kMaxNodes << ")");
    for (const std::string& m : mpcc) mpcc_of(m, "--mpcc");
    COLLO_CHECK(budgets.order_max_iterations >= 1,
                "--order-max-iter is " << budgets.order_max_iterations << " (expected >= 1)");
    COLLO_CHECK(budgets.max_iterations >= 1,
                "--max-iter is " << budgets.max_iterations << " (expected >= 1)");
    COLLO_CHECK(budgets.gait_nodes >= 2 && budgets.gait_nodes <= kMaxNodes,
                "--gait-nodes is " << budgets.gait_nodes << " (expected 2 .. " << kMaxNodes << ")");
    COLLO_CHECK(std::isfinite(budgets.seed_jitter) && budgets.seed_jitter > 0,
                "--seed-jitter is " << budgets.seed_jitter << " (expected a number > 0)");
    COLLO_CHECK(rotor_inertia == "reflected" || rotor_inertia == "printed",
                "--rotor-inertia is '" << rotor_inertia << "' (expected reflected or printed)");
    try {
      budgets.homotopy.check();
    } catch (const collo::Error& e) {
      COLLO_CHECK(false, "--homotopy / --homotopy-step-iter: " << e.what());
    }
  }

  /// The tasks in the table's order: speeds, then setups, seeds, integrators, N, MPCC. Setup 0
  /// (algorithms 1-3's order) has no order stage, so seeds, integrators, N and MPCC do not change
  /// it: it is one task per speed (with the axes' first values in its row).
  std::vector<StudyTask> tasks() const {
    std::vector<StudyTask> out;
    for (double v : speeds) {
      std::vector<int> ss = setups;
      if (ss.empty())
        for (int s = 1; s <= static_cast<int>(table4_setups(v).size()); ++s) ss.push_back(s);
      for (int s : ss) {
        if (s == 0) {
          out.push_back({v, 0, seeds.front(), integrators.front(), nodes.front(),
                         mpcc_of(mpcc.front(), "--mpcc")});
          continue;
        }
        for (std::uint64_t seed : seeds)
          for (const std::string& i : integrators)
            for (int n : nodes)
              for (const std::string& m : mpcc)
                out.push_back({v, s, seed, i, n, mpcc_of(m, "--mpcc")});
      }
    }
    return out;
  }
};

inline const char* cost_name(Cost c) {
  return c == Cost::penalty ? "penalty" : "penalty_and_torque";
}
inline Cost cost_of(const std::string& name, const std::string& where) {
  if (name == "penalty") return Cost::penalty;
  if (name == "penalty_and_torque") return Cost::penalty_and_torque;
  COLLO_CHECK(false, where << ": '" << name << "' (expected penalty or penalty_and_torque)");
  return Cost::penalty;
}

inline json budgets_json(const StudyBudgets& b) {
  return {{"order_cost", cost_name(b.order_cost)},
          {"order_max_iter", b.order_max_iterations},
          {"homotopy", b.homotopy.bounds},
          {"homotopy_step_iter", b.homotopy.step_max_iterations},
          {"max_iter", b.max_iterations},
          {"gait_nodes", b.gait_nodes},
          {"seed_jitter", b.seed_jitter},
          {"acceleration", b.acceleration}};
}

inline StudyBudgets budgets_of(const json& j) {
  StudyBudgets b;
  b.order_max_iterations = examples::json_number<int>(j.at("order_max_iter"), "'order_max_iter'");
  b.homotopy.bounds = j.at("homotopy").get<std::vector<double>>();
  b.homotopy.step_max_iterations =
      examples::json_number<int>(j.at("homotopy_step_iter"), "'homotopy_step_iter'");
  b.max_iterations = examples::json_number<int>(j.at("max_iter"), "'max_iter'");
  b.gait_nodes = examples::json_number<int>(j.at("gait_nodes"), "'gait_nodes'");
  b.seed_jitter = j.at("seed_jitter").get<double>();
  b.acceleration = j.at("acceleration").get<bool>();
  b.order_cost = cost_of(j.at("order_cost").get<std::string>(), "order_cost");
  return b;
}

inline json task_json(const StudyTask& t) {
  return {{"speed", t.speed},           {"setup", t.setup}, {"seed", t.seed},
          {"integrator", t.integrator}, {"nodes", t.nodes}, {"mpcc", mpcc_name(t.mpcc)}};
}

inline StudyTask task_of(const json& j) {
  StudyTask t;
  // Numbers as strictly as the command line's (strict_number.hpp): 2.7 is no setup.
  t.speed = examples::json_number<double>(j.at("speed"), "'speed'");
  t.setup = examples::json_number<int>(j.at("setup"), "'setup'");
  t.seed = examples::json_number<std::uint64_t>(j.at("seed"), "'seed'");
  t.integrator = j.at("integrator").get<std::string>();
  t.nodes = examples::json_number<int>(j.at("nodes"), "'nodes'");
  t.mpcc = mpcc_of(j.at("mpcc").get<std::string>(), "mpcc");
  return t;
}

/// What identifies a sweep: its tasks in order, the budgets and the model's rotor inertia. A
/// results file resumes only the sweep with this very value.
inline json grid_identity(const SweepGrid& g) {
  json tasks = json::array();
  for (const StudyTask& t : g.tasks()) tasks.push_back(task_json(t));
  return {
      {"tasks", tasks}, {"budgets", budgets_json(g.budgets)}, {"rotor_inertia", g.rotor_inertia}};
}

/// A task file's text (`in`; `path` names it in messages) into `g`: read_task_file below, and
/// the fuzz target fuzz/sweep_tasks.fuzz.cpp.
inline void read_task_json(std::istream& in, const std::string& path, SweepGrid& g) {
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    COLLO_CHECK(false, "--tasks: '" << path << "' is not JSON (" << e.what() << ")");
  }
  COLLO_CHECK(j.is_object(),
              "--tasks: '" << path << "' holds a " << j.type_name() << " (expected a JSON object)");
  static const std::set<std::string> axes{"speeds", "setups", "seeds",   "integrators",
                                          "nodes",  "mpcc",   "budgets", "rotor_inertia"};
  static const std::set<std::string> budget_keys{
      "order_max_iter", "homotopy",    "homotopy_step_iter", "max_iter",
      "gait_nodes",     "seed_jitter", "acceleration",       "order_cost"};
  const auto list = [](const std::set<std::string>& s) {
    std::string out;
    for (const std::string& k : s) out += (out.empty() ? "" : ", ") + k;
    return out;
  };
  for (const auto& [key, value] : j.items())
    COLLO_CHECK(axes.count(key), "--tasks: '" << path << "' has the key '" << key << "' (expected "
                                              << list(axes) << ")");
  // Numbers as the command line reads them (strict_number.hpp): 2.7 is not an int, true not a
  // number, -1 not a seed; never truncated or wrapped.
  const auto get = [&](const json& obj, const std::string& key, auto& into) {
    if (!obj.contains(key)) return;
    using T = std::decay_t<decltype(into)>;
    const json& v = obj.at(key);
    const std::string what = "--tasks '" + path + "': '" + key + "'";
    if constexpr (std::is_same_v<T, bool>) {
      COLLO_CHECK(v.is_boolean(), what << " is " << v.dump() << " (expected true or false)");
      into = v.get<bool>();
    } else if constexpr (std::is_arithmetic_v<T>) {
      into = examples::json_number<T>(v, what);
    } else if constexpr (std::is_arithmetic_v<typename T::value_type>) {
      COLLO_CHECK(v.is_array(), what << " is " << v.dump() << " (expected a list of numbers)");
      T out;
      for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(examples::json_number<typename T::value_type>(
            v[i], what + "[" + std::to_string(i) + "]"));
      into = std::move(out);
    } else {
      try {
        v.get_to(into);
      } catch (const json::exception&) {
        COLLO_CHECK(false, what << " is " << v.dump() << " (expected a list of names)");
      }
    }
  };
  get(j, "speeds", g.speeds);
  get(j, "setups", g.setups);
  get(j, "seeds", g.seeds);
  get(j, "integrators", g.integrators);
  get(j, "nodes", g.nodes);
  get(j, "mpcc", g.mpcc);
  if (j.contains("rotor_inertia")) {
    COLLO_CHECK(j["rotor_inertia"].is_string(),
                "--tasks: '" << path << "': 'rotor_inertia' is " << j["rotor_inertia"].dump()
                             << " (expected \"reflected\" or \"printed\")");
    g.rotor_inertia = j["rotor_inertia"].get<std::string>();
  }
  if (j.contains("budgets")) {
    const json& b = j["budgets"];
    COLLO_CHECK(b.is_object(),
                "--tasks: '" << path << "': 'budgets' is " << b.dump() << " (expected an object)");
    for (const auto& [key, value] : b.items())
      COLLO_CHECK(budget_keys.count(key), "--tasks: '" << path << "' has the budget '" << key
                                                       << "' (expected " << list(budget_keys)
                                                       << ")");
    get(b, "order_max_iter", g.budgets.order_max_iterations);
    get(b, "homotopy", g.budgets.homotopy.bounds);
    get(b, "homotopy_step_iter", g.budgets.homotopy.step_max_iterations);
    get(b, "max_iter", g.budgets.max_iterations);
    get(b, "gait_nodes", g.budgets.gait_nodes);
    get(b, "seed_jitter", g.budgets.seed_jitter);
    get(b, "acceleration", g.budgets.acceleration);
    if (b.contains("order_cost")) {
      COLLO_CHECK(b["order_cost"].is_string(), "--tasks: '" << path << "': 'order_cost' is "
                                                            << b["order_cost"].dump()
                                                            << " (expected \"penalty\" or "
                                                               "\"penalty_and_torque\")");
      g.budgets.order_cost = cost_of(b["order_cost"].get<std::string>(), "--tasks: order_cost");
    }
  }
}

/// Reads a JSON task file into `g` (its keys replace the defaults; the command line's options,
/// applied after, replace its keys). Unknown keys and wrong types are refused by name.
inline void read_task_file(const std::string& path, SweepGrid& g) {
  // A readable regular file: a FIFO would block the read forever, a device feed it garbage.
  examples::check_input_file("--tasks", path);
  std::ifstream in(path);
  COLLO_CHECK(in.good(), "--tasks: cannot read '" << path << "' (expected a JSON task file)");
  read_task_json(in, path, g);
}

}  // namespace baleka::sweep
