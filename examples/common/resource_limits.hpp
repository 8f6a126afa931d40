// SPDX-License-Identifier: MIT
#pragma once
// Bounded resources for every program (docs/reliability.md, "Bounded resources"):
//
//   --time-limit SECONDS  the whole run's wall clock. The program forks at its start: the child
//                         does the work, the parent waits. Past the limit the parent kills the
//                         child (SIGKILL; its own children die with it, PR_SET_PDEATHSIG),
//                         removes what it had staged (OUT.partial, OUT.tmp, the sweep's *.tmp,
//                         under OUT's lock), prints which limit was passed and exits 1. The
//                         outputs themselves are complete or absent (they are staged and moved
//                         into place in one rename), so nothing half-written is left.
//   --memory-limit MB     the address space (RLIMIT_AS), set before any work.
//
// Under any address-space limit (this option or `ulimit -v`) the start also makes OpenBLAS take
// its work buffer (128 MiB + 8 KiB, allocated on its first level-3 call: MUMPS's first dgemm),
// after checking that it fits: where it does not, OpenBLAS's allocator retries forever without
// a word (issue 32: a gait spun at 100 % CPU under `ulimit -v 200000` until the restart timeout).
// Now the run ends at once with a message and exit 1; past the start, an allocation that fails
// ends as std::bad_alloc (exit 1) or as the solver's failure.

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <collo/directory_lock.hpp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#if defined(__unix__)
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#endif
#if defined(__linux__)
#include <sys/prctl.h>
#endif

#include "strict_number.hpp"

#if defined(COLLO_HAS_IPOPT)  // Ipopt's link brings a BLAS (OpenBLAS where it is installed)
extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n,
                       const int* k, const double* alpha, const double* a, const int* lda,
                       const double* b, const int* ldb, const double* beta, double* c,
                       const int* ldc);
#endif

namespace examples {

/// A limit of the machine (memory, time) that ended the run: exit 1, its message as it is.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// --time-limit and --memory-limit as given (infinite / 0: none), and the output paths whose
/// staging a timed-out run's parent removes.
struct ResourceLimits {
  double time_limit = std::numeric_limits<double>::infinity();  ///< seconds
  double memory_limit_mb = 0;                                   ///< MiB of address space
  std::vector<std::string> outputs;                             ///< the --out values given
};

/// The one set of limits of this process (the options of every subcommand write here).
inline ResourceLimits& resource_limits() {
  static ResourceLimits limits;
  return limits;
}

/// --time-limit and --memory-limit on `app` (a program, or one of its subcommands).
inline void add_resource_options(CLI::App& app) {
  ResourceLimits& l = resource_limits();
  app.add_option(
         "--time-limit", l.time_limit,
         "stop the run after this many seconds of wall clock (exit 1, no output half-written)")
      ->check(positive());
  app.add_option("--memory-limit", l.memory_limit_mb,
                 "limit the run's address space to this many MiB (RLIMIT_AS; exit 1 with a "
                 "message when it is not enough)")
      ->check(number_range(16, 999999));  // up to about 1 TiB
}

namespace detail {

#if defined(__unix__)
inline volatile sig_atomic_t g_worker = 0;  ///< the child doing the work (forwarded signals)

inline void forward_signal(int sig) {
  if (g_worker > 0) ::kill(static_cast<pid_t>(g_worker), sig);
}

/// What a timed-out run staged for `out`: OUT.partial (a directory's staging), OUT.tmp (a
/// file's), and inside a directory OUT the *.tmp of its files written atomically (the sweep's
/// tables). A directory is cleaned only under its lock, so a run that took the path meanwhile
/// keeps its staging.
inline std::vector<std::string> remove_staging(const std::string& out) {
  namespace fs = std::filesystem;
  std::vector<std::string> removed;
  std::error_code ec;
  std::string path = out;
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  if (path.empty()) return removed;
  if (fs::exists(path + ".tmp", ec) && fs::remove(path + ".tmp", ec))
    removed.push_back(path + ".tmp");
  const bool directory = fs::is_directory(path, ec) || fs::exists(path + ".partial", ec);
  if (!directory) return removed;
  // The killed run's own children (its isolated solves) hold the lock until they have died of
  // their parent's death, a moment later: the lock is tried for up to 2 s.
  std::optional<collo::PathLock> lock;
  for (int attempt = 0; attempt < 100 && !lock; ++attempt) {
    try {
      lock.emplace(path, "--out");
    } catch (const collo::Error&) {
      const timespec pause{0, 20'000'000};  // 20 ms
      ::nanosleep(&pause, nullptr);
    }
  }
  if (!lock) return removed;  // another run holds the path now: its staging is its own
  if (fs::remove_all(path + ".partial", ec) > 0) removed.push_back(path + ".partial");
  if (fs::is_directory(path, ec))
    for (const fs::directory_entry& e : fs::directory_iterator(path, ec)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0 &&
          e.is_regular_file(ec) && fs::remove(e.path(), ec))
        removed.push_back(e.path().string());
    }
  return removed;
}
#endif

/// Makes OpenBLAS take its work buffer now, having checked that the address space has room for
/// it (its allocator would spin forever without): see the opening comment.
inline void reserve_blas_buffer() {
#if defined(__unix__) && defined(COLLO_HAS_IPOPT)
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) != 0 || as.rlim_cur == RLIM_INFINITY) return;
  // OpenBLAS's buffer (BUFFER_SIZE 128 MiB on x86-64, plus its guard) and room for the solve's
  // first allocations after it.
  constexpr std::size_t kBuffer = (std::size_t{128} << 20) + (std::size_t{32} << 20);
  void* probe =
      ::mmap(nullptr, kBuffer, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (probe == MAP_FAILED) {
    double mapped_mib = 0;  // what this process maps already (/proc/self/statm, in pages)
    std::ifstream statm("/proc/self/statm");
    if (double pages = 0; statm >> pages)
      mapped_mib = pages * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1 << 20);
    char text[512];
    std::snprintf(text, sizeof text,
                  "the address-space limit (RLIMIT_AS: --memory-limit or ulimit -v) is %.0f MiB, "
                  "this process maps %.0f MiB at its start, and that leaves less than the %zu MiB "
                  "that OpenBLAS's work buffer and a solve's first allocations need (OpenBLAS "
                  "would retry its allocation forever): expected a limit of at least %.0f MiB",
                  static_cast<double>(as.rlim_cur) / (1 << 20), mapped_mib, kBuffer >> 20,
                  std::ceil(mapped_mib + static_cast<double>(kBuffer >> 20)));
    throw ResourceError(text);
  }
  ::munmap(probe, kBuffer);
  // A product large enough for OpenBLAS's blocked path (small ones may skip the buffer).
  constexpr int n = 128;
  std::vector<double> a(n * n, 1.0), c(n * n, 0.0);
  const double one = 1.0, zero = 0.0;
  dgemm_("N", "N", &n, &n, &n, &one, a.data(), &n, a.data(), &n, &zero, c.data(), &n);
#endif
}

/// Runs the rest of the program in a child and waits for it at most `seconds`; returns in the
/// child (0), or exits in the parent with the child's status, or 1 past the limit.
inline void supervise(double seconds) {
#if defined(__unix__)
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0)
    throw ResourceError(std::string("--time-limit: fork failed (") + std::strerror(errno) + ")");
  if (child == 0) {
#if defined(__linux__)
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the parent killed: the work stops too
    if (::getppid() != parent) ::_exit(1);
#endif
    return;
  }
  g_worker = child;
  struct sigaction forward {};
  forward.sa_handler = forward_signal;
  ::sigemptyset(&forward.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) ::sigaction(sig, &forward, nullptr);
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration<double>(seconds);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(child, &status, WNOHANG);
    if (r == child) break;
    if (r < 0 && errno != EINTR) std::_Exit(1);
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(child, SIGKILL);
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      const double ran =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::string removed;
      for (const std::string& out : resource_limits().outputs)
        for (const std::string& r : remove_staging(out))
          removed += (removed.empty() ? "" : ", ") + r;
      std::fprintf(stderr,
                   "error: --time-limit %g s passed: the run was stopped (SIGKILL) after %.1f s; "
                   "its outputs are complete or absent%s%s\n",
                   seconds, ran, removed.empty() ? "" : " (its staging removed: ",
                   removed.empty() ? "" : (removed + ")").c_str());
      std::fflush(stderr);
      std::_Exit(1);
    }
    const timespec pause{0, 20'000'000};  // 20 ms
    ::nanosleep(&pause, nullptr);
  }
  if (WIFEXITED(status)) std::_Exit(WEXITSTATUS(status));
  // Ended by a signal: end the same way, so that the caller sees what it would have seen.
  const int sig = WTERMSIG(status);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
  std::_Exit(128 + sig);
#else
  (void)seconds;
#endif
}

}  // namespace detail

/// After a run that ended as a solver's failure (exit 1): under an address-space limit, says on
/// stderr that the failure may be memory. A solve short of memory does not always say so: a Baleka
/// gait at N = 100 under 230 MiB ended as Restoration_Failed (a factorisation MUMPS could not
/// make), where the cart-pole says Insufficient_Memory or std::bad_alloc.
inline void note_memory_limit() {
#if defined(__unix__)
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) != 0 || as.rlim_cur == RLIM_INFINITY) return;
  std::fprintf(stderr,
               "note: this run had an address-space limit of %.0f MiB (--memory-limit or ulimit "
               "-v): a solve that failed under it may have been short of memory\n",
               static_cast<double>(as.rlim_cur) / (1 << 20));
#endif
}

/// Applies the limits given (call after the command line is parsed, before any work): the
/// address space first, then OpenBLAS's buffer under any such limit, then the supervising
/// parent for --time-limit. `outputs` are the paths the run writes (their staging is removed
/// when the time limit stops it).
inline void apply_resource_limits(std::vector<std::string> outputs) {
  ResourceLimits& l = resource_limits();
  l.outputs = std::move(outputs);
#if defined(__unix__)
  if (l.memory_limit_mb > 0) {
    const auto bytes = static_cast<rlim_t>(l.memory_limit_mb * 1024.0 * 1024.0);
    rlimit as{};
    ::getrlimit(RLIMIT_AS, &as);
    rlimit want{bytes, as.rlim_max};
    if (as.rlim_max != RLIM_INFINITY && bytes > as.rlim_max) want.rlim_cur = as.rlim_max;
    if (::setrlimit(RLIMIT_AS, &want) != 0)
      throw ResourceError("--memory-limit " + std::to_string(l.memory_limit_mb) +
                          ": setrlimit(RLIMIT_AS) failed (" + std::strerror(errno) + ")");
  }
#endif
  detail::reserve_blas_buffer();
  if (!std::isfinite(l.time_limit)) return;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    COLLO_CHECK(!std::getenv(v),
                "--time-limit under an MPI launcher ("
                    << v
                    << " is set): each rank would stop on its own (expected the launcher's limit: "
                       "mpirun --timeout, srun --time)");
  detail::supervise(l.time_limit);
}

}  // namespace examples
