# libFuzzer targets for every text the programs parse (docs/reliability.md, "Fuzzed parsers"). Clang only:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCOLLO_BUILD_FUZZERS=ON \
#         -DCOLLO_BUILD_TESTS=OFF -DCOLLO_BUILD_EXAMPLES=OFF -DCOLLO_BUILD_BENCHMARKS=OFF
# scripts/fuzz.sh builds and runs them from a copy of fuzz/corpus/<target>.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "COLLO_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
    "configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(COLLO_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                     -fno-omit-frame-pointer)
set(COLLO_FUZZ_TARGETS ipopt_setting selection integrator_name commands_csv plan_csv
  sweep_journal sweep_tasks
  CACHE INTERNAL "the fuzz targets (fuzz/<name>.fuzz.cpp, executable fuzz_<name>)")
# The sweep's two readers include the Baleka headers (and through them Ipopt's: nothing of
# Ipopt is called): compiled once, instrumented without a main, for both sweep_* targets.
if(NOT TARGET collo::ipopt)
  message(FATAL_ERROR "fuzz/sweep_readers.cpp needs Ipopt's headers (pkg-config 'ipopt')")
endif()
include(${PROJECT_SOURCE_DIR}/examples/baleka/folders.cmake)
add_library(fuzz_sweep_readers STATIC sweep_readers.cpp)
target_include_directories(fuzz_sweep_readers PRIVATE ${PROJECT_SOURCE_DIR}/examples
                                                      ${PROJECT_SOURCE_DIR}/examples/baleka
                                                      ${BALEKA_INCLUDE_DIRS})
target_link_libraries(fuzz_sweep_readers PUBLIC collo::collo collo::ipopt)
target_compile_options(fuzz_sweep_readers PRIVATE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer -g ${COLLO_WARNING_FLAGS})

foreach(name IN LISTS COLLO_FUZZ_TARGETS)
  add_executable(fuzz_${name} ${name}.fuzz.cpp)
  # The parsers live beside the programs: examples/common, examples/baleka(/simulation).
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples
                                                  ${PROJECT_SOURCE_DIR}/examples/baleka
                                                  ${BALEKA_INCLUDE_DIRS})
  target_link_libraries(fuzz_${name} PRIVATE collo::collo)
  if(name MATCHES "^sweep_")
    target_link_libraries(fuzz_${name} PRIVATE fuzz_sweep_readers)
  endif()
  target_compile_options(fuzz_${name} PRIVATE ${COLLO_FUZZ_FLAGS} -g ${COLLO_WARNING_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${COLLO_FUZZ_FLAGS})
endforeach()
