// SPDX-License-Identifier: MIT
#pragma once
// Calls in child processes, several at once, forked from the one calling thread: for solves
// that cannot share a process (Ipopt's MUMPS keeps global state), and so that a solve that
// crashes or hangs takes nothing else down.
//
//   auto results = collo::run_isolated(8, /*base_seed=*/42, {.parallel = 2, .wall_seconds = 60},
//                                      [&](int restart, std::uint64_t seed) {
//                                        return collo::solve(make_problem(seed), options);
//                                      });
//   for (const auto& r : results)
//     if (!r.ok()) std::cerr << "restart " << r.index << ": " << r.error << '\n';
//
// f(index, restart_seed(base_seed, index)) runs in a child forked from this thread; its result
// comes back through a pipe (isolation/wire.hpp: any type with a wire::Codec, e.g. Solution).
// The parent keeps up to `parallel` children alive and waits on their pipes with poll(),
// reading whatever arrives (so a large result never blocks its child); it kills a child that
// runs past `wall_seconds` (SIGKILL) and records each failure's cause (an exception's message,
// a signal, an exit code, the limit) in that index's result while the others go on. Results
// are in index order whatever the timing, and every child is reaped before run_isolated
// returns or throws (no zombies; on Linux a child also dies with its parent).
//
// WARNINGS
// 1. The process must have a single thread (isolation/single_thread.hpp): run_isolated throws
//    collo::Error otherwise, before forking. Do not call it from run_restarts' threads.
// 2. The child is a copy of this process at the fork and ends with _exit: its changes to memory,
//    its atexit handlers and its unflushed stdio never reach the parent (this process's stdio is
//    flushed before each fork, so nothing is printed twice). Only f's return value comes back.
// 3. POSIX only. Elsewhere the calls run one after the other in this process, with exceptions
//    recorded and no wall-clock limit.
// 4. A limit that fires makes the result depend on the machine's speed and load: a run is
//    reproducible only while no limit fires (docs/reliability-isolation.md).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <source_location>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "collo/error.hpp"
#include "collo/isolation/single_thread.hpp"
#include "collo/isolation/wire.hpp"
#include "collo/multistart.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#define COLLO_HAS_FORK 1
#endif
#if defined(__linux__)
#include <sys/prctl.h>
#endif

namespace collo {

/// How run_isolated runs its children.
struct IsolationOptions {
  /// Children alive at once (<= 0: std::thread::hardware_concurrency()).
  int parallel = 1;
  /// Each child's wall-clock limit [s], from its fork; past it the child is killed (SIGKILL) and
  /// its result records the limit. Infinite: no limit.
  double wall_seconds = std::numeric_limits<double>::infinity();
  /// false: a child resets SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT to their default action,
  /// so that a crash ends it at once and is recorded as that signal (the parent's handlers, a
  /// test framework's or a crash reporter's, were written for the parent: Catch2's would print
  /// the parent's test report from the child). true keeps them, e.g. for AddressSanitizer's
  /// report of a child's crash (it then exits with code 1 instead).
  bool keep_crash_handlers = false;
};

/// How a child ended.
enum class IsolatedStatus {
  ok,           ///< it sent its result
  exception,    ///< f threw; `error` is the exception's message
  signaled,     ///< a signal killed it (SIGSEGV, SIGABRT, ...); `signal` says which
  exited,       ///< it exited (exit(), a failed check) before sending its result; `exit_code`
  timed_out,    ///< it ran past IsolationOptions::wall_seconds and was killed
  incomplete,   ///< it exited normally but its message was cut short or corrupt
  not_started,  ///< fork() failed
};

inline const char* to_string(IsolatedStatus s) {
  switch (s) {
    case IsolatedStatus::ok:
      return "ok";
    case IsolatedStatus::exception:
      return "exception";
    case IsolatedStatus::signaled:
      return "signaled";
    case IsolatedStatus::exited:
      return "exited";
    case IsolatedStatus::timed_out:
      return "timed_out";
    case IsolatedStatus::incomplete:
      return "incomplete";
    case IsolatedStatus::not_started:
      return "not_started";
  }
  return "unknown";
}

/// What one child gave.
template <class R>
struct IsolatedResult {
  int index = 0;           ///< the call's index
  std::uint64_t seed = 0;  ///< restart_seed(base_seed, index)
  int pid = -1;            ///< the child's process id (-1 if it was not started)
  std::optional<R> value;  ///< f's result; empty when the child failed
  IsolatedStatus status = IsolatedStatus::ok;  ///< how the child ended
  std::string error;                           ///< the cause in words (empty when ok)
  int signal = 0;           ///< the signal that ended the child (signaled; timed_out: SIGKILL)
  int exit_code = 0;        ///< its exit code (exited)
  double wall_seconds = 0;  ///< from the fork to the child's end

  /// True when the child returned a value.
  bool ok() const { return value.has_value(); }
};

/// "SIGSEGV" for SIGSEGV, ... (the usual fatal signals); "signal N" for others.
inline std::string signal_name(int sig) {
#ifdef COLLO_HAS_FORK
  switch (sig) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGKILL:
      return "SIGKILL";
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    case SIGPIPE:
      return "SIGPIPE";
    case SIGTRAP:
      return "SIGTRAP";
    case SIGXCPU:
      return "SIGXCPU";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
    case SIGSYS:
      return "SIGSYS";
  }
#endif
  return "signal " + std::to_string(sig);
}

namespace detail {

/// A child's message: magic, kind, payload length, payload.
constexpr std::uint32_t kIsolatedMagic = 0x636f6c6fu;  // "colo"
constexpr std::uint8_t kIsolatedValue = 0, kIsolatedException = 1;
constexpr std::size_t kIsolatedHeader = sizeof(std::uint32_t) + 1 + sizeof(std::uint64_t);

/// A result's wall-clock limit in words ("1.5 s").
inline std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", s);
  return text;
}

#ifdef COLLO_HAS_FORK

inline bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;  // the parent is gone: nobody to report to
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

/// waitpid that retries on EINTR; false if there is no such child (already reaped, or SIGCHLD
/// ignored).
inline bool reap(pid_t pid, int* status, bool block) {
  for (;;) {
    const pid_t r = ::waitpid(pid, status, block ? 0 : WNOHANG);
    if (r == pid) return true;
    if (r == 0) return false;
    if (errno == EINTR) continue;
    *status = 0;  // ECHILD: nothing left to reap
    return true;
  }
}

/// The children alive at a time. Whatever is left when it goes (the parent threw) is killed
/// and reaped, so no child outlives run_isolated as a zombie or an orphan.
struct IsolatedChild {
  pid_t pid = -1;
  int fd = -1;  ///< the pipe's read end, non-blocking (-1 once closed)
  int index = 0;
  std::chrono::steady_clock::time_point start, deadline;
  bool has_deadline = false;
  bool eof = false;
  std::string bytes;
};

class IsolatedChildren {
 public:
  IsolatedChildren() = default;
  IsolatedChildren(const IsolatedChildren&) = delete;
  IsolatedChildren& operator=(const IsolatedChildren&) = delete;
  ~IsolatedChildren() {
    for (IsolatedChild& c : live) {
      if (c.fd >= 0) ::close(c.fd);
      ::kill(c.pid, SIGKILL);
      int status = 0;
      reap(c.pid, &status, true);
    }
  }
  std::vector<IsolatedChild> live;
};

/// Reads what the pipe has now; sets eof when the writer closed it.
inline void drain(IsolatedChild& c) {
  char chunk[65536];
  while (c.fd >= 0 && !c.eof) {
    const ssize_t r = ::read(c.fd, chunk, sizeof chunk);
    if (r > 0) {
      c.bytes.append(chunk, static_cast<std::size_t>(r));
    } else if (r < 0 && errno == EINTR) {
      continue;
    } else if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return;
    } else {  // 0: end of file; another error: nothing more will come
      c.eof = true;
      ::close(c.fd);
      c.fd = -1;
    }
  }
}

/// The child's side: f's result (or its exception) down the pipe, then _exit.
template <class R, class F>
[[noreturn]] void run_child(F& f, int index, std::uint64_t seed, int fd) noexcept {
  // noexcept: nothing may unwind out of here into the parent's loop (whose cleanup would kill
  // the siblings); a failure to even report ends this child by std::terminate.
  std::uint8_t kind = kIsolatedValue;
  std::string payload;
  try {
    const R value = std::invoke(f, index, seed);
    wire::Writer w;
    w.put(value);
    payload = w.take();
  } catch (const std::exception& e) {
    kind = kIsolatedException;
    payload = e.what();
    if (payload.empty()) payload = "exception with an empty message";
  } catch (...) {
    kind = kIsolatedException;
    payload = "unknown exception (not derived from std::exception)";
  }
  char header[kIsolatedHeader];
  const std::uint64_t length = payload.size();
  std::memcpy(header, &kIsolatedMagic, sizeof kIsolatedMagic);
  header[sizeof kIsolatedMagic] = static_cast<char>(kind);
  std::memcpy(header + sizeof kIsolatedMagic + 1, &length, sizeof length);
  const bool sent =
      write_all(fd, header, sizeof header) && write_all(fd, payload.data(), payload.size());
  ::close(fd);
  ::_exit(sent ? 0 : 1);
}

/// The parent's side: a reaped child's status and bytes into its result.
template <class R>
void finish(IsolatedResult<R>& result, const IsolatedChild& c, int wait_status, bool timed_out,
            double limit) {
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
  result.pid = c.pid;
  const std::string who = "the child process of index " + std::to_string(c.index) + " (pid " +
                          std::to_string(c.pid) + ")";
  if (timed_out) {
    result.status = IsolatedStatus::timed_out;
    result.signal = SIGKILL;
    result.error = who + " ran past its wall-clock limit of " + seconds_text(limit) +
                   " and was killed (SIGKILL)";
    return;
  }
  if (WIFSIGNALED(wait_status)) {
    result.status = IsolatedStatus::signaled;
    result.signal = WTERMSIG(wait_status);
    result.error = who + " was killed by signal " + std::to_string(result.signal) + " (" +
                   signal_name(result.signal) + ") before sending its result";
    return;
  }
  const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
  const std::string& b = c.bytes;
  std::uint32_t magic = 0;
  std::uint64_t length = 0;
  const bool framed = b.size() >= kIsolatedHeader;
  if (framed) {
    std::memcpy(&magic, b.data(), sizeof magic);
    std::memcpy(&length, b.data() + sizeof magic + 1, sizeof length);
  }
  const bool whole =
      framed && magic == kIsolatedMagic && length == b.size() - kIsolatedHeader && code == 0;
  if (!whole) {
    if (code != 0) {
      result.status = IsolatedStatus::exited;
      result.exit_code = code;
      result.error =
          who + " exited with code " + std::to_string(code) + " before sending its result";
    } else {
      result.status = IsolatedStatus::incomplete;
      result.error = who + " exited normally after sending " + std::to_string(b.size()) +
                     " bytes, not a whole result (expected a " + std::to_string(kIsolatedHeader) +
                     "-byte header and " + (framed ? std::to_string(length) : std::string("its")) +
                     " payload bytes)";
    }
    return;
  }
  const std::string_view payload(b.data() + kIsolatedHeader, b.size() - kIsolatedHeader);
  if (static_cast<std::uint8_t>(b[sizeof magic]) == kIsolatedException) {
    result.status = IsolatedStatus::exception;
    result.error = std::string(payload);
    return;
  }
  try {
    wire::Reader in(payload);
    R value{};
    in.get(value);
    COLLO_CHECK(in.done(),
                "isolated result has " << in.remaining() << " bytes left over (expected none)");
    result.value.emplace(std::move(value));
    result.status = IsolatedStatus::ok;
  } catch (const Error& e) {
    result.status = IsolatedStatus::incomplete;
    result.error = who + ": " + e.what();
  }
}

#endif  // COLLO_HAS_FORK

struct NoCallback {
  template <class T>
  void operator()(const T&) const {}
};

}  // namespace detail

/// Calls f(index, restart_seed(base_seed, index)) for index = 0 .. count-1, each in a child
/// process forked from this thread, up to options.parallel at once (see the file comment).
/// `on_done(result)` is called in this process as each child ends (in the order they end, e.g.
/// to print progress). f's result type needs a wire::Codec and a default constructor.
template <class F, class Done>
requires(!std::is_same_v<std::remove_cvref_t<Done>, std::source_location>) auto run_isolated(
    int count, std::uint64_t base_seed, const IsolationOptions& options, F&& f, Done&& on_done,
    std::source_location where = std::source_location::current()) {
  using R = std::decay_t<std::invoke_result_t<F&, int, std::uint64_t>>;
  static_assert(!std::is_void_v<R>, "run_isolated: f must return the call's result");
  static_assert(wire::Encodable<R>,
                "run_isolated: f's result type needs a collo::wire::Codec (isolation/wire.hpp)");
  static_assert(std::is_default_constructible_v<R>,
                "run_isolated: f's result type must be default-constructible (it is read back)");
  COLLO_CHECK_AT(where, count >= 0, "isolated call count is " << count << " (expected >= 0)");
  COLLO_CHECK_AT(
      where, options.wall_seconds > 0,
      "wall-clock limit is " << options.wall_seconds << " s (expected > 0, or infinity for none)");
  std::vector<IsolatedResult<R>> results(count);
  for (int i = 0; i < count; ++i) {
    results[i].index = i;
    results[i].seed = restart_seed(base_seed, i, where);
  }
  if (count == 0) return results;
#ifndef COLLO_HAS_FORK
  for (IsolatedResult<R>& result : results) {
    const auto start = std::chrono::steady_clock::now();
    try {
      result.value.emplace(std::invoke(f, result.index, result.seed));
    } catch (const std::exception& e) {
      result.status = IsolatedStatus::exception;
      result.error = e.what();
    } catch (...) {
      result.status = IsolatedStatus::exception;
      result.error = "unknown exception (not derived from std::exception)";
    }
    result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    on_done(std::as_const(result));
  }
  return results;
#else
  int parallel = options.parallel > 0
                     ? options.parallel
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  parallel = std::min(parallel, count);
  const bool limited = std::isfinite(options.wall_seconds);
  using Clock = std::chrono::steady_clock;

  detail::IsolatedChildren children;
  std::vector<detail::IsolatedChild>& live = children.live;
  live.reserve(parallel);
  int next = 0;
  const auto launch = [&](int index) {
    // Before every fork, not only the first: an on_done that started a thread would make the
    // next child unsafe.
    require_single_thread("collo::run_isolated", where);
    int fds[2];
    if (::pipe(fds) != 0) {
      results[index].status = IsolatedStatus::not_started;
      results[index].error = std::string("cannot create a pipe: ") + std::strerror(errno);
      return;
    }
    // The read end stays out of later children (FD_CLOEXEC does not act at fork, so they are
    // closed in the child below); the write end is closed here right after the fork.
    ::fcntl(fds[0], F_SETFD, FD_CLOEXEC);
    ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
#if defined(__linux__)
    const pid_t parent = ::getpid();
#endif
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int err = errno;
      ::close(fds[0]);
      ::close(fds[1]);
      results[index].status = IsolatedStatus::not_started;
      results[index].error = std::string("cannot fork: ") + std::strerror(err);
      return;
    }
    if (pid == 0) {
#if defined(__linux__)
      // Die with the parent (killed, Ctrl-C) instead of solving on as an orphan.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(1);
#endif
      if (!options.keep_crash_handlers)
        for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
      ::close(fds[0]);
      for (const detail::IsolatedChild& other : live)
        if (other.fd >= 0) ::close(other.fd);
      detail::run_child<R>(f, index, results[index].seed, fds[1]);
    }
    ::close(fds[1]);
    ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
    detail::IsolatedChild c;
    c.pid = pid;
    c.fd = fds[0];
    c.index = index;
    c.start = Clock::now();
    c.has_deadline = limited;
    if (limited)
      c.deadline = c.start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(options.wall_seconds));
    live.push_back(std::move(c));
  };

  std::vector<pollfd> polled;
  while (next < count || !live.empty()) {
    while (static_cast<int>(live.size()) < parallel && next < count) {
      const int index = next++;
      launch(index);
      if (results[index].status == IsolatedStatus::not_started)
        on_done(std::as_const(results[index]));
    }
    if (live.empty()) continue;
    // Wake for data, for the nearest deadline, and at least every 50 ms: a child that ends
    // without closing its pipe (a grandchild holds the write end) is seen by waitpid.
    const Clock::time_point now = Clock::now();
    long timeout_ms = 50;
    for (const detail::IsolatedChild& c : live)
      if (c.has_deadline)
        timeout_ms = std::min<long>(
            timeout_ms,
            std::max<long>(0,
                           std::chrono::ceil<std::chrono::milliseconds>(c.deadline - now).count()));
    polled.clear();
    for (const detail::IsolatedChild& c : live)
      if (c.fd >= 0) polled.push_back({c.fd, POLLIN, 0});
    const int ready =
        ::poll(polled.data(), static_cast<nfds_t>(polled.size()), static_cast<int>(timeout_ms));
    COLLO_CHECK_AT(where, ready >= 0 || errno == EINTR,
                   "poll() on the isolated children's pipes failed: " << std::strerror(errno));
    for (std::size_t k = 0; k < live.size();) {
      detail::IsolatedChild& c = live[k];
      detail::drain(c);
      int wait_status = 0;
      bool ended = false, timed_out = false;
      if (detail::reap(c.pid, &wait_status, false)) {
        ended = true;
        detail::drain(c);  // what it wrote before it ended is all in the pipe
      } else if (c.has_deadline && Clock::now() >= c.deadline) {
        ::kill(c.pid, SIGKILL);
        detail::reap(c.pid, &wait_status, true);
        ended = timed_out = true;
      }
      if (!ended) {
        ++k;
        continue;
      }
      if (c.fd >= 0) ::close(c.fd);
      c.fd = -1;
      detail::finish(results[c.index], c, wait_status, timed_out, options.wall_seconds);
      const int index = c.index;
      live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
      on_done(std::as_const(results[index]));
    }
  }
  return results;
#endif
}

/// run_isolated with options only (no progress callback).
template <class F>
auto run_isolated(int count, std::uint64_t base_seed, const IsolationOptions& options, F&& f,
                  std::source_location where = std::source_location::current()) {
  return run_isolated(count, base_seed, options, std::forward<F>(f), detail::NoCallback{}, where);
}

}  // namespace collo
