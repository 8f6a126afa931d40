find_package(Catch2 REQUIRED)
include(Catch)

# Catch2's main() is compiled once and shared by every test executable.
add_library(collo_catch_main STATIC main.cpp)
target_link_libraries(collo_catch_main PUBLIC Catch2::Catch2)
target_compile_features(collo_catch_main PUBLIC cxx_std_20)

# collo_add_test(NAME <name> [NO_UNITY] SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds executable <name> from SOURCES (relative to this directory), links it to the shared
# Catch2 main, collo::collo and LIBRARIES, and registers every Catch2 test case as "<name>:<case>".
#
# A listed source that does not exist is a configure error naming it: a test is never skipped
# silently.
# Test executables named in COLLO_SKIP_TEST_EXECUTABLES are not built (the sanitizer pass skips
# two whose code other sanitized tests run: scripts/sanitize.sh, docs/reliability.md).
set(COLLO_SKIP_TEST_EXECUTABLES "" CACHE STRING "Catch2 test executables not to build")
# Each test executable compiles as one translation unit (a CMake unity build): its files share
# one parse of Catch2, Eigen and collo and one instantiation of the problems they have in common,
# a third less compiler time for the tests (docs/architecture.md, "Compile time"). Off, each
# file is compiled alone, as a check that it includes what it uses.
option(COLLO_UNITY_TESTS "Compile each Catch2 test executable as one translation unit" ON)
function(collo_add_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "NO_UNITY" "NAME" "SOURCES;LIBRARIES")
  if(NOT arg_NAME OR NOT arg_SOURCES)
    message(FATAL_ERROR "collo_add_test: NAME and SOURCES are required")
  endif()
  if(arg_NAME IN_LIST COLLO_SKIP_TEST_EXECUTABLES)
    message(STATUS "collo: test executable '${arg_NAME}' not built (COLLO_SKIP_TEST_EXECUTABLES)")
    return()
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
  if(COLLO_UNITY_TESTS AND NOT arg_NO_UNITY)
    set_target_properties(${arg_NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  target_link_libraries(${arg_NAME} PRIVATE collo_catch_main collo::collo ${arg_LIBRARIES})
  target_compile_options(${arg_NAME} PRIVATE ${COLLO_WARNING_FLAGS})
  catch_discover_tests(${arg_NAME} TEST_PREFIX "${arg_NAME}:")
endfunction()

collo_add_test(NAME ad SOURCES ad/jet.test.cpp ad/derivatives.test.cpp ad/hessian_jet.test.cpp
  ad/sparsity_jet.test.cpp)
collo_add_test(NAME core SOURCES error.test.cpp collo_header.test.cpp solution.test.cpp
  atomic_outputs.test.cpp)
collo_add_test(NAME costs SOURCES costs/control_effort.test.cpp costs/final_time.test.cpp
  costs/terminal.test.cpp costs/integral.test.cpp)
collo_add_test(NAME integrators SOURCES integrators/radau_iia.test.cpp)
collo_add_test(NAME nlp SOURCES nlp/component.test.cpp nlp/ad_block_set.test.cpp
  nlp/sparse_nlp.test.cpp nlp/local_functions.test.cpp)
collo_add_test(NAME transcription SOURCES transcription/derivatives.test.cpp
  transcription/bad_input.test.cpp transcription/differential.test.cpp
  transcription/forward_dynamics.test.cpp transcription/grid.test.cpp
  LIBRARIES cartpole_problem cartpendulum_problem)
collo_add_test(NAME contact SOURCES contact/complementarity.test.cpp)
collo_add_test(NAME control SOURCES control/lqr.test.cpp)
collo_add_test(NAME trajectory SOURCES trajectory/stitch.test.cpp trajectory/resample.test.cpp
  trajectory/multistart.test.cpp)
# The programs' text parsers (examples/common, baleka's --select and CSV readers; fuzz/): pure
# collo, no Ipopt or MuJoCo.
collo_add_test(NAME parsers SOURCES parsers/parsers.test.cpp parsers/strict_number.test.cpp
  parsers/boundary.test.cpp)
include(${PROJECT_SOURCE_DIR}/examples/baleka/folders.cmake)
target_include_directories(parsers PRIVATE ${PROJECT_SOURCE_DIR}/examples/baleka
                                           ${BALEKA_INCLUDE_DIRS})
if(TARGET collo::ipopt)
  collo_add_test(NAME baleka_tests SOURCES examples/baleka.test.cpp
    examples/baleka_locomotion.test.cpp examples/baleka_nlp.test.cpp
    examples/baleka_input.test.cpp examples/baleka_junctions.test.cpp
    LIBRARIES baleka_problem collo::ipopt)
  collo_add_test(NAME solvers SOURCES solvers/double_integrator.test.cpp solvers/coupling.test.cpp
    solvers/isolated.test.cpp solvers/process_pool.test.cpp solvers/numerical_faults.test.cpp
    transcription/variables.test.cpp
    contact/penalty.test.cpp solvers/ipopt_registry.test.cpp
    LIBRARIES collo::ipopt)
  collo_add_test(NAME examples SOURCES examples/cartpole.test.cpp examples/cartpendulum.test.cpp
    examples/formulations.test.cpp
    LIBRARIES cartpole_problem cartpendulum_problem collo::ipopt
      $<TARGET_NAME_IF_EXISTS:collo::nlopt>)
endif()
# The mechanics tests that solve (lagrangian_system) need Ipopt; the derivative and thread tests
# are pure collo.
set(mechanics_sources mechanics/structured_dynamics.test.cpp mechanics/threads.test.cpp
  mechanics/friction.test.cpp)
set(mechanics_libraries cartpendulum_problem)
if(TARGET collo::ipopt)
  list(APPEND mechanics_sources mechanics/lagrangian_system.test.cpp)
  list(APPEND mechanics_libraries collo::ipopt)
endif()
# NO_UNITY: its files instantiate different models' derivatives, so one unit shares little and
# is the build's longest compile (269 s of CPU against 247 s as three files, Release).
collo_add_test(NAME mechanics NO_UNITY SOURCES ${mechanics_sources}
  LIBRARIES ${mechanics_libraries})

# --- command-line programs: exit codes and messages -----------------------------------------
# collo_add_cli_test(NAME <name> EXIT <code> [MATCH <regex>] [NO_FILE <path>] [TIMEOUT <s>]
#                    COMMAND <program> <args...>)
#
# A bad input (EXIT 2) has a 5 s TIMEOUT unless given: it must be refused before any work, so a
# program that starts solving instead fails the test.
function(collo_add_cli_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;EXIT;MATCH;NO_FILE;TIMEOUT" "COMMAND")
  add_test(NAME cli:${arg_NAME}
    COMMAND ${CMAKE_COMMAND} "-DEXPECT_EXIT=${arg_EXIT}" "-DEXPECT_MATCH=${arg_MATCH}"
      "-DEXPECT_NO_FILE=${arg_NO_FILE}"
      "-DCOMMAND=${arg_COMMAND}" -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake")
  if(NOT arg_TIMEOUT AND "${arg_EXIT}" STREQUAL "2")
    set(arg_TIMEOUT 5)
  endif()
  if(arg_TIMEOUT)
    set_tests_properties(cli:${arg_NAME} PROPERTIES TIMEOUT ${arg_TIMEOUT})
  endif()
endfunction()

# A regular file where a directory is expected (and the other way round), for the path checks.
set(cli_a_file "${CMAKE_CURRENT_BINARY_DIR}/cli-a-file.txt")
file(WRITE "${cli_a_file}" "not a directory\n")
set(cli_a_dir "${CMAKE_CURRENT_BINARY_DIR}")

if(TARGET baleka)
  set(bk $<TARGET_FILE:baleka>)
  collo_add_cli_test(NAME baleka-unknown-task EXIT 2 MATCH "walk" COMMAND ${bk} walk)
  collo_add_cli_test(NAME baleka-bad-integrator EXIT 2 MATCH "unknown integrator 'rk9'"
    COMMAND ${bk} high-drop --integrator rk9)
  collo_add_cli_test(NAME baleka-solver-failure EXIT 1 MATCH "Maximum_Iterations_Exceeded"
    NO_FILE ${CMAKE_CURRENT_BINARY_DIR}/baleka-failed.csv
    COMMAND ${bk} high-drop --nodes 10 --max-iter 2 --out ${CMAKE_CURRENT_BINARY_DIR}/baleka-failed.csv)
  collo_add_cli_test(NAME baleka-negative-speed EXIT 2 MATCH "--speed is -1 m/s \\(expected > 0 and <= 6 m/s"
    COMMAND ${bk} pipeline --speed -1)
  collo_add_cli_test(NAME baleka-gait-too-few-nodes EXIT 2 MATCH "expected N >= 2"
    COMMAND ${bk} gait --nodes 1)
  collo_add_cli_test(NAME baleka-unwritable-out EXIT 2 MATCH "cannot create output directory"
    COMMAND ${bk} pipeline --out /proc/collo-cannot-write-here/out)
  collo_add_cli_test(NAME baleka-existing-out EXIT 2 MATCH "exists \\(expected a new path, or --overwrite"
    COMMAND ${bk} pipeline --out ${CMAKE_CURRENT_SOURCE_DIR})
  collo_add_cli_test(NAME baleka-bad-selection EXIT 2 MATCH "unknown category 'Z'"
    COMMAND ${bk} pipeline --select Z)
  collo_add_cli_test(NAME baleka-bad-restart-timeout EXIT 2 MATCH "--restart-timeout: 0 is out of range \\(expected > 0\\)"
    COMMAND ${bk} pipeline --restart-timeout 0)
  # baleka sweep (docs/sweep.md): every axis and budget checked before any task runs.
  set(sweep_out ${CMAKE_CURRENT_BINARY_DIR}/sweep-never-written)
  collo_add_cli_test(NAME baleka-sweep-bad-speed EXIT 2 NO_FILE ${sweep_out}
    MATCH "--speeds is 9 m/s \\(expected .*<= 6 m/s"
    COMMAND ${bk} sweep --speeds 1.5,9 --out ${sweep_out})
  collo_add_cli_test(NAME baleka-sweep-bad-setup EXIT 2 NO_FILE ${sweep_out}
    MATCH "--setups has 9 at 1.5 m/s \\(expected 0 \\.\\. [0-9]+: 0 is algorithms 1-3's order"
    COMMAND ${bk} sweep --setups 1,9 --out ${sweep_out})
  collo_add_cli_test(NAME baleka-sweep-bad-integrator EXIT 2 NO_FILE ${sweep_out}
    MATCH "--integrators: unknown integrator 'rk9'"
    COMMAND ${bk} sweep --integrators bwe,rk9 --out ${sweep_out})
  collo_add_cli_test(NAME baleka-sweep-bad-nodes EXIT 2 NO_FILE ${sweep_out}
    MATCH "--nodes has 1 \\(expected 2 \\.\\."
    COMMAND ${bk} sweep --nodes 50,1 --out ${sweep_out})
  collo_add_cli_test(NAME baleka-sweep-bad-mpcc EXIT 2 NO_FILE ${sweep_out}
    MATCH "--mpcc: 'lcp' \\(expected homotopy or penalty\\)"
    COMMAND ${bk} sweep --mpcc lcp --out ${sweep_out})
  collo_add_cli_test(NAME baleka-sweep-no-out EXIT 2 MATCH "--out is required"
    COMMAND ${bk} sweep --speeds 1.5)
  collo_add_cli_test(NAME baleka-sweep-bad-timeout EXIT 2 MATCH "--task-timeout"
    COMMAND ${bk} sweep --task-timeout 0 --out ${sweep_out})
  collo_add_cli_test(NAME baleka-sweep-foreign-out EXIT 2
    MATCH "exists and holds no results.jsonl \\(expected a new or empty directory, or a sweep's"
    COMMAND ${bk} sweep --out ${CMAKE_CURRENT_SOURCE_DIR})
  set(sweep_bad_tasks "${CMAKE_CURRENT_BINARY_DIR}/sweep-bad-tasks.json")
  file(WRITE "${sweep_bad_tasks}" "{\"speeds\": [1.5], \"sedes\": [0, 1]}\n")
  collo_add_cli_test(NAME baleka-sweep-task-file-key EXIT 2 NO_FILE ${sweep_out}
    MATCH "has the key 'sedes' \\(expected budgets, integrators, mpcc, nodes"
    COMMAND ${bk} sweep --tasks ${sweep_bad_tasks} --out ${sweep_out})
  set(sweep_bad_budget "${CMAKE_CURRENT_BINARY_DIR}/sweep-bad-budget.json")
  file(WRITE "${sweep_bad_budget}" "{\"budgets\": {\"max_iter\": \"many\"}}\n")
  collo_add_cli_test(NAME baleka-sweep-task-file-type EXIT 2 NO_FILE ${sweep_out}
    MATCH "'max_iter' is \"many\" \\(not a whole number\\)"
    COMMAND ${bk} sweep --tasks ${sweep_bad_budget} --out ${sweep_out})
  collo_add_cli_test(NAME baleka-bad-parallel EXIT 2 MATCH "--parallel: 0 is out of range \\(expected > 0\\)"
    COMMAND ${bk} pipeline --threads 0)
  collo_add_cli_test(NAME baleka-topspeed-bad-step EXIT 2 MATCH "--step is 0 m/s \\(expected > 0"
    COMMAND ${bk} topspeed --step 0)
  collo_add_cli_test(NAME baleka-negative-accel-strides EXIT 2 MATCH "--accel-strides is -1 \\(expected 0 .. 17 for --accel-nodes 50"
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
  # Every option checked before any work (docs/input-checks.md), in the library's option structs
  # (GaitOptions::check, TransitionOptions::check, PipelineOptions::check, TopSpeedOptions::check)
  # and the program's file checks.
  collo_add_cli_test(NAME baleka-gait-torque-headroom-out-of-range EXIT 2
    MATCH "--torque-headroom: 40 is out of range \\(expected 0 .. 29\\)" COMMAND ${bk} gait --torque-headroom 40)
  collo_add_cli_test(NAME baleka-gait-friction-margin-negative EXIT 2
    MATCH "--friction-margin: -1 is out of range \\(expected 0 .. 0.7\\)" COMMAND ${bk} gait --friction-margin -1)
  collo_add_cli_test(NAME baleka-gait-speed-too-high EXIT 2
    MATCH "--speed is 100 m/s \\(expected >= 0 and <= 6 m/s, the fast run's class"
    COMMAND ${bk} gait --speed 100)
  collo_add_cli_test(NAME baleka-gait-speed-nan EXIT 2 MATCH "--speed: 'nan' is not a finite number"
    COMMAND ${bk} gait --speed nan)
  collo_add_cli_test(NAME baleka-gait-transition-nodes EXIT 2
    MATCH "--transition-nodes is 100 \\(expected 0 .. 24 for --nodes 50: eq. 36"
    COMMAND ${bk} gait --transition-nodes 100)
  collo_add_cli_test(NAME baleka-gait-transition-nodes-small-mesh EXIT 2
    MATCH "--transition-nodes is 6 \\(expected 0 .. 5 for --nodes 8"
    COMMAND ${bk} gait --nodes 8 --transition-nodes 6)
  collo_add_cli_test(NAME baleka-gait-negative-transition-nodes EXIT 2
    MATCH "--transition-nodes is -1" COMMAND ${bk} gait --transition-nodes -1)
  collo_add_cli_test(NAME baleka-gait-unknown-formulation EXIT 2 MATCH "--formulation"
    COMMAND ${bk} gait --formulation forward)
  collo_add_cli_test(NAME baleka-gait-knee-max EXIT 2
    MATCH "--knee-max is 200 deg \\(expected above the knee minimum 10 deg and at most 180"
    COMMAND ${bk} gait --knee-max 200)
  collo_add_cli_test(NAME baleka-gait-h-max EXIT 2
    MATCH "--h-max is 0.1 with h_min 0.5 \\(expected 0 < h_min <= h_max"
    COMMAND ${bk} gait --h-max 0.1)
  collo_add_cli_test(NAME baleka-gait-h-guess EXIT 2 MATCH "--h-guess: 'nan' is not a finite number"
    COMMAND ${bk} gait --h-guess nan)
  collo_add_cli_test(NAME baleka-gait-zero-duration EXIT 2 MATCH "--duration is 0 s \\(expected TT > 0"
    COMMAND ${bk} gait --duration 0)
  collo_add_cli_test(NAME baleka-gait-long-duration EXIT 2
    MATCH "--duration is 100 s \\(expected TT > 0, at most 10 s\\)" COMMAND ${bk} gait --duration 100)
  collo_add_cli_test(NAME baleka-gait-too-many-nodes EXIT 2
    MATCH "--nodes is 5000 \\(expected N >= 2, at most 1000\\)" COMMAND ${bk} gait --nodes 5000)
  collo_add_cli_test(NAME baleka-gait-nodes-out-of-range EXIT 2 MATCH "--nodes: 20000 is out of range \\(expected 0 .. 10000\\)"
    COMMAND ${bk} gait --nodes 20000)
  collo_add_cli_test(NAME baleka-gait-bad-schedule EXIT 2
    MATCH "--schedule 'weird' \\(expected search, dissertation or none\\)" COMMAND ${bk} gait --schedule weird)
  collo_add_cli_test(NAME baleka-gait-out-is-directory EXIT 2
    MATCH "--out '.*' is a directory \\(expected a file path\\)" COMMAND ${bk} gait --out ${cli_a_dir})
  collo_add_cli_test(NAME baleka-gait-out-missing-directory EXIT 2
    MATCH "--out '/nonexistent-dir/gait.csv': cannot open, directory '/nonexistent-dir' does not exist"
    COMMAND ${bk} gait --out /nonexistent-dir/gait.csv)
  collo_add_cli_test(NAME baleka-gait-print-level EXIT 2 MATCH "--print-level: 13 is out of range \\(expected 0 .. 12\\)"
    COMMAND ${bk} gait --print-level 13)
  collo_add_cli_test(NAME baleka-gait-negative-grf-rate EXIT 2 MATCH "--grf-rate"
    COMMAND ${bk} gait --grf-rate -5)
  collo_add_cli_test(NAME baleka-gait-bad-ipopt-setting EXIT 2
    MATCH "--ipopt 'tol' \\(expected name=value\\)" COMMAND ${bk} gait --ipopt tol)
  collo_add_cli_test(NAME baleka-task-out-is-directory EXIT 2 MATCH "--out '.*' is a directory"
    COMMAND ${bk} high-drop --out ${cli_a_dir})
  collo_add_cli_test(NAME baleka-task-too-many-nodes EXIT 2
    MATCH "--nodes is 2000 \\(expected N >= 1, at most 1000" COMMAND ${bk} low-drop --nodes 2000)
  collo_add_cli_test(NAME baleka-pipeline-speed-too-high EXIT 2
    MATCH "--speed is 7 m/s \\(expected > 0 and <= 6 m/s" COMMAND ${bk} pipeline --speed 7)
  collo_add_cli_test(NAME baleka-pipeline-zero-speed EXIT 2 MATCH "--speed is 0 m/s \\(expected > 0"
    COMMAND ${bk} pipeline --speed 0)
  collo_add_cli_test(NAME baleka-pipeline-negative-seeds EXIT 2
    MATCH "--seeds is -1 \\(expected 0 .. 1000\\)" COMMAND ${bk} pipeline --seeds -1)
  collo_add_cli_test(NAME baleka-pipeline-too-parallel EXIT 2
    MATCH "--parallel is 300 \\(expected 1 .. 256\\)" COMMAND ${bk} pipeline --threads 300)
  collo_add_cli_test(NAME baleka-pipeline-negative-seed EXIT 2 MATCH "--seed"
    COMMAND ${bk} pipeline --seed -1)
  collo_add_cli_test(NAME baleka-pipeline-seed-fraction EXIT 2
    MATCH "--seed-fraction is 2 \\(expected 0 .. 1" COMMAND ${bk} pipeline --seed-fraction 2)
  collo_add_cli_test(NAME baleka-pipeline-zero-rate EXIT 2
    MATCH "--rate is 0 Hz \\(expected 100 .. 10000 Hz\\)" COMMAND ${bk} pipeline --rate 0)
  collo_add_cli_test(NAME baleka-pipeline-huge-rate EXIT 2 MATCH "--rate is 1e\\+09 Hz"
    COMMAND ${bk} stitch --rate 1e9)
  collo_add_cli_test(NAME baleka-pipeline-search-nodes EXIT 2
    MATCH "--search-nodes is 1 \\(expected N >= 2" COMMAND ${bk} pipeline --search-nodes 1)
  collo_add_cli_test(NAME baleka-pipeline-search-seconds-nan EXIT 2 MATCH "--search-max-seconds"
    COMMAND ${bk} pipeline --search-max-seconds nan)
  collo_add_cli_test(NAME baleka-pipeline-search-setups EXIT 2
    MATCH "--search-setups has 7 \\(expected 1 .. 5, table 4's setups\\)"
    COMMAND ${bk} pipeline --search-setups 1,7)
  collo_add_cli_test(NAME baleka-pipeline-search-seeds EXIT 2 MATCH "--search-seeds"
    COMMAND ${bk} pipeline --search-seeds 0)
  collo_add_cli_test(NAME baleka-pipeline-homotopy-order EXIT 2
    MATCH "homotopy bound 2 is 0.01 \\(expected finite, > 0 and below the one before\\)"
    COMMAND ${bk} pipeline --homotopy 1e-4,1e-2)
  collo_add_cli_test(NAME baleka-gait-bad-mpcc EXIT 2 MATCH "--mpcc"
    COMMAND ${bk} gait --mpcc smooth)
  collo_add_cli_test(NAME baleka-gait-homotopy-step-iter EXIT 2
    MATCH "homotopy step budget is 0 iterations \\(expected >= 1\\)"
    COMMAND ${bk} gait --homotopy-step-iter 0)
  collo_add_cli_test(NAME baleka-gait-search-setup EXIT 2 MATCH "--search-setup"
    COMMAND ${bk} gait --search-setup 9)
  collo_add_cli_test(NAME baleka-pipeline-out-is-file EXIT 2
    MATCH "--out '.*cli-a-file.txt' is a file \\(expected a directory\\)"
    COMMAND ${bk} pipeline --out ${cli_a_file} --overwrite)
  collo_add_cli_test(NAME baleka-pipeline-huge-distance EXIT 2
    MATCH "run length is 1e\\+06 m \\(expected a finite value >= 0 and <= 1000 m"
    COMMAND ${bk} stitch --distance 1e6)
  collo_add_cli_test(NAME baleka-pipeline-distance-for-speed EXIT 2
    MATCH "--distance 900 m at --speed 0.5 m/s is a 1800 s run \\(expected at most 1000 s\\)"
    COMMAND ${bk} pipeline --distance 900 --speed 0.5)
  collo_add_cli_test(NAME baleka-stitch-too-many-cycles EXIT 2 MATCH "run length is 5000 cycles"
    COMMAND ${bk} stitch --cycles 5000)
  collo_add_cli_test(NAME baleka-stitch-nan-duration EXIT 2 MATCH "--duration: 'nan' is not a finite number"
    COMMAND ${bk} stitch --duration nan)
  collo_add_cli_test(NAME baleka-accelerate-too-few-nodes EXIT 2
    MATCH "--accel-nodes is 3 \\(expected N >= 4" COMMAND ${bk} accelerate --accel-nodes 3)
  collo_add_cli_test(NAME baleka-accelerate-too-many-strides EXIT 2
    MATCH "--accel-strides is 30 \\(expected 0 .. 17 for --accel-nodes 50"
    COMMAND ${bk} accelerate --accel-strides 30)
  collo_add_cli_test(NAME baleka-accelerate-nan-duration EXIT 2 MATCH "--accel-duration: 'nan' is not a finite number"
    COMMAND ${bk} accelerate --accel-duration nan)
  collo_add_cli_test(NAME baleka-decelerate-negative-duration EXIT 2
    MATCH "--decel-duration is -1 s \\(expected TT > 0" COMMAND ${bk} decelerate --decel-duration -1)
  collo_add_cli_test(NAME baleka-decelerate-huge-nodes EXIT 2 MATCH "--decel-nodes is 100000"
    COMMAND ${bk} decelerate --decel-nodes 100000)
  collo_add_cli_test(NAME baleka-decel-relaxation-above-one EXIT 2
    MATCH "--decel-relaxation is 2 \\(expected 0 .. 1" COMMAND ${bk} decelerate --decel-relaxation 2)
  collo_add_cli_test(NAME baleka-accel-torque-headroom-at-limit EXIT 2
    MATCH "--accel-torque-headroom is 30 N m \\(expected 0 .. 30 N m"
    COMMAND ${bk} accelerate --accel-torque-headroom 30)
  collo_add_cli_test(NAME baleka-match-floor-negative EXIT 2
    MATCH "--match-floor is -0.1 \\(expected 0 .. 1" COMMAND ${bk} pipeline --match-floor -0.1)
  collo_add_cli_test(NAME baleka-feasibility-iter-zero EXIT 2 MATCH "--feasibility-iter"
    COMMAND ${bk} stitch --feasibility-iter 0)
  collo_add_cli_test(NAME baleka-topspeed-start-too-high EXIT 2
    MATCH "--start is 10 m/s \\(expected > 0 and <= 6 m/s" COMMAND ${bk} topspeed --start 10)
  collo_add_cli_test(NAME baleka-topspeed-resolution-above-step EXIT 2
    MATCH "--resolution is 1 m/s \\(expected > 0 and <= --step 0.5 m/s\\)"
    COMMAND ${bk} topspeed --resolution 1)
  collo_add_cli_test(NAME baleka-topspeed-too-few-nodes EXIT 2 MATCH "--nodes is 1 \\(expected N >= 2"
    COMMAND ${bk} topspeed --nodes 1)
  collo_add_cli_test(NAME baleka-topspeed-zero-max-iter EXIT 2 MATCH "--max-iter"
    COMMAND ${bk} topspeed --max-iter 0)
endif()

# --- issue 32: one boundary (examples::guarded_main: every exception a one-line message and
# exit 2 or 1, never an abort), every output path checked before any work (the 5 s timeout of
# an exit-2 test is far below any solve), and --check-only. The /dev/null tests run with
# --check-only, which stops before any output even if the check were lost: a program that wrote
# its CSV over /dev/null (as root) would replace the system's device with a regular file.
if(TARGET baleka)
  collo_add_cli_test(NAME baleka-sweep-task-spec-not-json EXIT 2 MATCH "--spec is not JSON \\(.*parse error"
    COMMAND ${bk} sweep-task --spec nope)
  collo_add_cli_test(NAME baleka-sweep-task-spec-not-object EXIT 2 MATCH "--spec is a JSON array"
    COMMAND ${bk} sweep-task --spec [1])
  set(sweep_wrong_journal ${CMAKE_CURRENT_BINARY_DIR}/sweep-journal-wrong-type)
  file(MAKE_DIRECTORY ${sweep_wrong_journal})
  file(WRITE ${sweep_wrong_journal}/results.jsonl "{\"sweep\": 5}\n")
  collo_add_cli_test(NAME baleka-sweep-journal-wrong-type EXIT 2
    MATCH "results.jsonl' does not start with a sweep's grid"
    COMMAND ${bk} sweep --setups 1 --out ${sweep_wrong_journal})
  string(REPEAT "a" 300 cli_long_name)
  collo_add_cli_test(NAME baleka-out-name-too-long EXIT 2
    MATCH "--out '.*[.][.][.] \\([0-9]+ bytes\\)' has a name of 300 bytes \\(expected a directory path whose names are at most 255 bytes\\)"
    COMMAND ${bk} pipeline --out ${CMAKE_CURRENT_BINARY_DIR}/${cli_long_name})
  collo_add_cli_test(NAME baleka-task-out-name-too-long EXIT 2 MATCH "--out '.*' has a name of 304 bytes"
    COMMAND ${bk} high-drop --out ${CMAKE_CURRENT_BINARY_DIR}/${cli_long_name}.csv)
  foreach(sub high-drop gait pipeline sweep)
    collo_add_cli_test(NAME baleka-${sub}-empty-out EXIT 2 MATCH "--out: '' is empty \\(expected a path\\)"
      COMMAND sh -c "exec ${bk} ${sub} --out ''")
  endforeach()
  collo_add_cli_test(NAME baleka-sweep-empty-tasks EXIT 2 MATCH "--tasks: '' is empty"
    COMMAND sh -c "exec ${bk} sweep --tasks '' --out ${sweep_out}")
  collo_add_cli_test(NAME baleka-task-out-dev-null EXIT 2
    MATCH "--out '/dev/null' is a character device \\(expected a file path\\)"
    COMMAND ${bk} high-drop --out /dev/null --check-only)
  collo_add_cli_test(NAME baleka-pipeline-out-dev-null EXIT 2
    MATCH "--out '/dev/null' is a character device \\(expected a directory path\\)"
    COMMAND ${bk} pipeline --out /dev/null --check-only)
  collo_add_cli_test(NAME baleka-sweep-out-dev-null EXIT 2 MATCH "--out '/dev/null' is a character device"
    COMMAND ${bk} sweep --out /dev/null --check-only)
  # A FIFO, and a symbolic link to one, made by the test itself (sh; no ';' in a CMake list).
  # (each test its own FIFO: ctest -j runs them at once)
  set(cli_fifo ${CMAKE_CURRENT_BINARY_DIR}/cli-a-fifo)
  set(cli_fifo2 ${CMAKE_CURRENT_BINARY_DIR}/cli-a-fifo-behind-a-link)
  set(cli_fifo_link ${CMAKE_CURRENT_BINARY_DIR}/cli-a-link-to-a-fifo)
  collo_add_cli_test(NAME baleka-gait-out-fifo EXIT 2 MATCH "--out '.*cli-a-fifo' is a FIFO \\(expected a file path\\)"
    COMMAND sh -c "rm -f ${cli_fifo} && mkfifo ${cli_fifo} && exec ${bk} gait --out ${cli_fifo}")
  collo_add_cli_test(NAME baleka-pipeline-out-link-to-fifo EXIT 2
    MATCH "--out '.*cli-a-link-to-a-fifo' is a symbolic link to a FIFO \\(expected a directory path\\)"
    COMMAND sh -c "rm -f ${cli_fifo2} ${cli_fifo_link} && mkfifo ${cli_fifo2} && ln -s ${cli_fifo2} ${cli_fifo_link} && exec ${bk} pipeline --out ${cli_fifo_link}")
  set(cli_fifo_journal ${CMAKE_CURRENT_BINARY_DIR}/sweep-fifo-journal)
  collo_add_cli_test(NAME baleka-sweep-journal-fifo EXIT 2
    MATCH "--out: '.*sweep-fifo-journal/results.jsonl' is a FIFO \\(expected the regular file results.jsonl"
    COMMAND sh -c "rm -rf ${cli_fifo_journal} && mkdir ${cli_fifo_journal} && mkfifo ${cli_fifo_journal}/results.jsonl && exec ${bk} sweep --setups 1 --out ${cli_fifo_journal}")
  # --overwrite on a directory that is not a sweep's: refused before anything is deleted (the
  # first, refused run must leave sweep.csv; the second gives the message).
  set(cli_foreign_sweep ${CMAKE_CURRENT_BINARY_DIR}/sweep-foreign-overwrite)
  collo_add_cli_test(NAME baleka-sweep-overwrite-foreign EXIT 2
    MATCH "holds no results.jsonl and files a sweep does not write .*nothing deleted"
    COMMAND sh -c "rm -rf ${cli_foreign_sweep} && mkdir ${cli_foreign_sweep} && echo notes > ${cli_foreign_sweep}/notes.txt && echo table > ${cli_foreign_sweep}/sweep.csv && ! ${bk} sweep --setups 1 --overwrite --out ${cli_foreign_sweep} 2>/dev/null && test -f ${cli_foreign_sweep}/sweep.csv && exec ${bk} sweep --setups 1 --overwrite --out ${cli_foreign_sweep}")
  collo_add_cli_test(NAME baleka-check-only EXIT 0 MATCH "options checked:.--speed=1.5.--nodes=20"
    COMMAND ${bk} gait --speed 1.5 --nodes 20 --check-only)
  collo_add_cli_test(NAME baleka-check-only-still-refuses EXIT 2 MATCH "--speed is 9 m/s"
    COMMAND ${bk} pipeline --speed 9 --check-only)
  collo_add_cli_test(NAME baleka-negative-seed EXIT 2 MATCH "--seeds: '-1' is negative"
    COMMAND ${bk} sweep --seeds 0,-1 --out ${sweep_out})
  # Repeated and contradicting options refused by name, not ignored.
  collo_add_cli_test(NAME baleka-sweep-repeated-setup EXIT 2 NO_FILE ${sweep_out}
    MATCH "--setups has 1 twice \\(expected each setup once"
    COMMAND ${bk} sweep --setups 1,1,1 --out ${sweep_out})
  collo_add_cli_test(NAME baleka-sweep-repeated-speed EXIT 2 NO_FILE ${sweep_out}
    MATCH "--speeds has 1.5 twice" COMMAND ${bk} sweep --speeds 1.5,1.50 --out ${sweep_out})
  collo_add_cli_test(NAME baleka-pipeline-repeated-search-setup EXIT 2
    MATCH "--search-setups has 2 twice" COMMAND ${bk} pipeline --search-setups 1,2,2)
  collo_add_cli_test(NAME baleka-gait-search-setup-without-search EXIT 2
    MATCH "--search-setup 5 needs --schedule search"
    COMMAND ${bk} gait --schedule dissertation --search-setup 5)
  collo_add_cli_test(NAME baleka-gait-ipopt2-under-search EXIT 2
    MATCH "--ipopt2 with --schedule search: .* would be ignored"
    COMMAND ${bk} gait --ipopt2 tol=1e-6)
  # --ipopt / --ipopt2 against Ipopt's registered options, before any solve (issue 32: each
  # reached the solver and ended as Invalid_Option, exit 1).
  collo_add_cli_test(NAME baleka-gait-ipopt-unknown-name EXIT 2
    MATCH "--ipopt 'max_itr=5': Ipopt 3.11.9 has no option 'max_itr' .*close names: max_iter"
    COMMAND ${bk} gait --ipopt max_itr=5)
  collo_add_cli_test(NAME baleka-gait-ipopt-integer-as-number EXIT 2
    MATCH "--ipopt 'max_iter=1.5': max_iter is an integer option, given the number 1.5"
    COMMAND ${bk} gait --ipopt max_iter=1.5)
  collo_add_cli_test(NAME baleka-gait-ipopt-out-of-range EXIT 2
    MATCH "--ipopt 'tol=-1': tol is -1, out of Ipopt's range \\(expected tol > 0\\)"
    COMMAND ${bk} gait --ipopt tol=-1)
  collo_add_cli_test(NAME baleka-gait-ipopt-bad-string EXIT 2
    MATCH "--ipopt2 'mu_strategy=fast': mu_strategy is a string option.*monotone, adaptive"
    COMMAND ${bk} gait --schedule dissertation --ipopt2 mu_strategy=fast)
  collo_add_cli_test(NAME baleka-gait-ipopt-missing-solver EXIT 2
    MATCH "--ipopt2 'linear_solver=ma57': Ipopt does not start with it \\(Selected linear solver MA57 not available"
    COMMAND ${bk} gait --schedule none --ipopt2 linear_solver=ma57)
  collo_add_cli_test(NAME baleka-gait-ipopt-accepted EXIT 0
    MATCH "options checked:.*--ipopt=tol=1"
    COMMAND ${bk} gait --ipopt tol=1 --ipopt mu_strategy=monotone --check-only)
  # Bounded resources (examples/common/resource_limits.hpp, issue 32). Under ulimit -v, a gait
  # spun in OpenBLAS's allocator retry loop at 100 % CPU with no message: now it ends at once.
  collo_add_cli_test(NAME baleka-gait-ulimit-v EXIT 1 TIMEOUT 30
    MATCH "address-space limit .* is 195 MiB.*OpenBLAS would retry its allocation forever.*expected a limit of at least"
    COMMAND sh -c "ulimit -v 200000 && exec ${bk} gait --nodes 20")
  collo_add_cli_test(NAME baleka-gait-memory-limit EXIT 1 TIMEOUT 30
    MATCH "address-space limit .* is 150 MiB.*OpenBLAS"
    COMMAND ${bk} gait --nodes 20 --memory-limit 150)
  # Past --time-limit: exit 1 naming the limit, no directory and no staging left.
  set(cli_timed_out ${CMAKE_CURRENT_BINARY_DIR}/pipeline-timed-out)
  collo_add_cli_test(NAME baleka-pipeline-time-limit EXIT 1 TIMEOUT 60
    MATCH "--time-limit 2 s passed: the run was stopped \\(SIGKILL\\) after 2[.][0-9] s. its outputs are complete or absent \\(its staging removed: .*pipeline-timed-out.partial\\)"
    COMMAND sh -c "rm -rf ${cli_timed_out} ${cli_timed_out}.partial ${cli_timed_out}.lock; ${bk} pipeline --speed 1.5 --no-search --nodes 20 --accel-nodes 20 --decel-nodes 20 --cycles 1 --no-plots --no-simulate --no-animation --out ${cli_timed_out} --time-limit 2; rc=$?; if test -e ${cli_timed_out} || test -e ${cli_timed_out}.partial || test -e ${cli_timed_out}.lock; then echo 'left behind' >&2; exit 99; fi; exit $rc")
  set(sweep_float_budget "${CMAKE_CURRENT_BINARY_DIR}/sweep-float-budget.json")
  file(WRITE "${sweep_float_budget}" "{\"budgets\": {\"max_iter\": 2.7}}\n")
  collo_add_cli_test(NAME baleka-sweep-task-file-truncation EXIT 2 NO_FILE ${sweep_out}
    MATCH "'max_iter' is 2.7 \\(not a whole number\\)"
    COMMAND ${bk} sweep --tasks ${sweep_float_budget} --out ${sweep_out})
endif()
if(TARGET cartpole)
  collo_add_cli_test(NAME cartpole-empty-out EXIT 2 MATCH "--out: '' is empty"
    COMMAND sh -c "exec $<TARGET_FILE:cartpole> --out ''")
  collo_add_cli_test(NAME cartpole-out-dev-null EXIT 2 MATCH "--out '/dev/null' is a character device"
    COMMAND $<TARGET_FILE:cartpole> --out /dev/null --check-only)
  collo_add_cli_test(NAME cartpole-octal-nodes EXIT 2 MATCH "--nodes: '010' has a leading zero"
    COMMAND $<TARGET_FILE:cartpole> --nodes 010)
  collo_add_cli_test(NAME cartpole-time-limit EXIT 1 TIMEOUT 30
    MATCH "--time-limit 1 s passed: the run was stopped"
    COMMAND $<TARGET_FILE:cartpole> --nodes 5000 --time-limit 1)
  # A limit that passes the start's check and runs out in the solve: said, exit 1, no hang.
  collo_add_cli_test(NAME cartpole-memory-limit-in-solve EXIT 1 TIMEOUT 60
    MATCH "the solver ended with Insufficient_Memory.*note: this run had an address-space limit of 260 MiB"
    COMMAND $<TARGET_FILE:cartpole> --nodes 10000 --memory-limit 260)
  collo_add_cli_test(NAME cartpole-memory-limit-bad-alloc EXIT 1 TIMEOUT 60
    MATCH "out of memory \\(std::bad_alloc\\)"
    COMMAND $<TARGET_FILE:cartpole> --nodes 10000 --integrator radau8 --memory-limit 230)
  # Limits that leave room change nothing: the solve and its CSV, exit 0.
  set(cli_limited_csv ${CMAKE_CURRENT_BINARY_DIR}/cartpole-limited.csv)
  collo_add_cli_test(NAME cartpole-limits-with-room EXIT 0 TIMEOUT 30
    MATCH "Solve_Succeeded.*trajectory +.*cartpole-limited.csv"
    COMMAND sh -c "rm -f ${cli_limited_csv} && ulimit -v 400000 && $<TARGET_FILE:cartpole> --time-limit 60 --memory-limit 300 --out ${cli_limited_csv} && test -s ${cli_limited_csv}")
  if(TARGET cartpendulum)
    collo_add_cli_test(NAME cartpendulum-time-limit EXIT 1 TIMEOUT 30
      MATCH "--time-limit 1 s passed: the run was stopped"
      COMMAND $<TARGET_FILE:cartpendulum> --links 3 --nodes 1000 --time-limit 1)
  endif()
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

# --- whole pipeline runs that must hold up (tests/reliability/pipeline_runs.py): SIGKILLed at
# random moments (the output directory absent or complete), and repeated (bitwise the same).
if(TARGET baleka AND EXISTS "${COLLO_VISUALS_PYTHON}")
  foreach(group kill determinism lock)
    add_test(NAME reliability:${group}
      COMMAND ${COLLO_VISUALS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reliability/pipeline_runs.py
        ${group})
    set_tests_properties(reliability:${group} PROPERTIES TIMEOUT 1200 LABELS reliability
      ENVIRONMENT "BALEKA=$<TARGET_FILE:baleka>")
  endforeach()
endif()

# --- baleka sweep (tests/sweep/sweep_runs.py, docs/sweep.md): a 7-task grid of about 1 s tasks;
# `local` makes the table that `mpi` (mpirun --oversubscribe -np 3) must reproduce.
if(TARGET baleka AND EXISTS "${COLLO_VISUALS_PYTHON}")
  set(sweep_work "${CMAKE_CURRENT_BINARY_DIR}/sweep")
  set(sweep_groups local resume lock)
  if(BALEKA_MPIEXEC)
    list(APPEND sweep_groups mpi)
  else()
    message(STATUS "collo: sweep:mpi not registered (no MPI)")
  endif()
  foreach(group IN LISTS sweep_groups)
    add_test(NAME sweep:${group}
      COMMAND ${COLLO_VISUALS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep/sweep_runs.py ${group})
    set_tests_properties(sweep:${group} PROPERTIES TIMEOUT 300 LABELS sweep
      ENVIRONMENT "BALEKA=$<TARGET_FILE:baleka>;MPIEXEC=${BALEKA_MPIEXEC};SWEEP_WORK=${sweep_work}")
  endforeach()
  set_tests_properties(sweep:local PROPERTIES FIXTURES_SETUP sweep_table)
  if(BALEKA_MPIEXEC)
    set_tests_properties(sweep:mpi PROPERTIES FIXTURES_REQUIRED sweep_table)
  endif()
endif()

# scripts/sweep_summary.py: the success rates of a study, from a hand-written table (every outcome:
# an order stage that failed, a gait that failed, an acceleration that failed).
if(EXISTS "${COLLO_VISUALS_PYTHON}")
  add_test(NAME scripts:sweep-summary
    COMMAND ${COLLO_VISUALS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/sweep_summary.py
            ${CMAKE_CURRENT_SOURCE_DIR}/data/sweep_summary_fixture.csv --markdown)
  set_tests_properties(scripts:sweep-summary PROPERTIES PASS_REGULAR_EXPRESSION
    "[|] 1[.]5 [|] 1 [|] 3 [|] 2/3 [(]67 %[)] [|] 2/3 [(]67 %[)] [|] 1/2 [(]50 %[)] [|] 0[.]750 [(]seed 2[)] [|]\n[|] 1[.]5 [|] 4 [|] 1 [|] 1/1 [(]100 %[)] [|] 0/1 [(]0 %[)] [|] - [|] - [|]")
endif()

if(TARGET cartpole)
  set(cp $<TARGET_FILE:cartpole>)
  collo_add_cli_test(NAME cartpole-solves EXIT 0 MATCH "\"status\":\"Solve_Succeeded\""
    COMMAND ${cp} --integrator radau2 --nodes 10 --json)
  collo_add_cli_test(NAME cartpole-unknown-option EXIT 2 MATCH "--bogus"
    COMMAND ${cp} --bogus)
  collo_add_cli_test(NAME cartpole-lifted-solves EXIT 0 MATCH "\"status\":\"Solve_Succeeded\""
    COMMAND ${cp} --integrator radau2 --nodes 10 --formulation lifted --json)
  collo_add_cli_test(NAME cartpole-unknown-formulation EXIT 2 MATCH "--formulation"
    COMMAND ${cp} --formulation integral)
  collo_add_cli_test(NAME cartpole-unknown-integrator EXIT 2 MATCH "unknown integrator 'rk4'"
    COMMAND ${cp} --integrator rk4)
  collo_add_cli_test(NAME cartpole-bad-nodes EXIT 2 MATCH "0 intervals.*N >= 1"
    COMMAND ${cp} --nodes 0)
  collo_add_cli_test(NAME cartpole-bad-solver EXIT 2 MATCH "--solver"
    COMMAND ${cp} --solver cplex)
  collo_add_cli_test(NAME cartpole-zero-duration EXIT 2 MATCH "--duration: 0 is out of range \\(expected > 0\\)"
    COMMAND ${cp} --duration 0)
  collo_add_cli_test(NAME cartpole-nan-distance EXIT 2 MATCH "--distance: 'nan' is not a finite number"
    COMMAND ${cp} --distance nan)
  collo_add_cli_test(NAME cartpole-out-is-directory EXIT 2 MATCH "--out '.*' is a directory"
    COMMAND ${cp} --out ${cli_a_dir})
  collo_add_cli_test(NAME cartpole-print-level EXIT 2 MATCH "--print-level: 20 is out of range \\(expected 0 .. 12\\)"
    COMMAND ${cp} --print-level 20)
  collo_add_cli_test(NAME cartpole-too-many-nodes EXIT 2 MATCH "--nodes: 100000 is out of range \\(expected 0 .. 10000\\)"
    COMMAND ${cp} --nodes 100000)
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
  collo_add_cli_test(NAME cartpendulum-unknown-formulation EXIT 2 MATCH "--formulation"
    COMMAND ${cpn} --formulation forward)
  collo_add_cli_test(NAME cartpendulum-forward-dynamics-solves EXIT 0
    MATCH "\"status\":\"Solve_Succeeded\"" COMMAND ${cpn} --links 1 --formulation differential --json)
  collo_add_cli_test(NAME cartpendulum-negative-duration EXIT 2
    MATCH "--duration: -1 is out of range \\(expected > 0\\)" COMMAND ${cpn} --duration -1)
endif()

# --- every numeric option of every program against issue 32's 16 hostile values
# (tests/cli/hostile_numbers.py; --check-only keeps it before any solve): exit 2 with the option
# named, or "-0" run exactly as "0".
if(EXISTS "${COLLO_VISUALS_PYTHON}" AND (TARGET baleka OR TARGET cartpole OR TARGET cartpendulum))
  set(hostile_programs)
  foreach(program baleka cartpole cartpendulum)
    if(TARGET ${program})
      list(APPEND hostile_programs $<TARGET_FILE:${program}>)
    else()
      list(APPEND hostile_programs -)
    endif()
  endforeach()
  add_test(NAME cli:hostile-numbers
    COMMAND ${COLLO_VISUALS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_numbers.py
      ${hostile_programs})
  set_tests_properties(cli:hostile-numbers PROPERTIES TIMEOUT 300)
  # Every path option against hostile paths (tests/cli/hostile_paths.py, --check-only): '',
  # /dev/null, a FIFO, a symlink to it, a symlink loop, a 300-byte name, a path under a file, a
  # directory or a file of the wrong kind; each exit 2 with the option named, none a hang.
  add_test(NAME cli:hostile-paths
    COMMAND ${COLLO_VISUALS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_paths.py
      ${hostile_programs})
  set_tests_properties(cli:hostile-paths PROPERTIES TIMEOUT 120)
  # --json prints JSON only on stdout (tests/cli/json_stdout.py: small solves, about 20 s).
  add_test(NAME cli:json-stdout
    COMMAND ${COLLO_VISUALS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/json_stdout.py
      ${hostile_programs})
  set_tests_properties(cli:json-stdout PROPERTIES TIMEOUT 300)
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
    examples/baleka_sim_physics.test.cpp examples/baleka_sim_replay.test.cpp LIBRARIES baleka_sim)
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
    set(commands ${CMAKE_CURRENT_SOURCE_DIR}/data/baleka_commands_1.5.csv)
    set(sim_out ${CMAKE_CURRENT_BINARY_DIR}/baleka-sim-bad)
    collo_add_cli_test(NAME baleka-simulate-commands-is-directory EXIT 2
      MATCH "--commands '.*' is not a regular file \\(expected a readable file\\)" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${cli_a_dir} --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-missing-plan EXIT 2
      MATCH "--plan '/nonexistent/stitched.csv' cannot be opened: no such file" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --plan /nonexistent/stitched.csv --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-no-out EXIT 2 MATCH "simulate needs --out DIR"
      COMMAND ${bk} simulate --commands ${commands})
    collo_add_cli_test(NAME baleka-simulate-out-is-file EXIT 2
      MATCH "--out '.*cli-a-file.txt' is a file \\(expected a directory\\)"
      COMMAND ${bk} simulate --commands ${commands} --out ${cli_a_file})
    collo_add_cli_test(NAME baleka-simulate-zero-timestep EXIT 2
      MATCH "--timestep is 0 s \\(expected 1e-6 .. 1e-3 s\\)" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --timestep 0 --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-negative-kp EXIT 2 MATCH "--kp is -1 \\(expected finite, >= 0\\)"
      NO_FILE ${sim_out} COMMAND ${bk} simulate --commands ${commands} --kp -1 --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-huge-duration EXIT 2
      MATCH "--duration is 1e\\+09 s \\(expected finite, at most 3600 s\\)" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --duration 1e9 --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-from-plan-without-plan EXIT 2
      MATCH "--from-plan needs the plan \\(stitched.csv\\); it excludes --no-plan" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --from-plan --no-plan --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-bad-controller EXIT 2
      MATCH "unknown controller 'mpc' \\(expected pd or lqr\\)" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --controller mpc --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-noise-without-seed EXIT 2
      MATCH "--sensor-noise 0.001 needs --noise-seed N" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --sensor-noise 0.001 --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-negative-delay EXIT 2
      MATCH "--delay-ms is -1 \\(expected 0 .. 100 ms\\)" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --delay-ms -1 --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-lqr-without-plan EXIT 2
      MATCH "--controller lqr needs the plan \\(stitched.csv\\); it excludes --no-plan"
      NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --controller lqr --no-plan --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-gains-without-lqr EXIT 2
      MATCH "--gains '.*' needs --controller lqr" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands}
        --gains ${CMAKE_CURRENT_SOURCE_DIR}/data/baleka_gains_2rows.csv --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-gains-do-not-match EXIT 2
      MATCH "the gains have 2 rows, the commands .* \\(expected one gain per command\\)"
      NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --controller lqr
        --plan ${CMAKE_CURRENT_SOURCE_DIR}/data/baleka_stitched_1.5.csv
        --gains ${CMAKE_CURRENT_SOURCE_DIR}/data/baleka_gains_2rows.csv --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-negative-motor-friction EXIT 2
      MATCH "--motor-friction-scale is -1 \\(expected finite, 0 .. 100\\)" NO_FILE ${sim_out}
      COMMAND ${bk} simulate --commands ${commands} --motor-friction-scale -1 --out ${sim_out})
    collo_add_cli_test(NAME baleka-simulate-write-model-directory EXIT 2
      MATCH "--write-model '.*' is a directory" COMMAND ${bk} simulate --write-model ${cli_a_dir})
  endif()
endif()
