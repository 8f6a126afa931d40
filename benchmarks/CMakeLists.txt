find_package(benchmark REQUIRED)

# The whole suite, its results and docs/benchmarks.md: bash scripts/benchmarks.sh
# (docs/benchmarks.md says what each program measures).

# main() of every benchmark program (bench_main.cpp: --collo_* options, non-zero exit on a
# failed benchmark).
add_library(collo_bench_main STATIC bench_main.cpp)
target_link_libraries(collo_bench_main PUBLIC collo::collo benchmark::benchmark)
target_compile_options(collo_bench_main PRIVATE ${COLLO_WARNING_FLAGS})

# collo_add_benchmark(NAME <name> SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds a Google Benchmark executable linked to collo::collo, LIBRARIES and collo_bench_main.
# Run them directly, e.g. ./build/benchmarks/<name> --benchmark_min_time=0.1
function(collo_add_benchmark)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME" "SOURCES;LIBRARIES")
  if(NOT arg_NAME OR NOT arg_SOURCES)
    message(FATAL_ERROR "collo_add_benchmark: NAME and SOURCES are required")
  endif()
  add_executable(${arg_NAME} ${arg_SOURCES})
  target_link_libraries(${arg_NAME} PRIVATE collo_bench_main collo::collo ${arg_LIBRARIES})
  target_compile_options(${arg_NAME} PRIVATE ${COLLO_WARNING_FLAGS})
endfunction()

# Evaluation cost of the cart-pole and cart-pendulum NLPs.
collo_add_benchmark(NAME bench_eval SOURCES eval.bench.cpp
  LIBRARIES cartpole_problem cartpendulum_problem)
if(TARGET collo::ipopt)
  # Whole solves of the cart models (Ipopt exact / L-BFGS, NLopt SLSQP where practical).
  collo_add_benchmark(NAME bench_solve SOURCES solve.bench.cpp
    LIBRARIES cartpole_problem cartpendulum_problem collo::ipopt
      $<TARGET_NAME_IF_EXISTS:collo::nlopt>)
  # Baleka II: gait NLP evaluation and gait solves.
  collo_add_benchmark(NAME bench_baleka SOURCES baleka.bench.cpp
    LIBRARIES baleka_problem collo::ipopt)
endif()

# A short smoke run of the suite belongs to the test run: the smallest cases only, a fraction of
# a second each; numbers are not checked, but a failed solve or an empty filter fails the test.
if(COLLO_BUILD_TESTS)
  add_test(NAME benchmarks:smoke:eval COMMAND bench_eval --benchmark_min_time=0.01
    "--benchmark_filter=^eval/(cartpole|cartpendulum1)/radau[12]/N:50/")
  set(smoke_tests benchmarks:smoke:eval)
  if(TARGET bench_solve)
    add_test(NAME benchmarks:smoke:solve COMMAND bench_solve --benchmark_min_time=0.01
      --collo_reference_nodes=50
      "--benchmark_filter=^solve/(cartpole/bwe/N:25/ipopt(-lbfgs)?|cartpendulum1/radau2/N:25/ipopt)$")
    add_test(NAME benchmarks:smoke:baleka COMMAND bench_baleka --benchmark_min_time=0.01
      "--benchmark_filter=^eval/baleka/radau1/N:50/")
    list(APPEND smoke_tests benchmarks:smoke:solve benchmarks:smoke:baleka)
  endif()
  set_tests_properties(${smoke_tests} PROPERTIES LABELS "benchmarks;smoke" TIMEOUT 120)
endif()
