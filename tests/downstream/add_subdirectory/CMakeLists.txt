# Consumer that vendors collo: cmake -DCOLLO_SOURCE_DIR=<collo checkout> ...
cmake_minimum_required(VERSION 3.21)
project(collo_downstream_add_subdirectory LANGUAGES CXX)

option(EXPECT_IPOPT "collo::ipopt must exist" OFF)
if(NOT COLLO_SOURCE_DIR)
  message(FATAL_ERROR "pass -DCOLLO_SOURCE_DIR=<path to collo>")
endif()

add_subdirectory(${COLLO_SOURCE_DIR} collo-build)

# Used as a subproject, collo must not build its tests, examples or benchmarks.
if(COLLO_BUILD_TESTS OR COLLO_BUILD_EXAMPLES OR COLLO_BUILD_BENCHMARKS OR TARGET collo_catch_main)
  message(FATAL_ERROR "collo enabled its tests/examples/benchmarks in add_subdirectory mode")
endif()
if(EXPECT_IPOPT AND NOT TARGET collo::ipopt)
  message(FATAL_ERROR "collo::ipopt was expected but not provided")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE collo::collo)
if(TARGET collo::ipopt)
  target_link_libraries(consumer PRIVATE collo::ipopt)
endif()
