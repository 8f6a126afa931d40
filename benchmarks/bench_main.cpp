// SPDX-License-Identifier: MIT
// main() of every collo benchmark program: Google Benchmark's, plus the --collo_* options of
// bench_support.hpp and an exit status that tells: 0 every selected benchmark ran and succeeded,
// 1 some benchmark reported an error (a solver that did not succeed), 2 bad arguments or a
// filter that selected nothing.

#include <cstdio>

#include "bench_support.hpp"

int main(int argc, char** argv) {
  if (!collo_bench::parse_options(argc, argv)) return 2;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (ran == 0) {
    std::fprintf(stderr, "error: --benchmark_filter '%s' selected no benchmark\n",
                 benchmark::GetBenchmarkFilter().c_str());
    return 2;
  }
  const auto& failures = collo_bench::failures();
  if (!failures.empty()) {
    std::fprintf(stderr, "error: %zu of %zu benchmarks failed:\n", failures.size(), ran);
    for (const std::string& f : failures) std::fprintf(stderr, "  %s\n", f.c_str());
    return 1;
  }
  return 0;
}
