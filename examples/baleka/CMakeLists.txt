# The Baleka II problem, compiled once for the program, its tests and bench_baleka: the model's
# dynamics and their derivatives (robot/baleka_instantiation.cpp) and the section 5.1 problem
# (problem/baleka_problem.cpp). Each file that includes the headers would otherwise instantiate them
# again, about 40 s of compile time per translation unit (docs/benchmarks.md).
include(folders.cmake)
add_library(baleka_problem STATIC robot/baleka_instantiation.cpp problem/baleka_problem.cpp)
target_include_directories(baleka_problem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${BALEKA_INCLUDE_DIRS})
target_link_libraries(baleka_problem PUBLIC collo::collo)
target_compile_options(baleka_problem PRIVATE ${COLLO_WARNING_FLAGS})
# These two files hold every derivative evaluation of the model, and GCC's inliner stops at its
# unit-growth limit there, leaving the dual numbers' small operators as calls. Raising the limits
# made the Jacobian about 1.6 and the Hessian about 1.25 times faster for about 8 s more compile time per file
# (docs/benchmarks.md, "NLP evaluation cost"). Not in a sanitizer build, where they buy no
# speed worth having and cost compile time (baleka_instantiation.cpp under ASan + UBSan at -O1:
# 186 s with them, 137 s without).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT COLLO_SANITIZE)
  target_compile_options(baleka_problem PRIVATE --param=inline-unit-growth=1000
                                                --param=large-function-growth=1000)
endif()

if(COLLO_BUILD_EXAMPLES AND TARGET collo::ipopt)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3 CONFIG REQUIRED)
  # The program's own files are an object library that does not depend on baleka_problem, so
  # that a parallel build compiles them beside the library instead of after it: the table of
  # subcommands (cli/baleka.cpp) and each subcommand in its own translation unit (cli/), so that an
  # edit to one subcommand, or to a header only it includes, rebuilds that one.
  add_library(baleka_cli OBJECT cli/baleka.cpp cli/common.cpp cli/tasks.cpp cli/gait.cpp
                                cli/locomotion.cpp cli/topspeed.cpp cli/sweep.cpp)
  target_include_directories(baleka_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${BALEKA_INCLUDE_DIRS})
  target_link_libraries(baleka_cli PRIVATE collo::ipopt CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(baleka_cli PRIVATE ${COLLO_WARNING_FLAGS})
  # Where the program finds scripts/baleka_plots.py (plots and animation of every run).
  target_compile_definitions(baleka_cli PRIVATE BALEKA_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
  # `baleka sweep` on MPI (docs/sweep.md): optional, only this program links it. The C bindings
  # only (FindMPI's C component needs the C language; the CXX component would link Open MPI's
  # deprecated C++ bindings).
  if(COLLO_WITH_MPI)
    include(CheckLanguage)
    check_language(C)
    if(CMAKE_C_COMPILER)
      enable_language(C)
      find_package(MPI COMPONENTS C QUIET)
    endif()
  endif()
  add_executable(baleka $<TARGET_OBJECTS:baleka_cli>)
  if(MPI_C_FOUND)
    message(STATUS "MPI ${MPI_C_VERSION} found: baleka sweep runs on mpirun")
    target_link_libraries(baleka_cli PRIVATE MPI::MPI_C)
    target_compile_definitions(baleka_cli PRIVATE BALEKA_HAS_MPI=1)
    # libmpi first, before Ipopt's MUMPS: Debian's sequential MUMPS (libdmumps_seq) exports
    # dummy MPI_Init, MPI_Comm_rank, MPI_Finalize and MPI_Wtime, and the dynamic linker binds
    # each symbol to the first library that defines it. With MUMPS first, MPI_Init would be the
    # dummy and Open MPI would abort at MPI_Comm_size ("called before MPI_INIT"). Nothing but
    # libmpi calls these four (MUMPS binds its own internally), so the order is safe for Ipopt.
    target_link_libraries(baleka PRIVATE MPI::MPI_C)
    set(BALEKA_MPIEXEC "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL "mpirun for the sweep tests")
  else()
    message(STATUS "MPI not found (or COLLO_WITH_MPI=OFF): baleka sweep runs on one machine only")
    set(BALEKA_MPIEXEC "" CACHE INTERNAL "mpirun for the sweep tests")
  endif()
  target_link_libraries(baleka PRIVATE baleka_problem collo::ipopt)
endif()

# Baleka II in MuJoCo (docs/simulation.md): an optional dependency like Ipopt. The simulation's
# own translation units include no problem template, so they build in seconds.
find_package(mujoco CONFIG QUIET)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 CONFIG QUIET)
if(TARGET mujoco::mujoco AND TARGET CLI11::CLI11 AND TARGET nlohmann_json::nlohmann_json)
  message(STATUS "MuJoCo ${mujoco_VERSION} found: baleka simulate is built")
  # Debian's libmujoco-dev 2.2.2 lists /usr/include/libqhull_r/ among its include directories
  # without depending on the package that provides it; CMake refuses a missing path.
  get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(mujoco_existing_includes "")
  foreach(dir IN LISTS mujoco_includes)
    if(EXISTS "${dir}")
      list(APPEND mujoco_existing_includes "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")
  add_library(baleka_sim STATIC simulation/baleka_sim_model.cpp simulation/baleka_sim_replay.cpp
                                simulation/baleka_sim_run.cpp simulation/baleka_sim_lqr.cpp)
  target_include_directories(baleka_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${BALEKA_INCLUDE_DIRS}
                                               ${CMAKE_CURRENT_SOURCE_DIR}/simulation)
  target_link_libraries(baleka_sim PUBLIC collo::collo mujoco::mujoco CLI11::CLI11
                                   PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(baleka_sim PUBLIC BALEKA_HAS_MUJOCO=1)
  target_compile_options(baleka_sim PRIVATE ${COLLO_WARNING_FLAGS})
elseif(NOT TARGET mujoco::mujoco)
  message(STATUS "MuJoCo not found: baleka simulate is not built")
else()
  message(STATUS "CLI11 or nlohmann_json not found: baleka simulate is not built")
endif()
if(TARGET baleka AND TARGET baleka_sim)
  target_sources(baleka_cli PRIVATE cli/simulate.cpp)
  target_link_libraries(baleka_cli PRIVATE baleka_sim)
  target_link_libraries(baleka PRIVATE baleka_sim)
endif()
