// SPDX-License-Identifier: MIT
#pragma once
// The sweep's readers with their properties (fuzz/sweep_readers.cpp): each returns when the
// text is accepted with every property holding, or refused with a collo::Error; anything else
// (another exception, a broken property, a crash) is a finding.
#include <string>

namespace collo_fuzz {

/// OUT/results.jsonl (baleka::sweep::read_journal) for a fixed 3-task grid.
void sweep_journal(const std::string& text);
/// A `baleka sweep --tasks` file (baleka::sweep::read_task_json), then its grid's checks.
void sweep_tasks(const std::string& text);

}  // namespace collo_fuzz
