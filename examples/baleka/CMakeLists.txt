find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

if(TARGET collo::ipopt)
  add_executable(baleka baleka.cpp)
  target_link_libraries(baleka PRIVATE collo::ipopt CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(baleka PRIVATE ${COLLO_WARNING_FLAGS})
endif()
