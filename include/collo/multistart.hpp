// SPDX-License-Identifier: MIT
#pragma once
// Seeded restarts: the same solve from several perturbed initial guesses, on a pool of threads,
// reproducibly. The same base seed gives the same restart seeds, the same draws on every standard
// library, and the results in restart order whatever the thread timing.
//
//   const std::vector<collo::PerturbRange> ranges = {{.index = 0, .half_width = 0.05}};
//   auto results = collo::run_restarts(8, /*base_seed=*/42, /*threads=*/0,
//                                      [&](int restart, std::uint64_t seed) {
//                                        const Eigen::VectorXd guess =
//                                            collo::perturb(nominal, ranges, seed);
//                                        return solve_from(guess);  // runs concurrently
//                                      });
//   for (const auto& r : results)
//     if (!r.ok()) std::cerr << "restart " << r.index << " failed: " << r.error << '\n';
//
// Requires Threads::Threads (linked by collo::collo).
// Tutorial: docs/tutorial.md, step 7.

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <source_location>
#include <string>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "collo/error.hpp"

namespace collo {

/// One step of Vigna's splitmix64 (https://prng.di.unimi.it/splitmix64.c): advances `state` and
/// returns the next output. From state 0 the first output is 0xe220a8397b1dcdaf.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The seed of restart `index`: output number index + 1 of splitmix64 started at base_seed, so
/// nearby base seeds or indices still give unrelated seeds.
inline std::uint64_t restart_seed(std::uint64_t base_seed, int index,
                                  std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, index >= 0, "restart index is " << index << " (expected >= 0)");
  // splitmix64's state advances by a constant, so output k is reached without k - 1 steps.
  std::uint64_t state = base_seed + static_cast<std::uint64_t>(index) * 0x9e3779b97f4a7c15ULL;
  return splitmix64(state);
}

/// Uniform doubles from std::mt19937_64 (whose output sequence the standard fixes), converted
/// here rather than by std::uniform_real_distribution, whose algorithm differs between standard
/// libraries.
class UniformRandom {
 public:
  /// The engine seeded with `seed`.
  explicit UniformRandom(std::uint64_t seed) : engine_(seed) {}

  /// The engine's next 64-bit output.
  std::uint64_t next_bits() { return engine_(); }

  /// In [0, 1): the top 53 bits of the next output, times 2^-53 (exact, no rounding).
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// In [lo, hi); lo itself when lo == hi. Always uses one output of the engine.
  double uniform(double lo, double hi,
                 std::source_location where = std::source_location::current()) {
    COLLO_CHECK_AT(where,
                   std::isfinite(lo) && std::isfinite(hi) && lo <= hi && std::isfinite(hi - lo),
                   "uniform range [" << lo << ", " << hi << ") (expected finite, lo <= hi)");
    const double r = lo + (hi - lo) * next();
    if (lo == hi) return lo;
    return r < hi ? r : std::nextafter(hi, lo);  // lo + (hi - lo) * u can round up to hi
  }

 private:
  std::mt19937_64 engine_;
};

/// A coordinate of a vector to perturb: uniform on [center - half_width, center + half_width]
/// intersected with the absolute bounds [lo, hi] (uniform on the intersection, so bounds are
/// respected without piling draws on them).
struct PerturbRange {
  int index = 0;          ///< the coordinate of the vector
  double half_width = 0;  ///< the draw lies within center +- half_width
  double lo = -std::numeric_limits<double>::infinity();  ///< and within [lo, hi]
  double hi = std::numeric_limits<double>::infinity();   ///< (see lo)
};

/// `center` with the listed coordinates drawn at random (in the order of `ranges`, one draw each
/// from UniformRandom(seed)); the other coordinates are copied unchanged.
inline Eigen::VectorXd perturb(const Eigen::VectorXd& center,
                               const std::vector<PerturbRange>& ranges, std::uint64_t seed,
                               std::source_location where = std::source_location::current()) {
  Eigen::VectorXd out = center;
  std::vector<bool> seen(center.size(), false);
  UniformRandom random(seed);
  for (std::size_t j = 0; j < ranges.size(); ++j) {
    const PerturbRange& r = ranges[j];
    COLLO_CHECK_AT(where, r.index >= 0 && r.index < center.size(),
                   "ranges[" << j << "].index is " << r.index << " (expected 0 .. "
                             << center.size() - 1 << ")");
    COLLO_CHECK_AT(where, !seen[r.index],
                   "ranges[" << j << "].index " << r.index << " is listed twice (expected once)");
    seen[r.index] = true;
    COLLO_CHECK_AT(
        where, std::isfinite(r.half_width) && r.half_width >= 0,
        "ranges[" << j << "].half_width is " << r.half_width << " (expected finite and >= 0)");
    const double c = center[r.index];
    COLLO_CHECK_AT(where, std::isfinite(c),
                   "center[" << r.index << "] is " << c << " (expected finite, it is perturbed)");
    const double lo = std::max(c - r.half_width, r.lo), hi = std::min(c + r.half_width, r.hi);
    COLLO_CHECK_AT(where, lo <= hi,
                   "ranges[" << j << "] (index " << r.index << "): [" << c - r.half_width << ", "
                             << c + r.half_width << "] does not meet the bounds [" << r.lo << ", "
                             << r.hi << "]");
    out[r.index] = random.uniform(lo, hi, where);
  }
  return out;
}

/// What one restart gave.
template <class R>
struct RestartResult {
  int index = 0;            ///< the restart's index
  std::uint64_t seed = 0;   ///< restart_seed(base_seed, index)
  std::optional<R> value;   ///< empty when the restart threw
  std::string error;        ///< the exception's message when it threw, empty otherwise
  double wall_seconds = 0;  ///< wall time of the call

  /// True when the call returned a value.
  bool ok() const { return value.has_value(); }
};

/// Calls f(index, restart_seed(base_seed, index)) for index = 0 .. count-1 on `threads` threads
/// (the calling thread is one of them; threads <= 0 means std::thread::hardware_concurrency()).
/// f runs concurrently and must not share mutable state between calls. An exception from one call
/// is recorded in its result (the other calls go on). Results are in index order.
template <class F>
auto run_restarts(int count, std::uint64_t base_seed, int threads, F&& f,
                  std::source_location where = std::source_location::current()) {
  using R = std::decay_t<std::invoke_result_t<F&, int, std::uint64_t>>;
  static_assert(!std::is_void_v<R>, "run_restarts: f must return the restart's result");
  COLLO_CHECK_AT(where, count >= 0, "restart count is " << count << " (expected >= 0)");
  std::vector<RestartResult<R>> results(count);
  for (int i = 0; i < count; ++i) {
    results[i].index = i;
    results[i].seed = restart_seed(base_seed, i, where);
  }
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, count);

  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      RestartResult<R>& result = results[i];
      const auto start = std::chrono::steady_clock::now();
      try {
        result.value.emplace(std::invoke(f, i, result.seed));
      } catch (const std::exception& e) {
        result.error = e.what();
        if (result.error.empty()) result.error = "exception with an empty message";
      } catch (...) {
        result.error = "unknown exception (not derived from std::exception)";
      }
      result.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    // Could not start every thread: the ones running (and this one) take all the work.
  }
  worker();
  for (std::thread& thread : pool) thread.join();
  return results;
}

}  // namespace collo
