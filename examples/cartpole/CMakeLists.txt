# The cart-pole problem, compiled once for the program, its tests and the benchmarks
# (cartpole_model.hpp declares it extern for every other file).
add_library(cartpole_problem STATIC cartpole_instantiation.cpp)
target_include_directories(cartpole_problem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cartpole_problem PUBLIC collo::collo)
target_compile_options(cartpole_problem PRIVATE ${COLLO_WARNING_FLAGS})

if(COLLO_BUILD_EXAMPLES)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3 CONFIG REQUIRED)
  add_executable(cartpole cartpole.cpp)
  target_link_libraries(cartpole PRIVATE cartpole_problem collo::collo CLI11::CLI11
    nlohmann_json::nlohmann_json
    $<TARGET_NAME_IF_EXISTS:collo::ipopt> $<TARGET_NAME_IF_EXISTS:collo::nlopt>)
  target_compile_options(cartpole PRIVATE ${COLLO_WARNING_FLAGS})
endif()
