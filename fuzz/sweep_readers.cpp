// SPDX-License-Identifier: MIT
// The sweep's two readers under the fuzzers (fuzz/sweep_journal.fuzz.cpp,
// fuzz/sweep_tasks.fuzz.cpp), compiled once: they include the Baleka headers, whose parse is
// most of the fuzz build's time, so both targets link this one object.
#include <baleka_sweep.hpp>
#include <set>
#include <sstream>

#include "fuzz_support.hpp"
#include "sweep_readers.hpp"

namespace {

/// The grid of the seed corpus (fuzz/corpus/sweep_journal): 3 tasks, made by
///   baleka sweep --speeds 1.5 --setups 0,1 --seeds 0,1 --nodes 10 --gait-nodes 10
///     --order-max-iter 30 --homotopy-step-iter 10 --max-iter 40 --no-acceleration --out DIR
const nlohmann::json& identity() {
  static const nlohmann::json id = [] {
    baleka::sweep::SweepGrid g;
    g.speeds = {1.5};
    g.setups = {0, 1};
    g.seeds = {0, 1};
    g.nodes = {10};
    g.budgets.gait_nodes = 10;
    g.budgets.order_max_iterations = 30;
    g.budgets.homotopy.step_max_iterations = 10;
    g.budgets.max_iterations = 40;
    g.budgets.acceleration = false;
    g.check();
    return baleka::sweep::grid_identity(g);
  }();
  return id;
}

}  // namespace

void collo_fuzz::sweep_journal(const std::string& text) {
  collo_fuzz::refuse_only_with_collo_error(text, [](const std::string& t) {
    std::istringstream in(t);
    const baleka::sweep::Journal j = baleka::sweep::read_journal(in, identity(), "fuzz.jsonl");
    const int count = static_cast<int>(identity()["tasks"].size());
    collo_fuzz::require(j.kept.size() == j.rows.size());
    for (const auto& [index, row] : j.rows)
      collo_fuzz::require(index >= 0 && index < count && row.index == index);
    // Torn exactly when the text does not end with a newline: nothing is ever appended to a
    // line without its newline.
    collo_fuzz::require(j.torn == (t.empty() || t.back() != '\n'));
    // The repaired file (what ResultsLog rewrites before appending) reads back whole, with
    // the same rows.
    std::string repaired = nlohmann::json{{"sweep", identity()}}.dump() + "\n";
    for (const std::string& line : j.kept) repaired += line + "\n";
    std::istringstream again(repaired);
    const baleka::sweep::Journal k = baleka::sweep::read_journal(again, identity(), "again");
    collo_fuzz::require(!k.torn && k.kept == j.kept && k.rows.size() == j.rows.size());
  });
}

void collo_fuzz::sweep_tasks(const std::string& text) {
  collo_fuzz::refuse_only_with_collo_error(text, [](const std::string& t) {
    std::istringstream in(t);
    baleka::sweep::SweepGrid g;
    baleka::sweep::read_task_json(in, "fuzz.json", g);
    g.check();  // a collo::Error here is a refusal too
    // Accepted: the grid expands (bounded here so that one input stays quick).
    const std::size_t axes = g.speeds.size() * std::max<std::size_t>(g.setups.size(), 5) *
                             g.seeds.size() * g.integrators.size() * g.nodes.size() * g.mpcc.size();
    if (axes > 20000) return;
    const std::vector<baleka::StudyTask> tasks = g.tasks();
    const nlohmann::json id = baleka::sweep::grid_identity(g);
    collo_fuzz::require(!tasks.empty() && id["tasks"].size() == tasks.size());
    // Every task round-trips through the journal's JSON unchanged.
    for (const baleka::StudyTask& task : tasks) {
      const nlohmann::json j = baleka::sweep::task_json(task);
      collo_fuzz::require(baleka::sweep::task_json(baleka::sweep::task_of(j)) == j);
    }
    collo_fuzz::require(baleka::sweep::budgets_json(baleka::sweep::budgets_of(id["budgets"])) ==
                        id["budgets"]);
  });
}
