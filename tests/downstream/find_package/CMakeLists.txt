# Consumer of an *installed* collo: cmake -DCMAKE_PREFIX_PATH=<collo prefix> ...
cmake_minimum_required(VERSION 3.21)
project(collo_downstream_find_package LANGUAGES CXX)

option(EXPECT_IPOPT "collo was built with Ipopt, so collo::ipopt must exist" ON)

find_package(collo 0.1 CONFIG REQUIRED)
message(STATUS "Found collo ${collo_VERSION} in ${collo_DIR}")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE collo::collo)
if(EXPECT_IPOPT)
  target_link_libraries(consumer PRIVATE collo::ipopt)
endif()
