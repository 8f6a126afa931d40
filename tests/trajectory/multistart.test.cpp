// SPDX-License-Identifier: MIT
// Seeded restarts: reproducible seeds and draws (checked against values computed independently
// from the published splitmix64 and MT19937-64 algorithms), ranges, ordering across thread
// counts, and failures recorded per restart.

#include <catch2/catch.hpp>
#include <chrono>
#include <collo/error.hpp>
#include <collo/multistart.hpp>
#include <condition_variable>
#include <mutex>
#include <thread>

using Catch::Contains;

TEST_CASE("splitmix64 and the restart seeds follow the reference algorithm",
          "[multistart][seeds]") {
  // https://prng.di.unimi.it/splitmix64.c from state 0.
  std::uint64_t state = 0;
  CHECK(collo::splitmix64(state) == 0xe220a8397b1dcdafULL);
  CHECK(collo::splitmix64(state) == 0x6e789e6aa1b965f4ULL);
  CHECK(collo::splitmix64(state) == 0x06c45d188009454fULL);
  CHECK(collo::splitmix64(state) == 0xf88bb8a8724c81ecULL);

  CHECK(collo::restart_seed(0, 0) == 0xe220a8397b1dcdafULL);
  CHECK(collo::restart_seed(0, 3) == 0xf88bb8a8724c81ecULL);
  // Restart i's seed is output i + 1 of the sequence from base_seed, for any base seed.
  std::uint64_t s42 = 42;
  for (int i = 0; i < 100; ++i) CHECK(collo::restart_seed(42, i) == collo::splitmix64(s42));
  CHECK(collo::restart_seed(1, 0) != collo::restart_seed(0, 0));
  CHECK_THROWS_WITH(collo::restart_seed(0, -1), Contains("restart index is -1"));
}

TEST_CASE("UniformRandom converts the standard MT19937-64 sequence itself",
          "[multistart][random]") {
  // The standard fixes the 10000th output of a default-seeded (5489) mt19937_64.
  collo::UniformRandom r(5489);
  for (int i = 0; i < 9999; ++i) r.next_bits();
  CHECK(r.next_bits() == 9981545732273789042ULL);

  // First outputs for seed 0xe220a8397b1dcdaf, from an independent MT19937-64, as (bits >> 11)
  // * 2^-53: exact, so equal on every standard library.
  collo::UniformRandom a(0xe220a8397b1dcdafULL);
  CHECK(a.next() == 0.8923741647765621);
  CHECK(a.next() == 0.9241077559368445);
  CHECK(a.next() == 0.77430114340078);

  collo::UniformRandom b(7);
  for (int i = 0; i < 10000; ++i) {
    const double v = b.uniform(-2.0, 3.0);
    REQUIRE(v >= -2.0);
    REQUIRE(v < 3.0);
  }
  CHECK(b.uniform(1.5, 1.5) == 1.5);
  // hi - lo at the resolution of lo: lo + (hi - lo) * u rounds to hi for u near 1.
  const double lo = 1.0, hi = std::nextafter(1.0, 2.0);
  collo::UniformRandom c(11);
  for (int i = 0; i < 1000; ++i) REQUIRE(c.uniform(lo, hi) == lo);
  CHECK_THROWS_WITH(b.uniform(2.0, 1.0), Contains("uniform range [2, 1)"));
  CHECK_THROWS_WITH(b.uniform(0.0, std::numeric_limits<double>::infinity()),
                    Contains("expected finite"));
}

TEST_CASE("perturb: same seed, same vector, only the listed coordinates, within their ranges",
          "[multistart][perturb]") {
  const Eigen::Vector4d center(10, 5, 7, -1);
  const std::vector<collo::PerturbRange> ranges = {{.index = 0, .half_width = 0.5},
                                                   {.index = 2, .half_width = 1.0}};
  const Eigen::VectorXd p = collo::perturb(center, ranges, 0xe220a8397b1dcdafULL);
  // The draws above: 9.5 + 1 * 0.8923741647765621 and 6 + 2 * 0.9241077559368445.
  CHECK(p[0] == Approx(10.392374164776562).epsilon(1e-15));
  CHECK(p[2] == Approx(7.848215511873689).epsilon(1e-15));
  CHECK(p[1] == 5);
  CHECK(p[3] == -1);

  CHECK(collo::perturb(center, ranges, 123) == collo::perturb(center, ranges, 123));
  CHECK(collo::perturb(center, ranges, 123) != collo::perturb(center, ranges, 124));

  // Many seeds: inside the ranges and spread over them; bounds cut the range, uniformly.
  const std::vector<collo::PerturbRange> bounded = {
      {.index = 0, .half_width = 0.5}, {.index = 3, .half_width = 2.0, .lo = -1.5, .hi = 0.0}};
  double min0 = 1e9, max0 = -1e9, min3 = 1e9, max3 = -1e9, sum0 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd q = collo::perturb(center, bounded, collo::restart_seed(9, i));
    REQUIRE(q[0] >= 9.5);
    REQUIRE(q[0] < 10.5);
    REQUIRE(q[3] >= -1.5);
    REQUIRE(q[3] < 0.0);
    REQUIRE(q[1] == 5);
    REQUIRE(q[2] == 7);
    min0 = std::min(min0, q[0]);
    max0 = std::max(max0, q[0]);
    min3 = std::min(min3, q[3]);
    max3 = std::max(max3, q[3]);
    sum0 += q[0];
  }
  CHECK(min0 < 9.51);
  CHECK(max0 > 10.49);
  CHECK(min3 < -1.49);
  CHECK(max3 > -0.01);
  CHECK(sum0 / n == Approx(10.0).margin(0.03));  // sd of the mean: 0.29 / sqrt(4000) = 0.005
}

TEST_CASE("perturb refuses bad ranges, naming them", "[multistart][perturb][errors]") {
  const Eigen::Vector3d c(0, 1, 2);
  using R = collo::PerturbRange;
  CHECK_THROWS_WITH(collo::perturb(c, {R{.index = 3, .half_width = 1}}, 1),
                    Contains("ranges[0].index is 3") && Contains("expected 0 .. 2"));
  CHECK_THROWS_WITH(collo::perturb(c, {R{.index = -1, .half_width = 1}}, 1),
                    Contains("ranges[0].index is -1"));
  CHECK_THROWS_WITH(
      collo::perturb(c, {R{.index = 1, .half_width = 1}, R{.index = 1, .half_width = 2}}, 1),
      Contains("ranges[1].index 1 is listed twice"));
  CHECK_THROWS_WITH(collo::perturb(c, {R{.index = 0, .half_width = -0.1}}, 1),
                    Contains("ranges[0].half_width is -0.1"));
  CHECK_THROWS_WITH(collo::perturb(c, {R{.index = 2, .half_width = 0.5, .lo = 5, .hi = 6}}, 1),
                    Contains("ranges[0] (index 2): [1.5, 2.5] does not meet the bounds [5, 6]"));
  Eigen::Vector3d nan_center = c;
  nan_center[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(collo::perturb(nan_center, {R{.index = 1, .half_width = 1}}, 1),
                    Contains("center[1] is nan"));
  // A coordinate that is not listed may be anything.
  CHECK(std::isnan(collo::perturb(nan_center, {R{.index = 0, .half_width = 1}}, 1)[1]));
}

namespace {
// A restart that finishes in reverse order of its index, to scramble completion order.
std::vector<collo::RestartResult<Eigen::VectorXd>> run_scrambled(int threads) {
  const Eigen::Vector3d center(1, 2, 3);
  const std::vector<collo::PerturbRange> ranges = {{.index = 0, .half_width = 0.1},
                                                   {.index = 2, .half_width = 0.3}};
  const int count = 6;
  return collo::run_restarts(count, 2024, threads, [&](int i, std::uint64_t seed) {
    std::this_thread::sleep_for(std::chrono::milliseconds(3 * (count - i)));
    return Eigen::VectorXd(collo::perturb(center, ranges, seed));
  });
}
}  // namespace

TEST_CASE("run_restarts returns results in restart order for any thread count",
          "[multistart][restarts]") {
  const auto one = run_scrambled(1), three = run_scrambled(3), all = run_scrambled(0);
  REQUIRE(one.size() == 6);
  REQUIRE(three.size() == 6);
  REQUIRE(all.size() == 6);
  for (int i = 0; i < 6; ++i) {
    CAPTURE(i);
    CHECK(one[i].index == i);
    CHECK(one[i].seed == collo::restart_seed(2024, i));
    REQUIRE(one[i].ok());
    REQUIRE(three[i].ok());
    REQUIRE(all[i].ok());
    CHECK(one[i].error.empty());
    CHECK(three[i].index == i);
    CHECK(three[i].seed == one[i].seed);
    CHECK(*three[i].value == *one[i].value);
    CHECK(*all[i].value == *one[i].value);
    CHECK(one[i].wall_seconds >= 0.003 * (6 - i) * 0.9);
  }
  CHECK(*one[0].value != *one[1].value);
  CHECK(collo::run_restarts(0, 1, 4, [](int, std::uint64_t) { return 1; }).empty());
  CHECK_THROWS_WITH(collo::run_restarts(-1, 1, 4, [](int, std::uint64_t) { return 1; }),
                    Contains("restart count is -1"));
}

TEST_CASE("run_restarts runs restarts at the same time", "[multistart][restarts]") {
  // Restart 0 waits for restart 1 to start: only possible when they run concurrently.
  std::mutex m;
  std::condition_variable cv;
  bool second_started = false;
  const auto results = collo::run_restarts(2, 5, 2, [&](int i, std::uint64_t) {
    std::unique_lock lock(m);
    if (i == 1) {
      second_started = true;
      cv.notify_all();
      return true;
    }
    return cv.wait_for(lock, std::chrono::seconds(20), [&] { return second_started; });
  });
  REQUIRE(results[0].ok());
  CHECK(*results[0].value);
}

TEST_CASE("a throwing restart is recorded and the others complete", "[multistart][restarts]") {
  for (const int threads : {1, 3}) {
    CAPTURE(threads);
    const auto results = collo::run_restarts(5, 77, threads, [](int i, std::uint64_t seed) {
      if (i == 1) throw collo::Error("restart 1 diverged");
      if (i == 3) throw 42;
      return static_cast<double>(seed % 1000);
    });
    REQUIRE(results.size() == 5);
    CHECK_FALSE(results[1].ok());
    CHECK(results[1].error == "restart 1 diverged");
    CHECK_FALSE(results[3].ok());
    CHECK_THAT(results[3].error, Contains("unknown exception"));
    for (int i : {0, 2, 4}) {
      CAPTURE(i);
      REQUIRE(results[i].ok());
      CHECK(results[i].error.empty());
      CHECK(*results[i].value == static_cast<double>(collo::restart_seed(77, i) % 1000));
    }
  }
}
