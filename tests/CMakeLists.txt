find_package(Catch2 REQUIRED)
include(Catch)

# Catch2's main() is compiled once and shared by every test executable.
add_library(collo_catch_main STATIC main.cpp)
target_link_libraries(collo_catch_main PUBLIC Catch2::Catch2)
target_compile_features(collo_catch_main PUBLIC cxx_std_20)

# collo_add_test(NAME <name> SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds executable <name> from SOURCES (relative to this directory), links it to the shared
# Catch2 main, collo::collo and LIBRARIES, and registers every Catch2 test case as "<name>:<case>".
#
# A listed source that does not exist is a configure error naming it: a test is never skipped
# silently.
function(collo_add_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME" "SOURCES;LIBRARIES")
  if(NOT arg_NAME OR NOT arg_SOURCES)
    message(FATAL_ERROR "collo_add_test: NAME and SOURCES are required")
  endif()
  set(sources "")
  foreach(src IN LISTS arg_SOURCES)
    cmake_path(ABSOLUTE_PATH src BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" OUTPUT_VARIABLE abs)
    if(NOT EXISTS "${abs}")
      message(FATAL_ERROR "collo_add_test: test '${arg_NAME}' lists ${src}, which does not exist "
        "(${abs})")
    endif()
    list(APPEND sources "${abs}")
  endforeach()
  add_executable(${arg_NAME} ${sources})
  target_link_libraries(${arg_NAME} PRIVATE collo_catch_main collo::collo ${arg_LIBRARIES})
  target_compile_options(${arg_NAME} PRIVATE ${COLLO_WARNING_FLAGS})
  catch_discover_tests(${arg_NAME} TEST_PREFIX "${arg_NAME}:")
endfunction()

collo_add_test(NAME ad SOURCES ad/jet.test.cpp ad/derivatives.test.cpp ad/hessian_jet.test.cpp)
collo_add_test(NAME core SOURCES error.test.cpp collo_header.test.cpp solution.test.cpp)
collo_add_test(NAME costs SOURCES costs/control_effort.test.cpp costs/final_time.test.cpp
  costs/terminal.test.cpp costs/integral.test.cpp)
collo_add_test(NAME integrators SOURCES integrators/radau_iia.test.cpp)
collo_add_test(NAME nlp SOURCES nlp/component.test.cpp nlp/ad_block_set.test.cpp
  nlp/sparse_nlp.test.cpp)
collo_add_test(NAME transcription SOURCES transcription/derivatives.test.cpp
  transcription/bad_input.test.cpp)
collo_add_test(NAME contact SOURCES contact/complementarity.test.cpp)
collo_add_test(NAME trajectory SOURCES trajectory/stitch.test.cpp trajectory/resample.test.cpp
  trajectory/multistart.test.cpp)
# The programs' text parsers (examples/common, baleka's --select and CSV readers; fuzz/): pure
# collo, no Ipopt or MuJoCo.
collo_add_test(NAME parsers SOURCES parsers/parsers.test.cpp)
target_include_directories(parsers PRIVATE ${PROJECT_SOURCE_DIR}/examples/baleka)
if(TARGET collo::ipopt)
  collo_add_test(NAME baleka_tests SOURCES examples/baleka.test.cpp
    examples/baleka_locomotion.test.cpp examples/baleka_nlp.test.cpp
    LIBRARIES baleka_problem collo::ipopt)
  collo_add_test(NAME solvers SOURCES solvers/double_integrator.test.cpp solvers/coupling.test.cpp
    solvers/isolated.test.cpp transcription/variables.test.cpp contact/penalty.test.cpp
    LIBRARIES collo::ipopt)
  collo_add_test(NAME examples SOURCES examples/cartpole.test.cpp examples/cartpendulum.test.cpp
    LIBRARIES collo::ipopt $<TARGET_NAME_IF_EXISTS:collo::nlopt>)
endif()
# The mechanics tests that solve (lagrangian_system) need Ipopt; the derivative and thread tests
# are pure collo.
set(mechanics_sources mechanics/structured_dynamics.test.cpp mechanics/threads.test.cpp)
set(mechanics_libraries "")
if(TARGET collo::ipopt)
  list(APPEND mechanics_sources mechanics/lagrangian_system.test.cpp)
  list(APPEND mechanics_libraries collo::ipopt)
endif()
collo_add_test(NAME mechanics SOURCES ${mechanics_sources} LIBRARIES ${mechanics_libraries})

# --- command-line programs: exit codes and messages -----------------------------------------
# collo_add_cli_test(NAME <name> EXIT <code> [MATCH <regex>] [NO_FILE <path>]
#                    COMMAND <program> <args...>)
function(collo_add_cli_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;EXIT;MATCH;NO_FILE" "COMMAND")
  add_test(NAME cli:${arg_NAME}
    COMMAND ${CMAKE_COMMAND} "-DEXPECT_EXIT=${arg_EXIT}" "-DEXPECT_MATCH=${arg_MATCH}"
      "-DEXPECT_NO_FILE=${arg_NO_FILE}"
      "-DCOMMAND=${arg_COMMAND}" -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake")
endfunction()

if(TARGET baleka)
  set(bk $<TARGET_FILE:baleka>)
  collo_add_cli_test(NAME baleka-unknown-task EXIT 2 MATCH "walk" COMMAND ${bk} walk)
  collo_add_cli_test(NAME baleka-bad-integrator EXIT 2 MATCH "unknown integrator 'rk9'"
    COMMAND ${bk} high-drop --integrator rk9)
  collo_add_cli_test(NAME baleka-solver-failure EXIT 1 MATCH "Maximum_Iterations_Exceeded"
    NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/baleka-failed.csv
    COMMAND ${bk} high-drop --nodes 10 --max-iter 2 --out ${CMAKE_CURRENT_BINARY_DIR}/baleka-failed.csv)
  collo_add_cli_test(NAME baleka-negative-speed EXIT 2 MATCH "speed is -1 m/s \\(expected > 0\\)"
    COMMAND ${bk} pipeline --speed -1)
  collo_add_cli_test(NAME baleka-gait-too-few-nodes EXIT 2 MATCH "expected N >= 2"
    COMMAND ${bk} gait --nodes 1)
  collo_add_cli_test(NAME baleka-unwritable-out EXIT 2 MATCH "cannot create output directory"
    COMMAND ${bk} pipeline --out /proc/collo-cannot-write-here/out)
  collo_add_cli_test(NAME baleka-existing-out EXIT 2 MATCH "exists \\(expected a new path, or --overwrite"
    COMMAND ${bk} pipeline --out ${CMAKE_CURRENT_SOURCE_DIR})
  collo_add_cli_test(NAME baleka-bad-selection EXIT 2 MATCH "unknown category 'Z'"
    COMMAND ${bk} pipeline --select Z)
  collo_add_cli_test(NAME baleka-topspeed-bad-step EXIT 2 MATCH "topspeed needs --start, --step and --resolution > 0"
    COMMAND ${bk} topspeed --step 0)
  collo_add_cli_test(NAME baleka-negative-accel-strides EXIT 2 MATCH "acceleration strides is -1 \\(expected >= 0\\)"
    COMMAND ${bk} accelerate --accel-strides -1 --nodes 10 --max-iter 2)
  collo_add_cli_test(NAME baleka-pipeline-failure EXIT 1 MATCH "ended with Maximum_Iterations_Exceeded; no results written"
    NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/baleka-failed-out
    COMMAND ${bk} pipeline --no-search --nodes 10 --max-iter 2 --out ${CMAKE_CURRENT_BINARY_DIR}/baleka-failed-out)
  # Run lengths, rotor model and touchdown limits are refused before any solve.
  collo_add_cli_test(NAME baleka-negative-cycles EXIT 2 MATCH "run length is -1 cycles"
    COMMAND ${bk} stitch --cycles -1)
  collo_add_cli_test(NAME baleka-negative-distance EXIT 2 MATCH "run length is -5 m"
    COMMAND ${bk} stitch --distance -5)
  collo_add_cli_test(NAME baleka-distance-and-cycles EXIT 2 MATCH "excludes"
    COMMAND ${bk} pipeline --distance 10 --cycles 2)
  collo_add_cli_test(NAME baleka-bad-rotor EXIT 2 MATCH "--rotor-inertia"
    COMMAND ${bk} gait --rotor-inertia heavy)
  collo_add_cli_test(NAME baleka-bad-touchdown-speed EXIT 2 MATCH "--touchdown-speed"
    COMMAND ${bk} gait --touchdown-speed -1)
  collo_add_cli_test(NAME baleka-touchdown-without-order EXIT 2 MATCH "needs both feet's contact orders"
    COMMAND ${bk} gait --touchdown-speed 0.5 --nodes 10)
endif()

# --- plots and animation of a run (scripts/baleka_plots.py): Debian's Python with matplotlib,
# and the animation in headless Chromium. Each group exits 77 (skipped) when its dependency is
# missing, except under CI=true, where it fails (scripts/install-deps.sh installs both).
set(COLLO_VISUALS_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib for the plot tests")
if(EXISTS "${COLLO_VISUALS_PYTHON}")
  foreach(group plots bad_input browser program)
    add_test(NAME visuals:${group}
      COMMAND ${COLLO_VISUALS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/visuals/test_visuals.py ${group})
    set_tests_properties(visuals:${group} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
      LABELS visuals)
  endforeach()
  if(TARGET baleka)
    set_tests_properties(visuals:program PROPERTIES ENVIRONMENT "BALEKA=$<TARGET_FILE:baleka>")
  endif()
else()
  message(STATUS "collo: plot tests not registered (no ${COLLO_VISUALS_PYTHON})")
endif()

if(TARGET cartpole)
  set(cp $<TARGET_FILE:cartpole>)
  collo_add_cli_test(NAME cartpole-solves EXIT 0 MATCH "\"status\":\"Solve_Succeeded\""
    COMMAND ${cp} --integrator radau2 --nodes 10 --json)
  collo_add_cli_test(NAME cartpole-unknown-option EXIT 2 MATCH "--bogus"
    COMMAND ${cp} --bogus)
  collo_add_cli_test(NAME cartpole-unknown-integrator EXIT 2 MATCH "unknown integrator 'rk4'"
    COMMAND ${cp} --integrator rk4)
  collo_add_cli_test(NAME cartpole-bad-nodes EXIT 2 MATCH "0 intervals.*N >= 1"
    COMMAND ${cp} --nodes 0)
  collo_add_cli_test(NAME cartpole-bad-solver EXIT 2 MATCH "--solver"
    COMMAND ${cp} --solver cplex)
  collo_add_cli_test(NAME cartpole-unwritable-out EXIT 2 MATCH "cannot open"
    COMMAND ${cp} --integrator bwe --nodes 10 --out /nonexistent-dir/traj.csv)
  collo_add_cli_test(NAME cartpole-solver-failure EXIT 1 MATCH "Maximum_Iterations_Exceeded"
    NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/cli-failed.csv
    COMMAND ${cp} --integrator bwe --nodes 10 --max-iter 2
      --out ${CMAKE_CURRENT_BINARY_DIR}/cli-failed.csv)
endif()

if(TARGET cartpendulum)
  set(cpn $<TARGET_FILE:cartpendulum>)
  collo_add_cli_test(NAME cartpendulum-solves EXIT 0 MATCH "\"status\":\"Solve_Succeeded\""
    COMMAND ${cpn} --links 2 --integrator radau3 --nodes 20 --json)
  collo_add_cli_test(NAME cartpendulum-bad-links EXIT 2 MATCH "--links is 4 .expected 1, 2 or 3."
    COMMAND ${cpn} --links 4)
endif()

# --- downstream: consume collo the two supported ways, from scratch, inside the build tree ----
# Each test configures, builds and runs a tiny consumer project (tests/downstream/*) with
# tests/downstream/run.cmake.
set(COLLO_DOWNSTREAM_DIR "${CMAKE_CURRENT_SOURCE_DIR}/downstream")
set(COLLO_DOWNSTREAM_BINARY_DIR "${CMAKE_BINARY_DIR}/downstream")
set(COLLO_DOWNSTREAM_PREFIX "${CMAKE_BINARY_DIR}/downstream-prefix")
if(CMAKE_BUILD_TYPE)
  set(downstream_build_type "${CMAKE_BUILD_TYPE}")
else()
  set(downstream_build_type Release)
endif()
set(downstream_common
  "-DGENERATOR=${CMAKE_GENERATOR}"
  "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
  "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
  "-DBUILD_TYPE=${downstream_build_type}"
  "-DEXPECT_IPOPT=${COLLO_HAS_IPOPT}")

# (a) find_package(collo): install into a prefix in the build tree (fixture), then consume it.
add_test(NAME downstream:install
  COMMAND ${CMAKE_COMMAND}
    -DMODE=install
    "-DCOLLO_BINARY_DIR=${CMAKE_BINARY_DIR}"
    "-DPREFIX=${COLLO_DOWNSTREAM_PREFIX}"
    -P "${COLLO_DOWNSTREAM_DIR}/run.cmake")
set_tests_properties(downstream:install PROPERTIES FIXTURES_SETUP collo_installed)

add_test(NAME downstream:find_package
  COMMAND ${CMAKE_COMMAND}
    -DMODE=consumer
    "-DSOURCE_DIR=${COLLO_DOWNSTREAM_DIR}/find_package"
    "-DBINARY_DIR=${COLLO_DOWNSTREAM_BINARY_DIR}/find_package"
    "-DPREFIX=${COLLO_DOWNSTREAM_PREFIX}"
    ${downstream_common}
    -P "${COLLO_DOWNSTREAM_DIR}/run.cmake")
set_tests_properties(downstream:find_package PROPERTIES
  FIXTURES_REQUIRED collo_installed TIMEOUT 600)

# (b) add_subdirectory(collo): collo's own tests/examples/benchmarks must stay off.
add_test(NAME downstream:add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DMODE=consumer
    "-DSOURCE_DIR=${COLLO_DOWNSTREAM_DIR}/add_subdirectory"
    "-DBINARY_DIR=${COLLO_DOWNSTREAM_BINARY_DIR}/add_subdirectory"
    "-DCOLLO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "-DCOLLO_WITH_IPOPT=${COLLO_WITH_IPOPT}"
    "-DCOLLO_WITH_NLOPT=${COLLO_WITH_NLOPT}"
    ${downstream_common}
    -P "${COLLO_DOWNSTREAM_DIR}/run.cmake")
set_tests_properties(downstream:add_subdirectory PROPERTIES TIMEOUT 600)

# Baleka II in MuJoCo (docs/simulation.md): only when MuJoCo was found.
if(TARGET baleka_sim)
  collo_add_test(NAME baleka_sim_tests SOURCES examples/baleka_sim_model.test.cpp
    examples/baleka_sim_replay.test.cpp LIBRARIES baleka_sim)
  target_compile_definitions(baleka_sim_tests PRIVATE
    BALEKA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(TARGET baleka)
    set(bk $<TARGET_FILE:baleka>)
    collo_add_cli_test(NAME baleka-simulate-bad-variant EXIT 2 MATCH "unknown variant 'boom'"
      NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/baleka-sim-bad
      COMMAND ${bk} simulate --commands ${CMAKE_CURRENT_SOURCE_DIR}/data/baleka_commands_1.5.csv
        --variant boom --out ${CMAKE_CURRENT_BINARY_DIR}/baleka-sim-bad)
    collo_add_cli_test(NAME baleka-simulate-missing-commands EXIT 2
      MATCH "'/nonexistent/commands.csv' cannot be opened"
      NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/baleka-sim-bad
      COMMAND ${bk} simulate --commands /nonexistent/commands.csv
        --out ${CMAKE_CURRENT_BINARY_DIR}/baleka-sim-bad)
    collo_add_cli_test(NAME baleka-simulate-write-model EXIT 0 MATCH "wrote .*baleka-rig.xml"
      COMMAND ${bk} simulate --write-model ${CMAKE_CURRENT_BINARY_DIR}/baleka-rig.xml)
  endif()
endif()
