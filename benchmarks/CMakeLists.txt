find_package(benchmark REQUIRED)

# collo_add_benchmark(NAME <name> SOURCES <files...> [LIBRARIES <targets...>] [NO_MAIN])
#
# Builds a Google Benchmark executable linked to collo::collo, LIBRARIES and benchmark_main
# (NO_MAIN: the sources define main() themselves).
# Benchmarks are not registered with ctest; run them directly, e.g.
#   ./build/benchmarks/<name> --benchmark_min_time=0.1
function(collo_add_benchmark)
  cmake_parse_arguments(PARSE_ARGV 0 arg "NO_MAIN" "NAME" "SOURCES;LIBRARIES")
  if(NOT arg_NAME OR NOT arg_SOURCES)
    message(FATAL_ERROR "collo_add_benchmark: NAME and SOURCES are required")
  endif()
  add_executable(${arg_NAME} ${arg_SOURCES})
  target_link_libraries(${arg_NAME} PRIVATE collo::collo ${arg_LIBRARIES} benchmark::benchmark)
  if(NOT arg_NO_MAIN)
    target_link_libraries(${arg_NAME} PRIVATE benchmark::benchmark_main)
  endif()
  target_compile_options(${arg_NAME} PRIVATE ${COLLO_WARNING_FLAGS})
endfunction()

collo_add_benchmark(NAME bench_cartpole_eval SOURCES cartpole_eval.bench.cpp)

# A short smoke run of the suite belongs to the test run (numbers are not checked there).
if(COLLO_BUILD_TESTS)
  add_test(NAME benchmarks:smoke COMMAND bench_cartpole_eval --benchmark_min_time=0.01
    --benchmark_filter=/1/50$)
endif()
