// SPDX-License-Identifier: MIT
#pragma once
// A `baleka sweep`'s results file, OUT/results.jsonl (docs/sweep.md): the grid on its first
// line and one row per line, appended as each task ends (examples::JournalFile: flushed and
// fsynced, the directory locked): what a killed sweep resumes from. Here: which directories a
// sweep may use, and which lines are rows of this grid.

#include <filesystem>
#include <fstream>
#include <istream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "../../common/file_checks.hpp"
#include "../../common/journal_file.hpp"
#include "baleka_sweep_rows.hpp"

namespace baleka::sweep {

/// What a results file holds: the rows of its grid, the lines they came from (in the file's
/// order, a repeated index's first row only), and whether its last line was torn (no newline
/// after it: a kill during a write; dropped).
struct Journal {
  std::map<int, SweepRow> rows;
  std::vector<std::string> kept;
  bool torn = false;
};

/// Reads a results file (`in`; `path` names it in messages) written for `identity`: its first
/// line must be {"sweep": identity}; a torn last line is dropped (the header's too, when it is
/// whole but lacks its newline); any other line that is not a row of this grid is refused with
/// its line number. ResultsLog, and the fuzz target fuzz/sweep_journal.fuzz.cpp.
inline Journal read_journal(std::istream& in, const json& identity, const std::string& path) {
  const int count = static_cast<int>(identity.at("tasks").size());
  Journal journal;
  examples::JournalLines lines = examples::read_journal_lines(in);
  journal.torn = lines.torn;
  json head;
  try {
    head = json::parse(lines.header);
  } catch (const json::exception&) {
  }
  COLLO_CHECK(head.is_object() && head.contains("sweep") && head["sweep"].is_object() &&
                  head["sweep"].contains("tasks") && head["sweep"]["tasks"].is_array(),
              "'" << path
                  << "' does not start with a sweep's grid (expected the first line "
                     "{\"sweep\": ...} written by baleka sweep; --overwrite to start again)");
  COLLO_CHECK(head["sweep"] == identity,
              "'" << path << "' belongs to a different grid (its " << head["sweep"]["tasks"].size()
                  << " tasks, budgets " << head["sweep"].value("budgets", json()).dump()
                  << "; this sweep's " << count << " tasks, budgets " << identity["budgets"].dump()
                  << "): expected the same options or task file to resume, or --overwrite to "
                     "start again");
  for (auto& [number, text] : lines.lines) {
    const int line_number = number;
    std::string& line = text;
    // A whole line (with its newline) that is no row of this grid is not a kill's doing:
    // refused with its number, the file left as it is (before, it and every row after it were
    // dropped from the file).
    const auto corrupt = [&](const std::string& why) {
      throw collo::Error("'" + path + "' line " + std::to_string(line_number) +
                         " is not a row of this sweep (" + examples::printable(why) +
                         "): expected a row written by baleka sweep; repair or delete the line "
                         "to resume the other rows, or --overwrite to start again");
    };
    try {
      SweepRow r = row_of(json::parse(line));
      COLLO_CHECK(
          r.index >= 0 && r.index < count && task_json(r.task) == identity["tasks"][r.index],
          "'" << path << "' has a row for task " << r.index
              << " that is not this grid's (expected a file written by this sweep)");
      if (!journal.rows.count(r.index)) {
        journal.rows.emplace(r.index, std::move(r));
        journal.kept.push_back(std::move(line));
      }
    } catch (const json::exception& e) {
      corrupt(e.what());
    } catch (const collo::Error& e) {
      corrupt(e.what());
    }
  }
  return journal;
}

/// OUT/results.jsonl: line 1 {"sweep": identity}, then one row_json per line in the order the
/// tasks ended. Each append is written, flushed and fsynced before the next task's row, so a
/// kill loses at most the rows of the tasks running then (they run again on resume).
class ResultsLog {
 public:
  /// Opens (or creates) the log in `dir`, first locking it for the sweep's lifetime (`dir.lock`,
  /// collo::PathLock: a second sweep on the same --out is refused at once): the rows already
  /// there are read, a torn last line (a kill during a write) is dropped, and a file of another
  /// grid is refused.
  ResultsLog(const std::string& dir, const json& identity, bool overwrite)
      : file_(dir, "results.jsonl", "--out"), path_(file_.path()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec)) {
      COLLO_CHECK(fs::is_directory(dir, ec),
                  "--out '" << dir << "' is a file (expected a directory for the sweep)");
      // --overwrite deletes only what a sweep wrote, and only once the directory is known to be
      // a sweep's (its results.jsonl, or nothing but a sweep's files): before, it deleted the
      // files and then refused the directory, the rows lost.
      if (overwrite) {
        bool only_sweep_files = true;
        for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
          const std::string name = e.path().filename().string();
          only_sweep_files =
              only_sweep_files &&
              (name == "results.jsonl" || name == "sweep.csv" || name == "sweep.json" ||
               (name.size() > 4 && name.substr(name.size() - 4) == ".tmp"));
        }
        COLLO_CHECK(fs::exists(path_, ec) || only_sweep_files,
                    "--out '" << dir
                              << "' holds no results.jsonl and files a sweep does not write "
                                 "(expected a sweep's directory for --overwrite); nothing "
                                 "deleted");
        for (const char* f : {"results.jsonl", "sweep.csv", "sweep.json"})
          fs::remove(dir + "/" + f, ec);
      }
      const bool has_log = fs::exists(path_, ec);
      // A FIFO or a device would block the read below or feed it garbage.
      const fs::file_type log_type = fs::status(path_, ec).type();
      COLLO_CHECK(!has_log || log_type == fs::file_type::regular,
                  "--out: '" << path_ << "' is " << examples::file_kind(log_type)
                             << " (expected the regular file results.jsonl that baleka sweep "
                                "writes, or none)");
      const bool empty = fs::directory_iterator(dir, ec) == fs::directory_iterator();
      COLLO_CHECK(has_log || empty, "--out '"
                                        << dir
                                        << "' exists and holds no results.jsonl (expected a new or "
                                           "empty directory, or a sweep's directory to resume)");
    } else {
      fs::create_directories(dir, ec);
      COLLO_CHECK(!ec,
                  "--out: cannot create output directory '" << dir << "' (" << ec.message() << ")");
    }
    Journal journal;
    if (fs::exists(path_, ec)) {
      std::ifstream in(path_);
      journal = read_journal(in, identity, path_);
      resumed_ = journal.rows.size();
    }
    done_ = std::move(journal.rows);
    const std::vector<std::string>& kept = journal.kept;
    const bool torn = journal.torn;
    // A torn tail is cut off before anything is appended (the file is rewritten whole, without
    // it): an append after it would land on the same line and make it a corrupt line.
    if (torn || !fs::exists(path_, ec)) file_.rewrite(json{{"sweep", identity}}.dump(), kept);
    file_.open();
  }

  bool has(int index) const { return done_.count(index) > 0; }
  std::size_t resumed() const { return resumed_; }
  const std::map<int, SweepRow>& rows() const { return done_; }

  /// Appends a row, durably (write, fsync) before returning.
  void append(const SweepRow& r) {
    file_.append(row_json(r).dump());
    done_.emplace(r.index, r);
  }

  const std::string& path() const { return path_; }

 private:
  examples::JournalFile file_;  ///< first: its lock is taken before the directory is read
  std::string path_;
  std::map<int, SweepRow> done_;
  std::size_t resumed_ = 0;
};

}  // namespace baleka::sweep
