// SPDX-License-Identifier: MIT
// Outputs that are complete or absent: a file written under a temporary name and renamed, and a
// directory staged and moved into place (or swapped for the old one) in one step.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <collo/atomic_directory.hpp>
#include <collo/atomic_file.hpp>
#include <collo/directory_lock.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fs = std::filesystem;

namespace {

/// A fresh, empty directory under the system's temporary directory, removed at the end.
struct Scratch {
  fs::path root;
  Scratch() {
    root = fs::temp_directory_path() /
           ("collo-atomic-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST_CASE("write_atomically leaves the whole file or none", "[files]") {
  Scratch s;
  const std::string path = (s.root / "a.txt").string();
  collo::write_atomically(path, [](std::ostream& out) { out << "complete\n"; });
  CHECK(slurp(path) == "complete\n");
  CHECK_FALSE(fs::exists(path + ".tmp"));

  // A writer that throws halfway: the old file stays as it was, no temporary is left.
  CHECK_THROWS_WITH(collo::write_atomically(path,
                                            [](std::ostream& out) {
                                              out << "half";
                                              throw collo::Error("writer failed");
                                            }),
                    "writer failed");
  CHECK(slurp(path) == "complete\n");
  CHECK_FALSE(fs::exists(path + ".tmp"));

  // A stale temporary from a killed run is overwritten, not appended to.
  put(path + ".tmp", "stale stale stale stale\n");
  collo::write_atomically(path, [](std::ostream& out) { out << "new\n"; });
  CHECK(slurp(path) == "new\n");
  CHECK_FALSE(fs::exists(path + ".tmp"));

  CHECK_THROWS_WITH(
      collo::write_atomically((s.root / "missing" / "b.txt").string(), [](std::ostream&) {}),
      Catch::Contains("cannot open") && Catch::Contains("missing/b.txt.tmp"));
}

TEST_CASE("an AtomicDirectory appears whole at commit, and not at all without it", "[files]") {
  Scratch s;
  const fs::path out = s.root / "run";
  {
    collo::AtomicDirectory dir(out.string(), false);
    CHECK(fs::path(dir.staging()).filename() == "run");  // the final name, for what records it
    CHECK(fs::path(dir.staging()).parent_path() == s.root / "run.partial");
    put(dir.file("a.csv"), "1\n");
    CHECK_FALSE(fs::exists(out));  // nothing at the final path before commit()
  }
  // Destroyed without commit(): no directory, no staging.
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(s.root / "run.partial"));

  {
    collo::AtomicDirectory dir(out.string(), false);
    put(dir.file("a.csv"), "1\n");
    fs::create_directories(dir.file("plots"));
    put(dir.file("plots/p.svg"), "<svg/>");
    dir.commit();
    CHECK(dir.committed());
  }
  CHECK(slurp(out / "a.csv") == "1\n");
  CHECK(slurp(out / "plots" / "p.svg") == "<svg/>");
  CHECK_FALSE(fs::exists(s.root / "run.partial"));
}

TEST_CASE("an AtomicDirectory with overwrite swaps the old directory for the new one", "[files]") {
  Scratch s;
  const fs::path out = s.root / "run";
  fs::create_directories(out);
  put(out / "old-only.csv", "old\n");
  put(out / "a.csv", "old\n");
  {
    collo::AtomicDirectory dir(out.string(), true);
    put(dir.file("a.csv"), "new\n");
    // Until commit() the old directory is untouched.
    CHECK(slurp(out / "a.csv") == "old\n");
    dir.commit();
  }
  CHECK(slurp(out / "a.csv") == "new\n");
  CHECK_FALSE(fs::exists(out / "old-only.csv"));  // replaced whole, not merged
  CHECK_FALSE(fs::exists(s.root / "run.partial"));

  // Without commit() the old directory survives as it was.
  {
    collo::AtomicDirectory dir(out.string(), true);
    put(dir.file("a.csv"), "newer\n");
  }
  CHECK(slurp(out / "a.csv") == "new\n");
}

TEST_CASE("an AtomicDirectory clears the staging a killed run left", "[files]") {
  Scratch s;
  const fs::path out = s.root / "run";
  fs::create_directories(s.root / "run.partial" / "run");
  put(s.root / "run.partial" / "run" / "stale.csv", "from a killed run\n");
  put(s.root / "run.partial" / "run" / "summary.json.tmp", "{\"torn");
  collo::AtomicDirectory dir(out.string(), false);
  put(dir.file("a.csv"), "1\n");
  dir.commit();
  CHECK(fs::exists(out / "a.csv"));
  CHECK_FALSE(fs::exists(out / "stale.csv"));
  CHECK_FALSE(fs::exists(out / "summary.json.tmp"));
}

TEST_CASE("an AtomicDirectory refuses a path it must not replace", "[files]") {
  Scratch s;
  const fs::path out = s.root / "run";
  fs::create_directories(out);
  CHECK_THROWS_WITH(
      collo::AtomicDirectory(out.string(), false),
      Catch::Contains("'" + out.string() + "' exists") && Catch::Contains("--overwrite"));
  put(s.root / "file", "x");
  CHECK_THROWS_WITH(collo::AtomicDirectory((s.root / "file").string(), true),
                    Catch::Contains("is a file (expected a directory)"));
  CHECK_THROWS_WITH(collo::AtomicDirectory("", false), Catch::Contains("expected a path"));

  // A directory that appears at the path during the run is not replaced without overwrite.
  const fs::path late = s.root / "late";
  collo::AtomicDirectory dir(late.string(), false);
  fs::create_directories(late);
  put(late / "theirs.csv", "theirs\n");
  CHECK_THROWS_WITH(dir.commit(), Catch::Contains("appeared during the run"));
  CHECK(slurp(late / "theirs.csv") == "theirs\n");
}

namespace {

/// In a forked child: 0 if it can take the lock on `path`, 3 if refused with a message naming
/// the holder's pid `holder` and the lock file, 4 refused otherwise.
int child_lock_outcome(const std::string& path, pid_t holder) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 0;
    try {
      collo::PathLock lock(path, "--out");
    } catch (const collo::Error& e) {
      const std::string m = e.what();
      const bool named = m.find("--out '" + path + "' is in use") != std::string::npos &&
                         m.find("(pid " + std::to_string(holder) + ")") != std::string::npos &&
                         m.find(path + ".lock") != std::string::npos;
      code = named ? 3 : 4;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

}  // namespace

TEST_CASE("a PathLock refuses a second holder at once and names the first", "[files]") {
  Scratch s;
  const std::string path = (s.root / "run").string();
  {
    collo::PathLock lock(path, "--out");
    CHECK(lock.lock_file() == path + ".lock");
    CHECK(slurp(path + ".lock") == std::to_string(::getpid()) + "\n");
    // Another process, and another open file in this one: both refused.
    CHECK(child_lock_outcome(path, ::getpid()) == 3);
    CHECK_THROWS_WITH(
        collo::PathLock(path, "--out"),
        Catch::Contains("is in use: another run (pid " + std::to_string(::getpid()) + ")"));
    // An AtomicDirectory on the locked path is refused before it touches any staging.
    fs::create_directories(path + ".partial/run");
    put(path + ".partial/run/theirs.csv", "theirs\n");
    CHECK_THROWS_WITH(collo::AtomicDirectory(path, false), Catch::Contains("is in use"));
    CHECK(slurp(path + ".partial/run/theirs.csv") == "theirs\n");
    fs::remove_all(path + ".partial");
  }
  // Released: the file is gone and the next one takes it.
  CHECK_FALSE(fs::exists(path + ".lock"));
  CHECK(child_lock_outcome(path, 0) == 0);
}

TEST_CASE("a PathLock of a killed process does not block the next run", "[files]") {
  Scratch s;
  const std::string path = (s.root / "run").string();
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t holder = ::fork();
  if (holder == 0) {
    collo::PathLock lock(path, "--out");
    (void)!::write(ready[1], "x", 1);
    ::pause();  // until SIGKILL
    ::_exit(0);
  }
  char byte = 0;
  REQUIRE(::read(ready[0], &byte, 1) == 1);
  CHECK(child_lock_outcome(path, holder) == 3);  // held: refused, the holder's pid named
  ::kill(holder, SIGKILL);
  ::waitpid(holder, nullptr, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  // The killed run left its lock file, but the kernel dropped the lock with the process.
  CHECK(fs::exists(path + ".lock"));
  CHECK(child_lock_outcome(path, 0) == 0);
  collo::AtomicDirectory dir(path, false);
  put(dir.file("a.csv"), "a\n");
  dir.commit();
  CHECK(slurp(fs::path(path) / "a.csv") == "a\n");
}
