// SPDX-License-Identifier: MIT
// collo::run_isolated: calls in child processes forked from one thread. The answers are those of
// ordinary solves, bit for bit and whatever the number at once; children run at once; a child
// that aborts, segfaults, exits, throws or hangs is recorded with its cause while the others
// complete; nothing is left behind (no zombie, no orphan); a fork beside other threads is refused.

#include <catch2/catch.hpp>
#include <chrono>
#include <collo/isolation/process_pool.hpp>
#include <collo/solvers/ipopt.hpp>
#include <collo/solvers/isolated.hpp>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../support/rest_to_rest.hpp"
#include "../support/test_policies.hpp"

using Catch::Matchers::Contains;

namespace {

using collo_test::rest_to_rest;

/// rest_to_rest(1) from the linear guess with every entry perturbed by up to 0.5 (seeded): the
/// solver takes a different path from each seed.
collo::Solution seeded_solve(std::uint64_t seed) {
  auto problem = rest_to_rest(1.0);
  const Eigen::VectorXd guess = collo::transcribe(problem).guess();
  std::vector<collo::PerturbRange> ranges;
  for (int i = 0; i < guess.size(); ++i) ranges.push_back({.index = i, .half_width = 0.5});
  problem.set_guess(collo::perturb(guess, ranges, seed));
  return collo::solve(problem, collo::IpoptOptions{});
}

/// True once `pid` is gone or a zombie of some other parent (it no longer runs).
bool not_running(int pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  if (!stat) return true;
  std::string line;
  std::getline(stat, line);
  const auto paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() &&
         (line[paren + 2] == 'Z' || line[paren + 2] == 'X');
}

bool no_children_left() {
  int status = 0;
  return ::waitpid(-1, &status, WNOHANG) == -1 && errno == ECHILD;
}

/// A result of our own, with its Codec: when the child ran (CLOCK_MONOTONIC is one clock for
/// every process) and what it computed.
struct Stamped {
  double start = 0, end = 0;
  double objective = 0;
};

double monotonic_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

template <>
struct collo::wire::Codec<Stamped> {
  static void write(Writer& w, const Stamped& s) {
    w.put(s.start);
    w.put(s.end);
    w.put(s.objective);
  }
  static void read(Reader& r, Stamped& s) {
    r.get(s.start);
    r.get(s.end);
    r.get(s.objective);
  }
};

TEST_CASE("run_isolated's answers are those of ordinary solves, bit for bit",
          "[solvers][isolated][pool]") {
  const auto results = collo::run_isolated(3, 7, {.parallel = 2}, [](int i, std::uint64_t) {
    return collo::solve(rest_to_rest(1.0 + i), collo::IpoptOptions{});
  });
  REQUIRE(results.size() == 3);
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i);
    const collo::Solution here = collo::solve(rest_to_rest(1.0 + i), collo::IpoptOptions{});
    REQUIRE(results[i].ok());
    CHECK(results[i].status == collo::IsolatedStatus::ok);
    CHECK(results[i].error.empty());
    CHECK(results[i].index == i);
    CHECK(results[i].seed == collo::restart_seed(7, i));
    CHECK(results[i].pid > 0);
    collo::Solution there = *results[i].value;
    CHECK(there.success());
    CHECK(there.solver_status == here.solver_status);
    CHECK(there.iterations == here.iterations);
    CHECK(std::memcmp(&there.objective, &here.objective, sizeof(double)) == 0);
    CHECK(there.primal == here.primal);
    CHECK(there.x == here.x);
    CHECK(there.t == here.t);
    CHECK(there.node == here.node);
    CHECK(there.evaluations.hessian_calls == here.evaluations.hessian_calls);
    // The point map crosses the pipe as data: handles read the same values on both sides.
    CHECK(there.values(collo::var::u(0)) == here.values(collo::var::u(0)));
    CHECK(there.values(collo::var::x(1)) == here.values(collo::var::x(1)));
    CHECK_THROWS_WITH(there.values(collo::var::u(3)), Contains("no variable u[3]"));
  }
  CHECK(no_children_left());
}

TEST_CASE("8 isolated restarts on 2 slots all complete, at most 2 at a time",
          "[solvers][isolated][pool]") {
  std::vector<int> done_order;
  const auto results = collo::run_isolated(
      8, 11, {.parallel = 2},
      [](int, std::uint64_t seed) {
        Stamped s;
        s.start = monotonic_now();
        s.objective = seeded_solve(seed).objective;
        s.end = monotonic_now();
        return s;
      },
      [&](const collo::IsolatedResult<Stamped>& r) { done_order.push_back(r.index); });
  REQUIRE(results.size() == 8);
  CHECK(done_order.size() == 8);  // on_done once per child
  for (int i = 0; i < 8; ++i) {
    CAPTURE(i);
    REQUIRE(results[i].ok());
    CHECK(results[i].value->objective == Approx(1.5).epsilon(1e-6));
    // No moment where three children were running.
    int overlapping = 0;
    for (int j = 0; j < 8; ++j)
      if (results[j].value && results[j].value->start <= results[i].value->start &&
          results[j].value->end > results[i].value->start)
        ++overlapping;
    CHECK(overlapping <= 2);
  }
  CHECK(no_children_left());
}

TEST_CASE("isolated children run at the same time", "[solvers][isolated][pool]") {
  // Child 0 waits for a byte that child 1 writes: only possible when both run at once.
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const auto results = collo::run_isolated(2, 1, {.parallel = 2}, [&](int i, std::uint64_t) {
    if (i == 1) return ::write(fds[1], "x", 1) == 1;
    pollfd p{fds[0], POLLIN, 0};
    return ::poll(&p, 1, 20000) == 1;
  });
  ::close(fds[0]);
  ::close(fds[1]);
  REQUIRE(results[0].ok());
  CHECK(*results[0].value);
}

TEST_CASE("a child that aborts, segfaults, exits, throws or hangs is recorded; the others complete",
          "[solvers][isolated][pool]") {
  const auto results = collo::run_isolated(
      7, 3, {.parallel = 3, .wall_seconds = 1.5}, [](int i, std::uint64_t seed) {
        switch (i) {
          case 1:
            std::abort();
          case 2:
            std::raise(SIGSEGV);  // the child has the default action (Catch2's handler is reset)
            break;
          case 3:
            ::_exit(3);
          case 4:
            throw collo::Error("restart 4 diverged");
          case 5:
            std::this_thread::sleep_for(std::chrono::seconds(120));
            break;
        }
        return seeded_solve(seed);
      });
  REQUIRE(results.size() == 7);
  for (int i : {0, 6}) {
    CAPTURE(i);
    REQUIRE(results[i].ok());
    CHECK(results[i].value->success());
  }
  CHECK(results[1].status == collo::IsolatedStatus::signaled);
  CHECK(results[1].signal == SIGABRT);
  CHECK_THAT(results[1].error, Contains("signal 6 (SIGABRT)"));
  CHECK(results[2].status == collo::IsolatedStatus::signaled);
  CHECK(results[2].signal == SIGSEGV);
  CHECK_THAT(results[2].error, Contains("(SIGSEGV)"));
  CHECK(results[3].status == collo::IsolatedStatus::exited);
  CHECK(results[3].exit_code == 3);
  CHECK_THAT(results[3].error, Contains("exited with code 3 before sending its result"));
  CHECK(results[4].status == collo::IsolatedStatus::exception);
  CHECK(results[4].error == "restart 4 diverged");
  CHECK(results[5].status == collo::IsolatedStatus::timed_out);
  CHECK(results[5].signal == SIGKILL);
  CHECK_THAT(results[5].error, Contains("wall-clock limit of 1.5 s"));
  CHECK(results[5].wall_seconds >= 1.5);
  for (int i = 1; i <= 5; ++i) {
    CAPTURE(i);
    CHECK_FALSE(results[i].ok());
    CHECK_THAT(results[i].error, Contains("index " + std::to_string(i)) || Contains("diverged"));
  }
  // Every child was reaped, and none runs on.
  CHECK(no_children_left());
  for (const auto& r : results) CHECK(not_running(r.pid));
}

TEST_CASE("a child killed past its limit takes its own children with it (no orphans)",
          "[solvers][isolated][pool]") {
  // The child starts a grandchild (a nested run_isolated) that reports its pid and hangs; the
  // child waits for it, so both hang, and the child is killed at the limit.
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const auto results = collo::run_isolated(1, 1, {.wall_seconds = 1.0}, [&](int, std::uint64_t) {
    return collo::run_isolated(1, 1, {},
                               [&](int, std::uint64_t) {
                                 const int pid = ::getpid();
                                 (void)!::write(fds[1], &pid, sizeof pid);
                                 std::this_thread::sleep_for(std::chrono::seconds(120));
                                 return 0;
                               })
        .front()
        .ok();
  });
  ::close(fds[1]);
  int grandchild = 0;
  REQUIRE(::read(fds[0], &grandchild, sizeof grandchild) == sizeof grandchild);
  ::close(fds[0]);
  CHECK(results[0].status == collo::IsolatedStatus::timed_out);
  // The grandchild gets SIGKILL as its parent dies (PR_SET_PDEATHSIG); it is then reaped by
  // init, which may take a moment: wait for it to stop running (up to 10 s, not a speed test).
  bool gone = false;
  for (int k = 0; k < 1000 && !gone; ++k) {
    gone = not_running(grandchild);
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(gone);
  CHECK(no_children_left());
}

TEST_CASE("a large result never blocks its child", "[solvers][isolated][pool]") {
  // 16 MB each, far past a pipe's buffer: the parent must read while the children write.
  const auto results = collo::run_isolated(3, 1, {.parallel = 3}, [](int i, std::uint64_t) {
    return Eigen::VectorXd(Eigen::VectorXd::LinSpaced(2'000'000, i, i + 1.0));
  });
  for (int i = 0; i < 3; ++i) {
    REQUIRE(results[i].ok());
    CHECK(*results[i].value == Eigen::VectorXd::LinSpaced(2'000'000, i, i + 1.0));
  }
}

TEST_CASE("isolated restarts are bitwise identical with 1, 2 or 3 at once",
          "[solvers][isolated][pool]") {
  const auto run = [](int parallel) {
    return collo::run_isolated(5, 2024, {.parallel = parallel},
                               [](int, std::uint64_t seed) { return seeded_solve(seed); });
  };
  const auto one = run(1), two = run(2), three = run(3);
  for (int i = 0; i < 5; ++i) {
    CAPTURE(i);
    REQUIRE(one[i].ok());
    REQUIRE(two[i].ok());
    REQUIRE(three[i].ok());
    const collo::Solution& a = *one[i].value;
    CHECK(a.success());
    for (const collo::Solution* b : {&*two[i].value, &*three[i].value}) {
      CHECK(std::memcmp(&a.objective, &b->objective, sizeof(double)) == 0);
      CHECK(a.primal == b->primal);
      CHECK(a.iterations == b->iterations);
    }
    // And those of the same solve in this process.
    const collo::Solution here = seeded_solve(one[i].seed);
    CHECK(std::memcmp(&a.objective, &here.objective, sizeof(double)) == 0);
    CHECK(a.primal == here.primal);
  }
  // Different seeds took different paths (the perturbation matters).
  CHECK(one[0].value->primal != one[1].value->primal);
}

TEST_CASE("a fork beside other threads is refused, naming the fix", "[solvers][isolated][pool]") {
  std::mutex m;
  std::condition_variable cv;
  bool release = false;
  std::thread other([&] {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return release; });
  });
  const auto f = [](int, std::uint64_t) { return 1; };
  CHECK(collo::process_thread_count() >= 2);
  CHECK_THROWS_AS(collo::run_isolated(2, 1, {.parallel = 2}, f), collo::Error);
  CHECK_THROWS_WITH(collo::run_isolated(2, 1, {.parallel = 2}, f),
                    Contains("collo::run_isolated forks, but this process has") &&
                        Contains("threads (expected 1") && Contains("run_isolated's `parallel`"));
  CHECK_THROWS_WITH(collo::solve_isolated(rest_to_rest(1.0), collo::IpoptOptions{}),
                    Contains("forks, but this process has") && Contains("process_pool.test.cpp"));
  {
    std::lock_guard lock(m);
    release = true;
  }
  cv.notify_all();
  other.join();
  // Alone again: allowed.
  CHECK(collo::process_thread_count() == 1);
  const auto results = collo::run_isolated(2, 1, {.parallel = 2}, f);
  CHECK(results[1].ok());
}

TEST_CASE("run_isolated refuses bad counts and limits", "[solvers][isolated][pool]") {
  const auto f = [](int, std::uint64_t) { return 1; };
  CHECK(collo::run_isolated(0, 1, {}, f).empty());
  CHECK_THROWS_WITH(collo::run_isolated(-1, 1, {}, f), Contains("isolated call count is -1"));
  CHECK_THROWS_WITH(collo::run_isolated(1, 1, {.wall_seconds = 0}, f),
                    Contains("wall-clock limit is 0 s (expected > 0"));
  CHECK_THROWS_WITH(collo::run_isolated(1, 1, {.wall_seconds = std::nan("")}, f),
                    Contains("wall-clock limit is nan s"));
}

namespace {
[[noreturn]] void exit_42(int) { ::_exit(42); }
}  // namespace

TEST_CASE("a child's crash handlers are the default ones unless kept",
          "[solvers][isolated][pool]") {
  // This process's SIGABRT handler (here one that exits with 42; under Catch2, its reporter).
  struct sigaction mine {
  }, previous{};
  mine.sa_handler = exit_42;
  sigemptyset(&mine.sa_mask);
  REQUIRE(::sigaction(SIGABRT, &mine, &previous) == 0);
  const auto aborting = [](int, std::uint64_t) -> int { std::abort(); };
  const auto reset = collo::run_isolated(1, 1, {}, aborting);
  const auto kept = collo::run_isolated(1, 1, {.keep_crash_handlers = true}, aborting);
  ::sigaction(SIGABRT, &previous, nullptr);
  CHECK(reset[0].status == collo::IsolatedStatus::signaled);
  CHECK(reset[0].signal == SIGABRT);
  CHECK(kept[0].status == collo::IsolatedStatus::exited);
  CHECK(kept[0].exit_code == 42);
}

TEST_CASE("a thread started between forks stops the pool, and its children are reaped",
          "[solvers][isolated][pool]") {
  // on_done starts a thread after the first child ends: the next fork is refused (collo::Error)
  // and the child still running is killed and reaped before the error leaves run_isolated.
  std::mutex m;
  std::condition_variable cv;
  bool release = false;
  std::optional<std::thread> other;
  const auto f = [](int i, std::uint64_t) {
    if (i == 1) std::this_thread::sleep_for(std::chrono::seconds(120));
    return i;
  };
  CHECK_THROWS_WITH(collo::run_isolated(3, 1, {.parallel = 2}, f,
                                        [&](const collo::IsolatedResult<int>&) {
                                          if (!other)
                                            other.emplace([&] {
                                              std::unique_lock lock(m);
                                              cv.wait(lock, [&] { return release; });
                                            });
                                        }),
                    Contains("threads (expected 1"));
  {
    std::lock_guard lock(m);
    release = true;
  }
  cv.notify_all();
  other->join();
  CHECK(no_children_left());
}
