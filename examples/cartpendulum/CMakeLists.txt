find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

add_executable(cartpendulum cartpendulum.cpp)
target_link_libraries(cartpendulum PRIVATE collo::collo CLI11::CLI11 nlohmann_json::nlohmann_json
  $<TARGET_NAME_IF_EXISTS:collo::ipopt> $<TARGET_NAME_IF_EXISTS:collo::nlopt>)
target_compile_options(cartpendulum PRIVATE ${COLLO_WARNING_FLAGS})
