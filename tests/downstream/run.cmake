# Driver for the downstream tests (see tests/CMakeLists.txt). Run with cmake -P.
#
#   MODE=install   COLLO_BINARY_DIR PREFIX
#       Wipe PREFIX and `cmake --install` the collo build tree into it.
#   MODE=consumer  SOURCE_DIR BINARY_DIR GENERATOR CXX_COMPILER BUILD_TYPE EXPECT_IPOPT
#                  [MAKE_PROGRAM] [PREFIX] [COLLO_SOURCE_DIR COLLO_WITH_IPOPT COLLO_WITH_NLOPT]
#       Wipe BINARY_DIR, configure + build the consumer in SOURCE_DIR and run its `consumer`
#       executable. With COLLO_SOURCE_DIR (add_subdirectory mode) also check that none of
#       collo's tests, examples or benchmarks were configured.
cmake_minimum_required(VERSION 3.21)

function(run)
  string(REPLACE ";" " " pretty "${ARGN}")
  message(STATUS "[downstream] ${pretty}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[downstream] failed (${rc}): ${pretty}")
  endif()
endfunction()

if(MODE STREQUAL "install")
  file(REMOVE_RECURSE "${PREFIX}")
  run("${CMAKE_COMMAND}" --install "${COLLO_BINARY_DIR}" --prefix "${PREFIX}")
  file(GLOB_RECURSE config "${PREFIX}/*/colloConfig.cmake")
  if(NOT config)
    message(FATAL_ERROR "[downstream] no colloConfig.cmake installed under ${PREFIX}")
  endif()

elseif(MODE STREQUAL "consumer")
  file(REMOVE_RECURSE "${BINARY_DIR}")
  set(args -S "${SOURCE_DIR}" -B "${BINARY_DIR}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
    "-DEXPECT_IPOPT=${EXPECT_IPOPT}")
  if(MAKE_PROGRAM)
    list(APPEND args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
  endif()
  if(PREFIX)
    list(APPEND args "-DCMAKE_PREFIX_PATH=${PREFIX}")
  endif()
  if(COLLO_SOURCE_DIR)
    list(APPEND args "-DCOLLO_SOURCE_DIR=${COLLO_SOURCE_DIR}"
      "-DCOLLO_WITH_IPOPT=${COLLO_WITH_IPOPT}" "-DCOLLO_WITH_NLOPT=${COLLO_WITH_NLOPT}")
  endif()
  run("${CMAKE_COMMAND}" ${args})
  run("${CMAKE_COMMAND}" --build "${BINARY_DIR}" --config "${BUILD_TYPE}")

  if(COLLO_SOURCE_DIR)
    foreach(dir tests examples benchmarks)
      if(EXISTS "${BINARY_DIR}/collo-build/${dir}")
        message(FATAL_ERROR "[downstream] collo's ${dir}/ was configured in add_subdirectory mode")
      endif()
    endforeach()
  endif()

  set(exe "${BINARY_DIR}/consumer")
  if(NOT EXISTS "${exe}" AND EXISTS "${BINARY_DIR}/${BUILD_TYPE}/consumer")
    set(exe "${BINARY_DIR}/${BUILD_TYPE}/consumer")  # multi-config generators
  endif()
  run("${exe}")

else()
  message(FATAL_ERROR "[downstream] unknown MODE '${MODE}'")
endif()
