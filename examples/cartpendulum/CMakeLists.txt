# The cart-pendulum problems (n = 1, 2, 3), compiled once for the program, its tests and the
# benchmarks: every other file that includes cartpendulum_model.hpp would instantiate the chain's
# derivatives again, 20-90 s of compile time per translation unit (docs/benchmarks.md).
add_library(cartpendulum_problem STATIC cartpendulum_instantiation_1.cpp
  cartpendulum_instantiation_2.cpp cartpendulum_instantiation_3.cpp)
target_include_directories(cartpendulum_problem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cartpendulum_problem PUBLIC collo::collo)
target_compile_options(cartpendulum_problem PRIVATE ${COLLO_WARNING_FLAGS})

if(COLLO_BUILD_EXAMPLES)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3 CONFIG REQUIRED)
  add_executable(cartpendulum cartpendulum.cpp)
  target_link_libraries(cartpendulum PRIVATE cartpendulum_problem collo::collo CLI11::CLI11
    nlohmann_json::nlohmann_json
    $<TARGET_NAME_IF_EXISTS:collo::ipopt> $<TARGET_NAME_IF_EXISTS:collo::nlopt>)
  target_compile_options(cartpendulum PRIVATE ${COLLO_WARNING_FLAGS})
endif()
