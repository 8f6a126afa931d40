// SPDX-License-Identifier: MIT
// The programs' boundary (examples::guarded_main, examples/common/example_cli.hpp; issue 32):
// every exception type ends as one line on stderr and exit 2 (bad input) or 1 (solver or system
// failure), and a std::terminate as one line and exit 1, never an abort.

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <functional>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include "../../examples/common/example_cli.hpp"

using Catch::Contains;

namespace {
/// guarded_main(body)'s exit code and what it printed on std::cerr; the terminate handler it
/// installs is put back afterwards (Catch2's own).
std::pair<int, std::string> guarded(const std::function<int()>& body) {
  std::ostringstream err;
  std::streambuf* const old = std::cerr.rdbuf(err.rdbuf());
  const std::terminate_handler handler = std::get_terminate();
  const int code = examples::guarded_main(body);
  std::set_terminate(handler);
  std::cerr.rdbuf(old);
  return {code, err.str()};
}
template <class E>
std::function<int()> throws(E e) {
  return [e]() -> int { throw e; };
}
}  // namespace

TEST_CASE("guarded_main: every exception type is one line and exit 2 or 1", "[parsers]") {
  namespace fs = std::filesystem;
  struct Case {
    const char* what;
    std::function<int()> body;
    int code;
    const char* words;
  };
  const auto json_parse = []() -> int { return nlohmann::json::parse("nope").size(); };
  const auto json_type = []() -> int {
    const nlohmann::json j = 5;
    return j.at("sweep").get<int>();
  };
  const std::vector<Case> cases = {
      {"collo::Error", throws(collo::Error("--speed is 9 m/s")), 2, "error: --speed is 9 m/s"},
      {"CLI11", throws(CLI::ValidationError("--nodes", "'010' has a leading zero")), 2,
       "--nodes: '010' has a leading zero"},
      {"json parse", json_parse, 2, "not the JSON expected: [json.exception.parse_error"},
      {"json type", json_type, 2, "not the JSON expected: [json.exception.type_error"},
      {"path too long",
       throws(fs::filesystem_error("status", fs::path("/tmp/aaaa"),
                                   std::make_error_code(std::errc::filename_too_long))),
       2, "'/tmp/aaaa'"},
      {"symlink loop",
       throws(fs::filesystem_error("status", fs::path("/tmp/loop"),
                                   std::make_error_code(std::errc::too_many_symbolic_link_levels))),
       2, "'/tmp/loop'"},
      {"I/O error",
       throws(fs::filesystem_error("write", fs::path("/tmp/x"),
                                   std::make_error_code(std::errc::io_error))),
       1, "'/tmp/x'"},
      {"bad_alloc", throws(std::bad_alloc()), 1, "out of memory (std::bad_alloc)"},
      // A machine's limit (resource_limits.hpp): its own words, not "internal error".
      {"ResourceError", throws(examples::ResourceError("the address-space limit is 195 MiB")), 1,
       "error: the address-space limit is 195 MiB\n"},
      {"invalid_argument", throws(std::invalid_argument("stoi")), 2, "error: stoi"},
      {"out_of_range", throws(std::out_of_range("vector::at")), 2, "error: vector::at"},
      {"runtime_error", throws(std::runtime_error("boom")), 1, "internal error: boom"},
      {"an int", throws(42), 1, "an exception of an unknown type"},
      {"a control character", throws(std::runtime_error("a\nb\x1b[2J")), 1, "a\\x0ab\\x1b[2J"},
      {"no exception", [] { return 0; }, 0, ""},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    const auto [code, err] = guarded(c.body);
    CHECK(code == c.code);
    CHECK_THAT(err, Contains(c.words));
    if (!err.empty()) {
      CHECK(err.find('\n') == err.size() - 1);  // one line
    }
  }
}

TEST_CASE("guarded_main: a std::terminate ends with one line and exit 1, not SIGABRT",
          "[parsers]") {
  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {  // the child: an exception escapes a thread
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    examples::guarded_main([]() -> int {
      std::thread t([] { throw std::runtime_error("from a thread"); });
      t.join();
      return 0;
    });
    std::_Exit(99);  // not reached
  }
  ::close(pipe_fds[1]);
  std::string err;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) err.append(buffer, n);
  ::close(pipe_fds[0]);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK_FALSE(WIFSIGNALED(status));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  CHECK_THAT(err, Contains("error: uncaught exception: from a thread"));
}
