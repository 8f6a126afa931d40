cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
project(collo VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Tests, examples and benchmarks are only built by default when collo is the top-level project,
# never when it is pulled in through add_subdirectory() / FetchContent.
option(COLLO_WITH_IPOPT "Provide collo::ipopt when Ipopt (pkg-config 'ipopt') is found" ON)
option(COLLO_WITH_NLOPT "Provide collo::nlopt when NLopt is found" ON)
option(COLLO_WITH_MPI "Build baleka sweep's MPI mode when MPI is found (only the baleka program links it)" ON)
option(COLLO_BUILD_TESTS "Build the collo tests" ${PROJECT_IS_TOP_LEVEL})
option(COLLO_BUILD_EXAMPLES "Build the collo examples" ${PROJECT_IS_TOP_LEVEL})
option(COLLO_BUILD_BENCHMARKS "Build the collo benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(COLLO_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
# Sanitizers for collo's own tests, examples, benchmarks and fuzzers (docs/reliability.md, "Sanitizers and valgrind"),
# e.g. -DCOLLO_SANITIZE=address,undefined; never put on consumers.
set(COLLO_SANITIZE "" CACHE STRING "Sanitizers for collo's own targets, e.g. address,undefined")
# Checks to leave out of those groups, e.g. alignment,null (scripts/sanitize.sh says why).
set(COLLO_NO_SANITIZE "" CACHE STRING "Checks left out of COLLO_SANITIZE, e.g. alignment,null")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(NOT DEFINED CMAKE_CXX_EXTENSIONS)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

# Warnings for collo's own targets (tests, examples, benchmarks) only; never put on consumers.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(COLLO_WARNING_FLAGS -Wall -Wextra)
endif()

# --- collo::collo: the header-only core -----------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # collo/multistart.hpp

add_library(collo INTERFACE)
add_library(collo::collo ALIAS collo)
target_compile_features(collo INTERFACE cxx_std_20)
target_include_directories(collo INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(collo INTERFACE Eigen3::Eigen Threads::Threads)
set(COLLO_EXPORTED_TARGETS collo)

# --- collo::ipopt ---------------------------------------------------------------------------
set(COLLO_HAS_IPOPT OFF)
if(COLLO_WITH_IPOPT)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(COLLO_IPOPT QUIET IMPORTED_TARGET GLOBAL ipopt)
  endif()
  if(COLLO_IPOPT_FOUND)
    set(COLLO_HAS_IPOPT ON)
    add_library(collo_ipopt INTERFACE)
    add_library(collo::ipopt ALIAS collo_ipopt)
    set_target_properties(collo_ipopt PROPERTIES EXPORT_NAME ipopt)
    target_link_libraries(collo_ipopt INTERFACE collo PkgConfig::COLLO_IPOPT)
    target_compile_definitions(collo_ipopt INTERFACE COLLO_HAS_IPOPT=1)
    list(APPEND COLLO_EXPORTED_TARGETS collo_ipopt)
    message(STATUS "collo: Ipopt ${COLLO_IPOPT_VERSION} found, providing collo::ipopt")
  else()
    message(STATUS "collo: Ipopt (pkg-config 'ipopt') not found, collo::ipopt disabled")
  endif()
endif()

# --- collo::nlopt ---------------------------------------------------------------------------
set(COLLO_HAS_NLOPT OFF)
set(COLLO_NLOPT_TARGET "")
if(COLLO_WITH_NLOPT)
  find_package(NLopt CONFIG QUIET)
  # Debian ships two configs named NLopt: nlopt (NLopt::nlopt, C library; nlopt.hpp is a
  # header-only wrapper over it) and nlopt_cxx (NLopt::nlopt_cxx). Accept either.
  if(TARGET NLopt::nlopt)
    set(COLLO_NLOPT_TARGET NLopt::nlopt)
  elseif(TARGET NLopt::nlopt_cxx)
    set(COLLO_NLOPT_TARGET NLopt::nlopt_cxx)
  endif()
  if(COLLO_NLOPT_TARGET)
    set(COLLO_HAS_NLOPT ON)
    add_library(collo_nlopt INTERFACE)
    add_library(collo::nlopt ALIAS collo_nlopt)
    set_target_properties(collo_nlopt PROPERTIES EXPORT_NAME nlopt)
    target_link_libraries(collo_nlopt INTERFACE collo ${COLLO_NLOPT_TARGET})
    target_compile_definitions(collo_nlopt INTERFACE COLLO_HAS_NLOPT=1)
    list(APPEND COLLO_EXPORTED_TARGETS collo_nlopt)
    message(STATUS "collo: NLopt ${NLopt_VERSION} found (${COLLO_NLOPT_TARGET}), providing collo::nlopt")
  else()
    message(STATUS "collo: NLopt not found, collo::nlopt disabled")
  endif()
endif()

# --- install / package ----------------------------------------------------------------------
set(COLLO_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/collo")
install(DIRECTORY include/collo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${COLLO_EXPORTED_TARGETS} EXPORT collo-targets)
install(EXPORT collo-targets NAMESPACE collo:: FILE colloTargets.cmake
  DESTINATION ${COLLO_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/colloConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/colloConfig.cmake
  INSTALL_DESTINATION ${COLLO_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/colloConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/colloConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/colloConfigVersion.cmake
  DESTINATION ${COLLO_INSTALL_CMAKEDIR})

# --- tests / examples / benchmarks ----------------------------------------------------------
# Directory scope: only the targets defined below (collo's own) get the sanitizers; the exported
# INTERFACE targets above never carry them.
if(COLLO_SANITIZE)
  set(COLLO_SANITIZE_FLAGS -fsanitize=${COLLO_SANITIZE} -fno-sanitize-recover=all
                           -fno-omit-frame-pointer)
  if(COLLO_NO_SANITIZE)
    list(APPEND COLLO_SANITIZE_FLAGS -fno-sanitize=${COLLO_NO_SANITIZE})
  endif()
  add_compile_options(${COLLO_SANITIZE_FLAGS})
  add_link_options(${COLLO_SANITIZE_FLAGS})
  message(STATUS "collo: sanitizers ${COLLO_SANITIZE} (without: ${COLLO_NO_SANITIZE}) on collo's own targets")
endif()
# Examples first: the tests drive the example programs. The tests and benchmarks also link the
# examples' compiled problems (cartpole_problem, cartpendulum_problem, baleka_problem), so those
# directories come with either.
# Testing is enabled first: the tutorial's programs (examples/tutorial) register their own tests.
if(COLLO_BUILD_TESTS)
  enable_testing()
endif()
if(COLLO_BUILD_EXAMPLES)
  add_subdirectory(examples)
elseif(COLLO_BUILD_TESTS OR COLLO_BUILD_BENCHMARKS)
  add_subdirectory(examples/cartpole)
  add_subdirectory(examples/cartpendulum)
  add_subdirectory(examples/baleka)
endif()
if(COLLO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(COLLO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(COLLO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
# The API reference (docs/Doxyfile.in): cmake --build build --target docs, HTML in build/docs/html.
# Fails on any undocumented public symbol of include/collo/.
if(PROJECT_IS_TOP_LEVEL)
  find_package(Doxygen)
  if(DOXYGEN_FOUND)
    set(COLLO_DOCS_DIR "${PROJECT_BINARY_DIR}/docs")
    configure_file(docs/Doxyfile.in "${COLLO_DOCS_DIR}/Doxyfile" @ONLY)
    add_custom_target(docs
      COMMAND Doxygen::doxygen "${COLLO_DOCS_DIR}/Doxyfile"
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
      COMMENT "collo: API reference in ${COLLO_DOCS_DIR}/html (warnings are errors)"
      VERBATIM)
  else()
    message(STATUS "collo: doxygen not found, no docs target")
  endif()
endif()
