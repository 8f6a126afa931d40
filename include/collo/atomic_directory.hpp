// SPDX-License-Identifier: MIT
#pragma once
// An output directory that is complete or absent, whatever happens to the process writing it
// (an exception, a failed solve, SIGKILL): its files are written under a staging name and the
// whole directory is moved into place by commit(), in one rename.
//
//   collo::AtomicDirectory out("runs/1.5", /*overwrite=*/false);
//   collo::write_atomically(out.file("summary.json"), ...);  // runs/1.5.partial/1.5/summary.json
//   out.commit();                                            // now runs/1.5/, all of it
//
// The staging directory is `<path>.partial/<name>`: it already has the final base name, so
// anything that records the directory's name (a plot's title) records the right one. A
// directory left behind by a run that was killed is removed by the next run to the same path.
// With `overwrite`, an existing directory is swapped for the new one in one step
// (renameat2 RENAME_EXCHANGE on Linux): a kill at any moment leaves the old one or the new one.
//
// One run per path at a time: the constructor takes an exclusive lock on the path
// (collo::PathLock, `<path>.lock` beside it, held until the destructor) before it touches any
// staging, so a second run to the same path is refused at once instead of removing the first's
// staging. Complete after a process kill, not after a power loss (nothing is fsync'ed).

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <source_location>
#include <string>
#include <system_error>

#include "collo/directory_lock.hpp"
#include "collo/error.hpp"

#if defined(__linux__)
#include <fcntl.h>  // AT_FDCWD
#endif

namespace collo {

/// An output directory staged under a temporary name and moved into place in one rename,
/// so that a run's outputs are complete or absent after a kill (see the opening comment).
class AtomicDirectory {
 public:
  /// Refuses an existing `path` unless `overwrite`, and a path another run holds (its lock,
  /// named `option` in the message); creates the parent directories and a fresh staging
  /// directory (removing one a killed run left).
  AtomicDirectory(std::string path, bool overwrite,
                  std::source_location where = std::source_location::current(),
                  const std::string& option = "output directory")
      : overwrite_(overwrite), where_(where) {
    namespace fs = std::filesystem;
    COLLO_CHECK_AT(where, !path.empty(), "output directory is empty (expected a path)");
    while (path.size() > 1 && path.back() == '/') path.pop_back();
    path_ = path;
    COLLO_CHECK_AT(where, overwrite_ || !fs::exists(path_),
                   "output directory '" << path_
                                        << "' exists (expected a new path, or --overwrite to "
                                           "replace it)");
    COLLO_CHECK_AT(where, !fs::exists(path_) || fs::is_directory(path_),
                   "output directory '" << path_ << "' is a file (expected a directory)");
    // Before any staging is touched: a second run must not remove the first's.
    lock_.emplace(path_, option, where);
    const fs::path target = fs::absolute(path_);
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    wrapper_ = target.parent_path() / (target.filename().string() + ".partial");
    staging_ = (wrapper_ / target.filename()).string();
    fs::remove_all(wrapper_, ec);
    ec.clear();
    fs::create_directories(staging_, ec);
    COLLO_CHECK_AT(where, !ec && fs::is_directory(staging_),
                   "cannot create output directory '" << staging_ << "': " << ec.message());
  }
  ~AtomicDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(wrapper_, ec);  // after commit(), what is left of the old one
  }
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  /// Where to write `name` (inside the staging directory).
  std::string file(const std::string& name) const { return staging_ + "/" + name; }
  /// The staging directory itself, for programs that write a directory's contents.
  const std::string& staging() const { return staging_; }
  /// The final path.
  const std::string& path() const { return path_; }
  /// True once commit() has moved the staged directory into place.
  bool committed() const { return committed_; }

  /// Moves the staging directory to the final path: a new path in one rename, an existing
  /// directory (with overwrite) swapped for it in one exchange and then removed.
  void commit() {
    namespace fs = std::filesystem;
    COLLO_CHECK_AT(where_, !committed_, "output directory '" << path_ << "' committed twice");
    const bool replace = fs::exists(path_);
    COLLO_CHECK_AT(where_, !replace || overwrite_,
                   "output directory '" << path_ << "' appeared during the run");
    if (!replace) {
      move(staging_, path_);
    } else if (!exchange(staging_, path_)) {
      // No atomic exchange here: the old directory moves aside first (a kill between the two
      // renames leaves no directory at `path`, and the old one under the .partial name).
      const std::string old = (wrapper_ / "old").string();
      move(path_, old);
      move(staging_, path_);
    }
    committed_ = true;
    std::error_code ec;
    fs::remove_all(wrapper_, ec);  // the old directory, if any, and the wrapper
  }

 private:
  void move(const std::string& from, const std::string& to) const {
    std::error_code ec;
    std::filesystem::rename(from, to, ec);
    COLLO_CHECK_AT(where_, !ec, "cannot move '" << from << "' to '" << to << "': " << ec.message());
  }
  /// Swaps two existing paths atomically; false where the system cannot.
  static bool exchange(const std::string& a, const std::string& b) {
#if defined(__linux__) && defined(RENAME_EXCHANGE)
    return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
#else
    (void)a;
    (void)b;
    return false;
#endif
  }

  std::string path_, staging_;
  std::filesystem::path wrapper_;
  bool overwrite_ = false;
  bool committed_ = false;
  std::source_location where_;
  std::optional<PathLock> lock_;  ///< released last, after the destructor's cleanup
};

}  // namespace collo
